find_package(mujoco 2.2.2 REQUIRED CONFIG)
grasp_add_library(NAME sim
  SRCS
    mass_properties.cpp
    physics.cpp
    scene.cpp
    sim_object.cpp
    views.cpp
  PUBLIC_LINK_LIBS grasp::core grasp::camera
  PRIVATE_LINK_LIBS mujoco::mujoco fmt::fmt)
