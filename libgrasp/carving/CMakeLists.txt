# grasp::carving — the model of an unknown object from images (thesis ch. 5):
# silhouettes, the beam-based visual hull, the laser stripe and its cookie
# cutter, the capture (its folder, and the procedure that drives the
# hardware interfaces to make one). Needs core, camera, hardware's interfaces
# and OpenCV; never sim, render or MuJoCo.
grasp_add_library(NAME carving
  SRCS
    beam_model.cpp
    capture_io.cpp
    capture_procedure.cpp
    laser_refinement.cpp
    laser_stripe.cpp
    model.cpp
    silhouette.cpp
    viewpoint_calibration_io.cpp
    viewpoints.cpp
    visual_hull.cpp
    yaml_fields.cpp
  PUBLIC_LINK_LIBS grasp::core grasp::camera grasp::hardware Eigen3::Eigen opencv_core
  PRIVATE_LINK_LIBS fmt::fmt yaml-cpp opencv_imgproc opencv_imgcodecs)
