#pragma once
// Ring-barcode targets as physical things (thesis §7.6.2.3, eq. 7-10,
// Figures 7-13, 7-14, 7-16, Appendix B): where each target sits on an
// object, how big it is and which rings are painted. The renderer paints
// them (grasp/render/render_scene.hpp), grasp::evaluation finds and reads
// them (grasp/evaluation/target_detection.hpp) and estimates the object's
// pose from them; this header is the one description both use.
//
// A target is a disc of `rings` concentric rings of equal width, ring 0 the
// centre disc; ring i is painted when bit i of the id is 1, so
// id = Σ b_i 2^i (7-10; the thesis prints the sum to 5 but has five rings,
// i = 0 … 4). The outermost ring is always painted — the thesis finds a
// target by following its outer boundary — so a valid id has bit rings − 1
// set: with 5 rings 16 … 31, the thesis's 2^(rings−1) ids (Figure 7-13: 21,
// 20, 17, 16).
//
//   for (const grasp::RingTargetSpec& t : grasp::ThesisBlockTargets()) { … t.centre_O, t.id … }
#include <Eigen/Core>
#include <vector>

namespace grasp {

/// Most rings a target may have (ids are int). [count]
inline constexpr int kMaxTargetRings = 16;

/// One ring-barcode target on a flat face of an object.
struct RingTargetSpec {
  /// Centre of the target on the face, in the object's frame O. [m]
  Eigen::Vector3d centre_O = Eigen::Vector3d::Zero();
  /// Outward unit normal of the face, frame O. []
  Eigen::Vector3d normal_O = Eigen::Vector3d::UnitZ();
  /// Radius of the outermost ring's outer edge; each ring is outer_radius_m / rings wide. [m]
  double outer_radius_m = 0.006;
  /// Number of concentric rings, ring 0 the centre disc (§7.6.2.3: 5). [count]
  int rings = 5;
  /// Barcode id (7-10): ring i is painted when bit i is 1; bit rings − 1 must be 1. []
  int id = 31;
};

/// Whether `id` is a valid id for a target of `rings` rings: 1 ≤ rings ≤ kMaxTargetRings, bit rings − 1 set,
/// id < 2^rings.
[[nodiscard]] bool IsValidRingTargetId(int id, int rings);
/// (7-10): the id whose ring i is painted when painted[i]; painted.size() is the ring count.
[[nodiscard]] int RingTargetId(const std::vector<bool>& painted);
/// Whether ring `ring` (0 = centre disc) of a target with this id is painted: bit `ring` of the id (7-10).
[[nodiscard]] inline bool RingIsPainted(int id, int ring) { return ((id >> ring) & 1) != 0; }

/// The targets of the repeatability block (§8.2: "on the two larger rectangular faces as well as the two end
/// faces"; Appendix B), in the block's frame o of grasp/core/thesis_objects.hpp (origin at the bottom face's centre,
/// x along the 85 mm edge, z up the 40 mm one). Ours: five 12 mm targets on each 85 × 57 mm face (a quincunx; top
/// face ids 16 … 20, bottom 21 … 25) and two on each 57 × 40 mm end face (+x: 26, 27; −x: 28, 29). The 85 × 40 mm
/// faces carry none: the jaws hold them (§8.2).
[[nodiscard]] std::vector<RingTargetSpec> ThesisBlockTargets();
/// The block's centre in its frame o, the origin of the §7.7 object frame: (0, 0, 0.020) m.
[[nodiscard]] Eigen::Vector3d ThesisBlockCentre();

}  // namespace grasp
