// The `grasp calibrate` contract (thesis §4.3.3): the JSON fields, the
// calibration file, exit codes, one-line errors. The data in
// tests/data/camera/ is made by tests/camera/golden_data_test.cpp; its truth
// is in the header of tsai_points_mm.txt.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace grasp {
namespace {

using ::testing::HasSubstr;
using testing::LineCount;
using testing::ReadFile;
using testing::RunCli;
using testing::ScratchDir;

const std::string kData = std::string(GRASP_SOURCE_DIR) + "/tests/data/camera/";
const std::string kPoints = kData + "tsai_points_mm.txt";
const std::string kSensor = kData + "dragonfly2_sensor.yaml";

// Truth of tsai_points_mm.txt (its header): f = 8 mm, κ1 = 1500 /m², C = (330.2, 239.7), 0.1 px noise.
constexpr double kTrueF = 0.008;
constexpr double kTrueKappa = 1500.0;
constexpr double kTrueCx = 330.2, kTrueCy = 239.7;

void ExpectStats(const nlohmann::json& s) {
  for (const char* key : {"mean", "stddev", "max"}) {
    ASSERT_TRUE(s.contains(key)) << key;
    EXPECT_GE(s[key].get<double>(), 0.0);
  }
  EXPECT_LE(s["mean"].get<double>(), s["max"].get<double>());
}

void ExpectOneLineError(const testing::CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(needle));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CalibrateCli, PointsFilePrintsTheDocumentedJson) {
  const auto r = RunCli({"calibrate", "--points", kPoints, "--units", "mm", "--sensor", kSensor});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The camera with the calibration YAML's keys (camera_json.hpp) and its pose X_WC, then the errors.
  for (const char* key : {"sensor", "f_m", "kappa1_per_m2", "sx", "Cx_px", "Cy_px", "T_m", "R_rpy_rad", "R", "X_WC",
                          "errors", "points"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"Ncx", "Nfx", "dx_m", "dy_m", "width_px", "height_px"}) {
    EXPECT_TRUE(j["sensor"].contains(key)) << key;
  }
  ASSERT_EQ(j["T_m"].size(), 3u);
  ASSERT_EQ(j["R_rpy_rad"].size(), 3u);
  ASSERT_EQ(j["R"].size(), 3u);
  for (const auto& row : j["R"]) EXPECT_EQ(row.size(), 3u);
  // X_WC is the inverse of (R, T): its translation is −Rᵀ T.
  ASSERT_EQ(j["X_WC"].size(), 4u);
  for (int i = 0; i < 3; ++i) {
    double p = 0.0;
    for (int k = 0; k < 3; ++k) p -= j["R"][k][i].get<double>() * j["T_m"][k].get<double>();
    EXPECT_NEAR(j["X_WC"][i][3].get<double>(), p, 1e-9) << i;
  }
  ExpectStats(j["errors"]["distorted_px"]);
  ExpectStats(j["errors"]["undistorted_px"]);
  ExpectStats(j["errors"]["object_space_m"]);
  EXPECT_EQ(j["points"], 118);
  // Tsai's mode with the nominal centre 6.7 px off the truth: f within 1 %, κ1 within 15 %
  // (measured 0.8 % and 0.4 %), the image error near the 0.1 px noise (1.25σ mean).
  EXPECT_NEAR(j["f_m"].get<double>(), kTrueF, 0.01 * kTrueF);
  EXPECT_NEAR(j["kappa1_per_m2"].get<double>(), kTrueKappa, 0.15 * kTrueKappa);
  EXPECT_EQ(j["Cx_px"], 323.5);  // held at the sensor file's value in Tsai's mode
  EXPECT_LT(j["errors"]["distorted_px"]["mean"].get<double>(), 0.3);
  // Metres in, metres out: T_z of the truth is 0.3406 m.
  EXPECT_NEAR(j["T_m"][2].get<double>(), 0.3406, 0.01);
}

TEST(CalibrateCli, FullModeFreesTheImageCentre) {
  const auto r = RunCli({"calibrate", "--points", kPoints, "--units", "mm", "--sensor", kSensor, "--mode", "full"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // One view pins C to a few pixels at 0.1 px noise (Cramér–Rao: ~2 px).
  EXPECT_NEAR(j["Cx_px"].get<double>(), kTrueCx, 10.0);
  EXPECT_NEAR(j["Cy_px"].get<double>(), kTrueCy, 10.0);
  EXPECT_NE(j["Cx_px"].get<double>(), 323.5);
  EXPECT_LT(j["errors"]["distorted_px"]["mean"].get<double>(), 0.2);
  EXPECT_EQ(j["mode"], "full");
}

TEST(CalibrateCli, WritesACalibrationFileAndNamedViewpoints) {
  const auto dir = ScratchDir();
  const std::string single = (dir / "camera.yaml").string();
  ASSERT_EQ(
      RunCli({"calibrate", "--points", kPoints, "--units", "mm", "--sensor", kSensor, "--output", single}).exit_code,
      0);
  const std::string text = ReadFile(single);
  EXPECT_THAT(text, HasSubstr("format: grasp-tsai-calibration"));
  EXPECT_THAT(text, HasSubstr("version: 1"));
  EXPECT_THAT(text, HasSubstr("camera:"));
  EXPECT_THAT(text, HasSubstr("errors:"));
  const std::string set = (dir / "viewpoints.yaml").string();
  for (const char* name : {"slant_0", "overhead_known_f", "slant_0"}) {
    ASSERT_EQ(RunCli({"calibrate", "--points", kPoints, "--units", "mm", "--sensor", kSensor, "--output", set, "--name",
                      name})
                  .exit_code,
              0);
  }
  const std::string set_text = ReadFile(set);
  EXPECT_THAT(set_text, HasSubstr("viewpoints:"));
  EXPECT_THAT(set_text, HasSubstr("slant_0:"));
  EXPECT_THAT(set_text, HasSubstr("overhead_known_f:"));
  EXPECT_EQ(set_text.find("slant_0:"), set_text.rfind("slant_0:"));  // replaced, not duplicated
  ExpectOneLineError(RunCli({"calibrate", "--points", kPoints, "--units", "mm", "--output", single, "--name", "x"}),
                     "holds a single camera");
}

TEST(CalibrateCli, DotGridImage) {
  const auto r = RunCli({"calibrate", "--image", kData + "dot_grid_5x5.png", "--mode", "full"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["detection"]["found"], 25);
  EXPECT_EQ(j["detection"]["missing"], nlohmann::json::array());
  EXPECT_EQ(j["points"], 25);
  // Drawn through f = 8 mm: 25 dots with ~0.02 px centroid error pin f to ~1 %.
  EXPECT_NEAR(j["f_m"].get<double>(), kTrueF, 0.03 * kTrueF);
  EXPECT_LT(j["errors"]["distorted_px"]["max"].get<double>(), 0.1);

  const auto m = RunCli({"calibrate", "--image", kData + "dot_grid_missing_1_3.png"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const auto jm = nlohmann::json::parse(m.out);
  EXPECT_EQ(jm["detection"]["missing"], nlohmann::json::parse("[[1, 3]]"));
  EXPECT_EQ(jm["points"], 24);
}

TEST(CalibrateCli, ParallelTargetIsAnErrorUnlessFIsKnown) {
  ExpectOneLineError(RunCli({"calibrate", "--image", kData + "dot_grid_overhead.png"}), "parallel to the image plane");
  const auto r = RunCli({"calibrate", "--image", kData + "dot_grid_overhead.png", "--known-f-m", "0.008"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["f_m"], 0.008);
}

TEST(CalibrateCli, BadInputIsExitTwoWithOneLine) {
  const auto dir = ScratchDir();
  ExpectOneLineError(RunCli({"calibrate"}), "give --points FILE or --image FILE");
  ExpectOneLineError(RunCli({"calibrate", "--points", "/nonexistent/p.txt"}), "/nonexistent/p.txt");
  ExpectOneLineError(RunCli({"calibrate", "--image", "/nonexistent/i.png"}), "/nonexistent/i.png");
  EXPECT_EQ(RunCli({"calibrate", "--points", kPoints, "--image", kData + "dot_grid_5x5.png"}).exit_code, 2);
  EXPECT_EQ(RunCli({"calibrate", "--points", kPoints, "--units", "inch"}).exit_code, 2);
  EXPECT_EQ(RunCli({"calibrate", "--points", kPoints, "--mode", "fast"}).exit_code, 2);

  const auto sensor = (dir / "sensor.yaml").string();
  std::ofstream(sensor)
      << "Ncx: 648\nNfx: 648\ndx_m: 7.4e-6\ndy_m: 7.4e-6\nCx_px: 323.5\nCy_px: 243.5\nsx: 1\nfocal: 8\n";
  ExpectOneLineError(RunCli({"calibrate", "--points", kPoints, "--units", "mm", "--sensor", sensor}),
                     "focal: unknown key");

  const auto few = (dir / "few.txt").string();
  std::ofstream(few) << "0 0 0 1 2\n10 0 0 3 4\n0 10 0 5 6\n10 10 0 7 9\n20 0 0 11 3\n";
  ExpectOneLineError(RunCli({"calibrate", "--points", few, "--units", "mm"}), "at least 6 points");

  const auto bad = (dir / "bad.txt").string();
  std::ofstream(bad) << "0 0 0 1 2\n10 0 zero 3 4\n";
  ExpectOneLineError(RunCli({"calibrate", "--points", bad}), "line 2: 'zero' is not a finite number");

  const auto small = (dir / "small_sensor.yaml").string();
  std::ofstream(small) << "Ncx: 640\nNfx: 640\ndx_m: 6e-6\ndy_m: 6e-6\nCx_px: 319.5\nCy_px: 239.5\nsx: 1\n"
                          "width_px: 640\nheight_px: 480\n";
  ExpectOneLineError(RunCli({"calibrate", "--image", kData + "dot_grid_5x5.png", "--sensor", small}),
                     "the image is 648 x 488 pixels but");
  ExpectOneLineError(RunCli({"calibrate", "--image", kData + "dot_grid_5x5.png", "--pattern", "chessboard"}),
                     "--grid COLSxROWS");
  ExpectOneLineError(RunCli({"calibrate", "--image", kData + "dot_grid_5x5.png", "--grid", "5by5"}), "--grid '5by5'");
  ExpectOneLineError(RunCli({"calibrate", "--image", kData + "dot_grid_5x5.png", "--grid", "6x5"}),
                     "dot_grid_5x5.png: the dots form a lattice of 5 x 5; expected 6 x 5");
}

TEST(CalibrateCli, HelpDescribesTheOptions) {
  const auto r = RunCli({"calibrate", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--points", "--image", "--units", "--sensor", "--pattern", "--mode", "--output"}) {
    EXPECT_THAT(r.out, HasSubstr(option));
  }
}

}  // namespace
}  // namespace grasp
