grasp_add_test(NAME test_sim
  SRCS
    mass_properties_test.cpp
    physics_test.cpp
    scene_test.cpp
    sim_calibration_test.cpp
    sim_conformance_test.cpp
    sim_devices_test.cpp
    views_test.cpp
  LIBS grasp::sim grasp::render grasp::camera grasp::hardware grasp::core opencv_core opencv_imgproc)
