# scripts/slurm/ on a real one-node Slurm cluster that the test starts and stops
# (scripts/slurm/local_cluster.sh; Debian's slurmctld, slurmd, slurm-client and
# munge from scripts/setup.sh): a 2-shard job array and its merge job equal the
# single-process run. It needs `grasp experiment`, so the simulator.
if(GRASP_BUILD_SIM)
  add_executable(test_slurm slurm_array_test.cpp)
  grasp_set_warnings(test_slurm)
  target_link_libraries(test_slurm PRIVATE nlohmann_json::nlohmann_json fmt::fmt GTest::gtest GTest::gtest_main)
  target_include_directories(test_slurm PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  # The wait for the jobs (s) stays under ctest's TIMEOUT, so that a hung cluster
  # fails the test and is still stopped; trials run ≈ 10× slower under ASan + UBSan.
  set(wait_s 240)
  set(timeout 360)
  if(GRASP_SANITIZE)
    set(wait_s 900)
    set(timeout 1100)
  endif()
  target_compile_definitions(test_slurm PRIVATE
    GRASP_CLI_PATH="$<TARGET_FILE:grasp_cli>"
    GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASP_SLURM_WAIT_S=${wait_s})
  add_dependencies(test_slurm grasp_cli)
  gtest_discover_tests(test_slurm DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout} LABELS slurm)
endif()
