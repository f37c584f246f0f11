grasp_add_test(NAME test_carving
  SRCS
    beam_model_test.cpp
    boundary_test.cpp
    silhouette_test.cpp
    visual_hull_test.cpp
  LIBS grasp::carving grasp::camera grasp::core fmt::fmt opencv_imgproc)
if(GRASP_BUILD_SIM)
  # Rendered images of the simulated workcell (links the simulator; test_carving does not).
  grasp_add_test(NAME test_carving_sim
    SRCS
      carving_sim_test.cpp
    LIBS grasp::carving grasp::sim grasp::render grasp::camera grasp::core fmt::fmt opencv_imgproc opencv_imgcodecs)
endif()
