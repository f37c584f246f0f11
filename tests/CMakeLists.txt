# One GoogleTest suite per module (tests/<module>/), the CLI tests (tests/apps/),
# the install test (an outside project built against the installed package),
# and the benchmarks (tests/bench/, not run as tests).
# DEV-GUARD: the EXISTS checks let suites land one at a time; removed once all exist.
include(GoogleTest)
foreach(suite core hardware camera hull planner sim workcell apps install bench)
  if((suite STREQUAL "camera" OR suite STREQUAL "hardware") AND NOT GRASP_BUILD_CAMERA)
    continue()
  endif()
  if(suite STREQUAL "bench" AND NOT GRASP_BUILD_BENCHMARKS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
