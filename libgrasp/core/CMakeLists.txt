grasp_add_library(NAME core
  SRCS
    cloud_io.cpp
    error.cpp
    file_io.cpp
    geometry.cpp
    io_util.cpp
    mesh.cpp
    mesh_io.cpp
    options.cpp
    ply_format.cpp
    point_cloud.cpp
    random.cpp
    record_log.cpp
    resting_pose.cpp
    ring_targets.cpp
    surface_sampling.cpp
    thesis_objects.cpp
    workcell_model.cpp
  PUBLIC_LINK_LIBS Eigen3::Eigen
  PRIVATE_LINK_LIBS fmt::fmt yaml-cpp)
