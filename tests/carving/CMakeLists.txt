grasp_add_test(NAME test_carving
  SRCS
    beam_model_test.cpp
    capture_io_test.cpp
    laser_refinement_test.cpp
    silhouette_test.cpp
    viewpoint_calibration_io_test.cpp
    visual_hull_test.cpp
  LIBS grasp::carving grasp::camera grasp::core fmt::fmt opencv_imgproc opencv_imgcodecs)
# Carving on rendered images: needs the simulator, so a separate executable (test_carving stays simulator-free).
if(GRASP_BUILD_SIM)
  grasp_add_test(NAME test_carving_sim
    SRCS
      carving_sim_test.cpp
    LIBS grasp::carving grasp::sim grasp::render grasp::camera grasp::hardware grasp::core fmt::fmt opencv_core
         opencv_imgcodecs opencv_imgproc)
  grasp_add_test(NAME test_carving_laser_sim
    SRCS
      laser_refinement_sim_test.cpp
    LIBS grasp::carving grasp::sim grasp::render grasp::camera grasp::hardware grasp::core fmt::fmt opencv_core
         opencv_imgcodecs opencv_imgproc)
endif()
