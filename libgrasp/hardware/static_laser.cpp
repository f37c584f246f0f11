#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"

namespace grasp {

StaticLaser::StaticLaser(const StaticLaserOptions& options) : X_FL_(options.X_FL), on_(options.on) {
  CheckRigidTransform(X_FL_, "StaticLaserOptions.X_FL");
}

namespace {
StaticLaserOptions LaserOptionsFrom(const BackendContext& context) {
  const BackendParams& params = context.params;
  StaticLaserOptions options;
  const bool has_xyz = params.Has("xyz_m");
  const bool has_rpy = params.Has("rpy_rad");
  if (has_xyz != has_rpy) {
    throw InvalidArgumentError(fmt::format("{}: give both xyz_m and rpy_rad (the laser frame in the flange) or neither "
                                           "(eq. 4-4); only {} is given",
                                           params.Source(), has_xyz ? "xyz_m" : "rpy_rad"));
  }
  const Eigen::Vector3d xyz_m = params.Vector3("xyz_m", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy_rad = params.Vector3("rpy_rad", Eigen::Vector3d::Zero());
  if (has_xyz) options.X_FL = PoseFromXyzRpy(xyz_m, rpy_rad);
  options.on = params.Flag("on", options.on);
  return options;
}
}  // namespace

StaticLaser::StaticLaser(const BackendContext& context) : StaticLaser(LaserOptionsFrom(context)) {}

Status StaticLaser::DoSetOn(bool on) {
  on_ = on;
  return Status::Ok();
}

}  // namespace grasp
