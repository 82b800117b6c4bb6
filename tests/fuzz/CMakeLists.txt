# tests/fuzz/: libFuzzer harnesses for what reaches tandem from outside (CAN
# frames, LCM gains and team requests) and for the configuration loaders
# (docs/fuzzing.md). Each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput and
# is built one of two ways:
#  - TANDEM_FUZZ=ON (preset fuzz, clang): the libFuzzer executable
#    fuzz_<name>, with ASan + UBSan (TANDEM_SANITIZE) and the fuzzer's
#    coverage instrumentation in every tandem library it links; the target
#    fuzz_targets builds them all and scripts/fuzz runs them;
#  - otherwise (the g++ builds): fuzz_replay_<name>, the same harness with
#    replay_main.cpp, which runs its seed corpus and its regression inputs
#    (regressions/<name>/, one per crash found) once: ctest fuzz.replay.<name>,
#    label unit, so the debug preset runs it under ASan + UBSan too.
# targets.txt (this build folder) lists each target's executable, dictionary
# and seed folders for scripts/fuzz.

set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_config_dir ${PROJECT_SOURCE_DIR}/config)

if(TANDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TANDEM_FUZZ needs clang (libFuzzer is clang's): use the fuzz preset")
  endif()
  if(NOT TANDEM_SANITIZE)
    message(FATAL_ERROR "TANDEM_FUZZ needs TANDEM_SANITIZE=ON: ASan + UBSan catch what the fuzzer reaches")
  endif()
  # Coverage feedback from the code under test, not only from the harness.
  # The tree's GCC-only warning options (msgs/: -Wno-maybe-uninitialized)
  # are unknown to clang, an error under -Werror without the second flag.
  target_compile_options(tandem_flags INTERFACE -fsanitize=fuzzer-no-link -Wno-unknown-warning-option)
  add_custom_target(fuzz_targets)

  # The scene and team loaders need eight files of control/, cooperation/ and
  # dynamics/ (rotations, trajectories, the task plan, the object model, the
  # virtual linkage, skew), not the 38 of those libraries: linking
  # tandem::scene and tandem::team would compile all of dynamics under ASan +
  # UBSan (op_space.cpp and the fixed-size files for 3..9 joints alone took
  # 8 minutes of compile with clang), far beyond the fuzz step's budget in
  # scripts/test. So the fuzz
  # build compiles the loaders from their sources with just these. A loader
  # that starts using more of them fails to link here: add the file.
  add_library(tandem_fuzz_loaders STATIC
    ${PROJECT_SOURCE_DIR}/scene/scene_file.cpp
    ${PROJECT_SOURCE_DIR}/team/team_file.cpp ${PROJECT_SOURCE_DIR}/team/team_trajectory.cpp
    ${PROJECT_SOURCE_DIR}/control/rotation.cpp ${PROJECT_SOURCE_DIR}/control/orientation_error.cpp
    ${PROJECT_SOURCE_DIR}/control/min_jerk.cpp ${PROJECT_SOURCE_DIR}/control/trajectory.cpp
    ${PROJECT_SOURCE_DIR}/control/task_plan.cpp
    ${PROJECT_SOURCE_DIR}/cooperation/object_model.cpp ${PROJECT_SOURCE_DIR}/cooperation/virtual_linkage.cpp
    ${PROJECT_SOURCE_DIR}/dynamics/spatial/skew.cpp)
  target_link_libraries(tandem_fuzz_loaders PUBLIC tandem::flags tandem::error tandem::schema Eigen3::Eigen
                                                   nlohmann_json::nlohmann_json)
  # The team gate of side/ alone, on these loaders (tandem::side would bring
  # tandem::team and so all of dynamics).
  add_library(tandem_fuzz_team_gate STATIC ${PROJECT_SOURCE_DIR}/side/team_gate.cpp)
  target_link_libraries(tandem_fuzz_team_gate PUBLIC tandem_fuzz_loaders tandem::gains_gate tandem::ipc tandem::msgs)
  set(_scene_libs tandem_fuzz_loaders)
  set(_team_libs tandem_fuzz_loaders)
  set(_team_gate_libs tandem_fuzz_team_gate)
else()
  set(_scene_libs tandem::scene tandem::control)
  set(_team_libs tandem::team)
  set(_team_gate_libs tandem::side)
  # The binary seeds of corpus/ from the real encoders (make_seeds.cpp).
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE tandem::flags tandem::drivers tandem::gains_lcm tandem::side)
  target_compile_definitions(fuzz_make_seeds PRIVATE TANDEM_FUZZ_CONFIG_DIR="${_config_dir}")
endif()

set_property(GLOBAL PROPERTY TANDEM_FUZZ_MANIFEST "")

# tandem_fuzz(NAME LIBS ... [SEEDS dir ...] [DICT file]): fuzz_NAME.cpp as a
# libFuzzer target or a replay test. Seeds: corpus/NAME/ if present, and SEEDS.
function(tandem_fuzz name)
  cmake_parse_arguments(ARG "" "DICT" "LIBS;SEEDS" ${ARGN})
  set(seeds ${ARG_SEEDS})
  if(EXISTS ${_fuzz_dir}/corpus/${name})
    list(PREPEND seeds ${_fuzz_dir}/corpus/${name})
  endif()
  set(regressions ${_fuzz_dir}/regressions/${name})
  if(TANDEM_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} fuzz_${name}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets ${exe})
    if(NOT ARG_DICT)
      set(ARG_DICT -)
    endif()
    string(JOIN "," seed_list ${seeds} ${regressions})
    set_property(GLOBAL APPEND_STRING PROPERTY TANDEM_FUZZ_MANIFEST
      "${name}\t$<TARGET_FILE:${exe}>\t${ARG_DICT}\t${seed_list}\n")
  else()
    set(exe fuzz_replay_${name})
    add_executable(${exe} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME fuzz.replay.${name} COMMAND ${exe} ${seeds} ${regressions})
    set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS unit TIMEOUT 300)
    add_dependencies(unit_tests ${exe})
  endif()
  target_link_libraries(${exe} PRIVATE tandem::flags ${ARG_LIBS})
  target_compile_definitions(${exe} PRIVATE TANDEM_FUZZ_CONFIG_DIR="${_config_dir}")
endfunction()

# Frames a node or sensor sends on the bus (drivers/).
tandem_fuzz(canopen LIBS tandem::drivers)
tandem_fuzz(pdo LIBS tandem::drivers)
tandem_fuzz(cia402_node LIBS tandem::drivers)
tandem_fuzz(base_drive LIBS tandem::drivers)
tandem_fuzz(ft_sensor LIBS tandem::drivers)
tandem_fuzz(mit_reply LIBS tandem::drivers)
tandem_fuzz(moteus_reply LIBS tandem::drivers)
tandem_fuzz(odrive_feedback LIBS tandem::drivers)
# The QDD drives' controller side on the cycle (issue 19).
tandem_fuzz(qdd_drive LIBS tandem::drivers)
# Requests from the LCM network: gains (gains/, as side/ uses it) and a team
# task with a whole team file (side/'s team gate).
tandem_fuzz(gains_request LIBS tandem::gains_lcm)
tandem_fuzz(team_task LIBS ${_team_gate_libs})
# Configuration files (vehicle/, scene/, team/).
tandem_fuzz(vehicle_file LIBS tandem::vehicle SEEDS ${_config_dir}/vehicles DICT ${_fuzz_dir}/toml.dict)
tandem_fuzz(robot_type LIBS tandem::vehicle SEEDS ${_config_dir}/robot_types DICT ${_fuzz_dir}/toml.dict)
tandem_fuzz(scene_file LIBS ${_scene_libs} SEEDS ${_config_dir}/scenes DICT ${_fuzz_dir}/toml.dict)
tandem_fuzz(team_file LIBS ${_team_libs} SEEDS ${_config_dir}/teams DICT ${_fuzz_dir}/toml.dict)

if(TANDEM_FUZZ)
  get_property(_manifest GLOBAL PROPERTY TANDEM_FUZZ_MANIFEST)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/targets.txt
    CONTENT "# name<TAB>executable<TAB>dictionary (- for none)<TAB>seed folders (comma-separated)\n${_manifest}")
endif()
