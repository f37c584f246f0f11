# grasp::camera — Tsai camera model, coplanar calibration, dot-grid and
# chessboard detection, the §4.4 procedure, workcell frames (thesis ch. 4),
# and the §7.6.2.1 boundary follower that carving and evaluation share.
# The model headers need only Eigen; OpenCV appears in the detection headers
# (cv::Mat) and is therefore PUBLIC.
grasp_add_library(NAME camera
  SRCS
    tsai_camera.cpp
    calibration.cpp
    calibration_io.cpp
    calibration_procedure.cpp
    dot_grid.cpp
    boundary.cpp
    frames.cpp
  PUBLIC_LINK_LIBS grasp::core Eigen3::Eigen opencv_core
  PRIVATE_LINK_LIBS fmt::fmt yaml-cpp opencv_imgproc opencv_calib3d opencv_imgcodecs)
