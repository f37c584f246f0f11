#pragma once
// Helpers shared by the render sources (not installed).
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "grasp/render/render_scene.hpp"

namespace grasp::internal {

/// Whether a ring target is drawn on a triangle of unit normal n_M through the point a_M (render_scene.hpp).
inline bool RingTargetFitsFace(const RingTarget& target, const Eigen::Vector3d& a_M, const Eigen::Vector3d& n_M) {
  return n_M.dot(target.normal_M) >= std::cos(kRingTargetMaxNormalAngleRad) &&
         std::abs(n_M.dot(target.centre_M - a_M)) <= kRingTargetMaxPlaneOffsetM;
}

/// Throws InvalidArgumentError "<what>: … expected a colour in [0, 1]" unless every channel is finite and in [0, 1].
void CheckColour(const Rgb& colour, const std::string& what);
/// Throws InvalidArgumentError unless every entry is finite.
void CheckFiniteVector(const Eigen::Vector3d& v, const std::string& what);
/// Throws InvalidArgumentError "<what>: …" unless X is finite and rigid (rotation within 1e-6, last row 0 0 0 1).
void CheckPose(const Eigen::Isometry3d& X, const std::string& what);

}  // namespace grasp::internal
