#pragma once
// The beam-based visual hull of thesis §5.2.4: the two beam stacks of
// beam_model.hpp, carved by each view's silhouette (silhouette.hpp) through
// the view's calibrated Tsai camera (extrinsics in w).
//
// Starting block (StartingBlock): the overhead silhouette's boundary pixels
// back-projected onto the table plane z_w = 0 and onto z_w =
// max_object_height_m; the x–y box of both footprints (every object point lies
// on a silhouette pixel's ray between those planes) plus block_margin_m, from
// z = 0 to max_object_height_m.
//
// Carving one view (CarveView), for every beam of the X stack, then the Y stack:
//  - kStepped, the thesis's procedure (Figure 5-7): project the beam's end
//    points (the full Tsai projection, distortion included, rounded to the
//    nearest pixel); while an end point's pixel is outside the silhouette,
//    move that end inwards by b_short (Table 5-1: 0.25 mm); a beam whose ends
//    cross is removed. A point outside the image or behind the camera is
//    outside the silhouette.
//  - kExact: the same predicate, evaluated on the straight segment the beam
//    projects to once the distortion is removed. Per view: the distortion map
//    (undistorted → distorted pixel, TsaiCamera::DistortPixel on a 4-pixel grid,
//    interpolated) and a lower bound on the distance to the silhouette (a 3 × 3
//    chamfer transform whose weights never exceed the Euclidean distance), both
//    over the silhouette's box only. Per beam end: walk the segment from that
//    end, jumping by the distance bound (less 1.5 px for pixel rounding) while
//    it is 8 px or more; nearer, follow the pixels the segment crosses
//    (Amanatides–Woo on the rounding grid, along the distorted chord of 8 px of
//    the segment) to the point where it first enters a silhouette pixel,
//    however thin the sliver it crosses; check the predicate 0.001 px past it
//    (perspective-correct: image fraction s ↦ beam fraction
//    t = s·z_A / ((1 − s)·z_B + s·z_A); a bracket wider than b_short/16 on the
//    beam is bisected). The end lands within b_short/16 of the first inside
//    point (docs/carving-silhouette.md measures it); the stepped mode's end is
//    the first inside point of its b_short grid, so the two agree within
//    b_short but where the grid steps over a sliver.
// Both modes shorten from the ends only and stop at the first inside point
// from each end: a beam whose middle leaves the silhouette (the notch of the
// L or T block seen along the beam) keeps its middle, as the BeamModel's one
// interval per beam has it; the other stack's beams, which cross the notch,
// carve it where a view sees it.
//
//   const grasp::CarveResult hull = grasp::CarveVisualHull(views, {});   // views[0] overhead
//   hull.model.EndPoints();     // the point cloud of §5.2.4
//   hull.views[k].volume_m3;    // the model after view k
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "grasp/camera/tsai_camera.hpp"
#include "grasp/carving/beam_model.hpp"
#include "grasp/core/options.hpp"

namespace grasp {

enum class CarveMode {
  kStepped,  ///< "stepped": Figure 5-7, b_short steps with the full projection (the thesis)
  kExact,    ///< "exact": the undistorted segment walked to the silhouette (see the overview)
};

struct CarveOptions {
  /// b_short: the beam shortening distance (Table 5-1: 0.25 mm). [m]
  double b_short_m = 0.00025;
  /// Side of a beam's square section (ours: the thesis does not give one). [m]
  double pitch_m = 0.001;
  /// Height of the starting block above the table (ours: the thesis objects are at most 60 mm tall). [m]
  double max_object_height_m = 0.15;
  /// Added to the overhead footprint's box on every horizontal side (ours). [m]
  double block_margin_m = 0.005;
  /// The exact mode (ours: ≈ 25 × faster than the thesis's stepped mode, the same ends within b_short but for
  /// beams grazing the silhouette's edge, docs/carving-silhouette.md), or the thesis's stepped one.
  CarveMode mode = CarveMode::kExact;
};

/// The YAML group "carving" of CarveOptions.
OptionGroup DescribeCarveOptions(CarveOptions& options);
/// Throws InvalidArgumentError naming the field ("carving.…") for a value out of range.
void ValidateCarveOptions(const CarveOptions& options);
const char* CarveModeName(CarveMode mode);

/// One view to carve with: its silhouette and its calibration.
struct SilhouetteView {
  std::string name;
  /// CV_8UC1, nonzero = object (Silhouette::mask).
  cv::Mat mask;
  /// Calibrated, extrinsics in w; its image size must be the mask's.
  TsaiCamera camera;
};

/// What one view did to the model.
struct CarveViewDiagnostics {
  std::string name;
  /// Beams made shorter but not removed, and beams removed, both stacks. []
  std::size_t beams_shortened = 0;
  std::size_t beams_removed = 0;
  /// BeamModel::Volume after the view. [m³]
  double volume_m3 = 0.0;
  /// Wall-clock time of the view. [s]
  double time_s = 0.0;
};

struct CarveResult {
  BeamModel model;
  /// One per view, in order.
  std::vector<CarveViewDiagnostics> views;
};

/// The starting block from the overhead silhouette (see the overview). Throws
/// InvalidArgumentError for an empty mask, a mask of the wrong size, a bad
/// camera, or a silhouette whose rays miss the table plane.
Eigen::AlignedBox3d StartingBlock(const SilhouetteView& overhead, const CarveOptions& options = {});

/// Carves `model` with one view (see the overview). Throws InvalidArgumentError
/// for an empty or non-CV_8UC1 mask, a mask whose size is not the camera's image, or a bad camera.
CarveViewDiagnostics CarveView(BeamModel& model, const SilhouetteView& view, const CarveOptions& options = {});

/// StartingBlock from views[0] (the overhead view), MakeBeamModel at pitch_m,
/// then CarveView for every view in order, views[0] included. Throws
/// InvalidArgumentError for no views or bad options (naming the field).
CarveResult CarveVisualHull(std::span<const SilhouetteView> views, const CarveOptions& options = {});

}  // namespace grasp
