# grasp::hardware — abstract Camera/Laser/Arm/Gripper, the backend registry and
# plug-in loader, the workcell YAML, the kinematic/static reference backends and
# the replay camera (thesis ch. 3; ARCHITECTURE §5). The public headers need
# only core and Eigen; yaml-cpp, fmt and OpenCV (image decoding for the replay
# camera) are private. Built when GRASP_BUILD_CAMERA is ON (it needs OpenCV's
# imgcodecs privately).
grasp_add_library(NAME hardware
  SRCS
    status.cpp
    clock.cpp
    devices.cpp
    thesis_poses.cpp
    backend_params.cpp
    registry.cpp
    plugin_loader.cpp
    kinematic_arm.cpp
    kinematic_gripper.cpp
    static_laser.cpp
    replay_camera.cpp
    workcell.cpp
  PUBLIC_LINK_LIBS grasp::core Eigen3::Eigen
  PRIVATE_LINK_LIBS fmt::fmt yaml-cpp opencv_core opencv_imgcodecs ${CMAKE_DL_LIBS})
