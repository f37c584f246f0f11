#include "grasp/evaluation/target_model.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include <fmt/format.h>

namespace grasp {
namespace {

using testing::ThrowsWithMessage;

std::filesystem::path TempPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("grasp_target_model_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(RingTargets, IdsFollowEquation7_10AndTheOuterRingRule) {
  // Figure 7-13's four barcodes read 21, 20, 17, 16 (rings 0, 2, 4 / 2, 4 / 0, 4 / 4 painted).
  EXPECT_EQ(RingTargetId({true, false, true, false, true}), 21);
  EXPECT_EQ(RingTargetId({false, false, true, false, true}), 20);
  EXPECT_EQ(RingTargetId({true, false, false, false, true}), 17);
  EXPECT_EQ(RingTargetId({false, false, false, false, true}), 16);
  EXPECT_TRUE(IsValidRingTargetId(16, 5));
  EXPECT_TRUE(IsValidRingTargetId(31, 5));
  EXPECT_FALSE(IsValidRingTargetId(15, 5)) << "outer ring unpainted";
  EXPECT_FALSE(IsValidRingTargetId(32, 5)) << "a sixth ring";
  EXPECT_FALSE(IsValidRingTargetId(1, 0));
}

TEST(TargetModel, TheBlockHasFourteenTargetsOnItsFourTargetFacesWithUniqueIds) {
  const TargetModel model = ThesisBlockTargetModel();
  ASSERT_EQ(model.targets.size(), 14u);
  std::set<int> ids;
  int top = 0, bottom = 0, ends = 0;
  for (const RingTargetSpec& t : model.targets) {
    ids.insert(t.id);
    // Every target lies on the block's surface, on the face its normal names.
    if (t.normal_O.z() > 0.5) {
      ++top;
      EXPECT_NEAR(t.centre_O.z(), 0.040, 1e-12);
    } else if (t.normal_O.z() < -0.5) {
      ++bottom;
      EXPECT_NEAR(t.centre_O.z(), 0.0, 1e-12);
    } else {
      ++ends;
      EXPECT_NEAR(std::abs(t.centre_O.x()), 0.0425, 1e-12);
      EXPECT_NEAR(std::abs(t.normal_O.x()), 1.0, 1e-12);
    }
    // … and wholly on it: 85 × 57 faces, 57 × 40 ends.
    EXPECT_LE(std::abs(t.centre_O.y()) + t.outer_radius_m, 0.0285);
  }
  EXPECT_EQ(ids.size(), 14u);
  EXPECT_EQ(*ids.begin(), 16);
  EXPECT_EQ(*ids.rbegin(), 29);
  EXPECT_EQ(top, 5);
  EXPECT_EQ(bottom, 5);
  EXPECT_EQ(ends, 4);
  EXPECT_NEAR(model.centre_O.z(), 0.020, 1e-12);
  ASSERT_NE(model.Find(21), nullptr);
  EXPECT_EQ(model.Find(21)->id, 21);
  EXPECT_EQ(model.Find(30), nullptr);
}

TEST(TargetModel, TheFileRoundTripsAndRefusesToOverwrite) {
  const TargetModel model = ThesisBlockTargetModel();
  const std::filesystem::path path = TempPath("block.txt");
  std::filesystem::remove(path);
  SaveTargetModel(model, path);
  const TargetModel back = LoadTargetModel(path);
  EXPECT_EQ(back.object, "block");
  ASSERT_EQ(back.targets.size(), model.targets.size());
  for (std::size_t i = 0; i < model.targets.size(); ++i) {
    EXPECT_EQ(back.targets[i].id, model.targets[i].id);
    EXPECT_LE((back.targets[i].centre_O - model.targets[i].centre_O).norm(), 1e-9);
    EXPECT_LE((back.targets[i].normal_O - model.targets[i].normal_O).norm(), 1e-9);
    EXPECT_EQ(back.targets[i].outer_radius_m, model.targets[i].outer_radius_m);
  }
  EXPECT_LE((back.centre_O - model.centre_O).norm(), 1e-9);
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { SaveTargetModel(model, path); }, "exists"));
  EXPECT_NO_THROW(SaveTargetModel(model, path, /*overwrite=*/true));
}

TEST(TargetModel, TheThesisFourColumnFormReads) {
  const std::filesystem::path path = TempPath("fig7_16.txt");
  // Figure 7-16's first lines, in metres, with a comment and no normals.
  WriteText(path, "grasp-target-model 1\n# from the thesis\n0.00 0.00 0.00 17\n0.05 0.0 0.0 16  # ID16\n"
                  "0.05 0.025 0.0 19\n-0.0173 0.025 -0.02 18\n");
  const TargetModel model = LoadTargetModel(path);
  ASSERT_EQ(model.targets.size(), 4u);
  EXPECT_EQ(model.targets[3].id, 18);
  EXPECT_DOUBLE_EQ(model.targets[3].centre_O.x(), -0.0173);
  EXPECT_EQ(model.targets[0].rings, 5);
}

TEST(TargetModel, BadFilesAreRefusedNamingTheLine) {
  const auto expect_bad = [](const std::string& text, const std::string& what) {
    const std::filesystem::path path = TempPath("bad.txt");
    WriteText(path, text);
    EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { LoadTargetModel(path); }, what)) << text;
  };
  expect_bad("0 0 0 17\n", "bad.txt:1: expected 'grasp-target-model 1'");
  expect_bad("grasp-target-model 2\n0 0 0 17\n", "version 2");
  expect_bad("grasp-target-model 1\n0 0 17\n", "bad.txt:2: 3 values");
  expect_bad("grasp-target-model 1\n0 0 zero 17\n", "'zero': not a number");
  expect_bad("grasp-target-model 1\n0 0 0 17.5\n", "id '17.5'");
  expect_bad("grasp-target-model 1\n0 0 0 15\n", "not a valid id for 5 rings");
  // Fuzz regression (tests/fuzz/regressions/target_model_txt/): a ring count past
  // the id's bit width was shifted by in the message (UBSan); now refused first.
  expect_bad("grasp-target-model 1\nrings 51\n0 0 0 21\n", "51 rings; must be in [1, 16]");
  expect_bad("grasp-target-model 1\nrings 0\n0 0 0 21\n", "0 rings; must be in [1, 16]");
  expect_bad("grasp-target-model 1\n0 0 0 17\n0 0 0.01 17\n", "id appears twice");
  expect_bad("grasp-target-model 1\n0 0 0 17\nrings 4\n", "must come before the first target");
  expect_bad("grasp-target-model 1\nradius 3\n0 0 0 17\n", "expected 'object NAME'");
  expect_bad("grasp-target-model 1\n", "has no targets");
  expect_bad("# only a comment\n", "empty");
  EXPECT_THROW(LoadTargetModel(TempPath("missing.txt")), FileError);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([] { TargetModelForObject("cube"); }, "known: block"));
}

TEST(TargetSheet, IsAtTrueScaleWithEveryTargetAndItsRings) {
  const TargetModel model = ThesisBlockTargetModel();
  const std::string svg = TargetSheetSvg(model);
  // Physical size in mm and a 1 mm user unit.
  EXPECT_NE(svg.find("mm\" height=\""), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 "), std::string::npos);
  for (const RingTargetSpec& t : model.targets) {
    EXPECT_NE(svg.find(fmt::format("id {} ·", t.id)), std::string::npos) << t.id;
  }
  // Five discs per target, the outermost 6 mm radius (painted: every id has its outer ring).
  std::size_t discs = 0, outer = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) {
    ++discs;
    const std::string painted_outer = "r=\"6.0000\" fill=\"#d8140f\"";
    if (svg.compare(svg.find("r=\"", at), painted_outer.size(), painted_outer) == 0) ++outer;
  }
  EXPECT_EQ(discs, 5 * model.targets.size());
  EXPECT_EQ(outer, model.targets.size());
  const std::filesystem::path path = TempPath("sheet.svg");
  std::filesystem::remove(path);
  SaveTargetSheetSvg(model, path);
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { SaveTargetSheetSvg(model, path); }, "exists"));
}

}  // namespace
}  // namespace grasp
