#pragma once
// Meshes the grasp::sim tests build by hand.
#include <Eigen/Core>

#include "grasp/core/mesh.hpp"

namespace grasp::test {

/// The closed box [lo, hi], 12 triangles, outward (counter-clockwise seen from outside).
inline TriangleMesh Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { return MakeBoxMesh(Eigen::AlignedBox3d(lo, hi)); }

}  // namespace grasp::test
