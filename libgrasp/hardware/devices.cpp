// The non-virtual public faces of Camera, Laser, Arm and Gripper: argument
// checks (throwing, per the status rule of status.hpp) and checks of what the
// backend answers.
#include <cmath>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/hardware/arm.hpp"
#include "grasp/hardware/camera.hpp"
#include "grasp/hardware/gripper.hpp"
#include "grasp/hardware/laser.hpp"

namespace grasp {
namespace {

void CheckPositive(double value, const char* what, const char* unit) {
  if (!(value > 0.0)) {  // also rejects NaN
    throw InvalidArgumentError(fmt::format("{} = {}: expected a value > 0 {}", what, value, unit));
  }
}

}  // namespace

Camera::~Camera() = default;

CaptureResult Camera::Capture(double timeout_s) {
  CheckPositive(timeout_s, "Camera::Capture timeout_s", "s");
  CaptureResult result = DoCapture(timeout_s);
  if (!result.status.IsOk()) {
    result.image = Image{};
    return result;
  }
  const Image& image = result.image;
  const bool size_ok = image.width > 0 && image.height > 0 && (image.channels == 1 || image.channels == 3) &&
                       image.data.size() == static_cast<std::size_t>(image.width) *
                                                static_cast<std::size_t>(image.height) *
                                                static_cast<std::size_t>(image.channels);
  if (!size_ok || !std::isfinite(image.stamp_s)) {
    return CaptureResult{
        Status::Failure(StatusCode::kFault,
                        fmt::format("backend delivered a malformed image ({} x {} x {}, {} bytes, stamp {} s)",
                                    image.width, image.height, image.channels, image.data.size(), image.stamp_s)),
        Image{}};
  }
  return result;
}

Laser::~Laser() = default;

Eigen::Isometry3d Laser::PlanePose() const {
  const Eigen::Isometry3d X_FL = DoPlanePose();
  GRASP_CHECK(IsRigidTransform(X_FL), "Laser backend returned a plane pose that is not a rigid transform");
  return X_FL;
}

Arm::~Arm() = default;

Status Arm::MoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double timeout_s) {
  CheckRigidTransform(X_BT, "Arm::MoveTo X_BT");
  CheckPositive(speed_mps, "Arm::MoveTo speed_mps", "m/s");
  if (std::isinf(speed_mps)) {
    throw InvalidArgumentError("Arm::MoveTo speed_mps = inf: expected a finite speed > 0 m/s");
  }
  CheckPositive(timeout_s, "Arm::MoveTo timeout_s", "s");
  return DoMoveTo(X_BT, speed_mps, timeout_s);
}

Status Arm::SetToolTransform(const Eigen::Isometry3d& X_FT) {
  CheckRigidTransform(X_FT, "Arm::SetToolTransform X_FT");
  return DoSetToolTransform(X_FT);
}

Gripper::~Gripper() = default;

Status Gripper::Close(double force_n) {
  CheckPositive(force_n, "Gripper::Close force_n", "N");
  if (std::isinf(force_n)) {
    throw InvalidArgumentError("Gripper::Close force_n = inf: expected a finite force > 0 N");
  }
  return DoClose(force_n);
}

GripperState Gripper::ReadState() {
  GripperState state = DoReadState();
  if (state.status.IsOk() && !(state.width_m >= 0.0 && std::isfinite(state.width_m))) {
    return GripperState{
        Status::Failure(StatusCode::kFault, fmt::format("backend reported a jaw width of {} m", state.width_m)), 0.0,
        false};
  }
  return state;
}

}  // namespace grasp
