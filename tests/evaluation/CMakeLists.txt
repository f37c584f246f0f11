grasp_add_test(NAME test_evaluation
  SRCS
    pose_estimation_test.cpp
    pose_offset_test.cpp
    target_model_test.cpp
  LIBS grasp::evaluation grasp::camera grasp::core fmt::fmt opencv_core opencv_imgproc)
