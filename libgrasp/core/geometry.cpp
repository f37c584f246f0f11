#include "grasp/core/geometry.hpp"

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

double OrthonormalityError(const Eigen::Matrix3d& R) {
  return (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
}

}  // namespace

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  // Willson's solve_RPY_transform (after R. Paul, Robot Manipulators, p. 70).
  const double rz = std::atan2(R(1, 0), R(0, 0));
  const double sg = std::sin(rz), cg = std::cos(rz);
  const double ry = std::atan2(-R(2, 0), R(0, 0) * cg + R(1, 0) * sg);
  const double rx = std::atan2(R(0, 2) * sg - R(1, 2) * cg, R(1, 1) * cg - R(0, 1) * sg);
  return {rx, ry, rz};
}

Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RotationFromRpy(rpy_rad);
  X.translation() = xyz_m;
  return X;
}

bool IsRotation(const Eigen::Matrix3d& R, double tolerance) {
  return R.allFinite() && OrthonormalityError(R) <= tolerance && std::abs(R.determinant() - 1.0) <= tolerance;
}

bool IsRigidTransform(const Eigen::Isometry3d& X, double tolerance) {
  return X.matrix().allFinite() && IsRotation(X.linear(), tolerance) &&
         X.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1);
}

void CheckRotation(const Eigen::Matrix3d& R, const char* what, double tolerance) {
  if (!R.allFinite()) {
    throw InvalidArgumentError(fmt::format("{}: rotation has NaN or Inf entries: expected a finite rotation", what));
  }
  const double orthonormality = OrthonormalityError(R);
  const double det = R.determinant();
  if (orthonormality > tolerance || std::abs(det - 1.0) > tolerance) {
    throw InvalidArgumentError(
        fmt::format("{}: not a proper rotation (max |R Rt - I| = {:.3g}, det R = {:.9g}): expected orthonormal "
                    "with det +1 within {}",
                    what, orthonormality, det, tolerance));
  }
}

void CheckRigidTransform(const Eigen::Isometry3d& X, const char* what, double tolerance) {
  if (!X.matrix().allFinite()) {
    throw InvalidArgumentError(fmt::format("{}: pose has NaN or Inf entries: expected a finite pose", what));
  }
  CheckRotation(X.linear(), what, tolerance);
  if (X.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw InvalidArgumentError(fmt::format("{}: last row of the pose matrix is not (0 0 0 1)", what));
  }
}

}  // namespace grasp
