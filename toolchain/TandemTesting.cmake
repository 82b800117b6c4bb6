# Test helpers. Labels: unit, integration, timing, vm (and tsan for the tests
# the tsan preset runs). Benchmarks are never ctest tests.
include(GoogleTest)

# The tsan preset builds only the executables of tests labelled tsan, the
# debug (sanitizer) step of scripts/test only those labelled unit.
add_custom_target(tsan_tests)
add_custom_target(unit_tests)

# tandem_gtest(NAME SOURCES ... LIBS ... LABELS ... [TIMEOUT s])
function(tandem_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE tandem::flags GTest::gtest GTest::gtest_main ${ARG_LIBS})
  # Anything but a pure unit test gets the machine to itself: timing and
  # integration tests must not compete with a parallel unit test for the cores.
  set(_serial FALSE)
  if(NOT ARG_LABELS STREQUAL "unit" AND NOT ARG_LABELS STREQUAL "unit;tsan")
    set(_serial TRUE)
  endif()
  gtest_discover_tests(${name}
    TEST_PREFIX "${name}."
    # 77: a passing test that could not judge a real-time property on this
    # host (tests/rt/host_noise.hpp); never a failure turned into a skip.
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${_serial} SKIP_RETURN_CODE 77
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60)
  if("tsan" IN_LIST ARG_LABELS)
    add_dependencies(tsan_tests ${name})
  endif()
  if("unit" IN_LIST ARG_LABELS)
    add_dependencies(unit_tests ${name})
  endif()
endfunction()
