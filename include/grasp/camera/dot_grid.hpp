#pragma once
// Planar calibration targets in images: the thesis's red dot grid (§4.3.3,
// Figure 4-8) and, as an alternative, OpenCV's chessboard.
//
// Dot grid. The thesis target is 25 red dots of 2 mm, 20 mm apart, in a
// 5 × 5 grid. Detection: a red threshold (R high and R − max(G, B) above a
// margin), connected components, and a sub-pixel centroid of each blob
// weighted by its redness over a window that includes the anti-aliased rim.
// The blobs are then put in rows and columns without assuming the grid is
// upright, unrotated or complete: from a seed near the middle, a lattice is
// grown dot by dot, each step predicted from the local lattice vectors (which
// follow the perspective as they go, and may jump a missing dot); a
// homography of the grown lattice then picks up stragglers and names every
// cell that has no dot. Blobs that fit no lattice cell are rejected and
// reported; a grid whose extent is not rows × cols is a failure with its
// reason (a whole missing edge row cannot be told from a smaller grid).
//
// Labels and the target frame t. A square grid looks the same after a
// quarter turn, so the labels follow the image: column index c grows along
// the grid direction closest to image +X (rightwards) and row index r along
// the direction that makes (c, r, z) right-handed with z towards the camera
// (rows grow upwards in the image). Dot (r, c) is at
// p_T = (origin_x + c·spacing, origin_y + r·spacing, 0): the temporary frame of
// §4.4, z out of the target. When the grid is turned close to 45° in the
// image the choice is flagged `ambiguous_orientation`; ResolveGridLabels
// (calibration_procedure.hpp) then settles it with a predicted camera.
//
// Chessboard: cv::findChessboardCorners and cv::cornerSubPix (11 × 11 window,
// as OpenCV's calibration sample), inner corners cols × rows in OpenCV's order
// (`indices` keeps OpenCV's (row, column)); corner (r, c) is at
// (c·square, r'·square, 0) with r' = r or rows − 1 − r, whichever makes the
// frame right-handed with z towards the camera like the dot grid's — so
// ordinary calibration images work too.
//
// DrawDotGridImage renders a dot grid through a TsaiCamera (supersampled,
// anti-aliased, optional seeded noise): test images, and the stand-in for the
// simulated camera until it exists.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/options.hpp"
#include "grasp/core/random.hpp"

namespace grasp {

struct DotGridOptions {
  /// Rows of dots (Figure 4-8: 5). [count]
  int rows = 5;
  /// Columns of dots (Figure 4-8: 5). [count]
  int cols = 5;
  /// Centre-to-centre spacing of the dots (§4.3.3: 20 mm). [m]
  double spacing_m = 0.020;
  /// Dot diameter (§4.3.3: 2 mm); used to draw, and to bound blob sizes. [m]
  double dot_diameter_m = 0.002;
  /// Target-frame x of dot (row 0, column 0); keep the origin off the image
  /// centre and the camera's y axis (§4.3.3). [m]
  double origin_x_m = 0.0;
  /// Target-frame y of dot (row 0, column 0). [m]
  double origin_y_m = 0.0;
  /// Red threshold: a dot pixel has R at least this. [0–255]
  int min_red = 80;
  /// Red threshold: and R − max(G, B) at least this. [0–255]
  int min_red_margin = 40;
  /// Smallest blob area kept. [px]
  int min_area_px = 2;
  /// Largest blob area kept. [px]
  int max_area_px = 20000;
  /// A dot matches a predicted lattice position within this fraction of the
  /// local spacing. []
  double lattice_tolerance = 0.3;
};

/// The YAML group "dot_grid" of DotGridOptions.
OptionGroup DescribeDotGridOptions(DotGridOptions& options);

struct GridIndex {
  int row = 0;
  int col = 0;
  friend bool operator==(const GridIndex&, const GridIndex&) = default;
};

struct GridDetection {
  /// One per detected target point: p_W in the target frame t (see overview).
  std::vector<Correspondence> correspondences;
  /// The (row, column) of each correspondence.
  std::vector<GridIndex> indices;
  /// Grid cells with no dot found.
  std::vector<GridIndex> missing;
  /// Centroids of red blobs that fit no cell of the grid. [px]
  std::vector<Eigen::Vector2d> rejected;
  /// Red blobs found by the threshold, before the lattice.
  int blobs = 0;
  /// The grid is turned within 10° of 45° in the image: the labelling of a
  /// square grid is then a guess.
  bool ambiguous_orientation = false;
  /// Empty on success; otherwise why no grid was found.
  std::string failure;
  [[nodiscard]] bool ok() const { return failure.empty(); }
};

/// Finds the dot grid in a BGR (or grey: then no dot can be red) 8-bit image.
GridDetection DetectDotGrid(const cv::Mat& image, const DotGridOptions& options = {});

/// Finds a chessboard of cols × rows inner corners with squares of square_m
/// metres in an 8-bit grey or BGR image.
GridDetection DetectChessboard(const cv::Mat& image, int cols, int rows, double square_m);

struct DotGridRenderOptions {
  /// Background colour, B G R. [0–255]
  Eigen::Vector3d background_bgr = Eigen::Vector3d(200.0, 200.0, 200.0);
  /// Dot colour, B G R. [0–255]
  Eigen::Vector3d dot_bgr = Eigen::Vector3d(30.0, 30.0, 220.0);
  /// Supersampling factor per axis (anti-aliasing). [count]
  int supersample = 8;
  /// Gaussian noise added to every channel (needs an Rng). [grey levels]
  double noise_stddev = 0.0;
  /// Boundary points per dot outline. [count]
  int outline_points = 48;
  /// Dots to leave out (to test a missing dot).
  std::vector<GridIndex> omit;
};

/// Renders the dot grid lying in the plane z = 0 of the camera's world frame
/// (the target frame), as `camera` sees it; image size from camera.sensor.
cv::Mat DrawDotGridImage(const TsaiCamera& camera, const DotGridOptions& grid, const DotGridRenderOptions& render = {},
                         Rng* rng = nullptr);

/// Reads an image file as 8-bit BGR; throws FileError naming the path (also for
/// a PNG or JPEG that declares more than 64 MP, before decoding it). The codec
/// libraries' own warnings are not printed.
cv::Mat LoadImageFile(const std::string& path);
/// Writes an image file (format from the extension) by the output rule of
/// grasp/core/file_io.hpp (temporary, fsync, rename); throws FileError.
void SaveImageFile(const std::string& path, const cv::Mat& image);

/// The target-frame position of dot (row, col).
Eigen::Vector3d DotPosition(const DotGridOptions& grid, int row, int col);

}  // namespace grasp
