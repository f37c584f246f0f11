// The `grasp plan` and `grasp hull` contract (docs/cli.md): JSON fields, exit
// codes, one-line errors naming the file and the problem.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "grasp/core/cloud_io.hpp"
#include "grasp/core/mesh.hpp"

namespace grasp {
namespace {

using ::testing::HasSubstr;
using testing::LineCount;
using testing::RunCli;
using testing::ScratchDir;

const std::string kBlockFlat = std::string(GRASP_SOURCE_DIR) + "/data/clouds/block_flat.ply";
const std::string kBlockTilted = std::string(GRASP_SOURCE_DIR) + "/data/clouds/block_tilted_noisy.ply";

// A 100 mm cube: wider than the 70 mm jaws in every direction.
std::string WriteWideCube(const std::filesystem::path& dir) {
  const auto path = dir / "cube100.xyz";
  std::ofstream out(path);
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      for (int k = 0; k <= 20; ++k) {
        if (i == 0 || i == 20 || j == 0 || j == 20 || k == 0 || k == 20) {
          out << 0.005 * i - 0.05 << ' ' << 0.005 * j - 0.05 << ' ' << 0.005 * k + 0.006 << '\n';
        }
      }
    }
  }
  return path.string();
}

void ExpectUnit(const nlohmann::json& v) {
  ASSERT_EQ(v.size(), 3u);
  // normalised in double and printed to round-trip: 1e-9 still catches any unnormalised vector.
  EXPECT_NEAR(std::hypot(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()), 1.0, 1e-9);
}

TEST(PlanCli, PrintsTheDocumentedJson) {
  const auto r = RunCli({"plan", kBlockTilted, "--top", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  ASSERT_EQ(j["grasps"].size(), 3u);
  for (const auto& g : j["grasps"]) {
    for (const char* key : {"grip_val", "terms", "width_m", "normal", "facet_area_m2", "p_facet", "p_opposite",
                            "tip_centre", "approach", "approach_point", "X_WG", "angles_rad", "class"}) {
      EXPECT_TRUE(g.contains(key)) << key;
    }
    for (const char* key : {"area", "com", "centre"}) EXPECT_TRUE(g["terms"].contains(key)) << key;
    for (const char* key : {"theta_x", "theta_y", "theta_z"}) EXPECT_TRUE(g["angles_rad"].contains(key)) << key;
    ExpectUnit(g["normal"]);
    ExpectUnit(g["approach"]);
    ASSERT_EQ(g["X_WG"].size(), 4u);
    EXPECT_EQ(g["X_WG"][3], nlohmann::json::array({0.0, 0.0, 0.0, 1.0}));
    EXPECT_LE(g["width_m"].get<double>(), 0.070);
  }
  EXPECT_GE(j["grasps"][0]["grip_val"].get<double>(), j["grasps"][1]["grip_val"].get<double>());
  ASSERT_FALSE(j["classes"].empty());
  for (const auto& c : j["classes"]) {
    for (const char* key : {"id", "normal", "width_m", "count", "feasible", "best_grip_val"}) {
      EXPECT_TRUE(c.contains(key)) << key;
    }
  }
  for (const char* key : {"facet_area", "too_narrow", "too_wide", "contact_band", "outside_facet", "grasp_angle",
                          "modelling_error_band", "table_collision", "tip_height", "support_collision"}) {
    EXPECT_TRUE(j["rejected"].contains(key)) << key;
  }
  for (const char* key : {"points_in", "points_used", "vertices", "facets", "area_m2", "volume_m3", "com",
                          "surface_centroid"}) {
    EXPECT_TRUE(j["hull"].contains(key)) << key;
  }
  for (const char* key : {"hull", "plan", "total"}) EXPECT_GE(j["timing_s"][key].get<double>(), 0.0);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(PlanCli, FlatBlockIsGraspedAcross57mm) {
  const auto r = RunCli({"plan", kBlockFlat, "--top", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // 1 mm: the block's 57 mm side as measured on the hull of the bundled sampled cloud, not on the exact box.
  EXPECT_NEAR(j["grasps"][0]["width_m"].get<double>(), 0.057, 0.001);
  EXPECT_EQ(j["classes"].size(), 2u);  // 57 and 40 mm; 85 mm exceeds the jaws
}

TEST(PlanCli, NoGraspIsAnOutcomeWithReasons) {
  const auto dir = ScratchDir();
  const auto r = RunCli({"plan", WriteWideCube(dir)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "no_grasp");
  EXPECT_TRUE(j["grasps"].empty());
  EXPECT_GT(j["rejected"]["too_wide"].get<int>(), 0);
}

TEST(PlanCli, AntipodalPlannerUsesTheSameContract) {
  const auto r = RunCli({"plan", kBlockFlat, "--planner", "antipodal", "--top", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["planner"], "antipodal");
  EXPECT_TRUE(j["grasps"][0].contains("X_WG"));
  // Its own rejection names, not the thesis's facet ones.
  for (const char* key : {"too_narrow", "too_wide", "no_second_contact", "friction_cone", "grasp_angle",
                          "modelling_error_band", "table_collision", "tip_height", "support_collision"}) {
    EXPECT_TRUE(j["rejected"].contains(key)) << key;
  }
  for (const char* key : {"facet_area", "contact_band", "outside_facet"}) EXPECT_FALSE(j["rejected"].contains(key)) << key;
  EXPECT_GT(j["rejected"]["no_second_contact"].get<int>(), 0) << j["rejected"].dump();
}

TEST(PlanCli, FlatFacePlannerUsesTheSameContract) {
  const auto r = RunCli({"plan", kBlockFlat, "--planner", "flat_face", "--top", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok") << j["summary"];
  EXPECT_EQ(j["planner"], "flat_face");
  ASSERT_FALSE(j["grasps"].empty());
  // The flat block (85 x 57 x 40 mm, 70 mm jaws): across its 57 mm, as the thesis planner.
  EXPECT_NEAR(j["grasps"][0]["width_m"].get<double>(), 0.057, 0.003);
  EXPECT_TRUE(j["grasps"][0]["terms"].is_null());
  for (const char* key : {"too_narrow", "too_wide", "not_parallel", "common_area", "grasp_angle", "tip_height"}) {
    EXPECT_TRUE(j["rejected"].contains(key)) << key;
  }
  for (const char* key : {"facet_area", "no_second_contact"}) EXPECT_FALSE(j["rejected"].contains(key)) << key;
  const std::size_t facets = j["hull"]["facets"].get<std::size_t>();
  EXPECT_EQ(j["candidates"].get<std::size_t>(), facets * (facets - 1) / 2);
  // Its options are a group of the options file, checked like the others.
  const auto dir = ScratchDir();
  const auto bad = dir / "flat_face.yaml";
  std::ofstream(bad) << "flat_face:\n  parallel_tolerance_rad: 3\n";
  const auto refused = RunCli({"plan", kBlockFlat, "--planner", "flat_face", "--config", bad.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("flat_face.parallel_tolerance_rad"), std::string::npos) << refused.err;
}

// A disc 80 mm across and 12 mm thick lying flat, 2 mm apart: nothing for the thesis planner.
std::string WriteFlatDisc(const std::filesystem::path& dir) {
  const auto path = dir / "disc.xyz";
  std::ofstream out(path);
  constexpr double kPi = 3.14159265358979323846;
  for (int ring = 0; ring <= 20; ++ring) {
    const double r = 0.040 * ring / 20;
    const int around = std::max(1, static_cast<int>(std::ceil(2 * kPi * r / 0.002)));
    for (int k = 0; k < around; ++k) {
      const double a = 2 * kPi * k / around;
      out << r * std::cos(a) << ' ' << r * std::sin(a) << " 0\n" << r * std::cos(a) << ' ' << r * std::sin(a) << " 0.012\n";
    }
  }
  for (int layer = 1; layer < 6; ++layer) {
    for (int k = 0; k < 126; ++k) {
      const double a = 2 * kPi * k / 126;
      out << 0.040 * std::cos(a) << ' ' << 0.040 * std::sin(a) << ' ' << 0.012 * layer / 6 << '\n';
    }
  }
  return path.string();
}

TEST(PlanCli, ContactPlannerSaysWhichStageAndExplainsItsScore) {
  // The block: the thesis stage's grasp, with the thesis's terms.
  const auto block = RunCli({"plan", kBlockFlat, "--planner", "contact", "--top", "2"});
  ASSERT_EQ(block.exit_code, 0) << block.err;
  const auto jb = nlohmann::json::parse(block.out);
  ASSERT_EQ(jb["status"], "ok") << jb["summary"];
  EXPECT_EQ(jb["planner"], "contact");
  EXPECT_EQ(jb["grasps"][0]["stage"], "thesis");
  EXPECT_TRUE(jb["grasps"][0]["terms"].contains("area"));
  for (const char* key : {"facet_area", "no_second_contact", "friction_cone", "object_collision"}) {
    EXPECT_TRUE(jb["rejected"].contains(key)) << key;
  }
  // A thin disc with 100 mm jaws: the cloud stage, its terms and weights.
  const auto dir = ScratchDir();
  const auto config = dir / "wide.yaml";
  std::ofstream(config) << "gripper:\n  max_opening_m: 0.10\ncontact:\n  weight_patch: 2\n";
  const auto disc = RunCli({"plan", WriteFlatDisc(dir), "--planner", "contact", "--config", config.string()});
  ASSERT_EQ(disc.exit_code, 0) << disc.err;
  const auto jd = nlohmann::json::parse(disc.out);
  ASSERT_EQ(jd["status"], "ok") << jd["summary"];
  const auto& g = jd["grasps"][0];
  EXPECT_EQ(g["stage"], "contact");
  for (const char* key : {"com", "alignment", "patch", "depth"}) EXPECT_TRUE(g["terms"].contains(key)) << key;
  EXPECT_EQ(g["weights"]["patch"], 2.0);
  EXPECT_EQ(g["patch_area_m2"].size(), 2u);
  EXPECT_NEAR(g["width_m"].get<double>(), 0.080, 0.004);
  // Its options are checked by name.
  const auto bad = dir / "bad.yaml";
  std::ofstream(bad) << "contact:\n  samples: 0\n";
  const auto refused = RunCli({"plan", kBlockFlat, "--planner", "contact", "--config", bad.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("contact.samples"), std::string::npos) << refused.err;
}

TEST(PlanCli, MovedOptionKeysNameTheirNewPlace) {
  const auto dir = ScratchDir();
  const auto old_hull = dir / "old_hull.yaml";
  std::ofstream(old_hull) << "hull:\n  min_point_height_m: 0.004\n";
  const auto r = RunCli({"plan", kBlockFlat, "--config", old_hull.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("hull.min_point_height_m: this key has moved to planner.min_point_height_m"), std::string::npos)
      << r.err;
  const auto old_antipodal = dir / "old_antipodal.yaml";
  std::ofstream(old_antipodal) << "planner:\n  antipodal_samples: 50\n";
  const auto a = RunCli({"plan", kBlockFlat, "--planner", "antipodal", "--config", old_antipodal.string()});
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_NE(a.err.find("planner.antipodal_samples: this key has moved to antipodal.samples"), std::string::npos)
      << a.err;
  // The new places work: 50 samples are 50 candidates; the filter at -.inf keeps every point.
  const auto fine = dir / "new.yaml";
  std::ofstream(fine) << "antipodal:\n  samples: 50\nplanner:\n  min_point_height_m: -.inf\n";
  const auto ok = RunCli({"plan", kBlockFlat, "--planner", "antipodal", "--config", fine.string()});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["candidates"], 50);
  EXPECT_EQ(j["hull"]["points_used"], j["hull"]["points_in"]);
}

TEST(PlanCli, OutputFileAndConfig) {
  const auto dir = ScratchDir();
  const auto config = dir / "cfg.yaml";
  std::ofstream(config) << "gripper:\n  max_opening_m: 0.050\n";  // 57 mm no longer fits
  const auto out = dir / "plan.json";
  const auto r = RunCli({"plan", kBlockFlat, "--config", config.string(), "--output", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const auto j = nlohmann::json::parse(testing::ReadFile(out));
  // Lying flat, the 40 mm class is vertical (grasp-angle window): nothing is left.
  EXPECT_EQ(j["status"], "no_grasp");
  EXPECT_GT(j["rejected"]["too_wide"].get<int>(), 0);
  EXPECT_GT(j["rejected"]["grasp_angle"].get<int>(), 0);
}

TEST(PlanCli, BadInputIsOneLineNamingTheProblem) {
  const auto dir = ScratchDir();
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const auto bad_ply = dir / "bad.ply";
  std::ofstream(bad_ply) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n2\n";
  const auto three = dir / "three.xyz";
  std::ofstream(three) << "0 0 0.01\n0.01 0 0.01\n0 0.01 0.01\n";
  const auto bad_key = dir / "bad.yaml";
  std::ofstream(bad_key) << "planner:\n  min_facet_area: 1\n";
  const auto bad_value = dir / "range.yaml";
  std::ofstream(bad_value) << "gripper:\n  max_opening_m: -1\n";
  const std::vector<Case> cases = {
      {{"plan", (dir / "missing.ply").string()}, "missing.ply"},
      {{"plan", (dir / "cloud.stl").string()}, "cloud.stl"},
      {{"plan", bad_ply.string()}, "bad.ply"},
      {{"plan", three.string()}, "4"},
      {{"plan", kBlockFlat, "--config", bad_key.string()}, "planner.min_facet_area"},
      {{"plan", kBlockFlat, "--config", bad_value.string()}, "gripper.max_opening_m"},
      {{"plan", kBlockFlat, "--top", "0"}, "--top"},
      {{"plan", kBlockFlat, "--planner", "magic"}, "--planner"},
      {{"plan"}, "CLOUD"},
      {{"plan", kBlockFlat, "--output", kBlockFlat}, "refusing to overwrite"},
      {{"frobnicate"}, "frobnicate"},
  };
  for (const auto& c : cases) {
    const auto r = RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args.back() << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expected));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(PlanCli, PrintConfigRoundTripsThroughConfig) {
  const auto dir = ScratchDir();
  const auto config = dir / "cfg.yaml";
  std::ofstream(config) << "weights:\n  area: 2.5\nhull:\n  backend: qhull\n";
  const auto printed = RunCli({"plan", "--print-config", "--config", config.string()});
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_THAT(printed.out, HasSubstr("area: 2.5"));
  EXPECT_THAT(printed.out, HasSubstr("backend: qhull"));
  EXPECT_THAT(printed.out, HasSubstr("max_opening_m: 0.07"));
  // What it prints is a valid --config.
  const auto saved = dir / "saved.yaml";
  std::ofstream(saved) << printed.out;
  const auto again = RunCli({"plan", "--print-config", "--config", saved.string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, printed.out);
}

TEST(PlanCli, HelpOnEveryCommand) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--help"}, {"plan", "--help"}, {"hull", "--help"}}) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_THAT(r.out, HasSubstr("Usage"));
  }
}

TEST(HullCli, PrintsFacetsAndWritesMeshes) {
  const auto dir = ScratchDir();
  for (const char* ext : {".ply", ".obj"}) {
    const auto mesh = dir / (std::string("hull") + ext);
    const auto r = RunCli({"hull", kBlockFlat, "--mesh", mesh.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GE(j["facets"].get<int>(), 6);
    EXPECT_EQ(j["facet_list"].size(), j["facets"].get<std::size_t>());
    // The flat block above the 5 mm filter: 85 x 57 x 35 mm.
    EXPECT_NEAR(j["volume_m3"].get<double>(), 0.085 * 0.057 * 0.035, 0.10 * 0.085 * 0.057 * 0.035);  // random samples miss the corners by ~1 mm
    EXPECT_GT(std::filesystem::file_size(mesh), 100u);
  }
}

// `grasp hull` and `grasp plan` filter the cloud in place (§6.4.5) and hand
// that buffer to the hull: the hull's points (the --mesh vertices) must be
// exactly the points at least 5 mm up, in the file's order, where the points
// below are scattered through the file.
TEST(HullCli, TheHullsPointsAreTheFilteredCloudInOrder) {
  const auto dir = ScratchDir();
  std::mt19937 engine(3);
  std::uniform_real_distribution<double> xy(-0.03, 0.03);
  std::uniform_real_distribution<double> z(0.0, 0.04);
  PointCloud cloud;
  cloud.points.resize(3, 500);
  std::vector<Eigen::Vector3d> expected;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    cloud.points.col(i) = Eigen::Vector3d(xy(engine), xy(engine), z(engine));
    if (cloud.points(2, i) >= 0.005) expected.push_back(cloud.points.col(i));
  }
  ASSERT_GT(expected.size(), 300u);
  ASSERT_LT(expected.size(), 480u);
  const auto cloud_path = (dir / "scattered.ply").string();
  WritePointCloud(cloud_path, cloud);  // ascii, 17 digits: read back exactly
  const auto mesh_path = dir / "scattered_hull.ply";
  const auto r = RunCli({"hull", cloud_path, "--mesh", mesh_path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points_in"], 500);
  EXPECT_EQ(j["points_used"], expected.size());
  const TriangleMesh mesh = ReadMesh(mesh_path);
  ASSERT_EQ(mesh.vertices.cols(), static_cast<Eigen::Index>(expected.size()));
  for (std::size_t k = 0; k < expected.size(); ++k) {
    ASSERT_TRUE(mesh.vertices.col(static_cast<Eigen::Index>(k)) == expected[k]) << "point " << k;
  }
  const auto plan = RunCli({"plan", cloud_path});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const auto p = nlohmann::json::parse(plan.out);
  EXPECT_EQ(p["hull"]["points_used"], expected.size());
  EXPECT_EQ(p["hull"]["vertices"], j["vertices"]);
  EXPECT_EQ(p["hull"]["volume_m3"], j["volume_m3"]);
}

}  // namespace
}  // namespace grasp

namespace grasp {
namespace {

// Regression (issue 8): four points in general position are a valid hull;
// `grasp plan` and `grasp hull` aborted on them (signal 6). Now: exit 0, and a
// plan (a 30 mm tetrahedron has no facet of 250 mm², so no grasp).
TEST(PlanCli, FourPointsOfATetrahedronArePlannedNotAborted) {
  const auto dir = testing::ScratchDir();
  const auto tetra = dir / "tetra.ply";
  std::ofstream(tetra) << "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                          "property double z\nend_header\n0 0 0.01\n0.03 0 0.01\n0 0.03 0.01\n0 0 0.04\n";
  for (const char* planner : {"thesis", "antipodal", "flat_face"}) {
    const auto r = testing::RunCli({"plan", tetra.string(), "--planner", planner});
    ASSERT_EQ(r.exit_code, 0) << planner << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["hull"]["facets"], 4);
    // 1e-15 m³ (2e-10 relative): the exact tetrahedron, rounding only.
    EXPECT_NEAR(j["hull"]["volume_m3"].get<double>(), 0.03 * 0.03 * 0.03 / 6.0, 1e-15);
  }
  const auto hull = testing::RunCli({"hull", tetra.string()});
  ASSERT_EQ(hull.exit_code, 0) << hull.err;
}

// The output rule (docs/cli.md): an output is written to a temporary beside it
// and renamed when complete; a run that fails leaves the old file untouched.
TEST(PlanCli, AFailedRunLeavesTheOldOutputUntouched) {
  const auto dir = testing::ScratchDir();
  const auto out = dir / "plan.json";
  std::ofstream(out) << "old contents\n";
  const auto bad = dir / "bad.yaml";
  std::ofstream(bad) << "planner:\n  max_grasps: -4\n";
  const auto r = testing::RunCli({"plan", kBlockFlat, "--config", bad.string(), "--output", out.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(testing::ReadFile(out), "old contents\n");
  const auto ok = testing::RunCli({"plan", kBlockFlat, "--output", out.string()});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(nlohmann::json::parse(testing::ReadFile(out))["status"], "ok");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u) << "no temporary is left beside the output";
}

}  // namespace
}  // namespace grasp
