#pragma once
// The volume representation of the silhouette model (thesis §5.2.4, after
// [39]): two stacks of square-section beams, one stack along X_w and one
// along Y_w, filling a starting block. Carving (visual_hull.hpp) and the
// laser's cookie cutter (laser_refinement.hpp) only ever shorten beams; the
// model's point cloud is the set of beam end points (§5.2.4: "The point cloud
// of the object is the set of beam endpoints").
//
// Layout. A stack along axis a ∈ {x, y} is a grid of cross-section cells over
// the other horizontal axis u (y for the X stack, x for the Y stack) and z_w:
// cell (i_u, i_z) is the beam whose centre line is u = u0 + i_u·pitch,
// z = z0 + i_z·pitch, running along a over [lo, hi] ⊆ the block's extent on a.
// One interval per beam, as in the thesis: a beam is shortened from its ends
// only, so a beam whose middle leaves the object (a concave object: the L and
// T blocks' notch seen along a beam) keeps that middle. A beam shortened to
// nothing is removed (`exists` false).
//
//   grasp::BeamModel model = grasp::MakeBeamModel(block_W, 0.001);
//   model.along_x.beams[k].hi -= 0.00025;          // b_short, Table 5-1
//   grasp::PointCloud cloud = model.EndPoints();   // the model, in w
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "grasp/core/point_cloud.hpp"

namespace grasp {

/// One beam: the interval [lo, hi] of its axis it still covers. [m]
struct Beam {
  double lo = 0.0;
  double hi = 0.0;
  bool exists = true;

  [[nodiscard]] double Length() const { return exists ? hi - lo : 0.0; }
  void Remove() {
    exists = false;
    hi = lo;
  }
};

/// A stack of parallel beams (see the overview for the layout).
struct BeamStack {
  /// The beams' axis: 0 = X_w, 1 = Y_w.
  int axis = 0;
  /// Centre of cell (0, 0): (u0, z0), u the other horizontal axis. [m]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  /// Side of a beam's square section = distance between neighbouring beams. [m]
  double pitch_m = 0.001;
  int count_u = 0;
  int count_z = 0;
  /// count_u × count_z beams, index i_u + count_u · i_z.
  std::vector<Beam> beams;

  [[nodiscard]] std::size_t Index(int i_u, int i_z) const {
    return static_cast<std::size_t>(i_u) + static_cast<std::size_t>(count_u) * static_cast<std::size_t>(i_z);
  }
  /// (u, z) of the centre line of beam `index`. [m]
  [[nodiscard]] Eigen::Vector2d CellCentre(std::size_t index) const;
  /// The point of beam `index`'s centre line at coordinate `t` along the axis, in w. [m]
  [[nodiscard]] Eigen::Vector3d PointAt(std::size_t index, double t) const;
  /// The beam's two end points in w (lo first). [m]
  [[nodiscard]] Eigen::Vector3d Start(std::size_t index) const { return PointAt(index, beams[index].lo); }
  [[nodiscard]] Eigen::Vector3d End(std::size_t index) const { return PointAt(index, beams[index].hi); }
  /// Beams that still exist.
  [[nodiscard]] std::size_t ExistingCount() const;
  /// Σ length × pitch² over existing beams. [m³]
  [[nodiscard]] double Volume() const;
};

struct BeamModel {
  /// The starting block (§5.2.4: "larger than the expected size of the object"). [m]
  Eigen::AlignedBox3d block_W;
  double pitch_m = 0.001;
  BeamStack along_x;
  BeamStack along_y;

  /// Both end points of every existing beam, X stack first, in w (a beam of
  /// zero length gives its one point twice). [m]
  [[nodiscard]] PointCloud EndPoints() const;
  [[nodiscard]] std::size_t ExistingBeams() const { return along_x.ExistingCount() + along_y.ExistingCount(); }
  /// Points on the surface of the X stack's solid, about one per pitch² of
  /// surface: each beam's two end caps, and its side faces wherever the
  /// neighbouring beam (±u, ±z) does not cover it, sampled every pitch along
  /// the beam. For measuring the model (the end points leave the top and
  /// bottom faces empty), not for planning. [m]
  [[nodiscard]] PointCloud SurfacePoints() const;
  /// Volume of the X stack (the two stacks model the same solid; the X stack is the one reported). [m³]
  [[nodiscard]] double Volume() const { return along_x.Volume(); }
};

/// Fills `block_W` with beams of side `pitch_m`: cell centres at half a pitch
/// inside the block's faces, every beam spanning the block. Throws
/// InvalidArgumentError for a non-finite or empty block, a pitch ≤ 0, or more
/// than kMaxBeamsPerStack beams in a stack (naming the count).
BeamModel MakeBeamModel(const Eigen::AlignedBox3d& block_W, double pitch_m);

/// Upper bound on the beams of one stack (a 0.3 m block at 0.1 mm pitch would need 9·10⁶). []
inline constexpr std::size_t kMaxBeamsPerStack = 4'000'000;

}  // namespace grasp
