#include "grasp/carving/viewpoint_calibration_io.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <variant>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "grasp/camera/calibration_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/geometry.hpp"
#include "yaml_fields.hpp"

namespace grasp {
namespace {

// The field readers and writers shared with the other carving file (yaml_fields.hpp).
using carving_yaml::CheckKeys;
using carving_yaml::Required;
using carving_yaml::Number;
using carving_yaml::Count;
using carving_yaml::Text;
using carving_yaml::Numbers;
using carving_yaml::PoseFromRows;
using carving_yaml::Num;
using carving_yaml::EmitPose;

constexpr const char* kLaserPlaneName = "laser_plane";  // as in a capture folder's calibration.yaml

// ------------------------------------------------------------------ reading helpers

/// The "views" option group (DescribeViewOptions): every field given, nothing else.
ViewOptions ReadViewOptions(const YAML::Node& node, const std::string& where) {
  ViewOptions options;
  OptionGroup group = DescribeViewOptions(options);
  if (!node.IsMap()) throw InvalidArgumentError(fmt::format("{}: expected a mapping", where));
  std::set<std::string> seen;
  for (const auto& entry : node) {
    const auto key = entry.first.as<std::string>();
    const auto field = std::find_if(group.fields.begin(), group.fields.end(),
                                    [&](const OptionField& f) { return f.name == key; });
    if (field == group.fields.end() || !std::holds_alternative<double*>(field->value)) {
      std::string list;
      for (const OptionField& f : group.fields) list += fmt::format("{}{}", list.empty() ? "" : ", ", f.name);
      throw InvalidArgumentError(fmt::format("{}: unknown key '{}'; expected one of {}", where, key, list));
    }
    if (!seen.insert(key).second) throw InvalidArgumentError(fmt::format("{}.{}: given twice", where, key));
    *std::get<double*>(field->value) = Number(entry.second, fmt::format("{}.{}", where, key));
  }
  for (const OptionField& f : group.fields) {
    if (std::holds_alternative<double*>(f.value) && !seen.contains(f.name)) {
      throw InvalidArgumentError(fmt::format("{}.{} is missing", where, f.name));
    }
  }
  try {
    ValidateOptions(std::span<const OptionGroup>(&group, 1));
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}: {}", where, e.what()));
  }
  return options;
}

// ------------------------------------------------------------------ writing helpers

void CheckFinitePose(const Eigen::Isometry3d& X, const char* what) {
  if (!X.matrix().allFinite()) throw InvalidArgumentError(fmt::format("viewpoint calibration {}: not finite", what));
  CheckRigidTransform(X, what);
}

void CheckToSave(const ViewpointCalibration& cal) {
  if (cal.views.empty()) throw InvalidArgumentError("viewpoint calibration: no calibrated view");
  if (!cal.centre_W.allFinite()) throw InvalidArgumentError("viewpoint calibration centre_W: not finite");
  CheckFinitePose(cal.X_WT, "X_WT");
  CheckFinitePose(cal.X_WL_calibration, "X_WL_calibration");
  if (cal.laser) CheckFinitePose(cal.laser->X_WP, "laser.X_WP");
  std::set<std::string> names;
  for (const CalibratedView& view : cal.views) {
    if (view.name.empty() || view.name == kLaserPlaneName) {
      throw InvalidArgumentError(fmt::format("viewpoint calibration view '{}': expected a name other than '' and '{}'",
                                             view.name, kLaserPlaneName));
    }
    if (!names.insert(view.name).second) {
      throw InvalidArgumentError(fmt::format("viewpoint calibration view '{}' is given twice", view.name));
    }
    if (view.dots < 0) throw InvalidArgumentError(fmt::format("viewpoint calibration view '{}': dots < 0", view.name));
  }
  ViewOptions views = cal.view_options;
  ValidateViewOptions(views);
}

}  // namespace

std::string ViewpointCalibrationToYaml(const ViewpointCalibration& cal) {
  CheckToSave(cal);
  std::vector<NamedCalibration> cameras;
  for (const CalibratedView& view : cal.views) cameras.push_back({view.name, view.camera, true, view.errors});
  if (cal.laser) cameras.push_back({kLaserPlaneName, cal.laser->camera_P, false, {}});
  const YAML::Node cameras_node = YAML::Load(CalibrationsToYaml(cameras));  // validates the cameras

  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << kViewpointCalibrationFormat;
  y << YAML::Key << "version" << YAML::Value << kViewpointCalibrationVersion;
  y << YAML::Key << "centre_W_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << Num(cal.centre_W.x())
    << Num(cal.centre_W.y()) << YAML::EndSeq;
  y << YAML::Key << "X_WT" << YAML::Value;
  EmitPose(y, cal.X_WT);
  y << YAML::Key << "X_WL_calibration" << YAML::Value;
  EmitPose(y, cal.X_WL_calibration);
  ViewOptions view_options = cal.view_options;
  y << YAML::Key << "view_options" << YAML::Value << YAML::BeginMap;
  for (const OptionField& field : DescribeViewOptions(view_options).fields) {
    if (const auto* value = std::get_if<double*>(&field.value)) y << YAML::Key << field.name << YAML::Value << Num(**value);
  }
  y << YAML::EndMap;
  y << YAML::Key << "views" << YAML::Value << YAML::BeginSeq;
  for (const CalibratedView& view : cal.views) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << view.name << YAML::Key << "dots"
      << YAML::Value << view.dots << YAML::EndMap;
  }
  y << YAML::EndSeq;
  if (!cal.skipped.empty()) {
    y << YAML::Key << "skipped" << YAML::Value << YAML::BeginSeq;
    for (const std::string& s : cal.skipped) y << s;
    y << YAML::EndSeq;
  }
  if (cal.laser) {
    y << YAML::Key << "laser" << YAML::Value << YAML::BeginMap << YAML::Key << "X_WP" << YAML::Value;
    EmitPose(y, cal.laser->X_WP);
    y << YAML::EndMap;
  }
  y << YAML::Key << "cameras" << YAML::Value << cameras_node;
  y << YAML::EndMap;
  if (!y.good()) throw InvalidArgumentError(fmt::format("viewpoint calibration: cannot write YAML: {}", y.GetLastError()));
  return std::string(y.c_str()) + "\n";
}

ViewpointCalibration ViewpointCalibrationFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(fmt::format("{}: YAML syntax error at line {}: {}", source, e.mark.line + 1, e.msg));
  }
  const std::string& where = source;
  if (!root.IsMap()) throw InvalidArgumentError(fmt::format("{}: expected a mapping", where));
  // The format first: another file (a camera calibration, a capture manifest) is named as such.
  const YAML::Node format = Required(root, where, "format");
  if (!format.IsScalar() || format.as<std::string>() != kViewpointCalibrationFormat) {
    throw InvalidArgumentError(fmt::format("{}.format: expected {}{}", where, kViewpointCalibrationFormat,
                                           format.IsScalar() ? fmt::format(", not {}", format.as<std::string>()) : ""));
  }
  CheckKeys(root, where,
            {"format", "version", "centre_W_m", "X_WT", "X_WL_calibration", "view_options", "views", "skipped", "laser",
             "cameras"});
  const double version = Number(Required(root, where, "version"), where + ".version");
  if (version != kViewpointCalibrationVersion) {
    throw InvalidArgumentError(
        fmt::format("{}.version = {}: this libgrasp reads version {}", where, version, kViewpointCalibrationVersion));
  }
  ViewpointCalibration cal;
  cal.centre_W = Numbers(Required(root, where, "centre_W_m"), where + ".centre_W_m", 2);
  cal.X_WT = PoseFromRows(Required(root, where, "X_WT"), where + ".X_WT");
  cal.X_WL_calibration = PoseFromRows(Required(root, where, "X_WL_calibration"), where + ".X_WL_calibration");
  cal.view_options = ReadViewOptions(Required(root, where, "view_options"), where + ".view_options");

  const YAML::Node cameras_node = Required(root, where, "cameras");
  if (!cameras_node.IsMap()) throw InvalidArgumentError(fmt::format("{}.cameras: expected a mapping", where));
  std::map<std::string, NamedCalibration> cameras;
  for (NamedCalibration& camera : CalibrationsFromYaml(YAML::Dump(cameras_node), where + ": cameras")) {
    const std::string name = camera.name;
    cameras[name] = std::move(camera);
  }

  const YAML::Node views = Required(root, where, "views");
  if (!views.IsSequence() || views.size() == 0) {
    throw InvalidArgumentError(fmt::format("{}.views: expected a non-empty list", where));
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string at = fmt::format("{}.views[{}]", where, i);
    CheckKeys(views[i], at, {"name", "dots"});
    CalibratedView view;
    view.name = Text(Required(views[i], at, "name"), at + ".name");
    if (view.name.empty() || view.name == kLaserPlaneName) {
      throw InvalidArgumentError(fmt::format("{}.name = '{}': expected a view name", at, view.name));
    }
    if (!names.insert(view.name).second) throw InvalidArgumentError(fmt::format("{}.name = '{}': given twice", at, view.name));
    view.dots = Count(Required(views[i], at, "dots"), at + ".dots");
    const auto camera = cameras.find(view.name);
    if (camera == cameras.end()) {
      throw InvalidArgumentError(fmt::format("{}.cameras.viewpoints: no camera named '{}' for {}", where, view.name, at));
    }
    view.camera = camera->second.camera;
    view.errors = camera->second.errors;
    cal.views.push_back(std::move(view));
  }

  if (const YAML::Node skipped = root["skipped"]) {
    if (!skipped.IsSequence()) throw InvalidArgumentError(fmt::format("{}.skipped: expected a list of strings", where));
    for (std::size_t i = 0; i < skipped.size(); ++i) {
      cal.skipped.push_back(Text(skipped[i], fmt::format("{}.skipped[{}]", where, i)));
    }
  }

  const auto laser_camera = cameras.find(kLaserPlaneName);
  if (const YAML::Node laser = root["laser"]) {
    const std::string at = where + ".laser";
    CheckKeys(laser, at, {"X_WP"});
    if (laser_camera == cameras.end()) {
      throw InvalidArgumentError(
          fmt::format("{}.cameras.viewpoints: no camera named '{}' for {}", where, kLaserPlaneName, at));
    }
    LaserPlaneCalibration plane;
    plane.X_WP = PoseFromRows(Required(laser, at, "X_WP"), at + ".X_WP");
    plane.camera_P = laser_camera->second.camera;
    cal.laser = std::move(plane);
  } else if (laser_camera != cameras.end()) {
    throw InvalidArgumentError(
        fmt::format("{}.cameras.viewpoints.{}: a laser-plane camera without a laser key", where, kLaserPlaneName));
  }
  for (const auto& [name, camera] : cameras) {
    if (name != kLaserPlaneName && !names.contains(name)) {
      throw InvalidArgumentError(fmt::format("{}.cameras.viewpoints.{}: a camera with no entry in views", where, name));
    }
  }
  return cal;
}

void SaveViewpointCalibration(const std::filesystem::path& path, const ViewpointCalibration& calibration) {
  WriteFileAtomically(path, ViewpointCalibrationToYaml(calibration), "viewpoint calibration");
}

ViewpointCalibration LoadViewpointCalibration(const std::filesystem::path& path) {
  const std::string text =
      ReadFileBytes(path, "viewpoint calibration", {.max_bytes = kMaxTextFileBytes, .text = true, .check_head = {}});
  return ViewpointCalibrationFromYaml(text, path.string());
}

}  // namespace grasp
