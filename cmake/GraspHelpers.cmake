# grasp_add_library(NAME <module> SRCS ... [PUBLIC_LINK_LIBS ...] [PRIVATE_LINK_LIBS ...])
#
# Declares the library target grasp_<module> with the alias grasp::<module>,
# installed as the package component <module>: the library, its headers
# (include/grasp/<module>/) and its own targets file grasp-<module>-targets.cmake
# (imported target grasp::<module>, whose link interface names the grasp
# components it uses). The component's dependencies are recorded for
# graspConfig.cmake (grasp_write_package_config), which loads only the requested
# components and finds only their public third-party packages. Every module is
# declared through this one helper so that they all build, warn and install the
# same way. Modules are declared in dependency order (libgrasp/CMakeLists.txt):
# a module's grasp dependencies must be declared before it.
function(grasp_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK_LIBS;PRIVATE_LINK_LIBS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SRCS)
    message(FATAL_ERROR "grasp_add_library needs NAME and SRCS")
  endif()
  if(NOT ARG_NAME IN_LIST GRASP_ALL_COMPONENTS)
    message(FATAL_ERROR "grasp_add_library: module '${ARG_NAME}' is not in GRASP_ALL_COMPONENTS "
                        "(top-level CMakeLists.txt): add it there so the package config knows it")
  endif()
  set(target grasp_${ARG_NAME})
  add_library(${target} ${ARG_SRCS})
  add_library(grasp::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${ARG_NAME}
    OUTPUT_NAME grasp_${ARG_NAME}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  grasp_set_warnings(${target})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LINK_LIBS} PRIVATE ${ARG_PRIVATE_LINK_LIBS})

  install(TARGETS ${target} EXPORT grasp-${ARG_NAME}-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT grasp-${ARG_NAME}-targets NAMESPACE grasp:: FILE grasp-${ARG_NAME}-targets.cmake
    DESTINATION "${GRASP_CMAKE_DIR}")
  if(IS_DIRECTORY "${PROJECT_SOURCE_DIR}/include/grasp/${ARG_NAME}")
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/grasp/${ARG_NAME}"
      DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/grasp")
  endif()

  # What a consumer of the installed component must find: the grasp components
  # and third-party packages of its link interface. A shared library's private
  # dependencies stay inside it; a static library passes them on to its users.
  set(interface_libs ${ARG_PUBLIC_LINK_LIBS})
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    list(APPEND interface_libs ${ARG_PRIVATE_LINK_LIBS})
  endif()
  get_property(declared GLOBAL PROPERTY GRASP_INSTALLED_COMPONENTS)
  set(grasp_deps "")
  set(packages "")
  foreach(item IN LISTS interface_libs)
    if(item MATCHES "^grasp::(.+)$")
      if(NOT CMAKE_MATCH_1 IN_LIST declared)
        message(FATAL_ERROR "grasp_add_library(${ARG_NAME}): it links ${item}, which is not declared yet: "
                            "declare the modules in dependency order (libgrasp/CMakeLists.txt)")
      endif()
      list(APPEND grasp_deps ${CMAKE_MATCH_1})
      continue()
    endif()
    _grasp_package_of_link_item("${item}" package package_component)
    if(NOT package)
      continue()  # a system library such as libdl: nothing to find
    endif()
    list(APPEND packages ${package})
    if(package_component)
      set_property(GLOBAL APPEND PROPERTY GRASP_COMPONENT_${ARG_NAME}_${package}_COMPONENTS ${package_component})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES grasp_deps)
  list(REMOVE_DUPLICATES packages)
  set_property(GLOBAL APPEND PROPERTY GRASP_INSTALLED_COMPONENTS ${ARG_NAME})
  set_property(GLOBAL PROPERTY GRASP_COMPONENT_${ARG_NAME}_GRASP_DEPS ${grasp_deps})
  set_property(GLOBAL PROPERTY GRASP_COMPONENT_${ARG_NAME}_PACKAGES ${packages})
endfunction()

# The third-party package behind a link item of a grasp module, as the installed
# config finds it (the find arguments are those of the top-level CMakeLists.txt
# and libgrasp/render, libgrasp/sim). A link item not listed here stops the
# configure: the package config could not find it for a consumer.
function(_grasp_package_of_link_item item out_package out_component)
  set(component "")
  if(item STREQUAL "Eigen3::Eigen")
    set(package Eigen3)
  elseif(item MATCHES "^opencv_([a-z0-9_]+)$")
    set(package OpenCV)
    set(component ${CMAKE_MATCH_1})
  elseif(item STREQUAL "fmt::fmt")
    set(package fmt)
  elseif(item STREQUAL "yaml-cpp")
    set(package yaml-cpp)
  elseif(item STREQUAL "CGAL::CGAL")
    set(package CGAL)
  elseif(item STREQUAL "Qhull::qhull_r")
    set(package Qhull)
  elseif(item STREQUAL "embree")
    set(package embree)
  elseif(item STREQUAL "mujoco::mujoco")
    set(package mujoco)
  elseif(item IN_LIST CMAKE_DL_LIBS)
    set(package "")
  else()
    message(FATAL_ERROR "grasp_add_library: link item '${item}' has no package in _grasp_package_of_link_item "
                        "(cmake/GraspHelpers.cmake); add it so the installed graspConfig.cmake can find it")
  endif()
  set(${out_package} "${package}" PARENT_SCOPE)
  set(${out_component} "${component}" PARENT_SCOPE)
endfunction()

# find_package arguments (version, mode) of each third-party package the
# installed config may need; the same as the build's own find_package calls.
set(GRASP_PACKAGE_FIND_ARGS_Eigen3 "3.4 NO_MODULE")
set(GRASP_PACKAGE_FIND_ARGS_OpenCV "4.6")
set(GRASP_PACKAGE_FIND_ARGS_fmt "9")
set(GRASP_PACKAGE_FIND_ARGS_yaml-cpp "0.7")
set(GRASP_PACKAGE_FIND_ARGS_CGAL "5.5")
set(GRASP_PACKAGE_FIND_ARGS_Qhull "8 CONFIG")
set(GRASP_PACKAGE_FIND_ARGS_embree "3 CONFIG")
set(GRASP_PACKAGE_FIND_ARGS_mujoco "2.2.2 CONFIG")

# grasp_write_package_config(<destination>)
#
# After every module is declared: writes and installs graspConfig.cmake (from
# cmake/graspConfig.cmake.in, with the table of installed components, their
# grasp dependencies and their packages) and graspConfigVersion.cmake.
function(grasp_write_package_config)
  get_property(installed GLOBAL PROPERTY GRASP_INSTALLED_COMPONENTS)
  macro(_grasp_table_set name)
    set(_value ${ARGN})  # a macro's ARGN is text, not a variable
    list(JOIN _value " " _value)
    string(APPEND table "set(${name} ${_value})\n")
  endmacro()
  set(table "")
  _grasp_table_set(_grasp_known_components ${GRASP_ALL_COMPONENTS})
  _grasp_table_set(_grasp_installed_components ${installed})
  foreach(c IN LISTS GRASP_ALL_COMPONENTS)
    if(NOT c IN_LIST installed)
      _grasp_table_set(_grasp_${c}_not_built_because "\"${GRASP_COMPONENT_OPTION_${c}}=OFF\"")
    endif()
  endforeach()
  set(all_packages "")
  foreach(c IN LISTS installed)
    get_property(deps GLOBAL PROPERTY GRASP_COMPONENT_${c}_GRASP_DEPS)
    get_property(packages GLOBAL PROPERTY GRASP_COMPONENT_${c}_PACKAGES)
    _grasp_table_set(_grasp_${c}_components ${deps})
    _grasp_table_set(_grasp_${c}_packages ${packages})
    foreach(p IN LISTS packages)
      get_property(pc GLOBAL PROPERTY GRASP_COMPONENT_${c}_${p}_COMPONENTS)
      if(pc)
        list(REMOVE_DUPLICATES pc)
        _grasp_table_set(_grasp_${c}_${p}_components ${pc})
      endif()
    endforeach()
    list(APPEND all_packages ${packages})
  endforeach()
  list(REMOVE_DUPLICATES all_packages)
  foreach(p IN LISTS all_packages)
    _grasp_table_set(_grasp_package_${p}_find_args ${GRASP_PACKAGE_FIND_ARGS_${p}})
  endforeach()
  set(GRASP_COMPONENT_TABLE "${table}")
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/graspConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/graspConfig.cmake" INSTALL_DESTINATION "${GRASP_CMAKE_DIR}")
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/graspConfigVersion.cmake"
    VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/graspConfig.cmake" "${PROJECT_BINARY_DIR}/graspConfigVersion.cmake"
    DESTINATION "${GRASP_CMAKE_DIR}")
endfunction()

# The warning set every grasp target compiles with.
function(grasp_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(GRASP_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# grasp_add_test(NAME <name> SRCS ... LIBS ...)
# One GoogleTest executable per module suite; its tests are discovered by ctest.
function(grasp_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  grasp_set_warnings(${ARG_NAME})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  # tests/common/: the helpers every suite shares (expect_error.hpp, eigen_expect.hpp).
  target_include_directories(${ARG_NAME} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${ARG_NAME} PRIVATE
    GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASP_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  # The tests' own code is instrumented too, although it is 60 % of that
  # build's compile time: Eigen allocates differently with and without ASan
  # (EIGEN_MALLOC_ALREADY_ALIGNED follows __SANITIZE_ADDRESS__), so a matrix
  # made in an instrumented library and freed in an uninstrumented test is a
  # bad free (tried: OracleTrial.*, Antipodal.* aborted).
  # Rendering and physics run 5–10× slower under ASan + UBSan: a rendered-image test of 60 s takes 250–300 s there.
  set(timeout 300)
  if(GRASP_SANITIZE)
    set(timeout 1200)
  endif()
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
endfunction()

# grasp_add_benchmark(NAME <name> SRCS ... LIBS ...)
# A Google Benchmark program under tests/bench/. Benchmarks are built with the
# tests but never run by ctest: docs/performance.md records their numbers.
function(grasp_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  grasp_set_warnings(${ARG_NAME})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} benchmark::benchmark_main)
  target_compile_definitions(${ARG_NAME} PRIVATE GRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
