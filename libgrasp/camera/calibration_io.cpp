#include "grasp/camera/calibration_io.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "grasp/camera/tsai_model.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp {
namespace {

std::string ReadText(const std::filesystem::path& path, const char* what) {
  FileReadLimits limits;
  limits.max_bytes = kMaxTextFileBytes;
  limits.text = true;
  return ReadFileBytes(path, what, limits);
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path, text, "calibration");
}

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(fmt::format("{}: line {}: YAML syntax error: {}", source, e.mark.line + 1, e.msg));
  }
}

// Rejects keys of `node` not in `allowed`, naming where.key and the allowed set.
void CheckKeys(const YAML::Node& node, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!node.IsMap()) throw InvalidArgumentError(fmt::format("{}: expected a mapping", where));
  for (const auto& item : node) {
    // A key that is a mapping, a list or null (`{[a]: 1}`) is refused here
    // rather than left to yaml-cpp's "bad conversion".
    if (!item.first.IsScalar()) {
      const char* colon = (!where.empty() && where.back() == ' ') ? "" : ": ";
      throw InvalidArgumentError(fmt::format("{}{}expected text keys", where, colon));
    }
    const std::string key = item.first.Scalar();
    bool known = false;
    std::string names;
    for (const char* a : allowed) {
      known = known || key == a;
      names += (names.empty() ? "" : ", ") + std::string(a);
    }
    if (!known) {
      // Top-level keys are named "source: key", nested ones "source: a.b.key".
      const char* dot = (!where.empty() && where.back() == ' ') ? "" : ".";
      throw InvalidArgumentError(fmt::format("{}{}{}: unknown key; expected one of: {}", where, dot, key, names));
    }
  }
}

double Number(const YAML::Node& node, const std::string& key) {
  if (!node || !node.IsScalar()) throw InvalidArgumentError(fmt::format("{}: expected a number", key));
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InvalidArgumentError(fmt::format("{} = '{}': expected a number", key, node.Scalar()));
  }
  if (!std::isfinite(v)) throw InvalidArgumentError(fmt::format("{} = {}: expected a finite number", key, v));
  return v;
}

double Required(const YAML::Node& map, const std::string& where, const char* key) {
  const YAML::Node node = map[key];
  if (!node) throw InvalidArgumentError(fmt::format("{}.{}: missing", where, key));
  return Number(node, where + "." + key);
}

int Count(const YAML::Node& node, const std::string& key) {
  const double v = Number(node, key);
  if (v != std::floor(v) || v < 0 || v > 1e9) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected a non-negative whole number", key, v));
  }
  return static_cast<int>(v);
}

std::vector<double> NumberList(const YAML::Node& node, const std::string& key, std::size_t n) {
  if (!node || !node.IsSequence() || node.size() != n) {
    throw InvalidArgumentError(fmt::format("{}: expected a list of {} numbers", key, n));
  }
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(Number(node[i], fmt::format("{}[{}]", key, i)));
  return v;
}

SensorConstants ParseSensor(const YAML::Node& node, const std::string& where) {
  CheckKeys(node, where, {"Ncx", "Nfx", "dx_m", "dy_m", "width_px", "height_px"});
  SensorConstants s;
  s.ncx = Required(node, where, "Ncx");
  s.nfx = Required(node, where, "Nfx");
  s.dx_m = Required(node, where, "dx_m");
  s.dy_m = Required(node, where, "dy_m");
  s.width_px = node["width_px"] ? Count(node["width_px"], where + ".width_px") : 0;
  s.height_px = node["height_px"] ? Count(node["height_px"], where + ".height_px") : 0;
  try {
    ValidateSensorConstants(s);
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}: {}", where, e.what()));
  }
  return s;
}

ErrorStats ParseStats(const YAML::Node& node, const std::string& where) {
  CheckKeys(node, where, {"mean", "stddev", "max"});
  return {Required(node, where, "mean"), Required(node, where, "stddev"), Required(node, where, "max")};
}

NamedCalibration ParseCamera(const YAML::Node& node, const std::string& where, const std::string& name) {
  CheckKeys(node, where, {"sensor", "f_m", "kappa1_per_m2", "sx", "Cx_px", "Cy_px", "R", "T_m", "R_rpy_rad", "errors"});
  NamedCalibration out;
  out.name = name;
  TsaiCamera& c = out.camera;
  if (!node["sensor"]) throw InvalidArgumentError(fmt::format("{}.sensor: missing", where));
  c.sensor = ParseSensor(node["sensor"], where + ".sensor");
  c.f_m = Required(node, where, "f_m");
  c.kappa1_per_m2 = Required(node, where, "kappa1_per_m2");
  c.sx = Required(node, where, "sx");
  c.cx_px = Required(node, where, "Cx_px");
  c.cy_px = Required(node, where, "Cy_px");
  const YAML::Node R = node["R"];
  if (!R || !R.IsSequence() || R.size() != 3) {
    throw InvalidArgumentError(fmt::format("{}.R: expected 3 rows of 3 numbers", where));
  }
  for (int r = 0; r < 3; ++r) {
    const auto row = NumberList(R[r], fmt::format("{}.R[{}]", where, r), 3);
    for (int k = 0; k < 3; ++k) c.R_CW(r, k) = row[k];
  }
  if (!node["T_m"]) throw InvalidArgumentError(fmt::format("{}.T_m: missing", where));
  const auto t = NumberList(node["T_m"], where + ".T_m", 3);
  c.T_CW = Eigen::Vector3d(t[0], t[1], t[2]);
  try {
    ValidateTsaiCamera(c);
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}: {}", where, e.what()));
  }
  if (node["R_rpy_rad"]) {
    const auto rpy = NumberList(node["R_rpy_rad"], where + ".R_rpy_rad", 3);
    const Eigen::Matrix3d from_rpy = RotationFromRpy(rpy[0], rpy[1], rpy[2]);
    constexpr double kAgreement = 1e-6;  // R is authoritative; the angles are a readable copy
    if ((from_rpy - c.R_CW).norm() > kAgreement) {
      throw InvalidArgumentError(
          fmt::format("{}.R_rpy_rad: [{}, {}, {}] does not match R (difference {:.3g}); remove it or fix it", where,
                      rpy[0], rpy[1], rpy[2], (from_rpy - c.R_CW).norm()));
    }
  }
  if (const YAML::Node e = node["errors"]) {
    const std::string w = where + ".errors";
    CheckKeys(e, w, {"distorted_px", "undistorted_px", "object_space_m", "points"});
    for (const char* key : {"distorted_px", "undistorted_px", "object_space_m"}) {
      if (!e[key]) throw InvalidArgumentError(fmt::format("{}.{}: missing", w, key));
    }
    out.has_errors = true;
    out.errors.distorted_px = ParseStats(e["distorted_px"], w + ".distorted_px");
    out.errors.undistorted_px = ParseStats(e["undistorted_px"], w + ".undistorted_px");
    out.errors.object_space_m = ParseStats(e["object_space_m"], w + ".object_space_m");
    out.errors.points = e["points"] ? Count(e["points"], w + ".points") : 0;
  }
  return out;
}

// The shortest text that reads back as the same double (fmt's default).
std::string Num(double v) { return fmt::format("{}", v); }

void EmitStats(YAML::Emitter& y, const char* key, const ErrorStats& s) {
  y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
  y << YAML::Key << "mean" << YAML::Value << Num(s.mean) << YAML::Key << "stddev" << YAML::Value << Num(s.stddev)
    << YAML::Key << "max" << YAML::Value << Num(s.max);
  y << YAML::EndMap;
}

void EmitCamera(YAML::Emitter& y, const NamedCalibration& cal) {
  const TsaiCamera& c = cal.camera;
  y << YAML::BeginMap;
  y << YAML::Key << "sensor" << YAML::Value << YAML::Flow << YAML::BeginMap;
  y << YAML::Key << "Ncx" << YAML::Value << Num(c.sensor.ncx) << YAML::Key << "Nfx" << YAML::Value << Num(c.sensor.nfx)
    << YAML::Key << "dx_m" << YAML::Value << Num(c.sensor.dx_m) << YAML::Key << "dy_m" << YAML::Value
    << Num(c.sensor.dy_m) << YAML::Key << "width_px" << YAML::Value << c.sensor.width_px << YAML::Key << "height_px"
    << YAML::Value << c.sensor.height_px;
  y << YAML::EndMap;
  y << YAML::Key << "f_m" << YAML::Value << Num(c.f_m);
  y << YAML::Key << "kappa1_per_m2" << YAML::Value << Num(c.kappa1_per_m2);
  y << YAML::Key << "sx" << YAML::Value << Num(c.sx);
  y << YAML::Key << "Cx_px" << YAML::Value << Num(c.cx_px);
  y << YAML::Key << "Cy_px" << YAML::Value << Num(c.cy_px);
  y << YAML::Key << "R" << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 3; ++r) {
    y << YAML::Flow << YAML::BeginSeq << Num(c.R_CW(r, 0)) << Num(c.R_CW(r, 1)) << Num(c.R_CW(r, 2)) << YAML::EndSeq;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "T_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << Num(c.T_CW.x()) << Num(c.T_CW.y())
    << Num(c.T_CW.z()) << YAML::EndSeq;
  const Eigen::Vector3d rpy = c.RpyAngles();
  y << YAML::Key << "R_rpy_rad" << YAML::Value << YAML::Flow << YAML::BeginSeq << Num(rpy.x()) << Num(rpy.y())
    << Num(rpy.z()) << YAML::EndSeq;
  if (cal.has_errors) {
    y << YAML::Key << "errors" << YAML::Value << YAML::BeginMap;
    EmitStats(y, "distorted_px", cal.errors.distorted_px);
    EmitStats(y, "undistorted_px", cal.errors.undistorted_px);
    EmitStats(y, "object_space_m", cal.errors.object_space_m);
    y << YAML::Key << "points" << YAML::Value << cal.errors.points;
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
}

}  // namespace

std::string CalibrationsToYaml(const std::vector<NamedCalibration>& calibrations) {
  if (calibrations.empty()) throw InvalidArgumentError("a calibration file needs at least one camera");
  const bool single = calibrations.size() == 1 && calibrations.front().name.empty();
  std::set<std::string> names;
  for (const auto& cal : calibrations) {
    ValidateTsaiCamera(cal.camera);
    if (!single) {
      if (cal.name.empty()) throw InvalidArgumentError("a set of viewpoints needs a name for every camera");
      if (!names.insert(cal.name).second) {
        throw InvalidArgumentError(fmt::format("viewpoint '{}' appears twice", cal.name));
      }
    }
  }
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << kCalibrationFileFormat;
  y << YAML::Key << "version" << YAML::Value << kCalibrationFileVersion;
  if (single) {
    y << YAML::Key << "camera" << YAML::Value;
    EmitCamera(y, calibrations.front());
  } else {
    y << YAML::Key << "viewpoints" << YAML::Value << YAML::BeginMap;
    for (const auto& cal : calibrations) {
      y << YAML::Key << cal.name << YAML::Value;
      EmitCamera(y, cal);
    }
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

std::vector<NamedCalibration> CalibrationsFromYaml(const std::string& text, const std::string& source) {
  const YAML::Node root = ParseYaml(text, source);
  if (!root.IsMap()) {
    throw InvalidArgumentError(
        fmt::format("{}: expected a calibration file (a mapping with format, version and "
                    "camera or viewpoints)",
                    source));
  }
  CheckKeys(root, source + ": ", {"format", "version", "camera", "viewpoints"});
  if (!root["format"] || !root["format"].IsScalar() || root["format"].Scalar() != kCalibrationFileFormat) {
    throw InvalidArgumentError(fmt::format("{}: format: expected '{}'", source, kCalibrationFileFormat));
  }
  const int version = root["version"] ? Count(root["version"], source + ": version") : -1;
  if (version != kCalibrationFileVersion) {
    throw InvalidArgumentError(
        fmt::format("{}: version {}: this libgrasp reads version {}", source, version, kCalibrationFileVersion));
  }
  const bool has_camera = static_cast<bool>(root["camera"]);
  const bool has_set = static_cast<bool>(root["viewpoints"]);
  if (has_camera == has_set) {
    throw InvalidArgumentError(fmt::format("{}: expected exactly one of 'camera' and 'viewpoints'", source));
  }
  std::vector<NamedCalibration> out;
  if (has_camera) {
    out.push_back(ParseCamera(root["camera"], source + ": camera", ""));
    return out;
  }
  const YAML::Node set = root["viewpoints"];
  if (!set.IsMap() || set.size() == 0) {
    throw InvalidArgumentError(fmt::format("{}: viewpoints: expected a non-empty mapping of name to camera", source));
  }
  for (const auto& item : set) {
    if (!item.first.IsScalar()) {
      throw InvalidArgumentError(fmt::format("{}: viewpoints: expected text names", source));
    }
    const std::string name = item.first.Scalar();
    if (name.empty()) throw InvalidArgumentError(fmt::format("{}: viewpoints: empty name", source));
    out.push_back(ParseCamera(item.second, fmt::format("{}: viewpoints.{}", source, name), name));
  }
  return out;
}

void SaveCalibrationFile(const std::filesystem::path& path, const std::vector<NamedCalibration>& calibrations) {
  WriteText(path, CalibrationsToYaml(calibrations));
}

std::vector<NamedCalibration> LoadCalibrationFile(const std::filesystem::path& path) {
  return CalibrationsFromYaml(ReadText(path, "calibration"), path.string());
}

TsaiCamera LoadCamera(const std::filesystem::path& path, const std::string& name) {
  const auto set = LoadCalibrationFile(path);
  std::string names;
  for (const auto& cal : set) {
    if (cal.name == name) return cal.camera;
    names += (names.empty() ? "" : ", ") + (cal.name.empty() ? std::string("(single camera)") : cal.name);
  }
  throw InvalidArgumentError(fmt::format("{}: no viewpoint '{}'; the file holds: {}", path.string(), name, names));
}

TsaiCamera SensorFromYaml(const std::string& text, const std::string& source) {
  const YAML::Node root = ParseYaml(text, source);
  if (!root.IsMap()) {
    throw InvalidArgumentError(
        fmt::format("{}: expected a mapping with Ncx, Nfx, dx_m, dy_m, Cx_px, Cy_px, sx", source));
  }
  CheckKeys(root, source + ": ", {"Ncx", "Nfx", "dx_m", "dy_m", "Cx_px", "Cy_px", "sx", "width_px", "height_px"});
  const std::string where = source + ": ";
  TsaiCamera camera;
  SensorConstants& s = camera.sensor;
  const auto required = [&](const char* key) {
    if (!root[key]) throw InvalidArgumentError(fmt::format("{}{}: missing", where, key));
    return Number(root[key], where + key);
  };
  s.ncx = required("Ncx");
  s.nfx = required("Nfx");
  s.dx_m = required("dx_m");
  s.dy_m = required("dy_m");
  camera.cx_px = required("Cx_px");
  camera.cy_px = required("Cy_px");
  camera.sx = required("sx");
  s.width_px = root["width_px"] ? Count(root["width_px"], where + "width_px") : 0;
  s.height_px = root["height_px"] ? Count(root["height_px"], where + "height_px") : 0;
  try {
    ValidateSensorConstants(s);
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}{}", where, e.what()));
  }
  if (!(camera.sx > 0.0)) throw InvalidArgumentError(fmt::format("{}sx = {}: expected > 0", where, camera.sx));
  camera.f_m = 8e-3;
  return camera;
}

TsaiCamera LoadSensorFile(const std::filesystem::path& path) {
  return SensorFromYaml(ReadText(path, "sensor"), path.string());
}

std::string SensorToYaml(const TsaiCamera& camera) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "Ncx" << YAML::Value << Num(camera.sensor.ncx) << YAML::Key << "Nfx" << YAML::Value
    << Num(camera.sensor.nfx) << YAML::Key << "dx_m" << YAML::Value << Num(camera.sensor.dx_m) << YAML::Key << "dy_m"
    << YAML::Value << Num(camera.sensor.dy_m) << YAML::Key << "Cx_px" << YAML::Value << Num(camera.cx_px) << YAML::Key
    << "Cy_px" << YAML::Value << Num(camera.cy_px) << YAML::Key << "sx" << YAML::Value << Num(camera.sx);
  if (camera.sensor.width_px > 0) y << YAML::Key << "width_px" << YAML::Value << camera.sensor.width_px;
  if (camera.sensor.height_px > 0) y << YAML::Key << "height_px" << YAML::Value << camera.sensor.height_px;
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

std::vector<Correspondence> CorrespondencesFromText(const std::string& text, const std::string& source,
                                                    double world_unit_m) {
  if (!(world_unit_m > 0.0) || !std::isfinite(world_unit_m)) {
    throw InvalidArgumentError(fmt::format("world unit {}: expected a positive number of metres", world_unit_m));
  }
  std::vector<Correspondence> points;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double v[5];
    int n = 0;
    std::string token;
    while (fields >> token) {
      if (n == 5) {
        throw InvalidArgumentError(
            fmt::format("{}: line {}: more than 5 columns; expected 'xw yw zw Xf Yf'", source, line_number));
      }
      std::size_t used = 0;
      try {
        v[n] = std::stod(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size() || !std::isfinite(v[n])) {
        throw InvalidArgumentError(fmt::format("{}: line {}: '{}' is not a finite number", source, line_number, token));
      }
      ++n;
    }
    if (n != 5) {
      throw InvalidArgumentError(
          fmt::format("{}: line {}: {} columns; expected 'xw yw zw Xf Yf'", source, line_number, n));
    }
    Correspondence c;
    c.p_W = Eigen::Vector3d(v[0], v[1], v[2]) * world_unit_m;
    c.pixel = Eigen::Vector2d(v[3], v[4]);
    points.push_back(c);
  }
  if (points.empty()) throw InvalidArgumentError(fmt::format("{}: no calibration points", source));
  return points;
}

std::vector<Correspondence> LoadCorrespondenceFile(const std::filesystem::path& path, double world_unit_m) {
  return CorrespondencesFromText(ReadText(path, "points"), path.string(), world_unit_m);
}

std::string CorrespondencesToText(const std::vector<Correspondence>& points, double world_unit_m) {
  std::string out = "# xw yw zw Xf Yf\n";
  for (const auto& c : points) {
    const Eigen::Vector3d p = c.p_W / world_unit_m;
    out += fmt::format("{} {} {} {} {}\n", p.x(), p.y(), p.z(), c.pixel.x(), c.pixel.y());
  }
  return out;
}

}  // namespace grasp
