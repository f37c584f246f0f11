#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"

namespace grasp {

StaticLaser::StaticLaser(const StaticLaserOptions& options) : X_FL_(options.X_FL), on_(options.on) {
  CheckRigidTransform(X_FL_, "StaticLaserOptions.X_FL");
}

namespace {
StaticLaserOptions LaserOptionsFrom(const BackendContext& context) {
  StaticLaserOptions options;
  options.X_FL = LaserPoseFromParams(context.params, LaserInFlange(context.model.mounts));
  options.on = context.params.Flag("on", options.on);
  return options;
}
}  // namespace

Eigen::Isometry3d LaserPoseFromParams(const BackendParams& params, const Eigen::Isometry3d& default_X_FL) {
  const bool has_xyz = params.Has("xyz_m");
  const bool has_rpy = params.Has("rpy_rad");
  if (has_xyz != has_rpy) {
    throw InvalidArgumentError(
        fmt::format("{}: give both xyz_m and rpy_rad (the laser frame in the flange) or neither "
                    "(eq. 4-4); only {} is given",
                    params.Source(), has_xyz ? "xyz_m" : "rpy_rad"));
  }
  if (!has_xyz) return default_X_FL;
  return PoseFromXyzRpy(params.Vector3("xyz_m", Eigen::Vector3d::Zero()),
                        params.Vector3("rpy_rad", Eigen::Vector3d::Zero()));
}

StaticLaser::StaticLaser(const BackendContext& context) : StaticLaser(LaserOptionsFrom(context)) {}

Status StaticLaser::DoSetOn(bool on) {
  on_ = on;
  return Status::Ok();
}

}  // namespace grasp
