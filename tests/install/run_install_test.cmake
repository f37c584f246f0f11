# cmake -DBUILD_DIR=… -DWORK_DIR=… -DEXAMPLES_DIR=… -DCLOUD=… -P run_install_test.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(f lib/cmake/grasp/graspConfig.cmake lib/cmake/grasp/graspConfigVersion.cmake
          include/grasp/planner/grasp_planner.hpp include/grasp/hull/convex_hull.hpp bin/grasp)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install is missing ${f}")
  endif()
endforeach()

run(${CMAKE_COMMAND} -S "${EXAMPLES_DIR}" -B "${WORK_DIR}/examples" -G "${GENERATOR}"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DCMAKE_CXX_FLAGS=${EXTRA_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/examples")
run("${WORK_DIR}/examples/plan_grasp" "${CLOUD}")
message(STATUS "plan_grasp printed:\n${last_output}")
if(NOT last_output MATCHES "width 57\\.[0-9] mm")
  message(FATAL_ERROR "plan_grasp on the flat block should grasp across its 57 mm faces; it printed:\n${last_output}")
endif()
# The installed CLI runs from its prefix (RPATH to the installed libraries).
run("${prefix}/bin/grasp" plan "${CLOUD}" --top 1)
if(NOT last_output MATCHES "\"status\": \"ok\"")
  message(FATAL_ERROR "installed grasp plan did not report status ok:\n${last_output}")
endif()
