#pragma once
// Finding and reading the ring-barcode targets in a pose image (thesis
// §7.6.1–7.6.2, Tables 7-2 … 7-5, Figures 7-7 … 7-15, eq. 7-10).
//
// 1. Segmentation (§7.6.1): the BGR image to HSV (H in degrees [0, 360), S in
//    [0, 1], V in [0, 255]); a pixel is a target pixel when it lies in any of
//    the threshold sets — Table 7-2's "front" set (H > 280° or H < 15°,
//    0.4 < S < 0.87, 100 < V ≤ 255) or Table 7-3's "side" set (H > 280° or
//    H < 5°, 0.25 < S < 0.7, 25 < V ≤ 120). The hue test wraps at 360°.
// 2. Morphology (Table 7-4): an open, then a close, with a square element
//    (the thesis prints the element as a picture the text does not carry;
//    ours is 3 × 3, settable).
// 3. Boundary following (§7.6.2.1): the outer boundary of every blob, by
//    the tracer carving uses (grasp/camera/boundary.hpp), both stop rules.
// 4. Filters (§7.6.2.2): boundary length in [170, 280] px and the larger of
//    the box's width and height ≥ 20 px. Those are the thesis's numbers for
//    its camera; ScaledTargetFilter scales them for another one.
// 5. Reading (§7.6.2.3): from the target's centre, each ring is sampled in
//    the four directions X+, X−, Y+, Y− (ring 0 once, at the centre); a
//    sample along X votes with weight = the box's width, along Y with its
//    height, so the better-resolved axis of a tilted target wins; a ring is
//    painted when its painted votes outweigh the unpainted ones (a tie reads
//    unpainted). The id is (7-10); an outer ring read as unpainted rejects the
//    blob. Ours where the thesis is silent: the centre is the centroid of the
//    filled outer boundary; ring i is sampled at its mid radius (i + ½)/rings
//    of the target's extent measured along that ray, from the centroid to the
//    edge of the fill, not of half the box (a target rotated in the image is
//    not spanned by its box along the X and Y rays).
//
// Every blob the tracer finds is either a DetectedTarget or a RejectedBlob
// with its reason: nothing is dropped silently.
//
//   cv::Mat bgr = cv::imread("pose.png");
//   grasp::TargetDetection found = grasp::DetectTargets(bgr);
//   for (const grasp::DetectedTarget& t : found.targets) { … t.id, t.centroid_px … }
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "grasp/core/options.hpp"

namespace grasp {

/// One HSV threshold set (Tables 7-2, 7-3): H > hue_above_deg or H < hue_below_deg (the wrap at 360°),
/// s_min < S < s_max, v_min < V ≤ v_max.
struct HsvThresholds {
  double hue_above_deg = 280.0;  ///< [deg]
  double hue_below_deg = 15.0;   ///< [deg]
  double s_min = 0.4;            ///< []
  double s_max = 0.87;           ///< []
  double v_min = 100.0;          ///< [0, 255]
  double v_max = 255.0;          ///< [0, 255]
};
/// Table 7-2, the front set.
HsvThresholds FrontTargetThresholds();
/// Table 7-3, the side set.
HsvThresholds SideTargetThresholds();

struct TargetDetectionOptions {
  /// The threshold sets; a pixel in any of them is a target pixel (§7.6.1: front and side).
  std::vector<HsvThresholds> thresholds{FrontTargetThresholds(), SideTargetThresholds()};
  /// Side of the square structuring element of the open and the close (Table 7-4); 1 = no morphology. [px]
  int morphology_size_px = 3;
  /// §7.6.2.2: boundary length limits. [px]
  double min_boundary_px = 170.0;
  double max_boundary_px = 280.0;
  /// §7.6.2.2: the larger of the blob's width and height must be at least this. [px]
  double min_extent_px = 20.0;
  /// Rings per target (§7.6.2.3: 5). [count]
  int rings = 5;
};

/// Throws InvalidArgumentError naming the field unless every threshold is finite and ordered (hue limits in
/// [0, 360], 0 ≤ s_min < s_max ≤ 1, 0 ≤ v_min < v_max ≤ 255), morphology_size_px is odd and in [1, 31],
/// 0 < min_boundary_px < max_boundary_px, min_extent_px ≥ 0 and 1 ≤ rings ≤ kMaxTargetRings.
void ValidateTargetDetectionOptions(const TargetDetectionOptions& options);
/// The "targets" option group (grasp/core/options.hpp).
OptionGroup DescribeTargetDetectionOptions(TargetDetectionOptions& options);

/// The reference diameter the §7.6.2.2 limits are scaled from: 280 / π, the frontal diameter whose circumference is
/// the thesis's upper limit. (The tracer counts boundary pixels, about 2.8 · d face-on and 2 · d edge-on, not π · d:
/// with this reference a face-on target's count sits at 0.89 of the scaled upper limit and the scaled lower limit
/// stays below the count of a target tilted 75°, so the lower limit no longer marks a tilt; the reading does,
/// docs/evaluation-detection.md.) [px]
inline constexpr double kThesisTargetDiameterPx = 89.1;
/// `options` with the §7.6.2.2 limits (boundary lengths and extent) scaled by
/// k = frontal_diameter_px / kThesisTargetDiameterPx, for a camera that sees a target face-on frontal_diameter_px
/// across (2 R f / (d · pixel size)).
/// The morphology element scales too: its side becomes the largest odd integer ≤ k · morphology_size_px (at least 1),
/// since an open erases ring segments narrower than the element (our 68 px targets: 3 × 3 → 1, no morphology;
/// docs/evaluation-detection.md). Throws InvalidArgumentError unless frontal_diameter_px is finite and > 0.
TargetDetectionOptions ScaledTargetFilter(const TargetDetectionOptions& options, double frontal_diameter_px);

/// A target found and read.
struct DetectedTarget {
  int id = 0;
  /// Centroid of the blob's filled outer boundary (the ellipse's area centroid). [px]
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Zero();
  /// Bounding box of the outer boundary (width, height: the §7.6.2.3 weights). [px]
  cv::Rect box;
  /// Number of boundary pixels (§7.6.2.2's length). [px]
  int boundary_px = 0;
  /// Per ring: the painted weight minus the unpainted weight over the total, in [−1, 1]; ring 0 first. []
  std::vector<double> ring_margin;
};

/// Why a blob is not a target.
enum class BlobRejection {
  kBoundaryTooShort,    ///< "boundary_too_short": under min_boundary_px
  kBoundaryTooLong,     ///< "boundary_too_long": over max_boundary_px
  kTooSmall,            ///< "too_small": width and height under min_extent_px
  kTouchesBorder,       ///< "touches_border": cut by the image border, its rings cannot be read
  kOpenBoundary,        ///< "open_boundary": the trace did not close (BoundaryStop::kStepLimit)
  kOuterRingUnpainted,  ///< "outer_ring_unpainted": the outer ring read as background
  kDuplicateId,         ///< "duplicate_id": another blob read the same id (every blob with it is rejected)
};
/// "boundary_too_short", …
const char* BlobRejectionName(BlobRejection reason);

struct RejectedBlob {
  cv::Rect box;                  ///< [px]
  int boundary_px = 0;           ///< [px]
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Zero();  ///< [px]
  BlobRejection reason = BlobRejection::kBoundaryTooShort;
  int id = -1;                   ///< the id read, when it was read (kOuterRingUnpainted, kDuplicateId), else −1
};

struct TargetDetection {
  /// The targets, in scan order of their boundary start (top to bottom, left to right).
  std::vector<DetectedTarget> targets;
  /// Every other blob, with its reason.
  std::vector<RejectedBlob> rejected;
  /// The target pixels after the open-close (CV_8UC1, 255 = target), for pictures like Figures 7-7, 7-8.
  cv::Mat mask;
};

/// Steps 1–2: the target mask of a BGR (CV_8UC3) image, 255 = target. Throws InvalidArgumentError for an empty or
/// non-CV_8UC3 image or invalid options.
cv::Mat SegmentTargets(const cv::Mat& bgr, const TargetDetectionOptions& options = {});

/// Steps 1–5 on a BGR (CV_8UC3) image. Throws as SegmentTargets.
TargetDetection DetectTargets(const cv::Mat& bgr, const TargetDetectionOptions& options = {});

}  // namespace grasp
