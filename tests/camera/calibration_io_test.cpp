// Calibration files, sensor files and point files: round trips and every
// malformed input a clear, named error.
#include "grasp/camera/calibration_io.hpp"

#include <gmock/gmock.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "synthetic.hpp"

using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using ::testing::HasSubstr;

NamedCalibration Sample(const std::string& name, double tilt) {
  NamedCalibration c;
  c.name = name;
  c.camera = testing::LookAtTarget(testing::TruthCamera(), Eigen::Vector3d(0.1, 0.05, 0), 0.37, tilt, 1.0, 0.2);
  c.camera.kappa1_per_m2 = 1234.5678901234567;
  return c;
}

void ExpectSameCamera(const TsaiCamera& a, const TsaiCamera& b) {
  EXPECT_EQ(a.f_m, b.f_m);
  EXPECT_EQ(a.kappa1_per_m2, b.kappa1_per_m2);
  EXPECT_EQ(a.sx, b.sx);
  EXPECT_EQ(a.cx_px, b.cx_px);
  EXPECT_EQ(a.cy_px, b.cy_px);
  EXPECT_EQ(a.R_CW, b.R_CW);
  EXPECT_EQ(a.T_CW, b.T_CW);
  EXPECT_EQ(a.sensor.ncx, b.sensor.ncx);
  EXPECT_EQ(a.sensor.dx_m, b.sensor.dx_m);
  EXPECT_EQ(a.sensor.width_px, b.sensor.width_px);
}

TEST(CalibrationFile, SingleCameraRoundTripsExactly) {
  const NamedCalibration c = Sample("", 0.5);
  const std::string text = CalibrationsToYaml({c});
  EXPECT_THAT(text, HasSubstr("format: grasp-tsai-calibration"));
  EXPECT_THAT(text, HasSubstr("version: 1"));
  EXPECT_THAT(text, HasSubstr("camera:"));
  const auto back = CalibrationsFromYaml(text, "cal.yaml");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "");
  EXPECT_FALSE(back[0].has_errors);
  ExpectSameCamera(back[0].camera, c.camera);
}

TEST(CalibrationFile, ViewpointSetRoundTripsWithErrors) {
  NamedCalibration a = Sample("overhead", 0.3), b = Sample("slant_0", 0.7);
  b.has_errors = true;
  b.errors.distorted_px = {0.25, 0.125, 0.75};
  b.errors.undistorted_px = {0.3, 0.15, 0.8};
  b.errors.object_space_m = {1e-4, 5e-5, 3e-4};
  b.errors.points = 25;
  const auto path = std::filesystem::temp_directory_path() / ("grasp_calibration_io_test." + std::to_string(::getpid()) + ".yaml");
  SaveCalibrationFile(path, {a, b});
  const auto back = LoadCalibrationFile(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].name, "overhead");
  EXPECT_EQ(back[1].name, "slant_0");
  ExpectSameCamera(back[1].camera, b.camera);
  EXPECT_TRUE(back[1].has_errors);
  EXPECT_EQ(back[1].errors.distorted_px.max, 0.75);
  EXPECT_EQ(back[1].errors.object_space_m.mean, 1e-4);
  EXPECT_EQ(back[1].errors.points, 25);
  ExpectSameCamera(LoadCamera(path, "slant_0"), b.camera);
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { LoadCamera(path, "slant_9"); }),
              HasSubstr("overhead, slant_0"));
  std::filesystem::remove(path);
}

TEST(CalibrationFile, RejectsMalformedFilesByName) {
  const std::string good = CalibrationsToYaml({Sample("", 0.5)});
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const auto parse = [](const std::string& text) { return [text] { CalibrationsFromYaml(text, "c.yaml"); }; };
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("version: 1", "version: 2"))),
              HasSubstr("c.yaml: version 2"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("format: grasp-tsai-calibration", "format: other"))),
              HasSubstr("format: expected 'grasp-tsai-calibration'"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("  f_m:", "  focal_m:"))),
              HasSubstr("c.yaml: camera.focal_m: unknown key"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("  sx:", "  # sx:"))), HasSubstr("camera.sx: missing"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("  sx: 1", "  sx: wide"))),
              HasSubstr("camera.sx = 'wide'"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("  sx: 1", "  sx: .nan"))), HasSubstr("finite"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("  sx: 1", "  sx: -1"))), HasSubstr("camera.sx"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("dx_m: 7.4", "dx_m: -7.4"))), HasSubstr("sensor.dx_m"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(good + "viewpoints: {}\n")),
              HasSubstr("exactly one of 'camera' and 'viewpoints'"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("R_rpy_rad: [", "R_rpy_rad: [0.1, 0.2, 0.3] #"))),
              HasSubstr("does not match R"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse("format: grasp-tsai-calibration\nversion: 1\n")),
              HasSubstr("exactly one of"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse("just text")), HasSubstr("expected a calibration file"));
  EXPECT_THROW(CalibrationsFromYaml("camera: [unclosed", "c.yaml"), FileError);
  // Found by the calibration_yaml fuzz target (tests/fuzz/regressions/calibration_yaml/):
  // a key that is a list or a mapping escaped as yaml-cpp's "bad conversion".
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse("format: grasp-tsai-calibration\nversion: 1\n[camera]: {}\n")),
              HasSubstr("c.yaml: expected text keys"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(
                  parse("format: grasp-tsai-calibration\nversion: 1\nviewpoints:\n  ? {a: 1}\n  : {}\n")),
              HasSubstr("c.yaml: viewpoints: expected text names"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(replace("  f_m:", "  [f_m]:"))),
              HasSubstr("c.yaml: camera: expected text keys"));
  EXPECT_THROW(LoadCalibrationFile("/nonexistent/cal.yaml"), FileError);
  // A matrix that is not a rotation: R's first row replaced by (1.5, 0, 0).
  std::string bad_r = good;
  const auto row = bad_r.find("R:\n    - [");
  ASSERT_NE(row, std::string::npos) << good;
  const auto open = row + std::string("R:\n    - ").size();
  bad_r.replace(open, bad_r.find(']', open) - open + 1, "[1.5, 0, 0]");
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(parse(bad_r)), HasSubstr("camera.R: not a proper rotation"));
}

TEST(CalibrationFile, RejectsUnsaveableSets) {
  EXPECT_THROW(CalibrationsToYaml({}), InvalidArgumentError);
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] {
                CalibrationsToYaml({Sample("a", 0.5), Sample("a", 0.6)});
              }),
              HasSubstr("'a' appears twice"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] {
                CalibrationsToYaml({Sample("a", 0.5), Sample("", 0.6)});
              }),
              HasSubstr("needs a name"));
  NamedCalibration broken = Sample("", 0.5);
  broken.camera.f_m = 0.0;
  EXPECT_THROW(CalibrationsToYaml({broken}), InvalidArgumentError);
}

TEST(SensorFile, ReadsExactlyTheDocumentedKeys) {
  const std::string text =
      "Ncx: 768\nNfx: 512\ndx_m: 8.4e-6\ndy_m: 9.8e-6\nCx_px: 256\nCy_px: 240\nsx: 1.02\nwidth_px: 512\n"
      "height_px: 480\n";
  const TsaiCamera c = SensorFromYaml(text, "s.yaml");
  EXPECT_EQ(c.sensor.ncx, 768);
  EXPECT_EQ(c.sensor.nfx, 512);
  EXPECT_EQ(c.sensor.dx_m, 8.4e-6);
  EXPECT_EQ(c.sensor.dy_m, 9.8e-6);
  EXPECT_EQ(c.cx_px, 256);
  EXPECT_EQ(c.cy_px, 240);
  EXPECT_EQ(c.sx, 1.02);
  EXPECT_EQ(c.sensor.width_px, 512);
  const TsaiCamera again = SensorFromYaml(SensorToYaml(c), "again");
  EXPECT_EQ(again.sensor.dy_m, c.sensor.dy_m);
  EXPECT_EQ(again.sx, c.sx);
  // width/height optional.
  EXPECT_EQ(SensorFromYaml("Ncx: 1\nNfx: 1\ndx_m: 1e-5\ndy_m: 1e-5\nCx_px: 1\nCy_px: 1\nsx: 1\n", "s").sensor.width_px,
            0);
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(
                  [] { SensorFromYaml("Ncx: 1\nNfx: 1\ndx_m: 1e-5\ndy_m: 1e-5\nCx_px: 1\nsx: 1\n", "s.yaml"); }),
              HasSubstr("s.yaml: Cy_px: missing"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { SensorFromYaml(text + "dz_m: 1\n", "s.yaml"); }),
              HasSubstr("s.yaml: dz_m: unknown key"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>(
                  [] { SensorFromYaml("Ncx: 1\nNfx: 1\ndx_m: 0\ndy_m: 1e-5\nCx_px: 1\nCy_px: 1\nsx: 1\n", "s.yaml"); }),
              HasSubstr("dx_m"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] {
                SensorFromYaml("Ncx: 1\nNfx: 1\ndx_m: 1e-5\ndy_m: 1e-5\nCx_px: 1\nCy_px: 1\nsx: 1\nwidth_px: 6.5\n",
                               "s");
              }),
              HasSubstr("whole number"));
}

TEST(PointsFile, ParsesWillsonRowsInMillimetres) {
  const std::string text = "# Willson-style data\n\n 0 0 0 100.5 200.25\n20 0 0 150 201\n\t40 20 0 190 150 \n";
  const auto points = CorrespondencesFromText(text, "p.txt", 1e-3);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_DOUBLE_EQ(points[1].p_W.x(), 0.020);
  EXPECT_DOUBLE_EQ(points[2].p_W.y(), 0.020);
  EXPECT_EQ(points[0].pixel, Eigen::Vector2d(100.5, 200.25));
  const auto back = CorrespondencesFromText(CorrespondencesToText(points, 1e-3), "again", 1e-3);
  EXPECT_DOUBLE_EQ(back[2].p_W.x(), 0.040);
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] { CorrespondencesFromText("1 2 3 4\n", "p.txt", 1.0); }),
              HasSubstr("p.txt: line 1: 4 columns"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] { CorrespondencesFromText("# c\n1 2 3 4 x5\n", "p.txt", 1.0); }),
              HasSubstr("p.txt: line 2: 'x5' is not a finite number"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] { CorrespondencesFromText("1 2 3 4 5 6\n", "p.txt", 1.0); }),
              HasSubstr("more than 5 columns"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] { CorrespondencesFromText("1 2 3 4 nan\n", "p.txt", 1.0); }),
              HasSubstr("not a finite number"));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] { CorrespondencesFromText("# nothing\n", "p.txt", 1.0); }),
              HasSubstr("no calibration points"));
  EXPECT_THROW(LoadCorrespondenceFile("/nonexistent/points.txt", 1.0), FileError);
}

}  // namespace
}  // namespace grasp
