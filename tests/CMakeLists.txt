# One GoogleTest suite per module (tests/<module>/), the CLI tests (tests/apps/),
# the Slurm scripts on a local cluster (tests/slurm/),
# the install test (an outside project built against the installed package),
# and the benchmarks (tests/bench/, built but not run as tests).
include(GoogleTest)
add_subdirectory(core)
if(GRASP_BUILD_CAMERA)
  add_subdirectory(hardware)
  add_subdirectory(camera)
  add_subdirectory(carving)
  add_subdirectory(evaluation)
endif()
add_subdirectory(hull)
add_subdirectory(planner)
if(GRASP_BUILD_SIM)
  add_subdirectory(render)
  add_subdirectory(sim)
  add_subdirectory(workcell)
endif()
if(GRASP_BUILD_APPS)
  add_subdirectory(apps)
  add_subdirectory(install)
  add_subdirectory(slurm)  # scripts/slurm/ on a one-node Slurm cluster started by the test
endif()
add_subdirectory(fuzz)  # replay of the fuzz corpora and regressions (docs/fuzzing.md)
if(GRASP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
