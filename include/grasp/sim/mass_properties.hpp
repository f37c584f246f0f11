#pragma once
// Mass properties of a rigid object from its convex collision pieces.
//
// The simulated workcell (ARCHITECTURE.md §6, thesis §3.1 and §8.5) gives
// MuJoCo each object's mass, centre of mass and inertia explicitly instead of
// letting it guess from the geoms, because object files are not to be
// trusted (the bundled YCB files all claim 1e-3 kg·m², far too much). The
// object is taken as a uniform solid: its volume is the union of the convex
// pieces (which must not overlap), and the density is mass / volume.
//
// Each closed, outward-oriented piece is split into tetrahedra (0, a, b, c)
// from the origin; a tetrahedron with det = a · (b × c) has volume det / 6 and
// second moment ∫ p pᵀ dV = det / 120 · (a aᵀ + b bᵀ + c cᵀ + s sᵀ), s = a+b+c.
// The inertia about the centre of mass Cm is I = tr(C) 1 − C with
// C = ρ (∫ p pᵀ dV − V p_OCm p_OCmᵀ).
//
//   const grasp::MassProperties m = grasp::ComputeMassProperties(pieces_O, 0.057);
#include <Eigen/Core>
#include <vector>

#include "grasp/core/mesh.hpp"

namespace grasp {

struct MassProperties {
  double mass_kg = 0.0;                             ///< [kg]
  double volume_m3 = 0.0;                           ///< sum of the pieces' volumes [m³]
  Eigen::Vector3d p_OCm = Eigen::Vector3d::Zero();  ///< centre of mass in the object frame o [m]
  Eigen::Matrix3d I_Cm_O = Eigen::Matrix3d::Zero(); ///< inertia about Cm, axes of o [kg·m²]
};

/// Mass properties of a uniform solid made of the (closed, outward-oriented,
/// non-overlapping) pieces, scaled to `mass_kg`. Throws InvalidArgumentError
/// for no pieces, a mass that is not positive and finite, a piece with bad
/// indices, or a total volume that is not positive.
MassProperties ComputeMassProperties(const std::vector<TriangleMesh>& pieces_O, double mass_kg);

}  // namespace grasp
