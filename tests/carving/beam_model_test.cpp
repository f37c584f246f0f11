#include "grasp/carving/beam_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/expect_error.hpp"

namespace grasp {
namespace {

TEST(BeamModel, FillsTheBlockWithCentredBeams) {
  const Eigen::AlignedBox3d block(Eigen::Vector3d(-0.01, -0.02, 0.0), Eigen::Vector3d(0.01, 0.02, 0.03));
  const BeamModel model = MakeBeamModel(block, 0.001);
  EXPECT_EQ(model.along_x.count_u, 40);  // y extent 40 mm
  EXPECT_EQ(model.along_x.count_z, 30);
  EXPECT_EQ(model.along_y.count_u, 20);  // x extent 20 mm
  EXPECT_NEAR(model.along_x.CellCentre(0).x(), -0.0195, 1e-12);
  EXPECT_NEAR(model.along_x.CellCentre(0).y(), 0.0005, 1e-12);
  EXPECT_NEAR(model.Volume(), 0.02 * 0.04 * 0.03, 1e-12);
  EXPECT_NEAR(model.along_y.Volume(), model.Volume(), 1e-12);
  const std::size_t last = model.along_y.beams.size() - 1;
  EXPECT_TRUE(model.along_y.End(last).isApprox(Eigen::Vector3d(0.0095, 0.02, 0.0295)));
  EXPECT_EQ(model.EndPoints().size(), 2 * (40 * 30 + 20 * 30));
}

TEST(BeamModel, RemovedBeamsLeaveTheCloudAndTheVolume) {
  BeamModel model = MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.004)), 0.001);
  const double full = model.Volume();
  model.along_x.beams[3].Remove();
  model.along_x.beams[4].hi -= 0.002;
  EXPECT_NEAR(model.Volume(), full - 0.004e-6 - 0.002e-6, 1e-15);
  EXPECT_EQ(model.ExistingBeams(), 16u + 16u - 1u);
  EXPECT_EQ(model.EndPoints().size(), 2u * (16u + 16u - 1u));
}

TEST(BeamModel, SurfacePointsLieOnTheSolidsFaces) {
  const Eigen::AlignedBox3d block(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.010, 0.006, 0.004));
  BeamModel model = MakeBeamModel(block, 0.001);
  const PointCloud surface = model.SurfacePoints();
  for (Eigen::Index i = 0; i < surface.points.cols(); ++i) {
    const Eigen::Vector3d p = surface.points.col(i);
    const double to_face = std::min({p.x(), 0.010 - p.x(), p.y(), 0.006 - p.y(), p.z(), 0.004 - p.z()});
    EXPECT_NEAR(to_face, 0.0, 1e-12) << p.transpose();
  }
  // The top face (10 × 6 mm) is covered every pitch: 6 beams × 11 samples.
  int top = 0;
  for (Eigen::Index i = 0; i < surface.points.cols(); ++i) top += std::abs(surface.points(2, i) - 0.004) < 1e-12 ? 1 : 0;
  EXPECT_GE(top, 6 * 11);
  // Remove the top middle beams: the face under them becomes surface.
  model.along_x.beams[model.along_x.Index(2, 3)].Remove();
  const PointCloud notched = model.SurfacePoints();
  int at_notch_floor = 0;
  for (Eigen::Index i = 0; i < notched.points.cols(); ++i) {
    at_notch_floor += (std::abs(notched.points(2, i) - 0.003) < 1e-12 && std::abs(notched.points(1, i) - 0.0025) < 1e-12) ? 1 : 0;
  }
  EXPECT_EQ(at_notch_floor, 11);
}

TEST(BeamModel, RejectsBadBlocksAndPitches) {
  const Eigen::AlignedBox3d block(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakeBeamModel(block, 0.0); }, "pitch_m"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.0, 0.1)), 0.001); },
      "starting block"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakeBeamModel(block, 1e-5); }, "beams per stack"));
}

}  // namespace
}  // namespace grasp
