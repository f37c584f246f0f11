#include "grasp/hardware/workcell.hpp"

#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

// Messages read "<source>: <key path>…".
struct Where {
  const std::string& source;
  std::string key;
  Where Child(const std::string& child) const { return Where{source, key.empty() ? child : key + "." + child}; }
  std::string Text() const { return fmt::format("{}: {}", source, key); }
};

void RequireMap(const YAML::Node& node, const Where& where) {
  if (!node.IsMap()) throw InvalidArgumentError(fmt::format("{}: expected a mapping", where.Text()));
}

// A mapping key as text; a key that is itself a mapping or a list (`{[a]: 1}`,
// `? {a: 1}`) or null is refused by name rather than left to yaml-cpp's
// "bad conversion".
std::string KeyText(const YAML::Node& key, const Where& where) {
  if (!key.IsScalar()) {
    throw InvalidArgumentError(fmt::format("{}: expected text keys", where.key.empty() ? where.source : where.Text()));
  }
  return key.Scalar();
}

void RejectUnknownKeys(const YAML::Node& node, const Where& where, std::initializer_list<const char*> known) {
  for (const auto& entry : node) {
    const std::string key = KeyText(entry.first, where);
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      throw InvalidArgumentError(fmt::format("{}: unknown key (expected one of: {})", where.Child(key).Text(),
                                             fmt::join(known, ", ")));
    }
  }
}

std::string RequireScalar(const YAML::Node& node, const Where& where, const char* expected) {
  if (!node.IsScalar()) throw InvalidArgumentError(fmt::format("{}: expected {}", where.Text(), expected));
  return node.Scalar();
}

BackendParams ReadParams(const YAML::Node& device, const Where& where) {
  const Where params_where = where.Child("params");
  BackendParams params(params_where.Text());
  const YAML::Node node = device["params"];
  if (!node || node.IsNull()) return params;
  RequireMap(node, params_where);
  for (const auto& entry : node) {
    const std::string key = KeyText(entry.first, params_where);
    const Where key_where = params_where.Child(key);
    const YAML::Node& value = entry.second;
    if (value.IsScalar()) {
      params.SetScalar(key, value.Scalar());
    } else if (value.IsSequence()) {
      std::vector<std::string> items;
      for (const auto& item : value) {
        items.push_back(RequireScalar(item, key_where, "a scalar or a flat list of scalars"));
      }
      params.SetList(key, std::move(items));
    } else {
      throw InvalidArgumentError(fmt::format("{}: expected a scalar or a flat list of scalars", key_where.Text()));
    }
  }
  return params;
}

std::string ReadBackendName(const YAML::Node& device, const Where& where, const std::vector<std::string>& registered,
                            const char* kind) {
  RequireMap(device, where);
  RejectUnknownKeys(device, where, {"backend", "params"});
  const YAML::Node backend = device["backend"];
  if (!backend) throw InvalidArgumentError(fmt::format("{}: missing key 'backend'", where.Text()));
  const std::string name = RequireScalar(backend, where.Child("backend"), "a backend name");
  if (std::find(registered.begin(), registered.end(), name) == registered.end()) {
    throw InvalidArgumentError(fmt::format("{} = {}: unknown {} backend (registered: {})", where.Child("backend").Text(),
                                           name, kind, registered.empty() ? "none" : fmt::format("{}", fmt::join(registered, ", "))));
  }
  return name;
}

std::unique_ptr<Clock> MakeClock(const YAML::Node& cell, const Where& where) {
  const YAML::Node node = cell["clock"];
  if (!node) return std::make_unique<SteadyClock>();
  const std::string name = RequireScalar(node, where.Child("clock"), "steady or manual");
  if (name == "steady") return std::make_unique<SteadyClock>();
  if (name == "manual") return std::make_unique<ManualClock>();
  throw InvalidArgumentError(fmt::format("{} = {}: expected steady or manual", where.Child("clock").Text(), name));
}

}  // namespace

Arm& Workcell::GetArm() const {
  if (!arm) throw InvalidArgumentError(fmt::format("{}: the workcell has no arm", source.string()));
  return *arm;
}

Gripper& Workcell::GetGripper() const {
  if (!gripper) throw InvalidArgumentError(fmt::format("{}: the workcell has no gripper", source.string()));
  return *gripper;
}

Laser& Workcell::GetLaser() const {
  if (!laser) throw InvalidArgumentError(fmt::format("{}: the workcell has no laser", source.string()));
  return *laser;
}

Camera& Workcell::GetCamera(const std::string& name) const {
  const auto it = cameras.find(name);
  if (it == cameras.end()) {
    std::vector<std::string> names;
    for (const auto& entry : cameras) names.push_back(entry.first);
    throw InvalidArgumentError(fmt::format("{}: the workcell has no camera '{}' (cameras: {})", source.string(), name,
                                           names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
  }
  return *it->second;
}

Workcell LoadWorkcellString(const std::string& text, const std::string& source, const std::filesystem::path& base_dir,
                            const BackendRegistry& registry, std::unique_ptr<Clock> clock) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw FileError(fmt::format("{}: YAML error at line {}: {}", source, error.mark.line + 1, error.msg));
  }
  const Where top{source, ""};
  if (!root.IsMap()) throw InvalidArgumentError(fmt::format("{}: expected a mapping with the key 'workcell'", source));
  RejectUnknownKeys(root, top, {"cell", "workcell"});
  const YAML::Node cell = root["workcell"];
  const Where where = top.Child("workcell");
  if (!cell) throw InvalidArgumentError(fmt::format("{}: missing key 'workcell'", source));
  RequireMap(cell, where);
  RejectUnknownKeys(cell, where, {"clock", "plugins", "arm", "gripper", "laser", "cameras"});

  Workcell workcell;
  workcell.source = source;
  if (const YAML::Node model = root["cell"]; model && !model.IsNull()) {
    RequireMap(model, top.Child("cell"));
    YAML::Emitter emitter;
    emitter << model;
    workcell.model = WorkcellModelFromYaml(emitter.c_str(), fmt::format("{} (cell)", source));
  }
  workcell.clock = clock ? std::move(clock) : MakeClock(cell, where);
  workcell.registry = registry;

  if (const YAML::Node plugins = cell["plugins"]) {
    const Where plugins_where = where.Child("plugins");
    if (!plugins.IsSequence()) throw InvalidArgumentError(fmt::format("{}: expected a list of paths", plugins_where.Text()));
    for (const auto& item : plugins) {
      const std::filesystem::path path(RequireScalar(item, plugins_where, "a list of paths"));
      workcell.registry.LoadPlugin(path.is_absolute() ? path : base_dir / path);
    }
  }
  const BackendRegistry& backends = workcell.registry;
  if (const YAML::Node node = cell["arm"]) {
    const Where device = where.Child("arm");
    const std::string name = ReadBackendName(node, device, backends.ArmNames(), "arm");
    const BackendParams params = ReadParams(node, device);
    workcell.arm = backends.MakeArm(name, BackendContext{params, *workcell.clock, base_dir, workcell.model});
  }
  if (const YAML::Node node = cell["gripper"]) {
    const Where device = where.Child("gripper");
    const std::string name = ReadBackendName(node, device, backends.GripperNames(), "gripper");
    const BackendParams params = ReadParams(node, device);
    workcell.gripper = backends.MakeGripper(name, BackendContext{params, *workcell.clock, base_dir, workcell.model});
  }
  if (const YAML::Node node = cell["laser"]) {
    const Where device = where.Child("laser");
    const std::string name = ReadBackendName(node, device, backends.LaserNames(), "laser");
    const BackendParams params = ReadParams(node, device);
    workcell.laser = backends.MakeLaser(name, BackendContext{params, *workcell.clock, base_dir, workcell.model});
  }
  if (const YAML::Node cameras = cell["cameras"]) {
    const Where cameras_where = where.Child("cameras");
    RequireMap(cameras, cameras_where);
    for (const auto& entry : cameras) {
      const std::string camera_name = KeyText(entry.first, cameras_where);
      const Where device = cameras_where.Child(camera_name);
      const std::string name = ReadBackendName(entry.second, device, backends.CameraNames(), "camera");
      const BackendParams params = ReadParams(entry.second, device);
      workcell.cameras.emplace(camera_name, backends.MakeCamera(name, BackendContext{params, *workcell.clock, base_dir, workcell.model}));
    }
  }
  return workcell;
}

Workcell LoadWorkcell(const std::filesystem::path& path, const BackendRegistry& registry, std::unique_ptr<Clock> clock) {
  std::ifstream in(path);
  if (!in) throw FileError(fmt::format("{}: cannot open the workcell file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(fmt::format("{}: cannot read the workcell file", path.string()));
  const std::filesystem::path base_dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  Workcell workcell = LoadWorkcellString(text.str(), path.string(), base_dir, registry, std::move(clock));
  workcell.source = path;
  return workcell;
}

Workcell LoadWorkcell(const std::filesystem::path& path) { return LoadWorkcell(path, BuiltinBackends()); }

}  // namespace grasp
