// The `grasp sim` CLI contract: it runs the built binary (GRASP_CLI_PATH).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "../apps/cli_runner.hpp"
#include "grasp/core/cloud_io.hpp"
#include "grasp/core/mesh.hpp"
#include "test_objects.hpp"

namespace grasp {
namespace {

using testing::LineCount;
using testing::ReadFile;
using testing::RunCli;
using testing::ScratchDir;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(SimCli, DropPrintsThePose) {
  const auto r = RunCli({"sim", "drop", "--object", "block", "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"X_WO", "tilt_rad", "settled"}) EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["X_WO"].size(), 4u);
  EXPECT_EQ(j["X_WO"][3], nlohmann::json({0.0, 0.0, 0.0, 1.0}));
  EXPECT_TRUE(j["settled"].get<bool>());
  const auto again = RunCli({"sim", "drop", "--object", "block", "--seed", "3"});
  EXPECT_EQ(again.out, r.out);
}

TEST(SimCli, TiltsSummariseTheRestingTilts) {
  const auto r = RunCli({"sim", "tilts", "--object", "block", "--seeds", "1..3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["drops"], 3);
  ASSERT_EQ(j["tilts_rad"].size(), 3u);
  int binned = 0;
  for (const auto& c : j["histogram"]["counts"]) binned += c.get<int>();
  EXPECT_EQ(binned, 3);
  for (const char* key : {"min", "p10", "p25", "median", "p75", "p90", "max", "mean"}) {
    EXPECT_TRUE(j["tilt_rad"].contains(key)) << key;
  }
  // The same drop as `sim drop --seed 2`.
  const auto drop = nlohmann::json::parse(RunCli({"sim", "drop", "--object", "block", "--seed", "2"}).out);
  EXPECT_EQ(j["tilts_rad"][1], drop["tilt_rad"]);
  const auto bad = RunCli({"sim", "tilts", "--object", "block", "--seeds", "1", "--bump-height-max-m", "0.5"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("playfield.bump_height"), std::string::npos) << bad.err;
}

TEST(SimCli, TrialRecordsSupportAndRepeatability) {
  const auto dir = ScratchDir();
  const auto out = (dir / "naive.jsonl").string();
  const auto r = RunCli({"sim", "trial", "--object", "block", "--seeds", "1", "--planner-support", "off",
                         "--repeatability", "off", "--output", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(Lines(ReadFile(out)).at(0));
  EXPECT_FALSE(j["planner_support"].get<bool>());
  EXPECT_EQ(j["repeatability"]["position_stddev_m"], 0.0);
  EXPECT_EQ(j["X_WG_executed"], j["grasp"]["X_WG"]);  // a perfect robot executes the plan
  EXPECT_EQ(j["grasp"]["support_raise_m"], 0.0);
  EXPECT_TRUE(j["plan"]["rejected"].contains("support_collision"));
  const auto bad = RunCli({"sim", "trial", "--object", "block", "--seeds", "1", "--position-stddev-m", "-1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--position-stddev-m"), std::string::npos) << bad.err;
}

TEST(SimCli, CloudWritesTheSurfaceAboveTheTable) {
  const auto dir = ScratchDir();
  const auto out = (dir / "cloud.ply").string();
  const auto r = RunCli({"sim", "cloud", "--object", "cube", "--seed", "2", "--surface", "flat", "--output", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PointCloud cloud = ReadPointCloud(out);
  ASSERT_GT(cloud.size(), 500u);
  EXPECT_EQ(nlohmann::json::parse(r.out)["points"].get<std::size_t>(), cloud.size());
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) ASSERT_GT(cloud.points(2, i), 0.0);
}

TEST(SimCli, TrialWritesOneJsonLinePerSeedAndASummary) {
  const auto dir = ScratchDir();
  const auto out = (dir / "trials.jsonl").string();
  const auto r = RunCli({"sim", "trial", "--object", "block", "--surface", "flat", "--seeds", "1..2", "--output", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = Lines(ReadFile(out));
  ASSERT_EQ(lines.size(), 2u);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto j = nlohmann::json::parse(lines[i]);
    for (const char* key : {"seed", "object", "X_WO", "status", "held", "reason", "grasp", "timing_s"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_EQ(j["seed"], i + 1);
    EXPECT_EQ(j["object"], "block");
    EXPECT_EQ(j["status"], "ok");
    ASSERT_TRUE(j["grasp"].is_object());
    for (const char* key : {"grip_val", "X_WG", "approach_point", "width_m", "class"}) {
      EXPECT_TRUE(j["grasp"].contains(key)) << key;
    }
    for (const char* key : {"drop", "plan", "execute", "total"}) EXPECT_TRUE(j["timing_s"].contains(key)) << key;
    EXPECT_EQ(j["held"].get<bool>(), j["reason"].is_null());
  }
  EXPECT_EQ(LineCount(r.out), 1);
  EXPECT_NE(r.out.find("block flat: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/2 held"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("trial 2/2"), std::string::npos) << r.err;
}

TEST(SimCli, TrialWithoutOutputPrintsJsonlThenTheSummary) {
  const auto r = RunCli({"sim", "trial", "--object", "block", "--surface", "flat", "--seeds", "5", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(nlohmann::json::parse(lines[0])["seed"], 5);
  EXPECT_EQ(lines[1].rfind("block flat: ", 0), 0u) << lines[1];
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(SimCli, UnknownObjectIsBadInputNamingIt) {
  const auto r = RunCli({"sim", "drop", "--object", "teapot_xyz", "--seed", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("teapot_xyz"), std::string::npos) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  const auto ycb = RunCli({"sim", "drop", "--object", "ycb:foam_brick", "--ycb-dir", "/nonexistent/ycb", "--seed", "1"});
  EXPECT_EQ(ycb.exit_code, 2);
  EXPECT_NE(ycb.err.find("/nonexistent/ycb"), std::string::npos) << ycb.err;
}

TEST(SimCli, BadSeedRangeIsBadInput) {
  for (const char* seeds : {"5..2", "a..3", "1..", "-1"}) {
    const auto r = RunCli({"sim", "trial", "--object", "block", "--seeds", seeds});
    EXPECT_EQ(r.exit_code, 2) << seeds;
    EXPECT_NE(r.err.find("--seeds"), std::string::npos) << seeds << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << seeds;
  }
}

TEST(SimCli, RefusesToOverwriteTheInputMesh) {
  const auto dir = ScratchDir();
  const auto mesh = (dir / "box.stl").string();
  WriteMesh(mesh, testing::BoxMesh({0.05, 0.04, 0.03}));
  const std::string before = ReadFile(mesh);
  const auto r = RunCli({"sim", "trial", "--object", mesh, "--mass-kg", "0.1", "--seeds", "1", "--output", mesh});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(mesh), before);
  const auto no_mass = RunCli({"sim", "drop", "--object", mesh, "--seed", "1"});
  EXPECT_EQ(no_mass.exit_code, 2);
  EXPECT_NE(no_mass.err.find("--mass-kg"), std::string::npos) << no_mass.err;
}

TEST(SimCli, GraspExecutesAPlanOfTheSameDrop) {
  const auto dir = ScratchDir();
  const auto cloud = (dir / "cloud.ply").string();
  const auto plan = (dir / "plan.json").string();
  ASSERT_EQ(RunCli({"sim", "cloud", "--object", "block", "--surface", "flat", "--seed", "1", "--output", cloud}).exit_code, 0);
  const auto p = RunCli({"plan", cloud, "--output", plan});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto r = RunCli({"sim", "grasp", "--object", "block", "--surface", "flat", "--seed", "1", "--grasp", plan});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"held", "reason", "lift_m", "X_GO"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["held"].get<bool>()) << r.out;
  const auto bad = RunCli({"sim", "grasp", "--object", "block", "--seed", "1", "--grasp", cloud});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(cloud), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace grasp
