# One GoogleTest suite per module (tests/<module>/), the CLI tests (tests/apps/),
# the install test (an outside project built against the installed package),
# and the benchmarks (tests/bench/, not run as tests).
# DEV-GUARD: the EXISTS checks let suites land one at a time; removed once all exist.
include(GoogleTest)
foreach(suite core camera hull planner apps install bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
