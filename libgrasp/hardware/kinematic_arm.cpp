#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"

namespace grasp {
namespace {

// Slack on the workspace box for the rounding of X_BF · X_FT products: far
// below any robot's repeatability (the thesis measures ~0.1 mm, Table 9-1).
constexpr double kWorkspaceSlackM = 1e-9;

std::string Xyz(const Eigen::Vector3d& p) { return fmt::format("({:.4f}, {:.4f}, {:.4f})", p.x(), p.y(), p.z()); }

}  // namespace

void KinematicArmOptions::Validate(const std::string& where) const {
  if (!workspace_min_m.allFinite() || !workspace_max_m.allFinite() ||
      !(workspace_min_m.array() < workspace_max_m.array()).all()) {
    throw InvalidArgumentError(fmt::format("{}.workspace_min_m = {}, workspace_max_m = {}: expected finite corners "
                                           "with min < max on every axis [m]",
                                           where, Xyz(workspace_min_m), Xyz(workspace_max_m)));
  }
  if (!(max_speed_mps > 0.0) || !std::isfinite(max_speed_mps)) {
    throw InvalidArgumentError(fmt::format("{}.max_speed_mps = {}: expected a finite value > 0 m/s", where, max_speed_mps));
  }
  if (!(max_angular_speed_radps > 0.0) || !std::isfinite(max_angular_speed_radps)) {
    throw InvalidArgumentError(fmt::format("{}.max_angular_speed_radps = {}: expected a finite value > 0 rad/s", where,
                                           max_angular_speed_radps));
  }
  CheckRigidTransform(initial_X_BT, (where + ".initial_X_BT").c_str());
  const Eigen::Vector3d p = initial_X_BT.translation();
  if (!((p.array() >= workspace_min_m.array() - kWorkspaceSlackM).all() &&
        (p.array() <= workspace_max_m.array() + kWorkspaceSlackM).all())) {
    throw InvalidArgumentError(fmt::format("{}.initial_X_BT: position {} m is outside the workspace box {} .. {} m",
                                           where, Xyz(p), Xyz(workspace_min_m), Xyz(workspace_max_m)));
  }
}

KinematicArm::KinematicArm(const KinematicArmOptions& options, Clock& clock)
    : options_(options), clock_(clock), X_BF_(options.initial_X_BT) {
  options_.Validate();
}

namespace {
KinematicArmOptions ArmOptionsFrom(const BackendContext& context) {
  const BackendParams& params = context.params;
  KinematicArmOptions options;
  options.workspace_min_m = params.Vector3("workspace_min_m", options.workspace_min_m);
  options.workspace_max_m = params.Vector3("workspace_max_m", options.workspace_max_m);
  options.max_speed_mps = params.Number("max_speed_mps", options.max_speed_mps);
  options.max_angular_speed_radps = params.Number("max_angular_speed_radps", options.max_angular_speed_radps);
  const Eigen::Isometry3d start = ThesisStartPose();
  const Eigen::Vector3d xyz_m = params.Vector3("initial_xyz_m", start.translation());
  // Table 5-1's start orientation (0, 90°, 0) as roll, pitch, yaw.
  const Eigen::Vector3d rpy_rad = params.Vector3("initial_rpy_rad", Eigen::Vector3d(0.0, std::numbers::pi / 2.0, 0.0));
  options.initial_X_BT = PoseFromXyzRpy(xyz_m, rpy_rad);
  options.Validate(params.Source());
  return options;
}
}  // namespace

KinematicArm::KinematicArm(const BackendContext& context) : KinematicArm(ArmOptionsFrom(context), context.clock) {}

bool KinematicArm::InWorkspace(const Eigen::Vector3d& p_BT) const {
  return (p_BT.array() >= options_.workspace_min_m.array() - kWorkspaceSlackM).all() &&
         (p_BT.array() <= options_.workspace_max_m.array() + kWorkspaceSlackM).all();
}

std::string KinematicArm::WorkspaceText() const {
  return fmt::format("the workspace box {} .. {} m", Xyz(options_.workspace_min_m), Xyz(options_.workspace_max_m));
}

Status KinematicArm::DoMoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double timeout_s) {
  const Eigen::Vector3d p_goal = X_BT.translation();
  if (!InWorkspace(p_goal)) {
    return Status::Failure(StatusCode::kOutOfReach,
                           fmt::format("tool goal {} m is outside {}", Xyz(p_goal), WorkspaceText()));
  }
  const Eigen::Isometry3d X_BT_start = X_BF_ * X_FT_;
  const Eigen::Vector3d p_start = X_BT_start.translation();
  const Eigen::Quaterniond q_start(X_BT_start.linear());
  const Eigen::Quaterniond q_goal(X_BT.linear());
  const double distance_m = (p_goal - p_start).norm();
  const double angle_rad = q_start.angularDistance(q_goal);
  const double speed = std::min(speed_mps, options_.max_speed_mps);
  const double duration_s = std::max(distance_m / speed, angle_rad / options_.max_angular_speed_radps);

  if (duration_s <= timeout_s) {
    clock_.SleepFor(duration_s);
    X_BF_ = X_BT * X_FT_.inverse();
    return Status::Ok();
  }
  // Stop where the interpolated motion is at the timeout.
  const double fraction = timeout_s / duration_s;
  Eigen::Isometry3d X_BT_stop = Eigen::Isometry3d::Identity();
  X_BT_stop.linear() = q_start.slerp(fraction, q_goal).normalized().toRotationMatrix();
  X_BT_stop.translation() = p_start + fraction * (p_goal - p_start);
  clock_.SleepFor(timeout_s);
  X_BF_ = X_BT_stop * X_FT_.inverse();
  return Status::Failure(StatusCode::kTimeout,
                         fmt::format("move of {:.4f} m and {:.4f} rad needs {:.3f} s at {} m/s, timeout {} s: stopped "
                                     "at {:.1f}% of the path",
                                     distance_m, angle_rad, duration_s, speed, timeout_s, 100.0 * fraction));
}

PoseReading KinematicArm::DoReadToolPose() { return PoseReading{Status::Ok(), X_BF_ * X_FT_}; }

Status KinematicArm::DoSetToolTransform(const Eigen::Isometry3d& X_FT) {
  const Eigen::Vector3d p_BT = (X_BF_ * X_FT).translation();
  if (!InWorkspace(p_BT)) {
    return Status::Failure(StatusCode::kOutOfReach,
                           fmt::format("with this tool the tool origin would be at {} m, outside {}", Xyz(p_BT),
                                       WorkspaceText()));
  }
  X_FT_ = X_FT;
  return Status::Ok();
}

}  // namespace grasp
