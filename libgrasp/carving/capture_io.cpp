#include "grasp/carving/capture_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/dot_grid.hpp"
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
using carving_yaml::Text;
using carving_yaml::Numbers;
using carving_yaml::PoseFromRows;
using carving_yaml::Num;
using carving_yaml::EmitPose;

namespace fs = std::filesystem;

constexpr const char* kManifestName = "capture.yaml";
constexpr const char* kCalibrationName = "calibration.yaml";
constexpr const char* kLaserPlaneName = "laser_plane";
constexpr std::size_t kMaxLaserFrames = 100'000;

// ------------------------------------------------------------------ reading helpers

/// A relative path inside the capture folder: no absolute paths, no "..".
fs::path InsidePath(const fs::path& folder, const std::string& relative, const std::string& where) {
  const fs::path p(relative);
  if (relative.empty() || p.is_absolute() ||
      std::any_of(p.begin(), p.end(), [](const fs::path& part) { return part == ".."; })) {
    throw InvalidArgumentError(
        fmt::format("{} = '{}': expected a relative path inside the capture folder", where, relative));
  }
  return folder / p;
}

Image LoadCheckedImage(const fs::path& path, const TsaiCamera& camera, const std::string& where) {
  const cv::Mat bgr = LoadImageFile(path.string());
  const int width = camera.sensor.width_px, height = camera.sensor.height_px;
  if (bgr.cols != width || bgr.rows != height) {
    throw InvalidArgumentError(fmt::format("{}: {} is {} × {} px; its calibration's sensor is {} × {} px", where,
                                           path.string(), bgr.cols, bgr.rows, width, height));
  }
  return ImageFromMat(bgr);
}

// ------------------------------------------------------------------ writing helpers

void CheckCaptureToSave(const Capture& capture) {
  std::set<std::string> names;
  for (const CaptureView& view : capture.views) {
    if (!IsCaptureViewName(view.name)) {
      throw InvalidArgumentError(
          fmt::format("capture view '{}': expected overhead or slanted_1 … slanted_8", view.name));
    }
    if (!names.insert(view.name).second) throw InvalidArgumentError(fmt::format("capture view '{}' is given twice", view.name));
    if (view.image.IsEmpty()) throw InvalidArgumentError(fmt::format("capture view '{}': the image is empty", view.name));
  }
  if (!names.contains("overhead")) throw InvalidArgumentError("capture: the overhead view is missing");
  if (capture.laser) {
    for (std::size_t k = 0; k < capture.laser->frames.size(); ++k) {
      if (capture.laser->frames[k].image.IsEmpty()) {
        throw InvalidArgumentError(fmt::format("capture laser frame {}: the image is empty", k));
      }
    }
  }
}

std::string ManifestText(const Capture& capture) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << kCaptureFormat;
  y << YAML::Key << "version" << YAML::Value << kCaptureVersion;
  y << YAML::Key << "centre_W_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << Num(capture.centre_W.x())
    << Num(capture.centre_W.y()) << YAML::EndSeq;
  y << YAML::Key << "calibration" << YAML::Value << kCalibrationName;
  y << YAML::Key << "views" << YAML::Value << YAML::BeginSeq;
  for (const CaptureView& view : capture.views) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << view.name << YAML::Key << "image"
      << YAML::Value << view.name + ".png" << YAML::EndMap;
  }
  y << YAML::EndSeq;
  if (!capture.skipped.empty()) {
    y << YAML::Key << "skipped" << YAML::Value << YAML::BeginSeq;
    for (const std::string& s : capture.skipped) y << s;
    y << YAML::EndSeq;
  }
  if (capture.laser) {
    const LaserScan& scan = *capture.laser;
    y << YAML::Key << "laser" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "speed_mps" << YAML::Value << Num(scan.speed_mps);
    y << YAML::Key << "frame_rate_hz" << YAML::Value << Num(scan.frame_rate_hz);
    y << YAML::Key << "X_WP" << YAML::Value;
    EmitPose(y, scan.calibration.X_WP);
    y << YAML::Key << "frames" << YAML::Value << YAML::BeginSeq;
    for (std::size_t k = 0; k < scan.frames.size(); ++k) {
      const Eigen::Vector3d& d = scan.frames[k].displacement_W;
      y << YAML::Flow << YAML::BeginMap << YAML::Key << "image" << YAML::Value
        << fmt::format("laser/frame_{:04d}.png", k) << YAML::Key << "displacement_W_m" << YAML::Value << YAML::Flow
        << YAML::BeginSeq << Num(d.x()) << Num(d.y()) << Num(d.z()) << YAML::EndSeq << YAML::EndMap;
    }
    y << YAML::EndSeq << YAML::EndMap;
  }
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

}  // namespace

bool IsCaptureViewName(const std::string& name) {
  if (name == "overhead") return true;
  for (int k = 1; k <= 8; ++k) {
    if (name == SlantedViewName(k)) return true;
  }
  return false;
}

std::string SlantedViewName(int k) { return fmt::format("slanted_{}", k); }

cv::Mat ImageToMat(const Image& image) {
  if (image.channels != 1 && image.channels != 3) {
    throw InvalidArgumentError(fmt::format("image: {} channels; expected 1 (grey) or 3 (R, G, B)", image.channels));
  }
  if (image.data.size() != static_cast<std::size_t>(image.width) * image.height * image.channels) {
    throw InvalidArgumentError(fmt::format("image: {} samples for {} × {} × {}", image.data.size(), image.width,
                                           image.height, image.channels));
  }
  const cv::Mat view(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat out;
  if (image.channels == 3) {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else {
    out = view.clone();
  }
  return out;
}

Image ImageFromMat(const cv::Mat& mat) {
  if (mat.depth() != CV_8U || (mat.channels() != 1 && mat.channels() != 3)) {
    throw InvalidArgumentError("image: expected an 8-bit grey or B, G, R matrix");
  }
  cv::Mat rgb;
  if (mat.channels() == 3) {
    cv::cvtColor(mat, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb = mat.isContinuous() ? mat : mat.clone();
  }
  Image image;
  image.width = rgb.cols;
  image.height = rgb.rows;
  image.channels = rgb.channels();
  image.data.assign(rgb.datastart, rgb.dataend);
  return image;
}

void SaveCapture(const fs::path& folder, const Capture& capture, const SaveCaptureOptions& options) {
  CheckCaptureToSave(capture);
  std::error_code ec;
  const bool exists = fs::exists(folder, ec);
  if (exists && !options.overwrite) {
    throw FileError(fmt::format("{}: already exists; a capture is written to a new folder (or ask to overwrite it)",
                                folder.string()));
  }
  if (exists && !fs::is_directory(folder, ec)) {
    throw FileError(fmt::format("{}: exists and is not a folder; it is not replaced", folder.string()));
  }
  const fs::path parent = folder.has_parent_path() ? folder.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) throw FileError(fmt::format("{}: the parent folder does not exist", folder.string()));
  static std::atomic<int> counter{0};  // temporaries of concurrent saves in one process never collide
  const fs::path temporary = parent / fmt::format(".{}.{}-{}.tmp", folder.filename().string(), ::getpid(), counter++);
  fs::remove_all(temporary, ec);
  try {
    fs::create_directories(temporary / "laser");
    std::vector<NamedCalibration> calibrations;
    for (const CaptureView& view : capture.views) {
      SaveImageFile((temporary / (view.name + ".png")).string(), ImageToMat(view.image));
      calibrations.push_back({view.name, view.camera, false, {}});
    }
    if (capture.laser) {
      calibrations.push_back({kLaserPlaneName, capture.laser->calibration.camera_P, false, {}});
      for (std::size_t k = 0; k < capture.laser->frames.size(); ++k) {
        SaveImageFile((temporary / fmt::format("laser/frame_{:04d}.png", k)).string(),
                      ImageToMat(capture.laser->frames[k].image));
      }
    }
    WriteFileAtomically(temporary / kCalibrationName, CalibrationsToYaml(calibrations), "calibration");
    WriteFileAtomically(temporary / kManifestName, ManifestText(capture), "capture manifest");
    if (exists) {
      const fs::path old = parent / fmt::format(".{}.{}-{}.old", folder.filename().string(), ::getpid(), counter++);
      fs::rename(folder, old);
      fs::rename(temporary, folder);
      fs::remove_all(old, ec);
    } else {
      fs::rename(temporary, folder);
    }
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(temporary, ec);
    throw FileError(fmt::format("{}: cannot write the capture: {}", folder.string(), e.code().message()));
  } catch (...) {
    fs::remove_all(temporary, ec);
    throw;
  }
}

Capture LoadCapture(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw FileError(fmt::format("{}: not a capture folder (no such folder)", folder.string()));
  const fs::path manifest_path = folder / kManifestName;
  const std::string where = manifest_path.string();
  const std::string text = ReadFileBytes(manifest_path, "capture manifest", {.max_bytes = kMaxTextFileBytes, .text = true, .check_head = {}});
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(fmt::format("{}: YAML syntax error at line {}: {}", where, e.mark.line + 1, e.msg));
  }
  CheckKeys(root, where, {"format", "version", "centre_W_m", "calibration", "views", "skipped", "laser"});
  if (Text(Required(root, where, "format"), where + ".format") != kCaptureFormat) {
    throw InvalidArgumentError(fmt::format("{}.format: expected {}", where, kCaptureFormat));
  }
  const double version = Number(Required(root, where, "version"), where + ".version");
  if (version != kCaptureVersion) {
    throw InvalidArgumentError(fmt::format("{}.version = {}: this libgrasp reads version {}", where, version, kCaptureVersion));
  }
  Capture capture;
  capture.centre_W = Numbers(Required(root, where, "centre_W_m"), where + ".centre_W_m", 2);

  const fs::path calibration_path =
      InsidePath(folder, Text(Required(root, where, "calibration"), where + ".calibration"), where + ".calibration");
  std::map<std::string, TsaiCamera> cameras;
  for (NamedCalibration& cal : LoadCalibrationFile(calibration_path)) cameras[cal.name] = cal.camera;

  const YAML::Node views = Required(root, where, "views");
  if (!views.IsSequence()) throw InvalidArgumentError(fmt::format("{}.views: expected a list", where));
  std::set<std::string> names;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string at = fmt::format("{}.views[{}]", where, i);
    CheckKeys(views[i], at, {"name", "image"});
    CaptureView view;
    view.name = Text(Required(views[i], at, "name"), at + ".name");
    if (!IsCaptureViewName(view.name)) {
      throw InvalidArgumentError(fmt::format("{}.name = '{}': expected overhead or slanted_1 … slanted_8", at, view.name));
    }
    if (!names.insert(view.name).second) throw InvalidArgumentError(fmt::format("{}.name = '{}': given twice", at, view.name));
    const auto camera = cameras.find(view.name);
    if (camera == cameras.end()) {
      throw InvalidArgumentError(fmt::format("{}: no calibration named '{}' for view {}", calibration_path.string(),
                                             view.name, view.name));
    }
    view.camera = camera->second;
    view.image = LoadCheckedImage(InsidePath(folder, Text(Required(views[i], at, "image"), at + ".image"), at + ".image"),
                                  view.camera, at + ".image");
    capture.views.push_back(std::move(view));
  }
  if (!names.contains("overhead")) throw InvalidArgumentError(fmt::format("{}.views: the overhead view is missing", where));
  // Model-building order: overhead first, then the slanted views by number.
  std::stable_sort(capture.views.begin(), capture.views.end(),
                   [](const CaptureView& a, const CaptureView& b) { return (a.name != "overhead") < (b.name != "overhead"); });

  if (const YAML::Node skipped = root["skipped"]) {
    if (!skipped.IsSequence()) throw InvalidArgumentError(fmt::format("{}.skipped: expected a list of strings", where));
    for (std::size_t i = 0; i < skipped.size(); ++i) {
      capture.skipped.push_back(Text(skipped[i], fmt::format("{}.skipped[{}]", where, i)));
    }
  }

  if (const YAML::Node laser = root["laser"]) {
    const std::string at = where + ".laser";
    CheckKeys(laser, at, {"speed_mps", "frame_rate_hz", "X_WP", "frames"});
    LaserScan scan;
    scan.speed_mps = Number(Required(laser, at, "speed_mps"), at + ".speed_mps");
    scan.frame_rate_hz = Number(Required(laser, at, "frame_rate_hz"), at + ".frame_rate_hz");
    if (!(scan.speed_mps > 0.0) || !(scan.frame_rate_hz > 0.0)) {
      throw InvalidArgumentError(fmt::format("{}: speed_mps and frame_rate_hz must be > 0", at));
    }
    scan.calibration.X_WP = PoseFromRows(Required(laser, at, "X_WP"), at + ".X_WP");
    const auto camera = cameras.find(kLaserPlaneName);
    if (camera == cameras.end()) {
      throw InvalidArgumentError(fmt::format("{}: no calibration named '{}' for the laser scan",
                                             calibration_path.string(), kLaserPlaneName));
    }
    scan.calibration.camera_P = camera->second;
    const YAML::Node frames = Required(laser, at, "frames");
    if (!frames.IsSequence() || frames.size() == 0 || frames.size() > kMaxLaserFrames) {
      throw InvalidArgumentError(fmt::format("{}.frames: expected a list of 1 … {} frames", at, kMaxLaserFrames));
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const std::string f = fmt::format("{}.frames[{}]", at, k);
      CheckKeys(frames[k], f, {"image", "displacement_W_m"});
      LaserFrame frame;
      frame.displacement_W = Numbers(Required(frames[k], f, "displacement_W_m"), f + ".displacement_W_m", 3);
      frame.image = LoadCheckedImage(InsidePath(folder, Text(Required(frames[k], f, "image"), f + ".image"), f + ".image"),
                                     scan.calibration.camera_P, f + ".image");
      scan.frames.push_back(std::move(frame));
    }
    capture.laser = std::move(scan);
  }
  for (const auto& [name, camera] : cameras) {
    if (name != kLaserPlaneName && !names.contains(name)) {
      throw InvalidArgumentError(
          fmt::format("{}: calibration '{}' has no view in {}", calibration_path.string(), name, where));
    }
  }
  return capture;
}

}  // namespace grasp
