#pragma once
// The object's silhouette in one model-building image (thesis §5.2.3):
// Sobel filter, threshold, boundary following (§7.6.2.1, grasp/camera/boundary.hpp), and
// the fill of the OUTER boundary — one mask per view, the input of the visual
// hull (visual_hull.hpp).
//
// Steps (ComputeSilhouette):
//  1. grey = the luminance of R, G, B (cv::COLOR_RGB2GRAY). Grey, not colour:
//     the scene is built for luminance contrast (a light object, albedo ≈ 0.7,
//     on black cloth, 0.03, under a ring light at the camera), so the colour
//     channels add no edge the grey image lacks, and a per-channel Sobel would
//     triple the cost and add three channels' noise to the maximum.
//  2. a Gaussian blur (blur_sigma_px, ours: 1 px), then the 3 × 3 Sobel
//     gradients; edge strength = |G_x| + |G_y|.
//  3. threshold: T = max(min_edge, edge_fraction · the strongest edge) (ours:
//     the thesis gives no value). Relative to the strongest edge — the object
//     against the cloth — so that a dimmer light or a lower exposure does not
//     lose the object; the floor keeps noise out of an empty scene. The
//     playfield's black bumps (0.06 on 0.03) give edges far below T.
//     A 3 × 3 closing (close_px, ours) bridges one-pixel gaps in the rim.
//  4. the outer boundary of every 8-connected blob of edge pixels with at least
//     min_boundary_px boundary pixels (TraceOuterBoundaries; holes skipped);
//     each blob's fill is its area; blobs under min_area_px are dropped.
//  5. the largest filled blob is the object. Several blobs: when the second
//     largest fills ≥ several_blobs_ratio of the largest, the status is
//     kSeveralBlobs (the mask is still the largest); smaller ones (specks, a
//     bump's rim) are ignored.
//  6. the fill is shrunk by shrink_px (ours, 2): the Sobel band straddles the
//     edge, half on the cloth, so the outer boundary of the band lies outside
//     the object — one pixel for the raw 3 × 3 Sobel, two after the 1 px blur
//     (measured: the shrunk mask's area is within 2 % of the true one).
//
// The fill closes every hole: the hex nut's bore is inside its silhouette, as
// the thesis's "filling the interior area of the detected boundary" has it.
//
//   grasp::Silhouette s = grasp::ComputeSilhouette(view.image);
//   if (s.status == grasp::SilhouetteStatus::kOk) use(s.mask);   // CV_8UC1, 255 = object
#include <opencv2/core.hpp>
#include <string>

#include "grasp/camera/boundary.hpp"
#include "grasp/core/options.hpp"
#include "grasp/hardware/image.hpp"

namespace grasp {

struct SilhouetteOptions {
  /// σ of a Gaussian blur before the Sobel filter, 0 = none (ours; the thesis filters the raw image): it cuts the
  /// Sobel response to pixel noise ≈ 3.5 times, which lets the threshold come down to the dim faces. [px]
  double blur_sigma_px = 1.0;
  /// Edge threshold as a fraction of the strongest |G_x| + |G_y| in the image (ours; measured on the rendered
  /// thesis objects, docs/carving-silhouette.md). []
  double edge_fraction = 0.05;
  /// Floor of the edge threshold (ours): ≈ 4 × the mean response to 2-grey-level noise after the 1 px blur, above the
  /// playfield bumps' rims under the default ring light. [grey levels]
  double min_edge = 12.0;
  /// Iterations of a 3 × 3 morphological closing of the thresholded edges, bridging gaps in the rim where a face
  /// seen at a grazing angle is dim against the cloth (ours; 0 = the thesis's plain threshold). [px]
  int close_px = 1;
  /// Blobs with fewer boundary pixels are noise (ours). [px]
  int min_boundary_px = 20;
  /// Blobs whose fill is smaller are noise (ours: a thesis object 0.3 m away fills ≥ 2000 px; noise specks joined by
  /// the closing fill tens). [px]
  int min_area_px = 200;
  /// A second blob at least this fraction of the largest's area makes the view kSeveralBlobs (ours). []
  double several_blobs_ratio = 0.2;
  /// Pixels removed from the fill's rim (ours; see step 6 of the overview: 2 with the 1 px blur). [px]
  int shrink_px = 2;
};

/// The YAML group "silhouette" of SilhouetteOptions.
OptionGroup DescribeSilhouetteOptions(SilhouetteOptions& options);
/// Throws InvalidArgumentError naming the field ("silhouette.…") for a value out of range.
void ValidateSilhouetteOptions(const SilhouetteOptions& options);

enum class SilhouetteStatus {
  kOk,             ///< "ok": one object blob
  kNoObject,       ///< "no_object": no blob with min_boundary_px boundary pixels and min_area_px
  kTouchesBorder,  ///< "touches_border": the object's boundary reaches the image border (it may be cut off)
  kSeveralBlobs,   ///< "several_blobs": a second blob of ≥ several_blobs_ratio of the largest's area
};
const char* SilhouetteStatusName(SilhouetteStatus status);

struct Silhouette {
  SilhouetteStatus status = SilhouetteStatus::kNoObject;
  /// One line: why the status (areas, the border touched).
  std::string reason;
  /// CV_8UC1, the image's size, 255 on the object; empty for kNoObject.
  cv::Mat mask;
  /// The outer boundary of the object's edge blob (before shrink_px).
  Boundary boundary;
  /// Pixels of `mask`. [px]
  double area_px = 0.0;
  /// Blobs above min_boundary_px and min_area_px. []
  int blobs = 0;
  /// Diagnostics: the edge strength |G_x| + |G_y| (CV_16UC1), the threshold used, and the thresholded edges (CV_8UC1,
  /// 255).
  cv::Mat edges;
  double edge_threshold = 0.0;
  cv::Mat thresholded;
};

/// Steps 1–6 of the overview. Throws InvalidArgumentError for an empty image, a
/// channel count other than 1 or 3, data of the wrong size, or bad options.
Silhouette ComputeSilhouette(const Image& image, const SilhouetteOptions& options = {});
/// The same on a grey CV_8UC1 image.
Silhouette ComputeSilhouetteFromGrey(const cv::Mat& grey, const SilhouetteOptions& options = {});

}  // namespace grasp
