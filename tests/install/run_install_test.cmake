# cmake -DMODE=install|examples|planner_only|components -DWORK_DIR=… [-D…] -P run_install_test.cmake
#
#   install       cmake --install BUILD_DIR into WORK_DIR/prefix; check the package's files.
#   examples      build EXAMPLES_DIR against the prefix and run plan_grasp on CLOUD; run the installed CLI.
#   planner_only  on a machine view without OpenCV, MuJoCo and Embree (CMAKE_DISABLE_FIND_PACKAGE_* and
#                 CMAKE_IGNORE_PATH = HIDDEN_DIRS, '|'-separated), build EXAMPLES_DIR/planner_only
#                 (find_package(grasp COMPONENTS planner), links grasp::planner alone), run it on CLOUD, and
#                 check neither its link line nor its loaded libraries (LDD, READELF) name them
#                 (SHARED_LIBS: libgrasp is shared, so they must show the installed libgrasp_*.so).
#   components    find_package(grasp) component handling: unknown and optional components, the camera
#                 component without MuJoCo and Embree.
# The modes after install use the prefix it made (ctest fixture grasp_installed).
set(prefix "${WORK_DIR}/prefix")

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

# Like run, but the command must fail; its stdout + stderr in last_output.
function(run_expect_failure)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "should have failed but succeeded: ${ARGV}\n${out}\n${err}")
  endif()
  set(last_output "${out}\n${err}" PARENT_SCOPE)
endfunction()

# The machine view without OpenCV, MuJoCo and Embree, as configure arguments: an initial cache
# (-C) that hides their folders from every find (CMAKE_IGNORE_PATH), and the same with
# find_package of them disabled outright.
string(REPLACE "|" ";" hidden_dirs "${HIDDEN_DIRS}")
set(hidden_paths_cache "${WORK_DIR}/hidden_paths_${MODE}.cmake")  # one per mode: they run in parallel
if(NOT MODE STREQUAL "install")
  file(WRITE "${hidden_paths_cache}" "set(CMAKE_IGNORE_PATH \"${hidden_dirs}\" CACHE STRING \"\")\n")
endif()
set(hidden_view_args -C "${hidden_paths_cache}" -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON
                     -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_embree=ON)
set(forbidden_libraries "opencv|mujoco|embree")

if(MODE STREQUAL "install")
  file(REMOVE_RECURSE "${WORK_DIR}")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
  set(expected lib/cmake/grasp/graspConfig.cmake lib/cmake/grasp/graspConfigVersion.cmake
      include/grasp/planner/grasp_planner.hpp include/grasp/hull/convex_hull.hpp include/grasp/core/cloud_io.hpp
      bin/grasp lib/cmake/grasp/grasp-tools-targets.cmake)
  set(components core hull planner)
  if(BUILT_CAMERA)
    list(APPEND components camera hardware)
  endif()
  if(BUILT_SIM)
    list(APPEND components render sim workcell)
  endif()
  foreach(c IN LISTS components)
    list(APPEND expected lib/cmake/grasp/grasp-${c}-targets.cmake include/grasp/${c})
  endforeach()
  foreach(f IN LISTS expected)
    if(NOT EXISTS "${prefix}/${f}")
      message(FATAL_ERROR "install is missing ${f}")
    endif()
  endforeach()
  if(EXISTS "${prefix}/lib/cmake/grasp/graspTargets.cmake")
    message(FATAL_ERROR "install still has the all-in-one graspTargets.cmake")
  endif()

elseif(MODE STREQUAL "examples")
  set(dir "${WORK_DIR}/examples")
  file(REMOVE_RECURSE "${dir}")
  run(${CMAKE_COMMAND} -S "${EXAMPLES_DIR}" -B "${dir}" -G "${GENERATOR}"
      -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}"
      "-DCMAKE_CXX_FLAGS=${EXTRA_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS}")
  run(${CMAKE_COMMAND} --build "${dir}")
  run("${dir}/plan_grasp" "${CLOUD}")
  message(STATUS "plan_grasp printed:\n${last_output}")
  if(NOT last_output MATCHES "width 57\\.[0-9] mm")
    message(FATAL_ERROR "plan_grasp on the flat block should grasp across its 57 mm faces; it printed:\n${last_output}")
  endif()
  # The installed CLI runs from its prefix (RPATH to the installed libraries).
  run("${prefix}/bin/grasp" plan "${CLOUD}" --top 1)
  if(NOT last_output MATCHES "\"status\": \"ok\"")
    message(FATAL_ERROR "installed grasp plan did not report status ok:\n${last_output}")
  endif()
  if(BUILT_SIM)
    # The vision model through the package: the installed CLI captures the block in the simulated cell
    # (seed 3 rests it on the playfield), the example models the folder and plans on the model.
    set(capture "${WORK_DIR}/capture_block_3")
    file(REMOVE_RECURSE "${capture}")
    run("${prefix}/bin/grasp" capture --object block --seed 3 --output "${capture}")
    run("${dir}/model_and_plan" "${capture}")
    message(STATUS "model_and_plan printed:\n${last_output}")
    if(NOT last_output MATCHES "grasp: grip_val [0-9.]+  width 5[0-9]\\.[0-9] mm")
      message(FATAL_ERROR "model_and_plan on the captured block should grasp across its 57 mm faces; it printed:\n${last_output}")
    endif()
  endif()

elseif(MODE STREQUAL "planner_only")
  # The view really hides them: without CMAKE_DISABLE_FIND_PACKAGE_*, CMAKE_IGNORE_PATH alone
  # must make every find of them fail.
  set(probe "${WORK_DIR}/hidden_view_probe")
  file(REMOVE_RECURSE "${probe}")
  run(${CMAKE_COMMAND} -S "${PROBES_DIR}/hidden_view_probe" -B "${probe}" -G "${GENERATOR}"
      -C "${hidden_paths_cache}")

  set(dir "${WORK_DIR}/planner_only")
  file(REMOVE_RECURSE "${dir}")
  run(${CMAKE_COMMAND} -S "${EXAMPLES_DIR}/planner_only" -B "${dir}" -G "${GENERATOR}"
      -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}" ${hidden_view_args}
      "-DCMAKE_CXX_FLAGS=${EXTRA_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS}")
  foreach(package OpenCV mujoco embree)
    file(STRINGS "${dir}/CMakeCache.txt" found REGEX "^${package}_DIR:")
    if(found AND NOT found MATCHES "NOTFOUND$")
      message(FATAL_ERROR "the planner-only consumer's configure found ${package}: ${found}")
    endif()
  endforeach()
  run(${CMAKE_COMMAND} --build "${dir}" --verbose)
  string(REGEX MATCH "[^\n]*-o plan_grasp_planner_only[^\n]*" link_line "${last_output}")
  if(NOT link_line MATCHES "libgrasp_planner")
    message(FATAL_ERROR "could not find the planner-only consumer's link line (linking libgrasp_planner) in:\n${last_output}")
  endif()
  string(TOLOWER "${link_line}" link_line_lower)
  if(link_line_lower MATCHES "${forbidden_libraries}")
    message(FATAL_ERROR "the planner-only consumer links ${CMAKE_MATCH_0}:\n${link_line}")
  endif()
  set(exe "${dir}/plan_grasp_planner_only")
  run("${exe}" "${CLOUD}")
  message(STATUS "plan_grasp_planner_only printed:\n${last_output}")
  if(NOT last_output MATCHES "width 57\\.[0-9] mm")
    message(FATAL_ERROR "the planner-only consumer on the flat block should grasp across its 57 mm faces; it printed:\n${last_output}")
  endif()

  # Its direct needs (readelf) and everything it loads, transitively (ldd).
  if(NOT READELF OR NOT LDD)
    message(FATAL_ERROR "the planner-only check needs readelf and ldd (binutils, libc-bin); found '${READELF}', '${LDD}'")
  endif()
  run("${READELF}" -d "${exe}")
  set(needed "${last_output}")
  run("${LDD}" "${exe}")
  set(loaded "${last_output}")
  message(STATUS "ldd plan_grasp_planner_only:\n${loaded}")
  if(loaded MATCHES "not found")
    message(FATAL_ERROR "ldd cannot resolve every library of the planner-only consumer:\n${loaded}")
  endif()
  if(SHARED_LIBS)  # a static libgrasp is inside the executable
    if(NOT needed MATCHES "\\(NEEDED\\)[^\n]*libgrasp_planner")
      message(FATAL_ERROR "readelf -d shows no libgrasp_planner among the consumer's NEEDED entries:\n${needed}")
    endif()
    if(NOT loaded MATCHES "libgrasp_planner[^\n]*=> [^\n]*${prefix}" OR NOT loaded MATCHES "libgrasp_hull"
       OR NOT loaded MATCHES "libgrasp_core")
      message(FATAL_ERROR "ldd should show the installed libgrasp_planner, _hull and _core:\n${loaded}")
    endif()
  endif()
  string(TOLOWER "${needed}\n${loaded}" all_lower)
  if(all_lower MATCHES "lib(${forbidden_libraries})[^\n]*")
    message(FATAL_ERROR "the planner-only consumer loads ${CMAKE_MATCH_0}; it must need no OpenCV, MuJoCo or Embree:\n${loaded}")
  endif()

elseif(MODE STREQUAL "components")
  set(probe_src "${PROBES_DIR}/component_probe")
  # probe_configure(ok|fail <name> <configure args...>): configures the probe project into its own
  # folder; it must succeed (ok) or fail (fail). Its output in last_output.
  macro(probe_configure expect name)
    set(dir "${WORK_DIR}/component_probe/${name}")
    file(REMOVE_RECURSE "${dir}")
    if(${expect} STREQUAL "ok")
      run(${CMAKE_COMMAND} -S "${probe_src}" -B "${dir}" -G "${GENERATOR}" "-DCMAKE_PREFIX_PATH=${prefix}" ${ARGN})
    else()
      run_expect_failure(${CMAKE_COMMAND} -S "${probe_src}" -B "${dir}" -G "${GENERATOR}"
                         "-DCMAKE_PREFIX_PATH=${prefix}" ${ARGN})
    endif()
  endmacro()
  # expect_in / expect_not_in(<output> <regex> <what>): the regex is matched against the output with
  # each run of white space made one space (CMake wraps its error messages) and a space at the end.
  function(expect_in output regex what)
    string(REGEX REPLACE "[ \t\r\n]+" " " flat "${output} ")
    if(NOT flat MATCHES "${regex}")
      message(FATAL_ERROR "${what}: expected /${regex}/ in:\n${output}")
    endif()
  endfunction()
  function(expect_not_in output regex what)
    string(REGEX REPLACE "[ \t\r\n]+" " " flat "${output} ")
    if(flat MATCHES "${regex}")
      message(FATAL_ERROR "${what}: did not expect '${CMAKE_MATCH_0}' in:\n${output}")
    endif()
  endfunction()

  # An unknown component fails the find and says which.
  probe_configure(fail unknown "-DPROBE_REQUIRED=planner nosuch")
  expect_in("${last_output}" "unknown component 'nosuch' \\(libgrasp's components: core, hardware, camera, carving, evaluation, hull"
            "REQUIRED COMPONENTS nosuch")

  # The hidden view: planner loads; an optional camera (needs OpenCV) does not, and is reported.
  probe_configure(ok optional_camera_hidden "-DPROBE_REQUIRED=planner" "-DPROBE_OPTIONAL=camera"
                  ${hidden_view_args})
  set(out "${last_output}")
  foreach(c planner hull core)
    expect_in("${out}" "probe: target grasp::${c} " "COMPONENTS planner")
  endforeach()
  expect_in("${out}" "probe: grasp_camera_FOUND=FALSE" "OPTIONAL_COMPONENTS camera without OpenCV")
  if(BUILT_CAMERA)
    expect_in("${out}" "optional component 'camera' not loaded: its dependency OpenCV was not found"
              "OPTIONAL_COMPONENTS camera without OpenCV")
  else()
    expect_in("${out}" "optional component 'camera' is not installed: this libgrasp was built with GRASP_BUILD_CAMERA=OFF"
              "OPTIONAL_COMPONENTS camera of a build without it")
  endif()
  expect_not_in("${out}" "probe: target grasp::(camera|hardware|render|sim|workcell)" "COMPONENTS planner")
  expect_not_in("${out}" "probe: found [A-Za-z]+" "COMPONENTS planner on the hidden view")

  if(BUILT_CAMERA)
    # A required camera on the view without OpenCV fails the find, naming OpenCV.
    probe_configure(fail camera_hidden "-DPROBE_REQUIRED=camera" ${hidden_view_args})
    expect_in("${last_output}" "OpenCV" "REQUIRED COMPONENTS camera without OpenCV")
    # The camera component needs OpenCV but no MuJoCo or Embree.
    probe_configure(ok camera_without_sim "-DPROBE_REQUIRED=camera"
                    -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON -DCMAKE_DISABLE_FIND_PACKAGE_embree=ON)
    set(out "${last_output}")
    expect_in("${out}" "probe: target grasp::camera " "COMPONENTS camera")
    expect_in("${out}" "probe: target grasp::core " "COMPONENTS camera")
    expect_in("${out}" "probe: found OpenCV" "COMPONENTS camera")
    expect_not_in("${out}" "probe: target grasp::(hardware|hull|planner|render|sim|workcell)" "COMPONENTS camera")
  else()
    probe_configure(fail camera_not_built "-DPROBE_REQUIRED=camera")
    expect_in("${last_output}" "component 'camera' is not installed: this libgrasp was built with GRASP_BUILD_CAMERA=OFF"
              "COMPONENTS camera of a build without it")
  endif()
  if(NOT BUILT_SIM)
    probe_configure(fail sim_not_built "-DPROBE_REQUIRED=sim")
    expect_in("${last_output}" "component 'sim' is not installed: this libgrasp was built with GRASP_BUILD_SIM=OFF"
              "COMPONENTS sim of a build without it")
  endif()

  # Without COMPONENTS every installed component loads (the examples' find_package).
  probe_configure(ok all)
  set(out "${last_output}")
  set(all core hull planner)
  if(BUILT_CAMERA)
    list(APPEND all camera hardware)
  endif()
  if(BUILT_SIM)
    list(APPEND all render sim workcell)
  endif()
  foreach(c IN LISTS all)
    expect_in("${out}" "probe: target grasp::${c} " "find_package(grasp) without COMPONENTS")
  endforeach()

else()
  message(FATAL_ERROR "run_install_test.cmake: MODE must be install, examples, planner_only or components, not '${MODE}'")
endif()
