#pragma once
// The laser half of the model (thesis §5.3): the top surface measured with the
// red line laser, and the "cookie cutter" that removes the silhouette model's
// hat-like excess above it (§5.3.1).
//
// §5.3.2, per laser-scan frame:
//   step 3  ExtractStripe: the stripe is the red line on a black cloth; the
//           object is light painted wood, so a pixel belongs to the stripe by
//           its red EXCESS e = R − max(G, B) (a white or grey surface has
//           e ≈ 0 however bright, a saturated stripe on it still has e > 0 in
//           a real camera, the black cloth has e ≈ 0). Thinning: in every image
//           column (the stripe runs along the columns: image x ≈ +Y_w) the
//           column's strongest excess gives one sub-pixel row: the vertex of
//           the Gaussian through it and its two neighbours (exact for the
//           laser's Gaussian profile), or, for a clipped (saturated) profile,
//           the midpoint of the two crossings of half the peak. Ours: only
//           a region of each frame need be read (StripeRegion) — BuildModel
//           reads the rows and columns where the stripe can fall on the
//           silhouette model (StripeRegionsOfModel): the same cut, ≈ 1/8 of
//           the pixels.
//   steps 4–5  TriangulateStripe: each peak's ray meets the calibrated
//           vertical laser plane (Figure 4-11, LaserPlaneCalibration::
//           PixelToWorld) moved by the frame's displacement; consecutive
//           frames are d = v_laser / f_laser_cam apart (5-7, LaserFrameSpacing).
//   step 3 (cont.), §5.3.3  SelectObjectPoints: the "modified convex
//           assumption". Rule: a point is the OBJECT's when it is more than
//           min_height_m above the table (z_w = table_z_m) AND, given the
//           silhouette model, inside that model grown by footprint_margin_m;
//           every other point is the TABLE's (the table, the playfield's
//           bumps, up to 16 mm high, beside the object: they lie outside the
//           silhouette model, which is a superset of the object). Then, in
//           each frame, every column between two object points that has no
//           object point (the stripe broke: the hex nut's bore, an occlusion,
//           Figure 5-10) gets a point interpolated linearly between the two,
//           flagged as an UPPER BOUND (the thesis: the unseen surface is lower
//           than the known points on either side), if the gap is at most
//           max_gap_m wide. Ours (fill_object_edges): a break between the
//           object's last point and the table's first is the object's laser
//           shadow (the emitter is above the stripe's centre) or its
//           occlusion of the stripe; the line joining the two points is the
//           shadow's ray, so points on it are upper bounds too.
//   step 6  the points, flagged, are the structured-light model.
//
// §5.3.4 CutWithLaser, two forms (CookieCutterForm):
//   kProjections — the thesis: both models projected into Y_w–Z_w, then into
//     X_w–Z_w. In a projection the laser model is its upper envelope
//     Z(y) = max over x of the points' z (in bins of one beam pitch); a beam
//     end with z above the envelope at its projected coordinate is moved in by
//     b_short until it is not (a beam across the projection plane projects to
//     one point and is removed when above).
//   kHeightMap (default) — ours: a height map z_top(x, y) on the beam grid,
//     the highest laser point in each pitch × pitch cell (empty cells take the
//     highest of their known 8 neighbours, once); every beam end is moved in by
//     b_short while its z is above z_top of its own (x, y). The envelope of a
//     projection is the height map's maximum along a whole row of cells, so
//     the thesis form leaves every excess above a lower part of the top (a
//     tilted or stepped top, docs/carving-laser.md gives the numbers); the
//     height map cuts each beam against the surface above it.
//   By default the table's points cut too (CookieCutterOptions::
//   cut_with_table_points): they are measurements of the surface, only not the
//   object's; the thesis's exact procedure drops them.
//   Both never cut where the laser has no data: a beam end over an empty cell
//   (an envelope bin without points), i.e. outside the scanned x range or
//   beyond the stripe's ends, stops the shortening of that end.
//
//   grasp::LaserRefinementOptions options;
//   grasp::LaserMeasurement laser = grasp::MeasureLaserScan(scan, &silhouette_model, options);
//   grasp::CookieCutterDiagnostics cut = grasp::CutWithLaser(silhouette_model, laser.points, options.cutter);
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "grasp/camera/calibration_procedure.hpp"
#include "grasp/carving/beam_model.hpp"
#include "grasp/carving/capture.hpp"
#include "grasp/core/options.hpp"
#include "grasp/hardware/image.hpp"

namespace grasp {

// ---------------------------------------------------------------- options

struct StripeOptions {
  /// A column has a stripe point when its strongest red excess R − max(G, B) reaches this. [grey levels]
  int min_peak_excess = 40;
  /// The run around a column's strongest pixel: the contiguous pixels with excess ≥ this fraction of the peak's
  /// (its ends give a clipped profile's centre; its length is checked against max_run_px). []
  double run_fraction = 0.5;
  /// A run taller than this is not a stripe (a red surface, a reflection): the column has no point. [px]
  int max_run_px = 30;
  /// A shorter run is not used: a stripe a pixel wide is a fragment at an edge of the object, where the pixel mixes
  /// the stripe on two surfaces (the stripe is ≈ 4 px wide in the thesis's geometry). [px]
  int min_run_px = 2;
  /// The search for each column's maximum reads every this-many-th row, then refines around it: 2 halves the reads
  /// and still samples a stripe two or more rows tall (1: every row). [px]
  int search_row_step = 2;
};

struct ObjectSelectionOptions {
  /// Height of the table top (the support the object rests on). [m]
  double table_z_m = 0.0;
  /// A point at most this far above the table is the table's (§5.3.2 step 3). [m]
  double min_height_m = 0.002;
  /// Growth of the silhouette model for the inside test (the model is a superset of the object; this absorbs the
  /// beams' discretisation). [m]
  double footprint_margin_m = 0.001;
  /// Widest gap in a frame filled by interpolation (§5.3.3); wider gaps stay empty. [m]
  double max_gap_m = 0.06;
  /// Also fill a break between the object's last point and the table's first (the object's laser shadow or its
  /// occlusion of the stripe at its edge) with upper bounds on the line joining them: the shadow's ray (ours; the
  /// thesis fills between object points only). []
  bool fill_object_edges = true;
};

enum class CookieCutterForm {
  kProjections,  ///< "projections": the thesis's Y_w–Z_w then X_w–Z_w envelopes (§5.3.4)
  kHeightMap,    ///< "height_map": each beam end against z_top(x, y) above it (ours)
};

struct CookieCutterOptions {
  CookieCutterForm form = CookieCutterForm::kHeightMap;
  /// b_short: the step a beam end is moved in by (Table 5-1: 0.25 mm). [m]
  double b_short_m = 0.00025;
  /// A beam end may be this far above the laser surface without being cut (0: the thesis's "above"). [m]
  double tolerance_m = 0.0;
  /// Also cut against the points flagged table: the laser and the camera saw the table (or a bump) there, so nothing
  /// stands above it — this trims the silhouette model's skirt around the object's base and its hat's rim, which no
  /// object point lies under. The thesis removes them (false: its exact procedure). []
  bool cut_with_table_points = true;
};

struct LaserRefinementOptions {
  StripeOptions stripe;
  ObjectSelectionOptions selection;
  CookieCutterOptions cutter;
  /// v_laser: the arm's speed during the scan (Table 5-1: 30 mm/s). [m/s]
  double speed_mps = 0.03;
  /// f_laser_cam: the camera's frame rate during the scan (Table 5-1: 30 frames/s). [1/s]
  double frame_rate_hz = 30.0;
  /// Growth of the silhouette model's box for each frame's stripe region (StripeRegionsOfModel; used by
  /// RefineWithLaser with StripeSearch::kModelRegion, as BuildModel calls it): covers the laser shadow beside the
  /// object, which the edge bridges reach across (ours). [m]
  double region_margin_m = 0.01;
};

/// The YAML group "laser" of LaserRefinementOptions (every field, stripe_/selection_/cutter_ prefixed keys).
OptionGroup DescribeLaserRefinementOptions(LaserRefinementOptions& options);
/// Throws InvalidArgumentError naming the field ("laser.…") for a value out of range.
void ValidateLaserRefinementOptions(const LaserRefinementOptions& options);

/// (5-7): d_laser_cam = v_laser / f_laser_cam. Throws InvalidArgumentError unless both are finite and > 0. [m]
double LaserFrameSpacing(double speed_mps, double frame_rate_hz);
/// The displacements of frames 0 … count − 1 of a scan along −X_w (LaserFrame::displacement_W): (−k d, 0, 0). [m]
std::vector<Eigen::Vector3d> LaserScanDisplacements(int count, double speed_mps, double frame_rate_hz);

// ---------------------------------------------------------------- stripe (§5.3.2 step 3)

/// One thinned stripe point of an image column.
struct StripePeak {
  /// The column (its centre, integer coordinates as in grasp::camera). [px]
  double column_px = 0.0;
  /// The sub-pixel row of the stripe's centre. [px]
  double row_px = 0.0;
  /// The strongest red excess of the column. [grey levels]
  int peak_excess = 0;
  /// Rows in the peak's run (StripeOptions::run_fraction). [px]
  int run_px = 0;
};

/// A rectangle of image pixels, columns [x_begin, x_end) × rows [y_begin, y_end), clipped to the image by its
/// users. The default is every pixel of any image; x_begin ≥ x_end or y_begin ≥ y_end is empty. [px]
struct StripeRegion {
  int x_begin = 0;
  int x_end = std::numeric_limits<int>::max();
  int y_begin = 0;
  int y_end = std::numeric_limits<int>::max();

  [[nodiscard]] bool Empty() const { return x_begin >= x_end || y_begin >= y_end; }
  /// Pixels of a width × height image inside the region. [px]
  [[nodiscard]] std::size_t Area(int width, int height) const;
};

/// At most one peak per column of an R, G, B image, in increasing column order. Only the columns of `region` get a
/// peak, and each column's strongest excess is searched for among the region's rows only (its run and sub-pixel fit
/// may read the rows just beyond); the default region is the whole image. Throws InvalidArgumentError for an image
/// that is not 3-channel or whose data does not match its size, or bad options.
std::vector<StripePeak> ExtractStripe(const Image& image, const StripeOptions& options = {},
                                      const StripeRegion& region = {});

/// The region of a frame's image where the stripe can meet `box_W` (in w at the frame's position) grown by
/// `margin_m`: the laser plane, moved by `displacement_W`, cut with the grown box, as a rectangle on the plane
/// (horizontal × vertical), widened sideways to the grown box's corners projected from the camera's centre onto the
/// plane (the stripe the box hides from the camera, which the edge bridges reach across), projected through the
/// calibration's camera (8 samples a side), plus 3 px. Empty when the plane misses the grown box; the whole image when
/// part of it is behind the camera or the plane is horizontal. Throws InvalidArgumentError for an empty or
/// non-finite box, a negative margin, or an image size ≤ 0. [px]
StripeRegion StripeRegionOfBox(const LaserPlaneCalibration& calibration, const Eigen::Vector3d& displacement_W,
                               const Eigen::AlignedBox3d& box_W, double margin_m, int width, int height);

/// The box of `model`'s existing beams (both stacks, their square sections included), reaching down to the table
/// at `table_z_m`; empty for a model without beams. [m]
Eigen::AlignedBox3d BeamModelBox(const BeamModel& model, double table_z_m);

/// One region per frame of `scan` (StripeRegionOfBox of BeamModelBox(silhouette, table_z_m), grown by margin_m):
/// every point the stripe can have on the silhouette model, and every table point within margin_m of it. A model
/// without beams gives empty regions.
std::vector<StripeRegion> StripeRegionsOfModel(const LaserScan& scan, const BeamModel& silhouette, double margin_m,
                                               double table_z_m);

// ---------------------------------------------------------------- points (§5.3.2 steps 4–6, §5.3.3)

enum class LaserPointKind : std::uint8_t {
  kObject,      ///< measured on the object
  kTable,       ///< measured, but on the table or the playfield (removed, §5.3.2 step 3)
  kUpperBound,  ///< interpolated across a break of the stripe: the surface is at most here (§5.3.3)
};
const char* LaserPointKindName(LaserPointKind kind);

struct LaserPoint {
  /// The point in w. [m]
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  LaserPointKind kind = LaserPointKind::kObject;
  /// The frame's index in the scan. []
  int frame = 0;
  /// The image column it came from (interpolated points: the missing column). [px]
  double column_px = 0.0;
};

/// Steps 4–5: every peak's point on the laser plane of a frame displaced by `displacement_W` (all kObject, to be
/// classified by SelectObjectPoints). Peaks whose ray misses the plane are dropped.
std::vector<LaserPoint> TriangulateStripe(std::span<const StripePeak> peaks, const LaserPlaneCalibration& calibration,
                                          const Eigen::Vector3d& displacement_W, int frame);

/// Whether p_W lies inside `model` (its X stack) grown by `margin_m`. [m]
bool InsideBeamModel(const BeamModel& model, const Eigen::Vector3d& p_W, double margin_m);

/// §5.3.2 step 3 and §5.3.3 on one frame's points (ordered by column, as TriangulateStripe makes them): flags the
/// table's points and appends the interpolated upper bounds (see the overview). `silhouette` may be null (then the
/// height rule alone decides).
void SelectObjectPoints(std::vector<LaserPoint>& frame_points, const BeamModel* silhouette,
                        const ObjectSelectionOptions& options = {});

struct LaserMeasurement {
  /// Every frame's points, frame by frame, flagged. [m]
  std::vector<LaserPoint> points;
  /// Stripe peaks found in each frame. [count]
  std::vector<std::size_t> stripe_points_per_frame;
  std::size_t object_points = 0;
  std::size_t table_points = 0;
  std::size_t upper_bound_points = 0;
};

/// §5.3.2 steps 3–6 over a whole scan, frame by frame (ExtractStripe, TriangulateStripe, SelectObjectPoints).
/// `regions`: none (the whole of every image) or one per frame (ExtractStripe's region; StripeRegionsOfModel).
/// Throws InvalidArgumentError for bad options, a bad frame, or a region count that is neither.
LaserMeasurement MeasureLaserScan(const LaserScan& scan, const BeamModel* silhouette,
                                  const LaserRefinementOptions& options = {},
                                  std::span<const StripeRegion> regions = {});

/// The structured-light model as a plain cloud: the object points and upper bounds (§5.3.2 step 6). [m]
PointCloud LaserModelCloud(std::span<const LaserPoint> points);

// ---------------------------------------------------------------- cookie cutter (§5.3.4)

struct CookieCutterDiagnostics {
  /// Beams of both stacks made shorter (still existing). [count]
  std::size_t beams_shortened = 0;
  /// Beams shortened to nothing. [count]
  std::size_t beams_removed = 0;
  /// Beam ends not cut because the laser has no data over them (outside the scan, beyond the stripe). [count]
  std::size_t ends_without_data = 0;
  /// Cells (height map) or bins (both projections) holding laser data. [count]
  std::size_t cells_with_data = 0;
  /// BeamModel::Volume before and after. [m³]
  double volume_before_m3 = 0.0;
  double volume_after_m3 = 0.0;
};

/// §5.3.4: shortens `model`'s beams against the laser points (object and upper-bound points; table points too with
/// options.cut_with_table_points, the default). Throws InvalidArgumentError for bad options.
CookieCutterDiagnostics CutWithLaser(BeamModel& model, std::span<const LaserPoint> points,
                                     const CookieCutterOptions& options = {});

struct LaserRefinementDiagnostics {
  LaserMeasurement measurement;
  CookieCutterDiagnostics cutter;
};

/// Where MeasureLaserScan looks for the stripe in RefineWithLaser.
enum class StripeSearch {
  kWholeImage,   ///< every pixel of every frame
  kModelRegion,  ///< StripeRegionsOfModel(scan, model, options.region_margin_m, options.selection.table_z_m)
};

/// MeasureLaserScan with `model` as the silhouette, then CutWithLaser on it. kModelRegion reads only the frames'
/// regions around the model (BuildModel's choice): the same cut as kWholeImage, fewer table points far from the
/// model (docs/carving-laser.md, "Performance").
LaserRefinementDiagnostics RefineWithLaser(BeamModel& model, const LaserScan& scan,
                                           const LaserRefinementOptions& options = {},
                                           StripeSearch search = StripeSearch::kWholeImage);

}  // namespace grasp
