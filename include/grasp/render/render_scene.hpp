#pragma once
// The static description of what the simulated workcell's camera sees
// (thesis §3.1, §5.2.3, §4.3.3, §7.6.2.3, Appendix B): the table top under
// its black cloth, object meshes with red ring-barcode targets, the
// playfield's spherical bumps and the dot-grid calibration card. A
// RenderScene is plain data; grasp::Renderer (grasp/render/renderer.hpp)
// validates it and turns it into a ray-tracing acceleration structure.
//
// Frames: W world (z up, the table top at z_w = 0), M a mesh's own frame, T a
// dot-grid card's target frame (z_T out of the card, towards the viewer, as
// grasp::DetectDotGrid labels it). Units SI: metres, radians. Colours are
// linear RGB reflectances (albedos) in [0, 1].
//
// Ring-barcode targets (§7.6.2.3, eq. 7-10, Figures 7-13, 7-14, Appendix B):
// a disc of `rings` concentric rings of equal width, ring 0 the centre disc;
// ring i is painted when bit i of the id is 1, so id = Σ b_i 2^i (7-10). The
// outermost ring is always painted — the thesis finds a target by following
// its outer boundary — so a valid id has bit rings − 1 set (with 5 rings: 16
// … 31, the thesis's 2^(rings−1) ids). Targets are decals: a ray that hits a
// face of the mesh whose normal is within kRingTargetMaxNormalAngleRad of
// normal_M and whose plane passes within kRingTargetMaxPlaneOffsetM of
// centre_M, at less than outer_radius_m from the centre, sees the ring's
// colour instead of the mesh's albedo.
//
// Labels (Renderer::Labels, Renderer::Hit::label): kLabelNone for no
// surface, kLabelTable for the table, then meshes 1 … M in order, spheres
// M + 1 … M + S, cards M + S + 1 … (MeshLabel, SphereLabel, CardLabel).
//
//   grasp::RenderScene scene;                       // the black-cloth table
//   scene.meshes.push_back({.name = "block", .mesh_M = block.mesh, .X_WM = X_WO});
//   scene.meshes[0].targets.push_back({.centre_M = {0, 0, 0.04}, .normal_M = {0, 0, 1}, .id = 21});
//   grasp::ValidateRenderScene(scene);              // the Renderer does this too
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "grasp/camera/dot_grid.hpp"
#include "grasp/core/mesh.hpp"

namespace grasp {

/// Linear RGB: each in [0, 1] for reflectances; light intensities may exceed 1.
using Rgb = Eigen::Vector3d;

/// A ring target applies to a face whose normal is within this angle of its normal_M. [rad]
inline constexpr double kRingTargetMaxNormalAngleRad = 10.0 * std::numbers::pi / 180.0;
/// … and whose plane passes within this distance of its centre_M. [m]
inline constexpr double kRingTargetMaxPlaneOffsetM = 0.5e-3;
/// Most rings a target may have (ids are int). [count]
inline constexpr int kRingTargetMaxRings = 16;

/// A circular ring-barcode target (§7.6.2.3, eq. 7-10, Appendix B) drawn on a flat face of a mesh.
struct RingTarget {
  /// Centre of the target on the face, mesh frame M. [m]
  Eigen::Vector3d centre_M = Eigen::Vector3d::Zero();
  /// Outward unit normal of the face, mesh frame M. []
  Eigen::Vector3d normal_M = Eigen::Vector3d::UnitZ();
  /// Radius of the outermost ring's outer edge; each ring is outer_radius_m / rings wide. [m]
  double outer_radius_m = 0.006;
  /// Number of concentric rings, ring 0 the centre disc (§7.6.2.3: 5). [count]
  int rings = 5;
  /// Barcode id (7-10): ring i is painted when bit i is 1; bit rings − 1 must be 1 (Figure 7-13: 16, 17, 20, 21). []
  int id = 31;
  /// Colour of the painted rings, linear RGB reflectance (red, the hue of Table 7-2). []
  Rgb colour{0.85, 0.08, 0.06};
};

/// Throws InvalidArgumentError naming `what` and the field unless the centre and normal are finite, the normal is a
/// unit vector (within 1e-6), 0 < outer_radius_m < 1 m, 1 ≤ rings ≤ kRingTargetMaxRings, the id has bit rings − 1
/// set and is below 2^rings, and the colour is in [0, 1].
void ValidateRingTarget(const RingTarget& target, const std::string& what = "RingTarget");

/// Whether ring `ring` (0 = centre disc) of the target is painted: bit `ring` of its id (7-10).
[[nodiscard]] inline bool RingIsPainted(const RingTarget& target, int ring) { return ((target.id >> ring) & 1) != 0; }

/// An object: a triangle mesh at a pose, uniformly coloured, with optional ring targets.
struct RenderMesh {
  /// For messages. []
  std::string name;
  /// Surface in the mesh's own frame M, triangles counter-clockwise seen from outside (grasp/core/mesh.hpp). [m]
  TriangleMesh mesh_M;
  /// Pose of the mesh frame M in the world W (Renderer::SetMeshPose changes it cheaply). [m]
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  /// Lambertian reflectance, linear RGB in [0, 1] (a grey plastic block by default). []
  Rgb albedo{0.7, 0.7, 0.65};
  /// Ring-barcode decals on the mesh's flat faces (§7.6.2.3, Appendix B).
  std::vector<RingTarget> targets;
};

/// A sphere fixed in the world: the playfield's bumps (§3.1, Figure 3-2), intersected exactly.
struct RenderSphere {
  /// For messages. []
  std::string name;
  /// Centre in the world (the bumps are sunk into the table: centre below z_w = 0 is fine). [m]
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  /// Radius, > 0. [m]
  double radius_m = 0.015;
  /// Lambertian reflectance, linear RGB in [0, 1]. []
  Rgb albedo{0.5, 0.5, 0.5};
};

/// The thesis's dot-grid calibration target (§4.3.3, Figure 4-8) as a scene object: a zero-thickness card in the
/// plane z_T = 0 whose red dots sit at p_T = (origin_x + c·spacing, origin_y + r·spacing, 0) exactly as
/// grasp::DetectDotGrid labels them (grasp/camera/dot_grid.hpp). The dots are on the +z_T side only; seen from behind
/// the card is plain card_albedo. The card may lie on the table (X_WT at z_w = 0): it wins over the coplanar table.
struct DotGridCard {
  /// For messages. []
  std::string name = "dot_grid";
  /// Pose of the target frame T in the world, z_T out of the printed side. [m]
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  /// rows, cols, spacing_m, dot_diameter_m, origin_x_m, origin_y_m are used; the detector thresholds are not.
  DotGridOptions grid;
  /// Card border beyond the outermost dot centres, ≥ 0. [m]
  double margin_m = 0.015;
  /// Reflectance of the card, linear RGB in [0, 1]. []
  Rgb card_albedo{0.8, 0.8, 0.8};
  /// Reflectance of the dots, linear RGB in [0, 1] (red). []
  Rgb dot_albedo{0.8, 0.05, 0.05};
};

struct RenderScene {
  /// Whether there is a table top: the rectangle table_min_xy_m … table_max_xy_m of the plane z_w = 0, two-sided.
  bool table = true;
  /// Corner of the table top with the smallest x_w, y_w (covers the drop region around (−0.545, 0), §8.5). [m]
  Eigen::Vector2d table_min_xy_m{-1.2, -0.7};
  /// Corner of the table top with the largest x_w, y_w. [m]
  Eigen::Vector2d table_max_xy_m{0.2, 0.7};
  /// Black non-reflective cloth on the table (§5.2.3), linear RGB reflectance. []
  Rgb table_albedo{0.03, 0.03, 0.03};
  /// Radiance of rays that hit nothing, linear RGB (0 = black). []
  Rgb background{0.0, 0.0, 0.0};
  std::vector<RenderMesh> meshes;
  std::vector<RenderSphere> spheres;
  std::vector<DotGridCard> cards;
};

/// Throws InvalidArgumentError naming the field (e.g. "scene.meshes[0] 'block'.targets[2].id") for a non-finite or
/// non-rigid pose, a colour outside [0, 1], a mesh with bad indices or non-finite vertices, targets on an empty mesh
/// or on no face of their mesh, a bad target (ValidateRingTarget), a sphere radius ≤ 0, a card whose grid is empty,
/// whose spacing or dot diameter is not positive or whose dots overlap, or an empty table rectangle.
void ValidateRenderScene(const RenderScene& scene);

/// What no surface is labelled (a ray into the background).
inline constexpr std::int32_t kLabelNone = -1;
/// The table top's label.
inline constexpr std::int32_t kLabelTable = 0;
/// The label of scene.meshes[index]: 1 + index.
[[nodiscard]] inline std::int32_t MeshLabel(std::size_t index) { return static_cast<std::int32_t>(1 + index); }
/// The label of scene.spheres[index]: 1 + M + index.
[[nodiscard]] inline std::int32_t SphereLabel(const RenderScene& scene, std::size_t index) {
  return static_cast<std::int32_t>(1 + scene.meshes.size() + index);
}
/// The label of scene.cards[index]: 1 + M + S + index.
[[nodiscard]] inline std::int32_t CardLabel(const RenderScene& scene, std::size_t index) {
  return static_cast<std::int32_t>(1 + scene.meshes.size() + scene.spheres.size() + index);
}

}  // namespace grasp
