#pragma once
// The static scene of the simulated workcell: the table top at z_w = 0 and
// the playfield (thesis §3.1, Figure 3-2), shared by the physics
// (grasp/sim/physics.hpp) and the renderer, so both see the same bumps.
//
// Playfield: a square grid of spherical bumps sunk into the table, each
// protruding a different height drawn once from a fixed layout seed, with
// jitter of position (see PlayfieldOptions and docs/sim.md). The flat-table
// variant has no bumps.
//
//   const std::vector<grasp::PlayfieldBump> bumps = grasp::MakePlayfieldBumps({});
//
// The planner sees the same bumps as a SupportSurface (grasp/planner/planner_options.hpp,
// built by the workcell), whose SupportHeightAt gives the surface's height.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace grasp {

enum class SimSurface { kPlayfield, kFlatTable };

struct PlayfieldOptions {
  /// Centre of the bump grid on the table: under the (8-1, 8-2) region. [m]
  Eigen::Vector2d centre_W{-0.545, 0.0};
  /// Extent of the grid along x_w, y_w (covers the drop region + bounce). [m]
  Eigen::Vector2d size_m{0.32, 0.44};
  /// Grid pitch. [m]
  double bump_pitch_m = 0.040;
  /// Radius of the spherical bumps. [m]
  double bump_radius_m = 0.015;
  /// Protrusion above the table, uniform in [min, max] per bump. 6–16 mm:
  /// most blocks rest tilted (> 5°), and the 25 mm thin L- and T-blocks still
  /// stand far enough above the bumps for the jaw plates (docs/sim.md). [m]
  double bump_height_min_m = 0.006;
  double bump_height_max_m = 0.016;
  /// Uniform jitter of each bump's x and y, ±. [m]
  double bump_jitter_m = 0.005;
  /// Seed of the fixed bump layout (heights, jitter).
  std::uint64_t layout_seed = 31;
};

/// One spherical bump of the playfield, in w. Its top is at centre_W.z() + radius_m.
struct PlayfieldBump {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  ///< [m]
  double radius_m = 0.0;                               ///< [m]
};

/// Valid playfields (ValidatePlayfieldOptions; docs/sim.md, "Valid ranges"):
/// centre within ±kMaxPlayfieldCentreM, size in (0, kMaxPlayfieldSizeM] per
/// axis (the table is 4 × 4 m), at most kMaxPlayfieldBumps bumps (the pitch
/// bounds the count), 0 < radius <= pitch / 2 (neighbours on the grid do not
/// overlap), 0 < height_min <= height_max <= 2 × radius (a bump is at most a
/// whole sphere on the table), 0 <= jitter <= pitch / 2.
inline constexpr double kMaxPlayfieldCentreM = 2.0;
inline constexpr double kMaxPlayfieldSizeM = 4.0;
inline constexpr int kMaxPlayfieldBumps = 10000;

/// Throws InvalidArgumentError naming the field (playfield.…), its value and
/// its range for bad options; NaN and ±Inf are refused.
void ValidatePlayfieldOptions(const PlayfieldOptions& options);

/// The bumps of a playfield: deterministic for PlayfieldOptions::layout_seed.
/// Validates the options first.
std::vector<PlayfieldBump> MakePlayfieldBumps(const PlayfieldOptions& options);

}  // namespace grasp
