# grasp_add_library(NAME <module> SRCS ... [PUBLIC_LINK_LIBS ...] [PRIVATE_LINK_LIBS ...])
#
# Declares the library target grasp_<module> with the alias grasp::<module>,
# exported (and installed) as grasp::<module>. Every module is declared through
# this one helper so that they all build, warn and install the same way.
function(grasp_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK_LIBS;PRIVATE_LINK_LIBS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SRCS)
    message(FATAL_ERROR "grasp_add_library needs NAME and SRCS")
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
  install(TARGETS ${target} EXPORT graspTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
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
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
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
