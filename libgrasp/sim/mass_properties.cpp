#include "grasp/sim/mass_properties.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {

MassProperties ComputeMassProperties(const std::vector<TriangleMesh>& pieces_O, double mass_kg) {
  if (pieces_O.empty()) {
    throw InvalidArgumentError("ComputeMassProperties: no pieces; need at least one closed mesh");
  }
  if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) {
    throw InvalidArgumentError(fmt::format("ComputeMassProperties: mass_kg = {}; must be positive and finite", mass_kg));
  }
  double volume = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();  // ∫ p pᵀ dV about the origin of o
  for (std::size_t k = 0; k < pieces_O.size(); ++k) {
    const TriangleMesh& piece = pieces_O[k];
    CheckMesh(piece, fmt::format("collision piece {}", k));
    for (const auto& tri : piece.triangles) {
      const Eigen::Vector3d a = piece.vertices.col(tri[0]);
      const Eigen::Vector3d b = piece.vertices.col(tri[1]);
      const Eigen::Vector3d c = piece.vertices.col(tri[2]);
      const double det = a.dot(b.cross(c));
      const Eigen::Vector3d s = a + b + c;
      volume += det / 6.0;
      first_moment += det / 24.0 * s;  // (det/6) · centroid s/4
      second_moment += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
  }
  if (!(volume > 0.0)) {
    throw InvalidArgumentError(
        fmt::format("ComputeMassProperties: total volume {} m^3; pieces must be closed and oriented outward", volume));
  }
  MassProperties out;
  out.mass_kg = mass_kg;
  out.volume_m3 = volume;
  out.p_OCm = first_moment / volume;
  const double density = mass_kg / volume;
  const Eigen::Matrix3d C = density * (second_moment - volume * out.p_OCm * out.p_OCm.transpose());
  out.I_Cm_O = C.trace() * Eigen::Matrix3d::Identity() - C;
  return out;
}

}  // namespace grasp
