#pragma once
// The device conformance suite's shared part: the properties every Camera and
// Laser backend must have, as parameterised tests. A test binary includes this
// header once, defines its cases and instantiates the suites:
//
//   INSTANTIATE_TEST_SUITE_P(Backends, CameraConformance, ::testing::ValuesIn(MyCameraCases()),
//                            [](const auto& info) { return info.param.name; });
//
// tests/hardware/conformance_test.cpp runs it on the built-in, replay and
// plug-in backends (and the arm and gripper suites); tests/sim runs it on the
// simulated camera and laser.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "grasp/core/error.hpp"
#include "grasp/hardware/camera.hpp"
#include "grasp/hardware/clock.hpp"
#include "grasp/hardware/laser.hpp"

namespace grasp {
namespace {

// Poses pass through a handful of products of rotation matrices: a few ulps of 1.
constexpr double kPoseTolerance = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Finite, R Rᵀ = I and det R = 1 to kPoseTolerance.
::testing::AssertionResult IsRigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  const double orthogonality = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double determinant = R.determinant();
  if (X.matrix().allFinite() && orthogonality < kPoseTolerance && std::abs(determinant - 1.0) < kPoseTolerance) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "not a rigid transform: max |R Rᵀ - I| = " << orthogonality
                                       << ", det R = " << determinant << "\n"
                                       << X.matrix();
}

::testing::AssertionResult PosesNear(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tolerance) {
  const double error = (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
  if (error <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "poses differ by " << error << " > " << tolerance << "\n"
                                       << a.matrix() << "\nvs\n"
                                       << b.matrix();
}

// ---------------------------------------------------------------- Laser

struct LaserCase {
  std::string name;
  std::function<std::unique_ptr<Laser>()> make;
  Eigen::Isometry3d X_FL;
};

class LaserConformance : public ::testing::TestWithParam<LaserCase> {};

TEST_P(LaserConformance, SwitchesOnAndOff) {
  const auto laser = GetParam().make();
  ASSERT_TRUE(laser->SetOn(true).IsOk());
  EXPECT_TRUE(laser->IsOn());
  ASSERT_TRUE(laser->SetOn(false).IsOk());
  EXPECT_FALSE(laser->IsOn());
}

TEST_P(LaserConformance, ReportsItsPlanePose) {
  const auto laser = GetParam().make();
  EXPECT_TRUE(IsRigid(laser->PlanePose()));
  EXPECT_TRUE(PosesNear(laser->PlanePose(), GetParam().X_FL, kPoseTolerance));
}

// ---------------------------------------------------------------- Camera

struct CameraCase {
  std::string name;
  std::function<std::unique_ptr<Camera>(Clock&)> make;
  CameraCalibration calibration;
};

class CameraConformance : public ::testing::TestWithParam<CameraCase> {
 protected:
  void SetUp() override { camera_ = GetParam().make(clock_); }
  ManualClock clock_;
  std::unique_ptr<Camera> camera_;
};

TEST_P(CameraConformance, DeliversWellFormedImages) {
  const CaptureResult shot = camera_->Capture();
  ASSERT_TRUE(shot.status.IsOk()) << shot.status.ToString();
  const Image& image = shot.image;
  EXPECT_GT(image.width, 0);
  EXPECT_GT(image.height, 0);
  EXPECT_TRUE(image.channels == 1 || image.channels == 3) << image.channels;
  EXPECT_EQ(image.data.size(), static_cast<std::size_t>(image.width * image.height * image.channels));
}

TEST_P(CameraConformance, StampsIncreaseFromFrameToFrame) {
  double previous_s = -kInf;
  for (int i = 0; i < 3; ++i) {
    const CaptureResult shot = camera_->Capture();
    ASSERT_TRUE(shot.status.IsOk()) << "frame " << i << ": " << shot.status.ToString();
    EXPECT_GT(shot.image.stamp_s, previous_s) << "frame " << i;
    EXPECT_LE(shot.image.stamp_s, clock_.NowS()) << "a frame cannot be stamped in the future";
    previous_s = shot.image.stamp_s;
  }
}

TEST_P(CameraConformance, InvalidTimeoutThrows) {
  for (const double timeout : {0.0, -1.0, kNaN}) {
    EXPECT_THROW((void)camera_->Capture(timeout), InvalidArgumentError) << "timeout " << timeout;
  }
}

TEST_P(CameraConformance, ReportsItsCalibration) {
  const CameraCalibration calibration = camera_->Calibration();
  EXPECT_EQ(calibration.file, GetParam().calibration.file);
  EXPECT_EQ(calibration.name, GetParam().calibration.name);
  EXPECT_EQ(calibration.IsCalibrated(), !GetParam().calibration.file.empty());
}

}  // namespace
}  // namespace grasp
