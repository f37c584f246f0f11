# grasp::evaluation — grasp evaluation (thesis ch. 7, §9.1–9.3): ring-barcode
# targets (their model file and printable sheet), HSV segmentation, morphology,
# boundary following (camera's tracer), target filtering and reading, POSIT and
# PnP, and the pose offsets of (7-1 … 7-9). Needs core, camera and OpenCV only.
grasp_add_library(NAME evaluation
  SRCS
    pose_estimation.cpp
    pose_offset.cpp
    target_detection.cpp
    target_model.cpp
  PUBLIC_LINK_LIBS grasp::core grasp::camera Eigen3::Eigen opencv_core
  PRIVATE_LINK_LIBS fmt::fmt opencv_imgproc opencv_calib3d)
