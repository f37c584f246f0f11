#pragma once
// Small objects for the workcell tests.
#include <Eigen/Core>

#include "grasp/core/mesh.hpp"

namespace grasp::testing {

/// A closed, outward-oriented box centred at the origin. [m]
inline TriangleMesh BoxMesh(const Eigen::Vector3d& size) { return MakeBoxMesh(Eigen::AlignedBox3d(-0.5 * size, 0.5 * size)); }

}  // namespace grasp::testing
