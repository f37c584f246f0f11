grasp_add_test(NAME test_evaluation
  SRCS
    pose_estimation_test.cpp
    pose_offset_test.cpp
    target_detection_test.cpp
    target_model_test.cpp
  LIBS grasp::evaluation grasp::camera grasp::core fmt::fmt opencv_core opencv_imgproc)
# Target detection on rendered pose images: needs the simulator, so a separate executable (test_evaluation stays
# simulator-free).
if(GRASP_BUILD_SIM)
  grasp_add_test(NAME test_evaluation_sim
    SRCS
      target_detection_sim_test.cpp
    LIBS grasp::evaluation grasp::sim grasp::render grasp::camera grasp::hardware grasp::core fmt::fmt opencv_core
         opencv_imgcodecs opencv_imgproc)
endif()
