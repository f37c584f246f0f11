# The installed package is a product: install this build into a scratch
# prefix, build examples/ against it as an outside project, and run it; then
# build examples/planner_only (find_package(grasp COMPONENTS planner), links
# grasp::planner alone) on a machine view without OpenCV, MuJoCo and Embree,
# run it, and check its executable loads none of them (run_install_test.cmake).
set(_example_flags "")
if(GRASP_SANITIZE)
  set(_example_flags "-fsanitize=address,undefined")
endif()
# The folders that hold the config files (and OpenCV's headers) of the packages
# the planner-only consumer must not need; '|'-separated (a ';' would split the
# test's argument).
set(_hidden "")
foreach(_package OpenCV mujoco embree)
  if(NOT ${_package}_DIR)
    # A build without the camera or the simulator did not look for it; the machine may still have it.
    find_package(${_package} CONFIG QUIET)
  endif()
endforeach()
foreach(_dir ${OpenCV_DIR} ${OpenCV_INCLUDE_DIRS} ${mujoco_DIR} ${embree_DIR})
  if(NOT _dir)
    continue()  # <package>_DIR-NOTFOUND: not on this machine
  endif()
  get_filename_component(_dir "${_dir}" REALPATH)
  list(APPEND _hidden "${_dir}")
  # A merged /usr (/lib -> usr/lib) reaches the same folder through a second path.
  if(_dir MATCHES "^/usr(/.+)$")
    set(_alias "${CMAKE_MATCH_1}")
    get_filename_component(_alias_real "${_alias}" REALPATH)
    if(IS_DIRECTORY "${_alias}" AND _alias_real STREQUAL _dir)
      list(APPEND _hidden "${_alias}")
    endif()
  endif()
endforeach()
list(REMOVE_DUPLICATES _hidden)
list(JOIN _hidden "|" _hidden)
find_program(GRASP_LDD ldd)
find_program(GRASP_READELF readelf)
set(_script_args
  -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
  -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
  -DPROBES_DIR=${CMAKE_CURRENT_SOURCE_DIR}
  -DCLOUD=${PROJECT_SOURCE_DIR}/data/clouds/block_flat.ply
  -DEXTRA_FLAGS=${_example_flags}
  -DGENERATOR=${CMAKE_GENERATOR}
  -DHIDDEN_DIRS=${_hidden}
  -DBUILT_CAMERA=${GRASP_BUILD_CAMERA}
  -DBUILT_SIM=${GRASP_BUILD_SIM}
  -DSHARED_LIBS=${BUILD_SHARED_LIBS}
  -DLDD=${GRASP_LDD}
  -DREADELF=${GRASP_READELF})
# install.package_installs makes the prefix the others build against.
foreach(_mode install examples planner_only components)
  if(_mode STREQUAL "install")
    set(_name install.package_installs)
  elseif(_mode STREQUAL "examples")
    set(_name install.examples_build_against_installed_package)
  elseif(_mode STREQUAL "planner_only")
    set(_name install.planner_only_consumer_needs_no_opencv_mujoco_embree)
  else()
    set(_name install.package_components)
  endif()
  add_test(NAME ${_name}
    COMMAND ${CMAKE_COMMAND} -DMODE=${_mode} ${_script_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
  if(_mode STREQUAL "install")
    set_tests_properties(${_name} PROPERTIES FIXTURES_SETUP grasp_installed TIMEOUT 300)
  else()
    # The examples test also captures an object with the installed CLI: 5–10× slower under the sanitizers.
    if(GRASP_SANITIZE)
      set_tests_properties(${_name} PROPERTIES FIXTURES_REQUIRED grasp_installed TIMEOUT 1800)
    else()
      set_tests_properties(${_name} PROPERTIES FIXTURES_REQUIRED grasp_installed TIMEOUT 600)
    endif()
  endif()
endforeach()
