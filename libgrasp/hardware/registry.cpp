#include "grasp/hardware/registry.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"
#include "grasp/hardware/replay_camera.hpp"
#include "plugin_library.hpp"

namespace grasp {

const WorkcellModel& BackendContext::DefaultWorkcellModel() {
  static const WorkcellModel model;
  return model;
}
namespace {

template <typename Factory>
void Insert(std::map<std::string, Factory>& factories, const std::string& name, Factory factory, const char* kind) {
  if (name.empty() || std::any_of(name.begin(), name.end(), [](unsigned char c) { return std::isspace(c) != 0; })) {
    throw InvalidArgumentError(fmt::format("{} backend name '{}': expected a non-empty name without spaces", kind, name));
  }
  if (!factory) {
    throw InvalidArgumentError(fmt::format("{} backend '{}': the factory is empty", kind, name));
  }
  if (factories.count(name) != 0) {
    throw InvalidArgumentError(fmt::format("{} backend '{}' is already registered", kind, name));
  }
  factories.emplace(name, std::move(factory));
}

template <typename Factory>
std::vector<std::string> Names(const std::map<std::string, Factory>& factories) {
  std::vector<std::string> names;
  for (const auto& entry : factories) names.push_back(entry.first);
  return names;
}

template <typename Factory>
auto Make(const std::map<std::string, Factory>& factories, const std::string& name, const BackendContext& context,
          const char* kind) {
  const auto it = factories.find(name);
  if (it == factories.end()) {
    throw InvalidArgumentError(fmt::format("unknown {} backend '{}' (registered: {})", kind, name,
                                           factories.empty() ? "none" : fmt::format("{}", fmt::join(Names(factories), ", "))));
  }
  auto device = it->second(context);
  if (device == nullptr) {
    throw InvalidArgumentError(fmt::format("{} backend '{}': its factory returned no device", kind, name));
  }
  context.params.RejectUnknown(name);
  return device;
}

}  // namespace

void BackendRegistry::RegisterCamera(const std::string& name, CameraFactory factory) {
  Insert(cameras_, name, std::move(factory), "camera");
}
void BackendRegistry::RegisterLaser(const std::string& name, LaserFactory factory) {
  Insert(lasers_, name, std::move(factory), "laser");
}
void BackendRegistry::RegisterArm(const std::string& name, ArmFactory factory) {
  Insert(arms_, name, std::move(factory), "arm");
}
void BackendRegistry::RegisterGripper(const std::string& name, GripperFactory factory) {
  Insert(grippers_, name, std::move(factory), "gripper");
}

std::unique_ptr<Camera> BackendRegistry::MakeCamera(const std::string& name, const BackendContext& context) const {
  return Make(cameras_, name, context, "camera");
}
std::unique_ptr<Laser> BackendRegistry::MakeLaser(const std::string& name, const BackendContext& context) const {
  return Make(lasers_, name, context, "laser");
}
std::unique_ptr<Arm> BackendRegistry::MakeArm(const std::string& name, const BackendContext& context) const {
  return Make(arms_, name, context, "arm");
}
std::unique_ptr<Gripper> BackendRegistry::MakeGripper(const std::string& name, const BackendContext& context) const {
  return Make(grippers_, name, context, "gripper");
}

std::vector<std::string> BackendRegistry::CameraNames() const { return Names(cameras_); }
std::vector<std::string> BackendRegistry::LaserNames() const { return Names(lasers_); }
std::vector<std::string> BackendRegistry::ArmNames() const { return Names(arms_); }
std::vector<std::string> BackendRegistry::GripperNames() const { return Names(grippers_); }

BackendRegistry BuiltinBackends() {
  BackendRegistry registry;
  registry.Register<KinematicArm>("kinematic");
  registry.Register<KinematicGripper>("kinematic");
  registry.Register<StaticLaser>("static");
  registry.Register<ReplayCamera>("replay");
  return registry;
}

}  // namespace grasp
