# tests/integration/: processes and LCM end to end. Tests that use LCM run in
# a private network namespace (side_netns_run.sh) so they never collide.
set(TANDEM_NETNS ${CMAKE_CURRENT_SOURCE_DIR}/side_netns_run.sh)

# --- issue 6: LCM side process -------------------------------------------
add_executable(side_core_test side_core_test.cpp)
target_link_libraries(side_core_test PRIVATE tandem::flags tandem::side GTest::gtest GTest::gtest_main)
target_compile_definitions(side_core_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME side.core_over_lcm COMMAND ${TANDEM_NETNS} $<TARGET_FILE:side_core_test>)
set_tests_properties(side.core_over_lcm PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE)

add_executable(lcm_spy_pub lcm_spy_pub.cpp)
target_link_libraries(lcm_spy_pub PRIVATE tandem::flags tandem::side)
if(TARGET tandem_types_jar)
  add_test(NAME lcm_spy.decodes_state_under_xvfb
    COMMAND ${TANDEM_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/lcm_spy_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            $<TARGET_FILE:lcm_spy_pub>)
  set_tests_properties(lcm_spy.decodes_state_under_xvfb PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE)
endif()

add_executable(side_gap_counter side_gap_counter.cpp)
target_link_libraries(side_gap_counter PRIVATE tandem::flags tandem::side CLI11::CLI11)
if(TARGET tandem-rt AND TARGET tandem-side)
  add_test(NAME side.telemetry_60s_kill_restart
    COMMAND ${TANDEM_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/side_telemetry_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  # 77: the functional checks passed but the host was too noisy to judge
  # the real-time one (the script says why, scripts/test names it).
  set_tests_properties(side.telemetry_60s_kill_restart PROPERTIES LABELS integration TIMEOUT 150 RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77)
endif()
if(TARGET tandem-side)
  add_test(NAME side.second_instance
    COMMAND ${TANDEM_NETNS} ${CMAKE_CURRENT_SOURCE_DIR}/side_second_instance_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(side.second_instance PROPERTIES LABELS integration TIMEOUT 60)
endif()

if(TARGET tandem-rt AND TARGET tandem-side AND TARGET tandem-gains AND TARGET tandem-sim)
  add_executable(side_gains_e2e_test side_gains_e2e_test.cpp)
  target_link_libraries(side_gains_e2e_test PRIVATE tandem::flags tandem::side GTest::gtest GTest::gtest_main)
  target_compile_definitions(side_gains_e2e_test PRIVATE
    TANDEM_RT_BIN="$<TARGET_FILE:tandem-rt>" TANDEM_SIDE_BIN="$<TARGET_FILE:tandem-side>"
    TANDEM_GAINS_BIN="$<TARGET_FILE:tandem-gains>" TANDEM_SIM_BIN="$<TARGET_FILE:tandem-sim>"
    TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TANDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(side_gains_e2e_test tandem-rt tandem-side tandem-gains tandem-sim)
  add_test(NAME side.gains_matrix_e2e COMMAND ${TANDEM_NETNS} $<TARGET_FILE:side_gains_e2e_test>)
  set_tests_properties(side.gains_matrix_e2e PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# --- issue 7: the closed loop as processes over the simulated CAN bus -----
# The one judgement of "the host stopped this run" (scripts/host_noise.py)
# that the scenario tests and scripts/demo (run-scene --retry-held) share.
add_test(NAME scenario.host_noise_judgement
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/host_noise_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(scenario.host_noise_judgement PROPERTIES LABELS unit TIMEOUT 60)
if(TARGET tandem-rt AND TARGET tandem-sim)
  # case@vehicle: the case with config/vehicles/<vehicle>.toml (default romeo,
  # 9 joints); mercutio carries a 7-joint arm (10 joints, issue 14).
  foreach(case no_sim reach reach_realtime sideways turn stretch whiteboard desk payload beyond_reach silent_drive rt_killed
          rt_stalled restart_after_nmt_stop iface_down corrupt_1pct
          late_feedback busoff_recovers rt_crashed ft_saturated
          second_controller_on_a_bus
          drive_dropout stuck_drive reach@mercutio whiteboard@mercutio
          # issue 19: the arm on MIT-mode actuators (tybalt), on moteus
          # (paris), one joint on an ODrive (balthasar): docs/drives.md
          reach@tybalt whiteboard@tybalt silent_drive@tybalt
          reach@paris whiteboard@paris silent_drive@paris
          reach@balthasar silent_drive@balthasar rt_killed@tybalt rt_killed@paris rt_killed@balthasar)
    add_test(NAME scenario.${case}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scenario_test.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${case})
    # 77: every run stopped by the host (scenario_test.py says how), never a failure.
    set_tests_properties(scenario.${case} PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE
      SKIP_RETURN_CODE 77)
  endforeach()
endif()
# --- issue 15: a team carries one object, one tandem-rt per vehicle over its
# own simulated buses, on the plant clock (deterministic: no host-noise skip),
# and once on the real-time clock (77: the host stopped or held the run).
if(TARGET tandem-rt AND TARGET tandem-sim)
  foreach(case basket basket3 heavier refusals juliet_silent via_lcm realtime)
    add_test(NAME team.${case}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/team_test.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${case})
    set_tests_properties(team.${case} PROPERTIES LABELS integration TIMEOUT 600 RUN_SERIAL TRUE
      SKIP_RETURN_CODE 77)
  endforeach()
endif()
