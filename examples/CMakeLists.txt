# An outside project that uses the installed libgrasp package, as a user's
# robot software would. Built by the install test (tests/install) against a
# fresh `cmake --install` of libgrasp:
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(grasp_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Without COMPONENTS every installed component loads; examples/planner_only asks
# for the planner alone and needs nothing but Eigen.
find_package(grasp CONFIG REQUIRED)

add_executable(plan_grasp plan_grasp.cpp)
target_link_libraries(plan_grasp PRIVATE grasp::planner grasp::core)

# The vision model (grasp::carving) when the package was built with the camera modules.
if(TARGET grasp::carving)
  add_executable(model_and_plan model_and_plan.cpp)
  target_link_libraries(model_and_plan PRIVATE grasp::carving grasp::planner grasp::core)
endif()
