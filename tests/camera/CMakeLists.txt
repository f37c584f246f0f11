grasp_add_test(NAME test_camera
  SRCS
    tsai_model_test.cpp
    calibration_test.cpp
    calibration_io_test.cpp
    frames_test.cpp
    dot_grid_test.cpp
    boundary_test.cpp
    calibration_procedure_test.cpp
    golden_data_test.cpp
    opencv_peer_test.cpp
  LIBS grasp::camera grasp::core fmt::fmt opencv_imgproc opencv_calib3d opencv_imgcodecs)
