#pragma once
// The object's silhouette in one model-building image (thesis §5.2.3):
// Sobel filter, threshold, boundary following (§7.6.2.1, boundary.hpp), and
// the fill of the OUTER boundary — one mask per view, the input of the visual
// hull (visual_hull.hpp).
//
// Steps (ComputeSilhouette):
//  1. grey = the luminance of R, G, B (cv::COLOR_RGB2GRAY). Grey, not colour:
//     the scene is built for luminance contrast (a light object, albedo ≈ 0.7,
//     on black cloth, 0.03, under a ring light at the camera), so the colour
//     channels add no edge the grey image lacks, and a per-channel Sobel would
//     triple the cost and add three channels' noise to the maximum.
//  2. optional Gaussian blur (blur_sigma_px, ours), then the 3 × 3 Sobel
//     gradients; edge strength = |G_x| + |G_y|.
//  3. threshold: T = max(min_edge, edge_fraction · the strongest edge) (ours:
//     the thesis gives no value). Relative to the strongest edge — the object
//     against the cloth — so that a dimmer light or a lower exposure does not
//     lose the object; the floor keeps noise out of an empty scene. The
//     playfield's black bumps (0.06 on 0.03) give edges far below T.
//  4. the outer boundary of every 8-connected blob of edge pixels with at least
//     min_boundary_px boundary pixels (TraceOuterBoundaries; holes skipped);
//     each blob's fill is its area.
//  5. the largest filled blob is the object. Several blobs: when the second
//     largest fills ≥ several_blobs_ratio of the largest, the status is
//     kSeveralBlobs (the mask is still the largest); smaller ones (specks, a
//     bump's rim) are ignored.
//  6. the fill is shrunk by shrink_px (ours, 1): the Sobel band straddles the
//     edge, one pixel of cloth and one of object, so the outer boundary of the
//     band lies one pixel outside the object.
//
// The fill closes every hole: the hex nut's bore is inside its silhouette, as
// the thesis's "filling the interior area of the detected boundary" has it.
//
//   grasp::Silhouette s = grasp::ComputeSilhouette(view.image);
//   if (s.status == grasp::SilhouetteStatus::kOk) use(s.mask);   // CV_8UC1, 255 = object
#include <opencv2/core.hpp>
#include <string>

#include "grasp/carving/boundary.hpp"
#include "grasp/core/options.hpp"
#include "grasp/hardware/image.hpp"

namespace grasp {

struct SilhouetteOptions {
  /// σ of a Gaussian blur before the Sobel filter, 0 = none (ours; the thesis filters the raw image). [px]
  double blur_sigma_px = 0.0;
  /// Edge threshold as a fraction of the strongest |G_x| + |G_y| in the image (ours). []
  double edge_fraction = 0.2;
  /// Floor of the edge threshold (ours): ≈ 12 × the Sobel response to 2-grey-level noise. [grey levels]
  double min_edge = 80.0;
  /// Blobs with fewer boundary pixels are noise (ours). [px]
  int min_boundary_px = 20;
  /// A second blob at least this fraction of the largest's area makes the view kSeveralBlobs (ours). []
  double several_blobs_ratio = 0.2;
  /// Pixels removed from the fill's rim (ours; see step 6 of the overview). [px]
  int shrink_px = 1;
};

/// The YAML group "silhouette" of SilhouetteOptions.
OptionGroup DescribeSilhouetteOptions(SilhouetteOptions& options);
/// Throws InvalidArgumentError naming the field ("silhouette.…") for a value out of range.
void ValidateSilhouetteOptions(const SilhouetteOptions& options);

enum class SilhouetteStatus {
  kOk,             ///< "ok": one object blob
  kNoObject,       ///< "no_object": no blob with min_boundary_px boundary pixels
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
  /// Blobs above min_boundary_px. []
  int blobs = 0;
  /// Diagnostics: the edge strength |G_x| + |G_y| (CV_16UC1), the threshold used, and the thresholded edges (CV_8UC1, 255).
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
