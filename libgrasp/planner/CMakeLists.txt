set(_planner_srcs grasp_planner.cpp grasp_pose.cpp planner_options.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/antipodal_planner.cpp)  # DEV-GUARD
  list(APPEND _planner_srcs antipodal_planner.cpp)
endif()
grasp_add_library(NAME planner
  SRCS ${_planner_srcs}
  PUBLIC_LINK_LIBS grasp::hull grasp::core
  PRIVATE_LINK_LIBS fmt::fmt)
