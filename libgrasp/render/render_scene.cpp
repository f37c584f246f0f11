#include "grasp/render/render_scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"
#include "render_internal.hpp"

namespace grasp {
namespace internal {

void CheckColour(const Rgb& colour, const std::string& what) {
  for (int c = 0; c < 3; ++c) {
    if (!(colour[c] >= 0.0 && colour[c] <= 1.0)) {  // also rejects NaN
      throw InvalidArgumentError(
          fmt::format("{} = ({}, {}, {}): expected each channel in [0, 1]", what, colour.x(), colour.y(), colour.z()));
    }
  }
}

void CheckFiniteVector(const Eigen::Vector3d& v, const std::string& what) {
  if (!v.allFinite()) {
    throw InvalidArgumentError(fmt::format("{} = ({}, {}, {}): expected finite values", what, v.x(), v.y(), v.z()));
  }
}

void CheckPose(const Eigen::Isometry3d& X, const std::string& what) { CheckRigidTransform(X, what.c_str()); }

}  // namespace internal

namespace {

using internal::CheckColour;
using internal::CheckFiniteVector;
using internal::CheckPose;

void CheckPositiveFinite(double value, const std::string& what, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected a finite value > 0 {}", what, value, unit));
  }
}

void ValidateMesh(const RenderMesh& mesh, const std::string& what) {
  CheckPose(mesh.X_WM, what + ".X_WM");
  CheckColour(mesh.albedo, what + ".albedo");
  const TriangleMesh& m = mesh.mesh_M;
  for (Eigen::Index v = 0; v < m.vertices.cols(); ++v) {
    if (!m.vertices.col(v).allFinite()) {
      throw InvalidArgumentError(fmt::format("{}.mesh_M: vertex {} = ({}, {}, {}): expected finite coordinates", what,
                                             v, m.vertices(0, v), m.vertices(1, v), m.vertices(2, v)));
    }
  }
  CheckMesh(m, what + ".mesh_M");  // indices in range
  if (m.empty() && !mesh.targets.empty()) {
    throw InvalidArgumentError(fmt::format("{}: {} ring targets on an empty mesh: expected triangles to draw them on",
                                           what, mesh.targets.size()));
  }
  for (std::size_t j = 0; j < mesh.targets.size(); ++j) {
    const RingTarget& target = mesh.targets[j];
    const std::string where = fmt::format("{}.targets[{}]", what, j);
    ValidateRingTarget(target, where);
    bool on_a_face = false;
    for (std::size_t t = 0; t < m.num_triangles() && !on_a_face; ++t) {
      const Eigen::Vector3d n = TriangleNormal(m, t);
      on_a_face = internal::RingTargetFitsFace(target, m.vertices.col(m.triangles[t][0]), n);
    }
    if (!on_a_face) {
      throw InvalidArgumentError(fmt::format(
          "{}: centre_M ({}, {}, {}) with normal_M ({}, {}, {}) lies on no face of the mesh: expected a face within "
          "{} mm of the centre whose normal is within {}° of normal_M",
          where, target.centre_M.x(), target.centre_M.y(), target.centre_M.z(), target.normal_M.x(),
          target.normal_M.y(), target.normal_M.z(), kRingTargetMaxPlaneOffsetM * 1e3,
          kRingTargetMaxNormalAngleRad * 180.0 / std::numbers::pi));
    }
  }
}

void ValidateCard(const DotGridCard& card, const std::string& what) {
  CheckPose(card.X_WT, what + ".X_WT");
  const DotGridOptions& g = card.grid;
  if (g.rows < 1 || g.cols < 1) {
    throw InvalidArgumentError(
        fmt::format("{}.grid: rows = {}, cols = {}: expected at least one row and one column", what, g.rows, g.cols));
  }
  CheckPositiveFinite(g.spacing_m, what + ".grid.spacing_m", "m");
  CheckPositiveFinite(g.dot_diameter_m, what + ".grid.dot_diameter_m", "m");
  if (g.dot_diameter_m >= g.spacing_m && (g.rows > 1 || g.cols > 1)) {
    throw InvalidArgumentError(fmt::format("{}.grid.dot_diameter_m = {}: expected less than spacing_m = {}", what,
                                           g.dot_diameter_m, g.spacing_m));
  }
  if (!std::isfinite(g.origin_x_m) || !std::isfinite(g.origin_y_m)) {
    throw InvalidArgumentError(
        fmt::format("{}.grid origin ({}, {}): expected finite values", what, g.origin_x_m, g.origin_y_m));
  }
  if (!(card.margin_m >= 0.0) || !std::isfinite(card.margin_m)) {
    throw InvalidArgumentError(fmt::format("{}.margin_m = {}: expected a finite value >= 0 m", what, card.margin_m));
  }
  CheckColour(card.card_albedo, what + ".card_albedo");
  CheckColour(card.dot_albedo, what + ".dot_albedo");
}

}  // namespace

void ValidateRingTarget(const RingTarget& target, const std::string& what) {
  CheckFiniteVector(target.centre_M, what + ".centre_M");
  CheckFiniteVector(target.normal_M, what + ".normal_M");
  constexpr double kUnitTolerance = 1e-6;  // a normal typed or computed in double; catches an unnormalised one
  if (std::abs(target.normal_M.norm() - 1.0) > kUnitTolerance) {
    throw InvalidArgumentError(fmt::format("{}.normal_M = ({}, {}, {}) has length {}: expected a unit vector", what,
                                           target.normal_M.x(), target.normal_M.y(), target.normal_M.z(),
                                           target.normal_M.norm()));
  }
  constexpr double kMaxRadiusM = 1.0;  // a target is a sticker; larger is a unit mistake (mm for m)
  if (!(target.outer_radius_m > 0.0 && target.outer_radius_m < kMaxRadiusM)) {
    throw InvalidArgumentError(fmt::format("{}.outer_radius_m = {}: expected a radius in (0, {}) m", what,
                                           target.outer_radius_m, kMaxRadiusM));
  }
  if (target.rings < 1 || target.rings > kRingTargetMaxRings) {
    throw InvalidArgumentError(
        fmt::format("{}.rings = {}: expected 1 to {} rings", what, target.rings, kRingTargetMaxRings));
  }
  const int outer_bit = 1 << (target.rings - 1);
  if (target.id < 0 || target.id >= 2 * outer_bit) {
    throw InvalidArgumentError(fmt::format("{}.id = {}: expected an id in [0, 2^rings) = [0, {}) for rings = {}", what,
                                           target.id, 2 * outer_bit, target.rings));
  }
  if ((target.id & outer_bit) == 0) {
    throw InvalidArgumentError(fmt::format(
        "{}.id = {}: the outermost ring (bit {}, value {}) must be painted so that the target can be found (§7.6.2.3): "
        "expected an id in [{}, {}]",
        what, target.id, target.rings - 1, outer_bit, outer_bit, 2 * outer_bit - 1));
  }
  CheckColour(target.colour, what + ".colour");
}

void ValidateRenderScene(const RenderScene& scene) {
  if (scene.table) {
    if (!scene.table_min_xy_m.allFinite() || !scene.table_max_xy_m.allFinite() ||
        !(scene.table_min_xy_m.x() < scene.table_max_xy_m.x()) ||
        !(scene.table_min_xy_m.y() < scene.table_max_xy_m.y())) {
      throw InvalidArgumentError(fmt::format(
          "scene.table_min_xy_m = ({}, {}), table_max_xy_m = ({}, {}): expected finite corners with min < max",
          scene.table_min_xy_m.x(), scene.table_min_xy_m.y(), scene.table_max_xy_m.x(), scene.table_max_xy_m.y()));
    }
    CheckColour(scene.table_albedo, "scene.table_albedo");
  }
  if (!scene.background.allFinite() || (scene.background.array() < 0.0).any()) {
    throw InvalidArgumentError(fmt::format("scene.background = ({}, {}, {}): expected finite values >= 0",
                                           scene.background.x(), scene.background.y(), scene.background.z()));
  }
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    ValidateMesh(scene.meshes[i], fmt::format("scene.meshes[{}] '{}'", i, scene.meshes[i].name));
  }
  for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
    const RenderSphere& s = scene.spheres[i];
    const std::string what = fmt::format("scene.spheres[{}] '{}'", i, s.name);
    CheckFiniteVector(s.centre_W, what + ".centre_W");
    CheckPositiveFinite(s.radius_m, what + ".radius_m", "m");
    CheckColour(s.albedo, what + ".albedo");
  }
  for (std::size_t i = 0; i < scene.cards.size(); ++i) {
    ValidateCard(scene.cards[i], fmt::format("scene.cards[{}] '{}'", i, scene.cards[i].name));
  }
}

}  // namespace grasp
