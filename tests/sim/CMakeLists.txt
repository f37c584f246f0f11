grasp_add_test(NAME test_sim
  SRCS
    mass_properties_test.cpp
    physics_test.cpp
    scene_test.cpp
    views_test.cpp
  LIBS grasp::sim grasp::camera grasp::core)
