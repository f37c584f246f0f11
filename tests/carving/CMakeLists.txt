grasp_add_test(NAME test_carving
  SRCS
    beam_model_test.cpp
    boundary_test.cpp
    capture_io_test.cpp
    laser_refinement_test.cpp
    silhouette_test.cpp
    visual_hull_test.cpp
  LIBS grasp::carving grasp::camera grasp::core fmt::fmt opencv_imgproc opencv_imgcodecs)
