# The embedding contract: software that only plans grasps links grasp::planner
# and needs Eigen and nothing else on its machine — no OpenCV, MuJoCo or Embree.
# find_package loads grasp::planner with what it links (grasp::hull,
# grasp::core) and finds only Eigen. The install test (tests/install) builds
# this project with OpenCV, MuJoCo and Embree hidden from CMake:
#   cmake -S examples/planner_only -B build/planner_only -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(grasp_planner_only LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(grasp CONFIG REQUIRED COMPONENTS planner)

# Only the planner's components were loaded (the install test relies on this).
foreach(other camera carving hardware render sim workcell)
  if(TARGET grasp::${other})
    message(FATAL_ERROR "find_package(grasp COMPONENTS planner) also loaded grasp::${other}")
  endif()
endforeach()

# The same program as examples/plan_grasp.cpp, linked against the planner alone:
# the cloud reader and the hull come with it (grasp::core, grasp::hull).
add_executable(plan_grasp_planner_only ../plan_grasp.cpp)
target_link_libraries(plan_grasp_planner_only PRIVATE grasp::planner)
