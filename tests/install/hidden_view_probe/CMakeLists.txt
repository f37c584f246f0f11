# Proves the install test's "machine view" lacks OpenCV, MuJoCo and Embree:
# configured with the same CMAKE_IGNORE_PATH as the planner-only consumer, and
# without CMAKE_DISABLE_FIND_PACKAGE_*, none of them may be found.
cmake_minimum_required(VERSION 3.25)
project(grasp_hidden_view_probe LANGUAGES CXX)
foreach(package OpenCV mujoco embree)
  find_package(${package} CONFIG QUIET)
  if(${package}_FOUND)
    message(FATAL_ERROR "the hidden view still finds ${package} (${${package}_DIR}): CMAKE_IGNORE_PATH misses its config folder")
  endif()
endforeach()
find_path(probe_opencv_header opencv2/core/mat.hpp PATH_SUFFIXES opencv4)
if(probe_opencv_header)
  message(FATAL_ERROR "the hidden view still finds OpenCV's headers in ${probe_opencv_header}")
endif()
message(STATUS "hidden view: OpenCV, mujoco and embree are not found")
