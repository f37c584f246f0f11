// Trials planned on the vision model (grasp/workcell/vision.hpp): the
// capture → model → plan → execute loop in the simulated cell, its model
// accuracy, its determinism, and the capture folder as the only thing the
// modelling reads.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <set>

#include "grasp/carving/capture_io.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/workcell/model_accuracy.hpp"
#include "grasp/workcell/trial.hpp"
#include "grasp/workcell/vision.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;

TEST(ModelAccuracy, AModelOneMillimetreFatIsOneMillimetreOffAndFatByItsVolume) {
  const TriangleMesh box = MakeBoxMesh(Eigen::AlignedBox3d(Eigen::Vector3d(-0.04, -0.03, 0.0), Eigen::Vector3d(0.04, 0.03, 0.05)));
  const TriangleMesh fat = MakeBoxMesh(Eigen::AlignedBox3d(Eigen::Vector3d(-0.041, -0.031, -0.001), Eigen::Vector3d(0.041, 0.031, 0.051)));
  Rng rng(3);
  SurfaceSamplingOptions sampling;
  sampling.num_points = 40000;
  const PointCloud model = SampleSurface(fat, sampling, rng);
  ModelAccuracyOptions options;
  options.keep = [](const Eigen::Matrix3Xd& p) {  // away from the box's edges, where "1 mm" is not the distance
    std::vector<int> kept;
    for (Eigen::Index i = 0; i < p.cols(); ++i) {
      if (std::abs(p(0, i)) < 0.035 && std::abs(p(1, i)) < 0.025) kept.push_back(static_cast<int>(i));
    }
    return kept;
  };
  const ModelAccuracy a = MeasureModelAccuracy(model, model, box, Eigen::Isometry3d::Identity(), options);
  EXPECT_NEAR(a.volume_ratio, (0.082 * 0.062 * 0.052) / (0.08 * 0.06 * 0.05), 2e-5);  // the hull of samples, not of corners
  EXPECT_NEAR(a.model_to_surface.mean_m, 0.001, 0.0001);
  EXPECT_NEAR(a.model_to_surface.max_m, 0.001, 0.0005);  // plus the true samples' spacing (≈ 0.5 mm)
  // The true surface is ≤ 1 mm from the fat one, plus the spacing of its samples.
  EXPECT_NEAR(a.surface_to_model.mean_m, 0.001, 0.0003);
  EXPECT_GT(a.model_to_surface.count, 10000u);
}

TEST(NearestDistances, AgreeWithBruteForce) {
  Rng rng(5);
  Eigen::Matrix3Xd to(3, 500), from(3, 200);
  for (Eigen::Index i = 0; i < to.cols(); ++i) to.col(i) = 0.05 * rng.UnitVector();
  for (Eigen::Index i = 0; i < from.cols(); ++i) from.col(i) = rng.Uniform(0.0, 0.2) * rng.UnitVector();
  double worst = 0.0, sum = 0.0;
  for (Eigen::Index i = 0; i < from.cols(); ++i) {
    const double d = (to.colwise() - from.col(i)).colwise().norm().minCoeff();
    worst = std::max(worst, d);
    sum += d;
  }
  const DistanceStats s = NearestDistances(from, to);
  EXPECT_DOUBLE_EQ(s.max_m, worst);
  EXPECT_NEAR(s.mean_m, sum / 200.0, 1e-15);
}

// Many points, repeated ones, a flat patch (one axis without extent) and queries up to 0.5 m away: the
// k-d tree's answer is the brute-force one, to the bit.
TEST(NearestDistances, AgreeWithBruteForceOnManyRepeatedAndFarPoints) {
  Rng rng(11);
  Eigen::Matrix3Xd to(3, 6000), from(3, 400);
  for (Eigen::Index i = 0; i < to.cols(); ++i) {
    if (i % 3 == 0) {
      to.col(i) = Eigen::Vector3d(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05), 0.0);  // flat patch
    } else if (i % 3 == 1) {
      to.col(i) = to.col(i - 1);  // the same point twice
    } else {
      to.col(i) = 0.08 * rng.UnitVector() + Eigen::Vector3d(0.0, 0.0, 0.1);
    }
  }
  for (Eigen::Index i = 0; i < from.cols(); ++i) from.col(i) = rng.Uniform(0.0, 0.5) * rng.UnitVector();
  std::vector<double> expected;
  for (Eigen::Index i = 0; i < from.cols(); ++i) expected.push_back((to.colwise() - from.col(i)).colwise().norm().minCoeff());
  double sum = 0.0;
  for (const double d : expected) sum += d;
  const DistanceStats s = NearestDistances(from, to);
  EXPECT_EQ(s.count, 400u);
  EXPECT_DOUBLE_EQ(s.max_m, *std::max_element(expected.begin(), expected.end()));
  EXPECT_NEAR(s.mean_m, sum / 400.0, 1e-15);
  std::sort(expected.begin(), expected.end());
  EXPECT_DOUBLE_EQ(s.p95_m, expected[static_cast<std::size_t>(std::floor(0.95 * 399))]);
}

class VisionTrial : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    object_ = std::make_unique<SimObject>(MakeSimThesisObject(ThesisObject::kRectangularBlock));
    calibration_ = std::make_shared<const ViewpointCalibration>(CalibrateSimCell(scene_, VisionOptions{}));
  }
  static TrialOptions Options() {
    TrialOptions options;
    options.model = TrialModel::kVision;
    options.calibration = calibration_;
    return options;
  }
  static inline SceneOptions scene_;  // the playfield
  static inline std::unique_ptr<SimObject> object_;
  static inline std::shared_ptr<const ViewpointCalibration> calibration_;
};

TEST_F(VisionTrial, ModelsThePlanningCloudAndHoldsTheBlock) {
  PhysicsWorld world(*object_, scene_);
  const TrialRecord r = RunTrial(world, *object_, 3, Options());
  EXPECT_EQ(r.model, TrialModel::kVision);
  ASSERT_TRUE(r.vision.has_value());
  EXPECT_EQ(r.vision->views_used.size(), 9u);
  EXPECT_GT(r.vision->laser_frames, 60u);  // the block's ≈ 85 mm along x_w at d = 1 mm, plus margins
  ASSERT_TRUE(r.model_accuracy.has_value());
  ASSERT_TRUE(r.silhouette_accuracy.has_value());
  // Measured (seed 3, the arm's own repeatability on the camera): volume 1.28 — the whole model's hull reaches
  // the table under the block, which rests on the bumps and which no camera sees — model to surface 1.0 mm mean;
  // silhouettes alone are fatter (the hats of §5.3.1: 1.63, 5.7 mm).
  EXPECT_GT(r.model_accuracy->volume_ratio, 0.9);
  EXPECT_LT(r.model_accuracy->volume_ratio, 1.4);
  EXPECT_LT(r.model_accuracy->model_to_surface.mean_m, 0.002);
  EXPECT_GT(r.silhouette_accuracy->volume_ratio, r.model_accuracy->volume_ratio);
  EXPECT_TRUE(r.held) << r.reason;
}

TEST_F(VisionTrial, SameSeedSameRecordAndTheSameDropAsTheOracleTrial) {
  PhysicsWorld world(*object_, scene_);
  const TrialRecord a = RunTrial(world, *object_, 7, Options());
  const TrialRecord b = RunTrial(world, *object_, 7, Options());
  TrialOptions oracle;
  const TrialRecord o = RunTrial(world, *object_, 7, oracle);
  EXPECT_TRUE(a.drop.X_WO.isApprox(o.drop.X_WO, 0.0));  // the capture never draws from the trial's Rng
  EXPECT_EQ(a.cloud_points, b.cloud_points);
  EXPECT_EQ(a.held, b.held);
  ASSERT_EQ(a.grasp.has_value(), b.grasp.has_value());
  if (a.grasp) {
    EXPECT_TRUE(a.grasp->pose.X_WG.isApprox(b.grasp->pose.X_WG, 0.0));
  }
  ASSERT_TRUE(a.model_accuracy && b.model_accuracy);
  EXPECT_EQ(a.model_accuracy->model_to_surface.mean_m, b.model_accuracy->model_to_surface.mean_m);
}

TEST_F(VisionTrial, TheModelComesFromTheCaptureFolderAlone) {
  PhysicsWorld world(*object_, scene_);
  Rng rng(3);
  const DropResult drop = world.Drop(rng);
  const VisionOptions vision;
  const SimCaptureResult captured = CaptureInSim(*object_, drop.X_WO, scene_, vision, *calibration_, CaptureSeed(3));
  const fs::path folder = fs::temp_directory_path() / ("grasp_vision_trial_test_capture." + std::to_string(::getpid()));
  fs::remove_all(folder);
  SaveCapture(folder, captured.capture);
  // Only the documented files: nothing of the simulator's truth.
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = fs::relative(entry.path(), folder).string();
    EXPECT_TRUE(name == "capture.yaml" || name == "calibration.yaml" || entry.path().extension() == ".png") << name;
    names.insert(name);
  }
  EXPECT_TRUE(names.contains("overhead.png"));
  const ModelResult from_memory = BuildModel(captured.capture, vision.model);
  const ModelResult from_folder = BuildModel(LoadCapture(folder), vision.model);
  ASSERT_TRUE(from_folder.ok()) << from_folder.failure;
  EXPECT_EQ(from_folder.cloud_W.points, from_memory.cloud_W.points);
  fs::remove_all(folder);
}

// Regression: the vision model of the hex nut lying on the flat table (seed 16) once gave a hull whose
// triangulation had a flipped sliver (its orientation decided per triangle, in roundoff), and the facet merging
// stopped the process: "an edge has no twin". The orientation is now decided for the whole surface.
TEST(VisionTrialRegression, TheHexNutOnTheFlatTableSeed16IsPlannedAndHeld) {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  const SimObject nut = MakeSimThesisObject(ThesisObject::kHexNut);
  TrialOptions options;
  options.model = TrialModel::kVision;
  options.max_tumbles = 3;
  options.calibration = std::make_shared<const ViewpointCalibration>(CalibrateSimCell(scene, VisionOptions{}));
  const TrialRecord r = RunTrial(nut, scene, 16, options);
  EXPECT_EQ(r.status, TrialStatus::kOk) << r.reason;
  EXPECT_GT(r.hull_facets, 0u);
  EXPECT_TRUE(r.held) << r.reason;
}

}  // namespace
}  // namespace grasp
