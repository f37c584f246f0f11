// The `grasp targets` and `grasp pose` contract (docs/cli.md, docs/evaluation.md):
// the printable sheet and target model of the block; a rendered pose image's
// pose through the camera it was rendered with, against the renderer's truth;
// "no pose" as an outcome (exit 0, status and reason); bad input with exit 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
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

Eigen::Isometry3d Pose(const nlohmann::json& m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) X.matrix()(r, c) = m[r][c].get<double>();
  }
  return X;
}

TEST(TargetsCli, WritesTheSheetAndTheModelOfTheBlock) {
  const auto dir = ScratchDir();
  const auto sheet = dir / "sheet.svg", model = dir / "block.txt";
  const auto r = RunCli({"targets", "--object", "block", "--out", sheet.string(), "--model-out", model.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["targets"], 14);
  EXPECT_EQ(j["ids"].front(), 16);
  EXPECT_EQ(j["ids"].back(), 29);
  EXPECT_THAT(ReadFile(sheet), HasSubstr("<svg"));
  EXPECT_THAT(ReadFile(model), HasSubstr("grasp-target-model 1"));
  // The model file makes the same sheet.
  const auto again = dir / "again.svg";
  ASSERT_EQ(RunCli({"targets", "--model", model.string(), "--out", again.string()}).exit_code, 0);
  EXPECT_EQ(ReadFile(again), ReadFile(sheet));
  // Exactly one source; an unknown object is named.
  const auto both = RunCli({"targets", "--object", "block", "--model", model.string(), "--out", again.string()});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_THAT(both.err, HasSubstr("exactly one of --object"));
  const auto cube = RunCli({"targets", "--object", "cube", "--out", again.string()});
  EXPECT_EQ(cube.exit_code, 2);
  EXPECT_EQ(LineCount(cube.err), 1) << cube.err;
  EXPECT_THAT(cube.err, HasSubstr("carries no ring targets"));
}

TEST(PoseCli, ThePoseOfARenderedPoseImageMatchesTheRenderersTruth) {
  const auto dir = ScratchDir();
  const auto png = dir / "pose.png", camera = dir / "camera.yaml", model = dir / "block.txt", overlay = dir / "o.png";
  const auto render = RunCli({"render", "--object", "block", "--seed", "1", "--view", "pose", "--out", png.string(),
                              "--camera-out", camera.string()});
  ASSERT_EQ(render.exit_code, 0) << render.err;
  const Eigen::Isometry3d X_WO_true = Pose(nlohmann::json::parse(render.out)["X_WO"]);
  ASSERT_EQ(RunCli({"targets", "--object", "block", "--out", (dir / "s.svg").string(), "--model-out", model.string()})
                .exit_code,
            0);
  // A 12 mm target at 0.60 m through f = 25 mm, 7.4 µm pixels: 68 px across.
  const auto r = RunCli({"pose", png.string(), "--calibration", camera.string(), "--targets", model.string(),
                         "--expected-diameter-px", "68", "--debug", overlay.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["status"], "ok") << j.dump(1);
  EXPECT_GE(j["points"].get<int>(), 5);
  const Eigen::Isometry3d X_WO = Pose(j["pose"]["X_WO"]);
  EXPECT_LT((X_WO.translation() - X_WO_true.translation()).norm(), 2e-3);
  EXPECT_LT(Eigen::AngleAxisd(X_WO.linear().transpose() * X_WO_true.linear()).angle(), 0.02);
  EXPECT_LT(j["pose"]["reprojection_rms_px"].get<double>(), 1.0);
  EXPECT_THAT(ReadFile(overlay).substr(1, 3), "PNG");
  // The thesis's own size limits (170–280 px boundaries) are for its camera: here they reject the targets, and
  // "no pose" is an outcome with its reason.
  const auto thesis = RunCli({"pose", png.string(), "--calibration", camera.string(), "--targets", model.string()});
  ASSERT_EQ(thesis.exit_code, 0) << thesis.err;
  const auto t = nlohmann::json::parse(thesis.out);
  EXPECT_NE(t["status"], "ok");
  EXPECT_TRUE(t["pose"].is_null());
  EXPECT_FALSE(t["rejected"].empty());
}

TEST(PoseCli, BadInputIsOneLineWithExitTwo) {
  const auto dir = ScratchDir();
  const auto model = dir / "block.txt", png = dir / "pose.png", camera = dir / "camera.yaml";
  ASSERT_EQ(RunCli({"targets", "--object", "block", "--out", (dir / "s.svg").string(), "--model-out", model.string()})
                .exit_code,
            0);
  ASSERT_EQ(RunCli({"render", "--object", "block", "--seed", "1", "--view", "pose", "--out", png.string(),
                    "--camera-out", camera.string()})
                .exit_code,
            0);
  const auto expect_bad = [](const std::vector<std::string>& args, const std::string& needle) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(needle));
    EXPECT_TRUE(r.out.empty()) << r.out;
  };
  const auto corrupt = dir / "corrupt.png";
  std::ofstream(corrupt) << "not a png";
  expect_bad({"pose", corrupt.string(), "--calibration", camera.string(), "--targets", model.string()}, "corrupt.png");
  expect_bad({"pose", png.string(), "--calibration", (dir / "none.yaml").string(), "--targets", model.string()},
             "none.yaml");
  expect_bad({"pose", png.string(), "--calibration", camera.string(), "--targets", camera.string()}, "camera.yaml");
  expect_bad({"pose", png.string(), "--calibration", camera.string(), "--targets", model.string(), "--method", "dlt"},
             "--method");
  expect_bad({"pose", png.string(), "--calibration", camera.string(), "--targets", model.string(), "--debug",
              png.string()},
             "--debug");
}

}  // namespace
}  // namespace grasp
