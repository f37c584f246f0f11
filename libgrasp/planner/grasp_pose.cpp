// Execution geometry of a grasp (thesis §6.5).
#include <cmath>
#include <numbers>

#include "grasp/core/error.hpp"
#include "grasp/planner/grasp_planner.hpp"

namespace grasp {

GraspPose ComputeGraspPose(const Eigen::Vector3d& normal, const Eigen::Vector3d& tip_centre,
                           const PlannerOptions& options) {
  constexpr double kPi = std::numbers::pi;
  const Eigen::Vector3d n = normal.normalized();
  const double horizontal = std::sqrt(std::max(0.0, 1.0 - n.z() * n.z()));
  if (!(horizontal > 1e-9)) {
    throw InvalidArgumentError("ComputeGraspPose: the grasp normal is vertical; no approach from above exists");
  }
  GraspPose pose;
  // (6-58 … 6-63): a = (v·n) n − v with v = z_w, the downward component of −v
  // orthogonal to n; |a| = sqrt(1 − n_z²), so normalise to a unit vector.
  pose.approach = Eigen::Vector3d(n.z() * n.x(), n.z() * n.y(), n.z() * n.z() - 1.0) / horizontal;

  // θz: the azimuth of the jaw-closing axis. The jaws are symmetric, so the
  // axis may be reversed (θz ± π, §6.5.1); fold it into [lo, lo + π), where lo
  // is 0, or −13π/36 when the laser-bracket rule applies (tip y_w < −50 mm).
  const double lo = tip_centre.y() < options.laser_bracket_y_m ? options.laser_bracket_theta_z_min_rad : 0.0;
  Eigen::Vector3d closing = n;
  double theta_z = std::atan2(n.y(), n.x());
  while (theta_z < lo) {
    theta_z += kPi;
    closing = -closing;
  }
  while (theta_z >= lo + kPi) {
    theta_z -= kPi;
    closing = -closing;
  }
  pose.theta_z = theta_z;
  // θy: the gripper's tilt about its own y axis that brings its x axis onto the
  // closing axis: x_G = (cos θy cos θz, cos θy sin θz, −sin θy) = closing.
  pose.theta_y = -std::asin(std::clamp(closing.z(), -1.0, 1.0));
  pose.theta_x = 0.0;  // §6.5.1, Figure 6-46

  // R_WG = Rz(θz) · Ry(θy) · Rx(π): Rx(π) turns the tool to point down (z_G = −z_w)
  // at θy = θz = 0; then x_G = closing axis and z_G = a.
  const Eigen::Matrix3d R_WG = (Eigen::AngleAxisd(pose.theta_z, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(pose.theta_y, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  GRASP_CHECK((R_WG.col(0) - closing).norm() < 1e-9, "gripper x axis must be the closing axis");
  GRASP_CHECK((R_WG.col(2) - pose.approach).norm() < 1e-9, "gripper z axis must be the approach vector");
  pose.X_WG.setIdentity();
  pose.X_WG.linear() = R_WG;
  pose.X_WG.translation() = tip_centre;
  // (6-69): the approach starts d_approach back along a from the tip centre.
  pose.approach_point = tip_centre - options.approach_distance_m * pose.approach;
  return pose;
}

}  // namespace grasp
