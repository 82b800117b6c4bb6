# tests/deploy: the install layout, the systemd units and their helpers
# (README.md here). The install, upgrade and removal test in a Debian 12
# root and the arm64 check are too slow for every run: scripts/test --long.
add_test(NAME deploy.units_verify
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/units_verify.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.units_verify PROPERTIES LABELS deploy TIMEOUT 120)
