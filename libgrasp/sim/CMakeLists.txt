# grasp::sim — the simulated workcell: scene and playfield, objects, MuJoCo
# physics, the simulated cameras' viewpoints, the render scene of the
# workcell and one composed look at it (workcell_view: `grasp render`), the
# simulated camera and laser behind grasp::hardware.
find_package(mujoco 2.2.2 REQUIRED CONFIG)
grasp_add_library(NAME sim
  SRCS
    mass_properties.cpp
    physics.cpp
    render_scene_builder.cpp
    sim_backends.cpp
    sim_devices.cpp
    sim_object.cpp
    sim_rig.cpp
    views.cpp
    workcell_view.cpp
  PUBLIC_LINK_LIBS grasp::core grasp::camera grasp::carving grasp::hardware grasp::render
  PRIVATE_LINK_LIBS mujoco::mujoco fmt::fmt opencv_imgproc)
