#pragma once
// BackendRegistry: device backends by name, and plug-ins that add more
// (ARCHITECTURE §5 "Hardware plug-ins").
//
// A backend is a name and a factory that builds a device from a
// BackendContext (its YAML parameters, the workcell clock, the folder that
// relative paths are taken from). The built-in ones (BuiltinBackends()):
//
//   arm      "kinematic"   KinematicArm      (reference_backends.hpp)
//   gripper  "kinematic"   KinematicGripper
//   laser    "static"      StaticLaser
//   camera   "replay"      ReplayCamera      (replay_camera.hpp)
//
// Users add their own, in-tree or from a plug-in:
//
//   class MyArm : public grasp::Arm {
//    public:
//     explicit MyArm(const grasp::BackendContext& context);   // reads context.params
//     …
//   };
//   registry.Register<MyArm>("my_arm");                        // or:
//   registry.RegisterArm("my_arm", [](const grasp::BackendContext& c) { return std::make_unique<MyArm>(c); });
//
// Plug-in ABI (docs/hardware.md has a complete example). An out-of-tree
// backend is a shared library, built against these headers and a shared
// libgrasp_hardware, that exports two C functions:
//
//   extern "C" int  grasp_plugin_abi_version();                  // returns kPluginAbiVersion
//   extern "C" void grasp_register_backends(grasp::BackendRegistry&);
//
// GRASP_DEFINE_PLUGIN(registry) { registry.Register<MyArm>("my_arm"); } writes
// both. LoadPlugin(path) dlopen()s the file, checks the version first (so a
// plug-in built against an incompatible libgrasp is refused before any of its
// C++ runs), then calls the entry point on a copy of the registry that is
// committed only if registration succeeds. The library stays loaded as long as
// this registry or any copy of it lives; devices built from a plug-in's
// factories must not outlive that (a Workcell keeps its registry for exactly
// this reason).
//
// Not thread-safe.
#include <concepts>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "grasp/core/workcell_model.hpp"
#include "grasp/hardware/arm.hpp"
#include "grasp/hardware/backend_params.hpp"
#include "grasp/hardware/camera.hpp"
#include "grasp/hardware/clock.hpp"
#include "grasp/hardware/gripper.hpp"
#include "grasp/hardware/laser.hpp"

namespace grasp {

/// The version of the plug-in ABI: the device interfaces, BackendContext,
/// BackendParams and BackendRegistry as laid out in these headers. Raised
/// whenever any of them changes incompatibly; a plug-in reporting another
/// number is refused.
inline constexpr int kPluginAbiVersion = 2;  // 2: BackendContext::model
/// The names of the two symbols a plug-in exports.
inline constexpr const char* kPluginAbiVersionSymbol = "grasp_plugin_abi_version";
inline constexpr const char* kPluginEntryPointSymbol = "grasp_register_backends";

/// What a factory gets to build a device from: its own YAML parameters and
/// the cell's one description (the `cell:` section of the workcell file), from
/// which a backend takes every physical fact — jaw opening and force, mounts,
/// table — instead of a parameter of its own.
struct BackendContext {
  /// `model` defaults to the thesis's cell (a default WorkcellModel).
  BackendContext(const BackendParams& params_in, Clock& clock_in, std::filesystem::path base_dir_in = {},
                 const WorkcellModel& model_in = DefaultWorkcellModel())
      : params(params_in), clock(clock_in), base_dir(std::move(base_dir_in)), model(model_in) {}

  const BackendParams& params;    ///< the device's `params` mapping
  Clock& clock;                   ///< the workcell clock; outlives the device
  std::filesystem::path base_dir; ///< folder that relative paths in params are taken from
  const WorkcellModel& model;     ///< the cell; valid during the factory call: copy what the device needs

  /// The thesis's cell, for contexts built without one.
  static const WorkcellModel& DefaultWorkcellModel();
};

namespace internal {
class PluginLibrary;
}

class BackendRegistry {
 public:
  using CameraFactory = std::function<std::unique_ptr<Camera>(const BackendContext&)>;
  using LaserFactory = std::function<std::unique_ptr<Laser>(const BackendContext&)>;
  using ArmFactory = std::function<std::unique_ptr<Arm>(const BackendContext&)>;
  using GripperFactory = std::function<std::unique_ptr<Gripper>(const BackendContext&)>;

  /// Each throws InvalidArgumentError for an empty name, a name with white
  /// space, an empty factory, or a name already registered for that device kind.
  void RegisterCamera(const std::string& name, CameraFactory factory);
  void RegisterLaser(const std::string& name, LaserFactory factory);
  void RegisterArm(const std::string& name, ArmFactory factory);
  void RegisterGripper(const std::string& name, GripperFactory factory);

  /// Registers T (derived from exactly one of Camera, Laser, Arm, Gripper and
  /// constructible from const BackendContext&) under name.
  template <typename T>
    requires std::constructible_from<T, const BackendContext&>
  void Register(const std::string& name) {
    auto make = [](const BackendContext& context) { return std::make_unique<T>(context); };
    constexpr int kKinds = std::is_base_of_v<Camera, T> + std::is_base_of_v<Laser, T> +
                           std::is_base_of_v<Arm, T> + std::is_base_of_v<Gripper, T>;
    static_assert(kKinds == 1, "T must derive from exactly one of Camera, Laser, Arm, Gripper");
    if constexpr (std::is_base_of_v<Camera, T>) RegisterCamera(name, make);
    if constexpr (std::is_base_of_v<Laser, T>) RegisterLaser(name, make);
    if constexpr (std::is_base_of_v<Arm, T>) RegisterArm(name, make);
    if constexpr (std::is_base_of_v<Gripper, T>) RegisterGripper(name, make);
  }

  /// Builds the device, then rejects parameters the backend did not ask for
  /// (BackendParams::RejectUnknown). Throws InvalidArgumentError for an
  /// unknown name, listing the registered ones; the factory's own exceptions
  /// pass through.
  std::unique_ptr<Camera> MakeCamera(const std::string& name, const BackendContext& context) const;
  std::unique_ptr<Laser> MakeLaser(const std::string& name, const BackendContext& context) const;
  std::unique_ptr<Arm> MakeArm(const std::string& name, const BackendContext& context) const;
  std::unique_ptr<Gripper> MakeGripper(const std::string& name, const BackendContext& context) const;

  /// Registered names, sorted.
  std::vector<std::string> CameraNames() const;
  std::vector<std::string> LaserNames() const;
  std::vector<std::string> ArmNames() const;
  std::vector<std::string> GripperNames() const;

  /// Loads a plug-in by path (see the header overview). Loading a library that
  /// is already loaded into this registry does nothing. Throws FileError
  /// "<path>: …" if the file does not exist or is not a loadable shared
  /// library (with dlerror's text), InvalidArgumentError "<path>: …" if a
  /// symbol is missing, the ABI version differs, or registration fails (e.g. a
  /// duplicate name; the registry is then unchanged).
  void LoadPlugin(const std::filesystem::path& path);
  /// Canonical paths of the loaded plug-ins, in load order.
  std::vector<std::filesystem::path> PluginPaths() const;

 private:
  // Declared first so it is destroyed last: the factories below may hold code
  // that lives in these libraries.
  std::vector<std::shared_ptr<const internal::PluginLibrary>> plugins_;
  std::map<std::string, CameraFactory> cameras_;
  std::map<std::string, LaserFactory> lasers_;
  std::map<std::string, ArmFactory> arms_;
  std::map<std::string, GripperFactory> grippers_;
};

/// A registry holding the built-in backends listed in the header overview.
BackendRegistry BuiltinBackends();

}  // namespace grasp

#define GRASP_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Defines both plug-in symbols; the block that follows is the body of
/// grasp_register_backends, with `registry_name` the BackendRegistry&.
#define GRASP_DEFINE_PLUGIN(registry_name)                                              \
  GRASP_PLUGIN_EXPORT int grasp_plugin_abi_version() { return ::grasp::kPluginAbiVersion; } \
  GRASP_PLUGIN_EXPORT void grasp_register_backends(::grasp::BackendRegistry& registry_name)
