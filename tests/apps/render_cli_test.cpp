// The `grasp render` contract (docs/cli.md, docs/render.md): a PNG of the asked
// size, the simulator's true camera in the JSON, one-line errors with exit 2;
// and calibration in the loop (ARCHITECTURE §6, thesis §4.4): `grasp calibrate`
// on a rendered dot-grid image recovers the simulated camera.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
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

// Width and height from a PNG's IHDR chunk (bytes 16–23, big-endian).
std::pair<std::uint32_t, std::uint32_t> PngSize(const std::filesystem::path& path) {
  const std::string bytes = ReadFile(path);
  EXPECT_GE(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

void ExpectOneLineError(const testing::CliResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(needle));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(RenderCli, OverheadViewWritesThePngLabelsAndTheTrueCamera) {
  const auto dir = ScratchDir();
  const auto png = dir / "overhead.png", labels = dir / "labels.png", camera = dir / "camera.yaml";
  const auto r = RunCli({"render", "--object", "block", "--seed", "3", "--view", "overhead", "--out", png.string(),
                         "--labels-out", labels.string(), "--camera-out", camera.string(), "--samples", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(PngSize(png), std::make_pair(648u, 488u));
  EXPECT_EQ(PngSize(labels), std::make_pair(648u, 488u));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["object"], "block");
  EXPECT_EQ(j["camera"]["f_m"], 0.006);
  ASSERT_EQ(j["X_WO"].size(), 4u);
  // The overhead camera is h = 309 mm above the view centre, which is z_drop = 15 mm above the table.
  EXPECT_NEAR(j["camera"]["X_WC"][2][3].get<double>(), 0.324, 1e-9);
  // Over the object's (x, y).
  EXPECT_NEAR(j["camera"]["X_WC"][0][3].get<double>(), j["X_WO"][0][3].get<double>(), 1e-9);
  EXPECT_THAT(ReadFile(camera), HasSubstr("f_m"));
  // Same seeds, same picture.
  const auto again = dir / "again.png";
  ASSERT_EQ(RunCli({"render", "--object", "block", "--seed", "3", "--view", "overhead", "--out", again.string(),
                    "--samples", "1"})
                .exit_code,
            0);
  EXPECT_EQ(ReadFile(png), ReadFile(again));
}

TEST(RenderCli, NineViewsMakeFigure54sContactSheet) {
  const auto dir = ScratchDir();
  const auto png = dir / "nine.png";
  const auto r = RunCli(
      {"render", "--object", "t_block", "--seed", "2", "--view", "nine", "--out", png.string(), "--samples", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(PngSize(png), std::make_pair(3u * 324u, 3u * 244u));
  const auto cameras = nlohmann::json::parse(r.out)["cameras"];
  ASSERT_EQ(cameras.size(), 9u);
  // The overhead camera is higher (h = 309 mm over the view centre) than the slanted ones (h_c = 267.6 mm).
  EXPECT_NEAR(cameras[0]["X_WC"][2][3].get<double>() - cameras[1]["X_WC"][2][3].get<double>(), 0.309 - 0.2676, 1e-3);
}

// Calibration in the loop: a 9 × 7 card of the Figure 4-8 dots 15 mm apart on the bare table seen from slanted
// view 1, rendered with 2 grey levels of noise; `grasp calibrate --mode full` on that PNG.
TEST(RenderCli, CalibratingARenderedDotGridRecoversTheSimulatedCamera) {
  const auto dir = ScratchDir();
  const auto png = dir / "grid.png";
  const auto r = RunCli({"render", "--target", "dot_grid", "--grid", "9x7", "--spacing-m", "0.015", "--view",
                         "slanted:1", "--out", png.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto truth = nlohmann::json::parse(r.out)["camera"];
  const auto c = RunCli(
      {"calibrate", "--image", png.string(), "--grid", "9x7", "--spacing", "15", "--units", "mm", "--mode", "full"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto est = nlohmann::json::parse(c.out);
  EXPECT_EQ(est["points"], 63);
  // Both commands print a camera the same way (the calibration YAML's keys): every key of the true camera is in
  // the estimate, and the sensor (Dragonfly2 pitch, the image's size) is the same.
  for (const auto& [key, value] : truth.items()) EXPECT_TRUE(est.contains(key)) << key;
  for (const char* key : {"sensor", "R_rpy_rad", "T_m", "R"}) EXPECT_TRUE(truth.contains(key)) << key;
  EXPECT_EQ(est["sensor"], truth["sensor"]);
  // Tolerances: docs/sim-cameras.md "Calibration in the loop" measures slanted:1 at f +0.30 %, κ1 +0.74 %,
  // C (+0.63, −1.27) px and the camera position within 0.96 mm; these bounds are about 3× those.
  EXPECT_NEAR(est["f_m"].get<double>(), truth["f_m"].get<double>(), 0.01 * truth["f_m"].get<double>());
  EXPECT_NEAR(est["kappa1_per_m2"].get<double>(), truth["kappa1_per_m2"].get<double>(), 400.0);
  EXPECT_NEAR(est["Cx_px"].get<double>(), truth["Cx_px"].get<double>(), 4.0);
  EXPECT_NEAR(est["Cy_px"].get<double>(), truth["Cy_px"].get<double>(), 4.0);
  EXPECT_LT(est["errors"]["distorted_px"]["mean"].get<double>(), 0.1);
  // The camera's height above the card: z of −Rᵀ T in the target frame, the true camera's z_w.
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) R(i, k) = est["R"][i][k].get<double>();
  }
  const Eigen::Vector3d T(est["T_m"][0].get<double>(), est["T_m"][1].get<double>(), est["T_m"][2].get<double>());
  const double height = (-R.transpose() * T).z();
  EXPECT_NEAR(height, truth["X_WC"][2][3].get<double>(), 0.002);
}

TEST(RenderCli, BadInputGivesOneLineErrors) {
  const auto dir = ScratchDir();
  const auto png = (dir / "x.png").string();
  ExpectOneLineError(RunCli({"render", "--object", "block", "--view", "slanted:9", "--out", png}), "slanted:9");
  ExpectOneLineError(RunCli({"render", "--object", "block", "--view", "sideways", "--out", png}), "'sideways'");
  ExpectOneLineError(RunCli({"render", "--object", "block", "--view", "overhead", "--out", (dir / "x.jpg").string()}),
                     ".png");
  ExpectOneLineError(RunCli({"render", "--view", "overhead", "--out", png}), "--object");
  ExpectOneLineError(RunCli({"render", "--object", "teapot", "--view", "overhead", "--out", png}), "teapot");
  ExpectOneLineError(RunCli({"render", "--target", "dot_grid", "--grid", "5by5", "--view", "overhead", "--out", png}),
                     "--grid");
  EXPECT_FALSE(std::filesystem::exists(png));
}

}  // namespace
}  // namespace grasp
