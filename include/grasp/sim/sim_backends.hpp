#pragma once
// The simulated camera and laser as registry backends (grasp/hardware/registry.hpp),
// so a workcell YAML (grasp/hardware/workcell.hpp) can pick them by name like
// any real device:
//
//   workcell:
//     camera: {backend: sim_camera, params: {object: block, seed: 3, view: "slanted:1"}}
//     laser:  {backend: sim_laser,  params: {jitter_stddev_m: 0.0002}}
//
// sim_camera parameters (all optional): camera (eye_in_hand | pose), object
// (a thesis object name, default block), seed (of the drop that places it,
// default 1), surface (playfield | flat), view (grasp/sim/views.hpp
// ParseViewSpec; default overhead, centred on the resting object),
// pixel_noise (grey levels, default kSimPixelNoiseStddev), noise_seed,
// samples_per_axis, frame_period_s, calibration_file, calibration_name.
// The object is dropped once, when the camera is made (MuJoCo, grasp/sim/physics.hpp),
// and rendered at rest.
//
// sim_laser parameters: xyz_m and rpy_rad (X_FL, both or neither; default
// (4-4)), on (default false), jitter_stddev_m, jitter_seed, line_width_m. A
// registry-made laser is not wired to a registry-made camera (the registry
// makes devices one by one); use SimCamera::SetLaser to see its stripe.
#include "grasp/hardware/registry.hpp"

namespace grasp {

/// Registers "sim_camera" (a SimCamera) and "sim_laser" (a SimLaser).
void RegisterSimBackends(BackendRegistry& registry);

}  // namespace grasp
