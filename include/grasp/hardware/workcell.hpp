#pragma once
// Workcell: the devices of a workcell, chosen by backend name in a YAML file
// (ARCHITECTURE §5; the thesis's workcell is §3.1: one arm, one gripper, one
// line laser, the eye-in-hand and pose cameras).
//
//   cell:                    # the physical cell, grasp/core/workcell_model.hpp (optional: the thesis's)
//     gripper: {max_opening_m: 0.07, grip_force_n: 26}
//     mounts:  {laser_length_m: 0.155}
//   workcell:                # the devices
//     clock: steady            # or manual: simulated time, waits advance it (dry runs)
//     plugins: [../plugins/libmy_robot.so]   # loaded first; relative to this file
//     arm:     {backend: kinematic, params: {max_speed_mps: 0.25,
//               workspace_min_m: [-0.4, -0.4, 0.0], workspace_max_m: [0.4, 0.4, 0.6]}}
//     gripper: {backend: kinematic, params: {speed_mps: 0.1}}   # opening and force: cell.gripper
//     laser:   {backend: static}
//     cameras:
//       eye_in_hand: {backend: replay, params: {folder: images/}}
//
// Every device is optional; `params` is optional and holds scalars or flat
// lists. Unknown keys at any level — including parameters the chosen backend
// does not know — are rejected by name ("cell.yaml: workcell.arm.params.max_sped_mps:
// unknown parameter …"), as are unknown backends (listing the registered ones).
// docs/hardware.md is the full reference.
//
//   Workcell cell = LoadWorkcell("cell.yaml");
//   Status s = cell.GetArm().MoveTo(ThesisStartPose(), 0.1);
//   CaptureResult shot = cell.GetCamera("eye_in_hand").Capture();
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "grasp/core/workcell_model.hpp"
#include "grasp/hardware/arm.hpp"
#include "grasp/hardware/camera.hpp"
#include "grasp/hardware/clock.hpp"
#include "grasp/hardware/gripper.hpp"
#include "grasp/hardware/laser.hpp"
#include "grasp/hardware/registry.hpp"

namespace grasp {

/// Owns the devices, the clock they share and the registry (with its loaded
/// plug-ins) they were made from. Members are destroyed in reverse order, so
/// the devices go before the plug-in code and the clock they use; do not move
/// a device out of a Workcell that dies first.
struct Workcell {
  std::filesystem::path source;    ///< the YAML file, or the source name given to LoadWorkcellString
  WorkcellModel model;             ///< the `cell:` section (defaults: the thesis's cell); the devices were made from it
  std::unique_ptr<Clock> clock;    ///< shared by all devices
  BackendRegistry registry;        ///< keeps plug-ins loaded
  std::unique_ptr<Arm> arm;        ///< null if the file has none
  std::unique_ptr<Gripper> gripper;
  std::unique_ptr<Laser> laser;
  std::map<std::string, std::unique_ptr<Camera>> cameras;  ///< by the YAML's camera name

  /// The device, or InvalidArgumentError "<source>: the workcell has no arm".
  Arm& GetArm() const;
  Gripper& GetGripper() const;
  Laser& GetLaser() const;
  /// InvalidArgumentError listing the cameras if there is none of that name.
  Camera& GetCamera(const std::string& name) const;
};

/// Loads a workcell file with the built-in backends.
Workcell LoadWorkcell(const std::filesystem::path& path);

/// Loads a workcell file with the backends of `registry` (copied into the
/// Workcell, then extended by the file's plug-ins). If `clock` is given it is
/// used and the file's `clock` key is ignored. Throws FileError if the file
/// cannot be read or parsed, InvalidArgumentError naming the key for bad
/// content, and whatever the backends throw for bad parameters.
Workcell LoadWorkcell(const std::filesystem::path& path, const BackendRegistry& registry,
                      std::unique_ptr<Clock> clock = nullptr);

/// The same from YAML text; `source` names it in messages, relative paths are
/// taken from base_dir.
Workcell LoadWorkcellString(const std::string& text, const std::string& source, const std::filesystem::path& base_dir,
                            const BackendRegistry& registry, std::unique_ptr<Clock> clock = nullptr);

}  // namespace grasp
