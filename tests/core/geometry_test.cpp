#include "grasp/core/geometry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

using ::testing::HasSubstr;

// Entries of rotations built from a handful of sines and cosines in double
// precision: a few ulps of 1.
constexpr double kRoundoff = 1e-15;

TEST(RollPitchYaw, EachAngleTurnsAboutItsFixedAxis) {
  constexpr double kAngle = 0.3;
  const double c = std::cos(kAngle), s = std::sin(kAngle);
  // Roll turns y towards z about x; pitch turns z towards x about y; yaw turns x towards y about z.
  const Eigen::Vector3d roll_y = RotationFromRpy(Eigen::Vector3d(kAngle, 0, 0)) * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d pitch_z = RotationFromRpy(Eigen::Vector3d(0, kAngle, 0)) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d yaw_x = RotationFromRpy(Eigen::Vector3d(0, 0, kAngle)) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR((roll_y - Eigen::Vector3d(0, c, s)).norm(), 0.0, kRoundoff);
  EXPECT_NEAR((pitch_z - Eigen::Vector3d(s, 0, c)).norm(), 0.0, kRoundoff);
  EXPECT_NEAR((yaw_x - Eigen::Vector3d(c, s, 0)).norm(), 0.0, kRoundoff);
}

TEST(RollPitchYaw, OrderIsRollThenPitchThenYawAboutFixedAxes) {
  // Roll first: x stays x under roll, pitch by π/2 sends it to −z, yaw leaves −z alone.
  const Eigen::Matrix3d R = RotationFromRpy(Eigen::Vector3d(0.7, std::numbers::pi / 2, 0.0));
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, kRoundoff);
  // The other order (yaw first, about fixed axes) would send x elsewhere: compare with a reference built by hand.
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR((RotationFromRpy(Eigen::Vector3d(0.1, 0.2, 0.5)) - Rz * Ry * Rx).norm(), 0.0, kRoundoff);
  EXPECT_GT((RotationFromRpy(Eigen::Vector3d(0.1, 0.2, 0.5)) - Rx * Ry * Rz).norm(), 0.05);
}

TEST(RollPitchYaw, TemplateAndVectorFormsAgree) {
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0.1, -0.4, 2.9), Eigen::Vector3d(-3.0, 1.2, -0.2),
                                    Eigen::Vector3d(0.0, std::numbers::pi / 2, 0.3)}) {
    EXPECT_NEAR((RotationFromRpy(rpy) - RotationFromRpy(rpy.x(), rpy.y(), rpy.z())).cwiseAbs().maxCoeff(), 0.0,
                kRoundoff)
        << rpy.transpose();
  }
}

TEST(RollPitchYaw, AnglesFromRotationRoundTrip) {
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0.1, -0.4, 2.9), Eigen::Vector3d(-3.0, 1.2, -0.2),
                                    Eigen::Vector3d(2.0, -1.5, 1.0)}) {
    const Eigen::Vector3d back = RpyFromRotation(RotationFromRpy(rpy));
    // Inside the principal ranges the angles themselves come back (atan2 of exact-to-rounding entries).
    EXPECT_NEAR((back - rpy).norm(), 0.0, 1e-12) << rpy.transpose();
  }
  // Gimbal lock: r_y = π/2, only r_x − r_z is defined; whichever split comes back reproduces the rotation
  // (to 1e-9: atan2 of entries that are zero only to rounding).
  const Eigen::Matrix3d locked = RotationFromRpy(Eigen::Vector3d(0.4, std::numbers::pi / 2, 0.1));
  const Eigen::Vector3d back = RpyFromRotation(locked);
  EXPECT_NEAR(back.y(), std::numbers::pi / 2, 1e-7);
  EXPECT_NEAR((RotationFromRpy(back) - locked).norm(), 0.0, 1e-9);
}

TEST(PoseFromXyzRpy, PutsTheTranslationAndRotationTogether) {
  const Eigen::Isometry3d X = PoseFromXyzRpy({0.43, -0.1, 0.316}, {0.2, 0.3, -0.4});
  EXPECT_EQ(X.translation(), Eigen::Vector3d(0.43, -0.1, 0.316));
  EXPECT_EQ(X.linear(), RotationFromRpy(Eigen::Vector3d(0.2, 0.3, -0.4)));
  EXPECT_EQ(X.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(RigidTransform, AcceptsRotationsStoredWithSevenDigits) {
  Eigen::Isometry3d X = PoseFromXyzRpy({1, 2, 3}, {0.1, 0.2, 0.3});
  // Rounded to 7 significant digits, as a hand-written file might hold it.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = std::round(X.linear()(i, j) * 1e7) / 1e7;
  }
  EXPECT_TRUE(IsRigidTransform(X));
  EXPECT_NO_THROW(CheckRigidTransform(X, "X"));
}

TEST(RigidTransform, RefusesEachWayOfNotBeingOne) {
  const Eigen::Isometry3d good = PoseFromXyzRpy({1, 2, 3}, {0.1, 0.2, 0.3});
  Eigen::Isometry3d scaled = good;
  scaled.linear() *= 1.001;
  Eigen::Isometry3d mirrored = good;
  mirrored.linear().col(0) *= -1.0;
  Eigen::Isometry3d sheared = good;
  sheared.linear()(0, 1) += 1e-3;
  Eigen::Isometry3d nan = good;
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  Eigen::Isometry3d projective = good;
  projective.matrix()(3, 0) = 0.5;

  EXPECT_TRUE(IsRigidTransform(good));
  for (const auto& [X, message] : {std::pair{scaled, "not a proper rotation"}, std::pair{mirrored, "det R = -1"},
                                   std::pair{sheared, "not a proper rotation"}, std::pair{nan, "NaN or Inf"},
                                   std::pair{projective, "last row"}}) {
    EXPECT_FALSE(IsRigidTransform(X)) << message;
    EXPECT_THAT([&] { CheckRigidTransform(X, "the test pose"); },
                ::testing::ThrowsMessage<InvalidArgumentError>(
                    ::testing::AllOf(HasSubstr("the test pose: "), HasSubstr(message))));
  }
  EXPECT_THAT([&] { CheckRotation(mirrored.linear(), "R_CW"); },
              ::testing::ThrowsMessage<InvalidArgumentError>(HasSubstr("R_CW: not a proper rotation")));
}

}  // namespace
}  // namespace grasp
