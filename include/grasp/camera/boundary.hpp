#pragma once
// The 8-neighbour boundary follower of thesis §7.6.2.1, on a binary mask
// (cv::Mat CV_8UC1, nonzero = foreground). Used for the object silhouettes of
// §5.2.3 (silhouette.hpp) and the ring-barcode targets of §7.6.2.
//
// Directions (Table 7-5), image rows growing downwards:
//     1 2 3
//     0 P 4
//     7 6 5
// 0 is the left neighbour, 1 … 7 clockwise. The start P0 is found by
// scanning rows left to right (FindBoundaryStart), so P0's left neighbour is
// background and, for a scan from the image's top-left corner, so are 1, 2, 3.
// From P_i the search starts at direction V_{i−1} + 3 (mod 8; V_{−1} = 4, "as
// if P0 had been entered from the left", so the first search starts at 7) and
// goes counter-clockwise (decreasing direction); the first foreground pixel
// is P_{i+1} and its direction V_i. The trace runs counter-clockwise on the
// screen: down the left side of a blob first.
//
// Stop rules. The thesis's rule 1 — back at P0 with V ∈ {2, 3} — read as
// "the search at P0 starts at 2 or 3", i.e. P0 was re-entered from its right
// neighbour (V_{i+n} + 3 ∈ {2, 3}): the search from there sweeps 3 … 0
// (background) and finds P1 again, so the boundary is closed. A peninsula
// through P0 (Figure 7-10: P0 → P1 → P0, P1 a dead end below P0) re-enters P0
// from below and does not stop. Rule 1 never fires when P0 has no right
// neighbour (the top of a one-pixel spike): there we stop by its general
// form, Jacob's criterion, "the next move from P0 repeats the first move"
// (rule 1 is the special case of it), recorded as kClosedGeneral. Rule 2: the
// search around P0 finds no foreground at all — an isolated pixel. A trace
// longer than 4 · (pixels in the mask) + 8 steps is cut off (kStepLimit);
// with the rules above it cannot happen for a start found by
// FindBoundaryStart, but a caller's arbitrary start is not trusted.
//
// Holes are never entered: started on the outer boundary (a scan from a row
// above the blob), the trace is the blob's outer boundary.
//
//   std::optional<cv::Point> p0 = grasp::FindBoundaryStart(mask);
//   grasp::Boundary outline = grasp::TraceBoundary(mask, *p0);
//   // outline.pixels: P0, P1, …; outline.touches_border
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace grasp {

/// Why a trace ended (see the overview).
enum class BoundaryStop {
  kClosed,         ///< "closed": rule 1, back at P0 entered from its right neighbour (search starts at 2 or 3)
  kClosedGeneral,  ///< "closed_general": back at P0 and the next move would repeat the first one
  kIsolatedPixel,  ///< "isolated_pixel": rule 2, P0 has no foreground 8-neighbour
  kStepLimit,      ///< "step_limit": cut off after 4 · pixels + 8 steps
};
/// "closed", "closed_general", "isolated_pixel", "step_limit".
const char* BoundaryStopName(BoundaryStop stop);

struct Boundary {
  /// P0, P1, … in order (counter-clockwise on the screen); P0 is not repeated at
  /// the end, but a pixel passed twice (a one-pixel bridge or spike) is listed twice. [px]
  std::vector<cv::Point> pixels;
  /// V_i: the direction from pixels[i] to pixels[i + 1] (the last one back to P0), Table 7-5; empty for an isolated
  /// pixel.
  std::vector<int> directions;
  /// Whether a boundary pixel lies in the first or last row or column.
  bool touches_border = false;
  BoundaryStop stop = BoundaryStop::kClosed;
  /// Bounding box of the pixels. [px]
  cv::Rect box;

  /// Whether the trace closed (kClosed, kClosedGeneral or kIsolatedPixel).
  [[nodiscard]] bool Closed() const { return stop != BoundaryStop::kStepLimit; }
};

/// The offset (dx, dy) of direction `v` (mod 8) of Table 7-5.
cv::Point BoundaryDirectionOffset(int v);

/// The first foreground pixel scanning rows from `from` (its row from its column
/// on, then every following row from column 0), or nullopt. Throws
/// InvalidArgumentError for a mask that is not CV_8UC1 or a `from` outside it.
std::optional<cv::Point> FindBoundaryStart(const cv::Mat& mask, cv::Point from = {0, 0});

/// Follows the boundary through `start` (see the overview). `start` must be
/// foreground with a background (or outside) left neighbour, as
/// FindBoundaryStart returns it; otherwise InvalidArgumentError, as for a mask
/// that is not CV_8UC1 or a start outside it.
Boundary TraceBoundary(const cv::Mat& mask, cv::Point start);

/// The outer boundaries of every 8-connected foreground blob with at least
/// `min_pixels` boundary pixels, in scan order of their P0 (the blobs' holes and
/// anything inside them are skipped). Throws as TraceBoundary.
std::vector<Boundary> TraceOuterBoundaries(const cv::Mat& mask, int min_pixels = 1);

/// The pixels on or inside a closed boundary (the fill of §5.2.3) as a CV_8UC1
/// mask of `size` (255 inside): everything the outside cannot reach through
/// 4-connected pixels off the boundary. Throws InvalidArgumentError for an
/// empty boundary or a pixel outside `size`.
cv::Mat FillBoundary(const Boundary& boundary, cv::Size size);

}  // namespace grasp
