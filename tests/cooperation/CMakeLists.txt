# tests/cooperation/: THEORY.md 7.1–7.6 and oracle tests 23–24 (unit).
tandem_gtest(cooperation_test
  SOURCES grasp_transfer_test.cpp object_model_test.cpp augmented_object_test.cpp virtual_linkage_test.cpp
          decentralized_share_test.cpp team_law_test.cpp
  LIBS tandem::cooperation tandem::dynamics_urdf)
target_compile_definitions(cooperation_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Counts allocations with the project's guard (allocation interposition in this binary).
tandem_gtest(cooperation_alloc_test SOURCES alloc_test.cpp LIBS tandem::cooperation tandem::rt_guard)
