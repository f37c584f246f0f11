grasp_add_library(NAME core
  SRCS
    error.cpp
    options.cpp
    point_cloud.cpp
    random.cpp
  PUBLIC_LINK_LIBS Eigen3::Eigen
  PRIVATE_LINK_LIBS fmt::fmt yaml-cpp)
