# hostile_input_test.cpp calls MuJoCo's mju_warning / mju_error directly to
# check the handlers grasp::sim installs.
find_package(mujoco 2.2.2 REQUIRED CONFIG)
grasp_add_test(NAME test_sim
  SRCS
    hostile_input_test.cpp
    mass_properties_test.cpp
    physics_test.cpp
    sim_calibration_test.cpp
    sim_conformance_test.cpp
    sim_devices_test.cpp
    views_test.cpp
    capture_procedure_test.cpp
    workcell_view_test.cpp
  LIBS grasp::carving grasp::sim grasp::render grasp::camera grasp::hardware grasp::core fmt::fmt opencv_core opencv_imgproc mujoco::mujoco)
