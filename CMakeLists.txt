# libgrasp — vision-guided parallel-jaw grasping of unknown objects
# (M. Irvine, "A New Approach for Robotic Grasping of Unknown Three Dimensional
# Objects", McMaster 2012). See docs/architecture.md for the module map.
cmake_minimum_required(VERSION 3.25)
project(grasp VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Parallel-jaw grasp planning for unknown objects")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build the grasp libraries as shared libraries" ON)
option(GRASP_BUILD_APPS "Build the grasp command-line tool" ON)
option(GRASP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GRASP_BUILD_CAMERA "Build grasp::camera and grasp::hardware (need OpenCV)" ON)
option(GRASP_BUILD_SIM "Build grasp::render, grasp::sim and grasp::workcell (need MuJoCo, Embree and GRASP_BUILD_CAMERA)" ON)
if(GRASP_BUILD_SIM AND NOT GRASP_BUILD_CAMERA)
  message(FATAL_ERROR "GRASP_BUILD_SIM=ON needs GRASP_BUILD_CAMERA=ON (the simulated cameras use grasp::camera's Tsai "
                      "model); turn GRASP_BUILD_SIM off as well")
endif()
option(GRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GRASP_FUZZ "Build only the libFuzzer targets of tests/fuzz and the libraries they need (clang only; docs/fuzzing.md)" OFF)
if(GRASP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASP_FUZZ=ON needs clang for libFuzzer, but the C++ compiler is ${CMAKE_CXX_COMPILER_ID} "
                        "(${CMAKE_CXX_COMPILER}): configure a fresh build folder with CC=clang CXX=clang++ "
                        "(scripts/fuzz.sh does)")
  endif()
  if(GRASP_SANITIZE)
    message(FATAL_ERROR "GRASP_FUZZ=ON already builds with ASan + UBSan: leave GRASP_SANITIZE off")
  endif()
  # Only what the fuzz targets need: core, hull, planner, hardware, camera.
  set(GRASP_BUILD_APPS OFF)
  set(GRASP_BUILD_TESTS OFF)
  set(GRASP_BUILD_BENCHMARKS OFF)
  set(GRASP_BUILD_SIM OFF)
  set(GRASP_BUILD_CAMERA ON)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(GraspHelpers)

# The installed package's components, one per library (grasp::<component>), and
# the option that builds each. find_package(grasp CONFIG COMPONENTS planner)
# loads only grasp::planner and the components it links (cmake/graspConfig.cmake.in).
set(GRASP_ALL_COMPONENTS core hardware camera carving evaluation hull planner render sim workcell)
set(GRASP_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/grasp")
foreach(c hardware camera carving evaluation)
  set(GRASP_COMPONENT_OPTION_${c} GRASP_BUILD_CAMERA)
endforeach()
foreach(c render sim workcell)
  set(GRASP_COMPONENT_OPTION_${c} GRASP_BUILD_SIM)
endforeach()

find_program(GRASP_CCACHE ccache)
if(GRASP_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${GRASP_CCACHE}")
  set(CMAKE_C_COMPILER_LAUNCHER "${GRASP_CCACHE}")
endif()

if(GRASP_FUZZ)
  # Every library is instrumented for libFuzzer's coverage and checked by ASan
  # + UBSan; the fuzz executables add -fsanitize=fuzzer (tests/fuzz).
  # -O1 (after the build type's -O3) as libFuzzer recommends: fast to build, fast enough to run.
  add_compile_options(-O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRASP_SANITIZE)
  # -g1 (after the build type's -g): line tables and function names, all a
  # sanitizer report prints, for three quarters of the compile time.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Installed libraries find their siblings next to themselves.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}:$ORIGIN")

# ---- dependencies (all from Debian 12 packages; see docs/dependencies.md) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt 9 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(Qhull 8 REQUIRED CONFIG)
if(GRASP_BUILD_CAMERA)
  find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
endif()
if(GRASP_BUILD_APPS)
  find_package(CLI11 2 REQUIRED CONFIG)
  find_package(nlohmann_json 3.11 REQUIRED)
endif()

add_subdirectory(libgrasp)
if(GRASP_FUZZ)
  # Code that no reader runs — the hull and planner, whose option tables the
  # options target needs — is compiled at -O0 without instrumentation: linked
  # in, never fuzzed, and CGAL under sanitizers would take minutes per file.
  # The camera readers link only their own sources (tests/fuzz), so the
  # calibration numerics are not built at all.
  target_compile_options(grasp_hull PRIVATE -O0 -fno-sanitize=all)
  target_compile_options(grasp_planner PRIVATE -O0 -fno-sanitize=all)
  set_target_properties(grasp_camera PROPERTIES EXCLUDE_FROM_ALL ON)
  # Likewise the evaluation library: its one reader (the target model) is compiled on its own (tests/fuzz).
  if(TARGET grasp_evaluation)
    set_target_properties(grasp_evaluation PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()
if(GRASP_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(GRASP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(GRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()

# ---- installed package: find_package(grasp CONFIG [COMPONENTS ...]) -> grasp::core, grasp::hull, ... ----
# Each library installs its own targets file and headers (grasp_add_library);
# graspConfig.cmake knows which components were built and what each needs.
grasp_write_package_config()
if(GRASP_BUILD_APPS)
  # The command-line tools, exported by apps/ as grasp::grasp_cli and grasp::grasp-make-clouds;
  # graspConfig.cmake loads them with any components (they depend on nothing at configure time).
  install(EXPORT graspTargets NAMESPACE grasp:: FILE grasp-tools-targets.cmake DESTINATION "${GRASP_CMAKE_DIR}")
endif()
