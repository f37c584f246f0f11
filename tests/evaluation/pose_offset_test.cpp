// The offsets of thesis (7-1 … 7-9) and the §7.7 symmetry folding.
#include "grasp/evaluation/pose_offset.hpp"

#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <numbers>

#include "common/eigen_expect.hpp"
#include "grasp/core/random.hpp"

namespace grasp {
namespace {

using testing::MaxAbsDiffWithin;

constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d Rzyx(const Eigen::Vector3d& a) {
  return (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d RandomPose(Rng& rng, double max_angle, double max_shift) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  X.linear() = Eigen::AngleAxisd(rng.Uniform(0.0, max_angle), axis).toRotationMatrix();
  X.translation() = Eigen::Vector3d(rng.Uniform(-max_shift, max_shift), rng.Uniform(-max_shift, max_shift),
                                    rng.Uniform(-max_shift, max_shift));
  return X;
}

Eigen::Isometry3d HalfTurn(const Eigen::Vector3d& axis) {
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.linear() = Eigen::AngleAxisd(kPi, axis).toRotationMatrix();
  return S;
}

TEST(PoseOffset, AnglesRoundTripThroughRzRyRx) {
  Rng rng(41);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d a(rng.Uniform(-kPi, kPi), rng.Uniform(-kPi / 2 + 1e-3, kPi / 2 - 1e-3),
                            rng.Uniform(-kPi, kPi));
    const Eigen::Vector3d got = OffsetAngles(Rzyx(a));
    EXPECT_TRUE(MaxAbsDiffWithin(got, a, 1e-9)) << i;
    // (7-6 … 7-8) as printed, with the divisions by cos θ_y, on the same matrix.
    const Eigen::Matrix3d H = Rzyx(a);
    const double ty = -std::asin(H(2, 0));
    const double tx = std::atan2(H(2, 1) / std::cos(ty), H(2, 2) / std::cos(ty));
    const double tz = std::atan2(H(1, 0) / std::cos(ty), H(0, 0) / std::cos(ty));
    EXPECT_TRUE(MaxAbsDiffWithin(got, Eigen::Vector3d(tx, ty, tz), 1e-7)) << i;
  }
  EXPECT_TRUE(MaxAbsDiffWithin(OffsetAngles(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero(), 0.0));
}

TEST(PoseOffset, SecondSolutionIsAlsoADecomposition) {
  Rng rng(42);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d a(rng.Uniform(-kPi, kPi), rng.Uniform(-kPi / 2 + 1e-3, kPi / 2 - 1e-3),
                            rng.Uniform(-kPi, kPi));
    const Eigen::Matrix3d H = Rzyx(a);
    const Eigen::Vector3d second = OffsetAnglesSecondSolution(H);
    EXPECT_TRUE(MaxAbsDiffWithin(Rzyx(second), H, 1e-12)) << i;
    // (7-9): θ_y' = π + asin(H₃₁), in (−π, π].
    EXPECT_NEAR(std::remainder(second.y() - (kPi + std::asin(H(2, 0))), 2 * kPi), 0.0, 1e-9);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(second(k), -kPi);
      EXPECT_LE(second(k), kPi);
    }
    // It is another set: θ_y' lies outside [−π/2, π/2] and θ_x', θ_z' differ from θ_x, θ_z by π.
    EXPECT_GT(std::abs(second.y()), kPi / 2);
    EXPECT_NEAR(std::abs(std::remainder(second.x() - a.x(), 2 * kPi)), kPi, 1e-9);
  }
}

TEST(PoseOffset, GimbalLockGivesAValidDecomposition) {
  for (const double ty : {kPi / 2, -kPi / 2}) {
    for (const double tx : {0.3, -2.0}) {
      const Eigen::Matrix3d H = Rzyx(Eigen::Vector3d(tx, ty, 0.7));
      const Eigen::Vector3d a = OffsetAngles(H);
      EXPECT_TRUE(a.allFinite());
      EXPECT_NEAR(a.y(), ty, 1e-7);
      EXPECT_EQ(a.z(), 0.0);
      EXPECT_TRUE(MaxAbsDiffWithin(Rzyx(a), H, 1e-9)) << ty << " " << tx;
      EXPECT_TRUE(MaxAbsDiffWithin(Rzyx(OffsetAnglesSecondSolution(H)), H, 1e-9));
    }
  }
}

TEST(PoseOffset, ThesisOffsetIsOursSeenFromTheCamera) {
  Rng rng(43);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d p = RandomPose(rng, kPi, 0.5);
    const Eigen::Isometry3d o = p * RandomPose(rng, 0.3, 0.01);
    const PoseOffset thesis = ThesisPoseOffset(o, p);
    const PoseOffset ours = PoseOffsetInPerfectFrame(o, p);
    EXPECT_TRUE(MaxAbsDiffWithin(thesis.H.matrix(), (o * p.inverse()).matrix(), 1e-12));
    EXPECT_TRUE(MaxAbsDiffWithin(ours.H.matrix(), (p.inverse() * o).matrix(), 1e-12));
    // H_thesis = p H_ours p⁻¹: the same rotation angle, different axes and translations.
    EXPECT_TRUE(MaxAbsDiffWithin(thesis.H.matrix(), (p * ours.H * p.inverse()).matrix(), 1e-12));
    EXPECT_NEAR(thesis.rotation_angle_rad, ours.rotation_angle_rad, 1e-9);
    EXPECT_TRUE(MaxAbsDiffWithin(ours.translation_m, ours.H.translation(), 0.0));
    EXPECT_TRUE(MaxAbsDiffWithin(ours.angles_rad, OffsetAngles(ours.H.linear()), 0.0));
  }
  // Ours does not depend on the frame o and p are given in; the thesis's does.
  const Eigen::Isometry3d p = RandomPose(rng, kPi, 0.5);
  const Eigen::Isometry3d o = p * RandomPose(rng, 0.2, 0.01);
  const Eigen::Isometry3d X_AC = RandomPose(rng, kPi, 1.0);
  EXPECT_TRUE(MaxAbsDiffWithin(PoseOffsetInPerfectFrame(X_AC * o, X_AC * p).H.matrix(),
                               PoseOffsetInPerfectFrame(o, p).H.matrix(), 1e-12));
  EXPECT_GT((ThesisPoseOffset(X_AC * o, X_AC * p).H.matrix() - ThesisPoseOffset(o, p).H.matrix()).norm(), 1e-3);
  // A pure shift of o along p's x axis reads as that shift.
  Eigen::Isometry3d shifted = p;
  shifted.translation() += p.linear() * Eigen::Vector3d(0.002, 0.0, 0.0);
  EXPECT_TRUE(MaxAbsDiffWithin(PoseOffsetInPerfectFrame(shifted, p).translation_m, Eigen::Vector3d(0.002, 0, 0), 1e-12));
  EXPECT_NEAR(PoseOffsetInPerfectFrame(shifted, p).rotation_angle_rad, 0.0, 1e-12);
}

TEST(PoseOffset, FoldingUndoesTheBlocksHalfTurns) {
  Rng rng(44);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d p = RandomPose(rng, kPi, 0.5);
    const Eigen::Isometry3d o = p * RandomPose(rng, 0.5, 0.01);  // under 90°: o itself is the closest
    // Small offsets are kept unchanged.
    EXPECT_TRUE(MaxAbsDiffWithin(FoldBoxSymmetry(o, p).matrix(), o.matrix(), 0.0)) << i;
    const PoseOffset reference = PoseOffsetInPerfectFrame(o, p);
    for (const Eigen::Vector3d& axis : std::array<Eigen::Vector3d, 3>{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                                                       Eigen::Vector3d::UnitZ()}) {
      const Eigen::Isometry3d turned = o * HalfTurn(axis);
      ASSERT_GT(PoseOffsetInPerfectFrame(turned, p).rotation_angle_rad, kPi / 2);
      const Eigen::Isometry3d folded = FoldBoxSymmetry(turned, p);
      EXPECT_TRUE(MaxAbsDiffWithin(folded.matrix(), o.matrix(), 1e-12)) << i;
      const PoseOffset off = PoseOffsetInPerfectFrame(folded, p);
      EXPECT_TRUE(MaxAbsDiffWithin(off.angles_rad, reference.angles_rad, 1e-9));
      EXPECT_TRUE(MaxAbsDiffWithin(off.translation_m, reference.translation_m, 1e-12));
      EXPECT_TRUE(MaxAbsDiffWithin(folded.translation(), turned.translation(), 0.0));  // the centre is kept
    }
  }
}

TEST(PoseOffset, FoldedAnglesStayInsideTheOpenInterval) {
  // §7.7: after folding every angle lies in (−π, π), and the rotation is at most the box's best (≤ 2π/3 for the
  // four-element group; ≤ π/2 about any single axis).
  Rng rng(45);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Isometry3d p = RandomPose(rng, kPi, 0.5);
    const Eigen::Isometry3d o = p * RandomPose(rng, kPi, 0.01);
    const Eigen::Isometry3d folded = FoldBoxSymmetry(o, p);
    const double angle = PoseOffsetInPerfectFrame(folded, p).rotation_angle_rad;
    EXPECT_LE(angle, PoseOffsetInPerfectFrame(o, p).rotation_angle_rad + 1e-12);
    EXPECT_LE(angle, 2.0 * kPi / 3.0 + 1e-9);
    const Eigen::Vector3d a = PoseOffsetInPerfectFrame(folded, p).angles_rad;
    EXPECT_TRUE((a.array().abs() < kPi).all()) << a.transpose();
  }
}

}  // namespace
}  // namespace grasp
