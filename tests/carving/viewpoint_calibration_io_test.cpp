// The viewpoint-calibration file (grasp/carving/viewpoint_calibration_io.hpp,
// docs/formats.md): it reads back exactly what was written, and every bad file
// is a one-line error naming the file and the key.
#include "grasp/carving/viewpoint_calibration_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "common/expect_error.hpp"
#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/sensor.hpp"
#include "grasp/carving/capture_io.hpp"
#include "grasp/carving/viewpoints.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("grasp_viewpoint_calibration_io_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TsaiCamera CameraAt(const Eigen::Isometry3d& X_WC, double kappa1) {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 6.3e-3 + 1e-6 / 3.0);
  camera.kappa1_per_m2 = kappa1;
  camera.cx_px = 331.0 / 3.0;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

ViewpointCalibration MakeCalibration(bool laser) {
  ViewpointCalibration cal;
  cal.centre_W = {-0.545, 1.0 / 3.0 * 1e-3};
  cal.view_options.h_m = 0.311;  // not the default: the file must carry it
  for (int k : {5, 1, 2}) {
    CalibratedView view;
    view.name = SlantedViewName(k);
    view.camera = CameraAt(SlantedCameraPose(k, cal.centre_W, cal.view_options), 1500.0 + k);
    view.errors.distorted_px = {0.1 * k, 0.01, 0.3};
    view.errors.undistorted_px = {0.2, 0.02, 0.4};
    view.errors.object_space_m = {1e-4, 1e-5, 3e-4};
    view.errors.points = 63;
    view.dots = 60 + k;
    cal.views.push_back(view);
  }
  CalibratedView overhead;
  overhead.name = "overhead";
  overhead.camera = CameraAt(OverheadCameraPose(cal.centre_W, cal.view_options), 1499.0);
  overhead.dots = 63;
  cal.views.push_back(overhead);
  cal.skipped = {"slanted_3: out of reach: the workspace ends at x = 0.58 m", "slanted_4: grid not found"};
  cal.X_WT.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  cal.X_WT.translation() = Eigen::Vector3d(-0.6, -0.045, 0.0);
  if (laser) {
    LaserPlaneCalibration plane;
    plane.X_WP = VerticalPlaneFrame(-0.545, -0.06, 0.006);
    plane.camera_P = CameraAt(Eigen::Isometry3d::Identity() * Eigen::Translation3d(0.01, 0.2, 0.3), 1400.0);
    cal.laser = plane;
    cal.X_WL_calibration = LaserPlanePose(-0.545, 0.0, cal.view_options);
  }
  return cal;
}

void ExpectSameCamera(const TsaiCamera& a, const TsaiCamera& b, const std::string& name) {
  EXPECT_EQ(a.f_m, b.f_m) << name;
  EXPECT_EQ(a.kappa1_per_m2, b.kappa1_per_m2) << name;
  EXPECT_EQ(a.cx_px, b.cx_px) << name;
  EXPECT_EQ(a.cy_px, b.cy_px) << name;
  EXPECT_EQ(a.sx, b.sx) << name;
  EXPECT_EQ(a.R_CW, b.R_CW) << name;
  EXPECT_EQ(a.T_CW, b.T_CW) << name;
  EXPECT_EQ(a.sensor.width_px, b.sensor.width_px) << name;
  EXPECT_EQ(a.sensor.dx_m, b.sensor.dx_m) << name;
}

TEST(ViewpointCalibrationIo, ReadsBackExactlyWhatItWrote) {
  const fs::path file = Scratch("roundtrip") / "cal.yaml";
  const ViewpointCalibration written = MakeCalibration(true);
  SaveViewpointCalibration(file, written);
  const ViewpointCalibration read = LoadViewpointCalibration(file);
  EXPECT_EQ(read.centre_W, written.centre_W);
  ASSERT_EQ(read.views.size(), written.views.size());
  for (std::size_t i = 0; i < read.views.size(); ++i) {
    const CalibratedView& a = read.views[i];
    const CalibratedView& b = written.views[i];
    EXPECT_EQ(a.name, b.name);  // in calibration order, not sorted
    EXPECT_EQ(a.dots, b.dots);
    ExpectSameCamera(a.camera, b.camera, a.name);
    EXPECT_EQ(a.errors.distorted_px.mean, b.errors.distorted_px.mean);
    EXPECT_EQ(a.errors.object_space_m.max, b.errors.object_space_m.max);
    EXPECT_EQ(a.errors.points, b.errors.points);
  }
  EXPECT_EQ(read.skipped, written.skipped);
  EXPECT_EQ(read.X_WT.matrix(), written.X_WT.matrix());
  EXPECT_EQ(read.X_WL_calibration.matrix(), written.X_WL_calibration.matrix());
  EXPECT_EQ(read.view_options.h_m, 0.311);
  EXPECT_EQ(read.view_options.theta_initial_rad, written.view_options.theta_initial_rad);
  ASSERT_TRUE(read.laser.has_value());
  EXPECT_EQ(read.laser->X_WP.matrix(), written.laser->X_WP.matrix());
  ExpectSameCamera(read.laser->camera_P, written.laser->camera_P, "laser_plane");
  // The same text again: nothing is lost or reordered on a second pass.
  EXPECT_EQ(ViewpointCalibrationToYaml(read), ViewpointCalibrationToYaml(written));
}

TEST(ViewpointCalibrationIo, WithoutALaserThereIsNoLaser) {
  const ViewpointCalibration read =
      ViewpointCalibrationFromYaml(ViewpointCalibrationToYaml(MakeCalibration(false)), "cal.yaml");
  EXPECT_FALSE(read.laser.has_value());
  EXPECT_EQ(read.views.size(), 4u);
}

TEST(ViewpointCalibrationIo, RefusesCalibrationsThatWouldNotReadBack) {
  ViewpointCalibration none = MakeCalibration(false);
  none.views.clear();
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { (void)ViewpointCalibrationToYaml(none); },
                                                                      "no calibrated view"));
  ViewpointCalibration twice = MakeCalibration(false);
  twice.views[1].name = twice.views[0].name;
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { (void)ViewpointCalibrationToYaml(twice); },
                                                                      "given twice"));
  ViewpointCalibration reserved = MakeCalibration(true);
  reserved.views[0].name = "laser_plane";
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { (void)ViewpointCalibrationToYaml(reserved); }, "laser_plane"));
  ViewpointCalibration nan = MakeCalibration(false);
  nan.centre_W.x() = std::nan("");
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { (void)ViewpointCalibrationToYaml(nan); },
                                                                      "centre_W"));
  const fs::path file = Scratch("refuse") / "cal.yaml";
  EXPECT_THROW(SaveViewpointCalibration(file, nan), InvalidArgumentError);
  EXPECT_FALSE(fs::exists(file));
}

/// The good file's text with `from` replaced by `to`, and the message reading it gives.
std::string MessageAfter(const std::string& from, const std::string& to) {
  std::string text = ViewpointCalibrationToYaml(MakeCalibration(true));
  const auto at = text.find(from);
  if (at == std::string::npos) return "the test's text '" + from + "' is not in the file";
  text.replace(at, from.size(), to);
  return testing::ThrownMessage<Error>([&] { (void)ViewpointCalibrationFromYaml(text, "cell/cal.yaml"); });
}

TEST(ViewpointCalibrationIo, BadFilesAreOneLineErrorsNamingTheFileAndKey) {
  const auto one_line = [](const std::string& m) { return m.find('\n') == std::string::npos; };
  struct Case {
    std::string from, to, names;
  };
  const std::vector<Case> cases = {
      {"format: grasp-viewpoint-calibration", "format: grasp-capture", "cell/cal.yaml.format"},
      {"version: 1\ncentre", "version: 2\ncentre", "cell/cal.yaml.version = 2"},
      {"centre_W_m: [", "centre_W_m: [.nan, ", "centre_W_m"},
      {"centre_W_m: [", "centre_W_m: [1, ", "centre_W_m: expected a list of 2 numbers"},
      {"centre_W_m:", "centre_W_mm:", "unknown key 'centre_W_mm'"},
      {"X_WT:", "X_WT_typo:", "unknown key 'X_WT_typo'"},
      {"  h_m: 0.311\n", "", "view_options.h_m is missing"},
      {"  h_m: 0.311\n", "  h_m: 0.311\n  h_mm: 1\n", "view_options: unknown key 'h_mm'"},
      {"  h_m: 0.311\n", "  h_m: -0.3\n", "view_options"},
      {"{name: slanted_5, dots: 65}", "{name: slanted_5, dots: 65, colour: red}", "views[0]: unknown key 'colour'"},
      {"{name: slanted_5, dots: 65}", "{name: slanted_1, dots: 65}", "views[1].name = 'slanted_1': given twice"},
      {"{name: slanted_5, dots: 65}", "{name: slanted_6, dots: 65}", "no camera named 'slanted_6'"},
      {"{name: slanted_5, dots: 65}", "{name: slanted_5, dots: -1}", "views[0].dots"},
      {"{name: slanted_5, dots: 65}", "{name: slanted_5}", "views[0].dots is missing"},
      {"laser:\n  X_WP:", "lazer:\n  X_WP:", "unknown key 'lazer'"},
      {"format: grasp-tsai-calibration", "format: grasp-tsai-calibrashun", "cameras"},
      {"f_m:", "f_mm:", "cameras"},
      {"cameras:", "camera_set:", "unknown key 'camera_set'"},
      {"format: grasp", "format: [grasp", "cell/cal.yaml"},
  };
  for (const Case& c : cases) {
    const std::string message = MessageAfter(c.from, c.to);
    EXPECT_THAT(message, HasSubstr(c.names)) << c.from << " → " << c.to;
    EXPECT_THAT(message, HasSubstr("cell/cal.yaml")) << c.from << " → " << c.to;
    EXPECT_TRUE(one_line(message)) << message;
  }
  // A key the file needs, missing.
  std::string text = ViewpointCalibrationToYaml(MakeCalibration(false));
  const auto at = text.find("X_WL_calibration:");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("X_WL_calibration:").size(), "X_WL_calibration_old:");
  EXPECT_THAT(testing::ThrownMessage<Error>([&] { (void)ViewpointCalibrationFromYaml(text, "c.yaml"); }),
              HasSubstr("X_WL_calibration_old"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [] { (void)ViewpointCalibrationFromYaml("format: grasp-viewpoint-calibration\nversion: 1\n", "c.yaml"); },
      "c.yaml.centre_W_m is missing"));
}

TEST(ViewpointCalibrationIo, ALaserPlaneCameraNeedsItsLaserKeyAndTheOtherWayRound) {
  const ViewpointCalibration with = MakeCalibration(true);
  std::string text = ViewpointCalibrationToYaml(with);
  const auto at = text.find("laser:\n  X_WP:");
  ASSERT_NE(at, std::string::npos);
  const auto end = text.find("cameras:", at);
  text.erase(at, end - at);
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { (void)ViewpointCalibrationFromYaml(text, "c.yaml"); }, "laser_plane", "without a laser key"));
}

TEST(ViewpointCalibrationIo, FilesThatAreNotOneAreFileErrorsNamingThePath) {
  const fs::path dir = Scratch("files");
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<FileError>([&] { (void)LoadViewpointCalibration(dir / "none.yaml"); },
                                                           "none.yaml"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<FileError>([&] { (void)LoadViewpointCalibration(dir); }, dir.string()));
  // A camera calibration file is not a viewpoint calibration.
  const fs::path tsai = dir / "tsai.yaml";
  SaveCalibrationFile(tsai, {{"", CameraAt(Eigen::Isometry3d::Identity(), 0.0), false, {}}});
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { (void)LoadViewpointCalibration(tsai); },
                                                                      "tsai.yaml.format", "not grasp-tsai-calibration"));
  const fs::path binary = dir / "binary.yaml";
  std::ofstream(binary) << std::string("format\0\0\0", 9);
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<FileError>([&] { (void)LoadViewpointCalibration(binary); }, "binary.yaml"));
}

}  // namespace
}  // namespace grasp
