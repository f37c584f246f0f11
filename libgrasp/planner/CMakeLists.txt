grasp_add_library(NAME planner
  SRCS
    antipodal_planner.cpp
    contact_planner.cpp
    flat_face_planner.cpp
    normal_estimation.cpp
    point_grid.cpp
    grasp_planner.cpp
    grasp_pose.cpp
    planner_options.cpp
    support.cpp
    slab_cloud.cpp
  PUBLIC_LINK_LIBS grasp::hull grasp::core
  PRIVATE_LINK_LIBS fmt::fmt)
