grasp_add_test(NAME test_evaluation
  SRCS
    target_model_test.cpp
  LIBS grasp::evaluation grasp::camera grasp::core fmt::fmt opencv_core opencv_imgproc)
