// Calibration targets (§4.3.3) and image files: detecting the dot grid
// (red blobs, lattice growth, homography fill), OpenCV's chessboard, drawing a
// synthetic grid image, and the bounded image reader / atomic writer
// (LoadImageFile, SaveImageFile). ~700 lines: the detection steps share the
// blob and lattice helpers of the anonymous namespace; the image-file code
// (~100 lines) could move to its own file when a second module needs it.
#include "grasp/camera/dot_grid.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <cstdio>
#include <cstdint>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp {
namespace {

using Cell = std::pair<int, int>;  // lattice coordinates (i, j) before labelling

struct Blob {
  Eigen::Vector2d centroid;
  int area = 0;
};

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// ---------------------------------------------------------------------------
// Red threshold, components, sub-pixel centroids

std::vector<Blob> FindRedBlobs(const cv::Mat& image, const DotGridOptions& o, std::vector<Eigen::Vector2d>* rejected) {
  std::vector<Blob> blobs;
  if (image.channels() != 3) return blobs;  // a grey image has no red
  std::vector<cv::Mat> bgr;
  cv::split(image, bgr);
  cv::Mat max_gb, margin;
  cv::max(bgr[0], bgr[1], max_gb);
  cv::subtract(bgr[2], max_gb, margin);  // saturates at 0: R − max(G, B), "redness"
  const cv::Mat mask = (bgr[2] >= o.min_red) & (margin >= o.min_red_margin);

  // Background redness: the median (the background is most of the image) plus
  // three robust standard deviations, so that noise does not weigh in.
  std::array<int, 256> hist{};
  for (int r = 0; r < margin.rows; ++r) {
    const auto* row = margin.ptr<std::uint8_t>(r);
    for (int c = 0; c < margin.cols; ++c) ++hist[row[c]];
  }
  const auto percentile = [&](double q) {
    const double target = q * margin.total();
    double acc = 0.0;
    for (int v = 0; v < 256; ++v) {
      acc += hist[v];
      if (acc >= target) return v;
    }
    return 255;
  };
  const int median = percentile(0.5);
  const int spread = std::max(0, percentile(0.8413) - median);  // one standard deviation above the median
  const double background = median + 3.0 * spread;

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  constexpr int kRim = 2;  // anti-aliased rim pixels below the threshold still carry weight
  for (int label = 1; label < n; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    const Eigen::Vector2d plain(centroids.at<double>(label, 0), centroids.at<double>(label, 1));
    if (area < o.min_area_px || area > o.max_area_px) {
      rejected->push_back(plain);
      continue;
    }
    const int x0 = std::max(0, stats.at<int>(label, cv::CC_STAT_LEFT) - kRim);
    const int y0 = std::max(0, stats.at<int>(label, cv::CC_STAT_TOP) - kRim);
    const int x1 = std::min(
        image.cols - 1, stats.at<int>(label, cv::CC_STAT_LEFT) + stats.at<int>(label, cv::CC_STAT_WIDTH) - 1 + kRim);
    const int y1 = std::min(
        image.rows - 1, stats.at<int>(label, cv::CC_STAT_TOP) + stats.at<int>(label, cv::CC_STAT_HEIGHT) - 1 + kRim);
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (int y = y0; y <= y1; ++y) {
      const auto* m = margin.ptr<std::uint8_t>(y);
      const auto* l = labels.ptr<int>(y);
      for (int x = x0; x <= x1; ++x) {
        if (l[x] != 0 && l[x] != label) continue;  // another blob
        const double w = m[x] - background;
        if (w <= 0.0) continue;
        sw += w;
        sx += w * x;
        sy += w * y;
      }
    }
    Blob blob;
    blob.area = area;
    blob.centroid = sw > 0.0 ? Eigen::Vector2d(sx / sw, sy / sw) : plain;
    blobs.push_back(blob);
  }
  return blobs;
}

// ---------------------------------------------------------------------------
// Lattice growing

struct Lattice {
  std::map<Cell, int> cells;  // cell → blob index
  std::vector<int> cell_of;   // blob index → assigned (1) or not (0)
};

int NearestFree(const std::vector<Blob>& blobs, const std::vector<int>& used, const Eigen::Vector2d& q, double radius) {
  int best = -1;
  double best_d = radius;
  for (int k = 0; k < static_cast<int>(blobs.size()); ++k) {
    if (used[k]) continue;
    const double d = (blobs[k].centroid - q).norm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

// Grows a lattice from `seed`; each node carries its local lattice vectors.
Lattice GrowLattice(const std::vector<Blob>& blobs, int seed, double tolerance) {
  Lattice lattice;
  lattice.cell_of.assign(blobs.size(), 0);
  const int n = static_cast<int>(blobs.size());
  // Seed basis: a = the nearest neighbour, b = the nearest one well off a's line.
  std::vector<std::pair<double, int>> by_distance;
  for (int k = 0; k < n; ++k) {
    if (k != seed) by_distance.emplace_back((blobs[k].centroid - blobs[seed].centroid).norm(), k);
  }
  std::sort(by_distance.begin(), by_distance.end());
  if (by_distance.size() < 2) return lattice;
  const Eigen::Vector2d a0 = blobs[by_distance[0].second].centroid - blobs[seed].centroid;
  Eigen::Vector2d b0 = Eigen::Vector2d::Zero();
  for (std::size_t k = 1; k < std::min<std::size_t>(by_distance.size(), 10); ++k) {
    const Eigen::Vector2d v = blobs[by_distance[k].second].centroid - blobs[seed].centroid;
    const double sine = std::abs(Cross(a0, v)) / (a0.norm() * v.norm());
    if (sine > 0.7 && v.norm() < 2.5 * a0.norm()) {  // within 45° of perpendicular, not a far dot
      b0 = v;
      break;
    }
  }
  if (b0.norm() == 0.0) return lattice;

  struct Node {
    Eigen::Vector2d a, b;
  };
  std::map<Cell, Node> nodes;
  std::deque<Cell> queue;
  lattice.cells[{0, 0}] = seed;
  lattice.cell_of[seed] = 1;
  nodes[{0, 0}] = Node{a0, b0};
  queue.push_back({0, 0});
  while (!queue.empty()) {
    const Cell cell = queue.front();
    queue.pop_front();
    const Node node = nodes[cell];
    const Eigen::Vector2d p = blobs[lattice.cells[cell]].centroid;
    const std::array<std::pair<Cell, Eigen::Vector2d>, 4> steps = {
        {{{1, 0}, node.a}, {{-1, 0}, -node.a}, {{0, 1}, node.b}, {{0, -1}, -node.b}}};
    for (const auto& [delta, step] : steps) {
      // One step, or two when the dot in between is missing.
      for (int reach = 1; reach <= 2; ++reach) {
        const Cell target{cell.first + reach * delta.first, cell.second + reach * delta.second};
        if (lattice.cells.count(target)) break;
        const double radius = tolerance * std::min(node.a.norm(), node.b.norm()) * (reach == 1 ? 1.0 : 1.5);
        const int k = NearestFree(blobs, lattice.cell_of, p + reach * step, radius);
        if (k < 0) continue;
        lattice.cells[target] = k;
        lattice.cell_of[k] = 1;
        const Eigen::Vector2d moved = (blobs[k].centroid - p) / reach;
        Node next = node;
        if (delta.first != 0)
          next.a = moved * delta.first;
        else
          next.b = moved * delta.second;
        nodes[target] = next;
        queue.push_back(target);
        break;
      }
    }
  }
  return lattice;
}

// Least-squares homography of cell (i, j) → pixel.
Eigen::Matrix3d FitHomography(const std::vector<Blob>& blobs, const std::map<Cell, int>& cells) {
  std::vector<cv::Point2d> src, dst;
  for (const auto& [cell, k] : cells) {
    src.emplace_back(cell.first, cell.second);
    dst.emplace_back(blobs[k].centroid.x(), blobs[k].centroid.y());
  }
  const cv::Mat H = cv::findHomography(src, dst, 0);
  Eigen::Matrix3d out = Eigen::Matrix3d::Identity();
  if (H.empty()) return out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = H.at<double>(r, c);
  }
  return out;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& H, double i, double j) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(i, j, 1.0);
  return q.head<2>() / q.z();
}

struct Span {
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;
  [[nodiscard]] int Width() const { return i1 - i0 + 1; }
  [[nodiscard]] int Height() const { return j1 - j0 + 1; }
};

Span SpanOf(const std::map<Cell, int>& cells) {
  Span s{std::numeric_limits<int>::max(), std::numeric_limits<int>::min(), std::numeric_limits<int>::max(),
         std::numeric_limits<int>::min()};
  for (const auto& [cell, k] : cells) {
    s.i0 = std::min(s.i0, cell.first);
    s.i1 = std::max(s.i1, cell.first);
    s.j0 = std::min(s.j0, cell.second);
    s.j1 = std::max(s.j1, cell.second);
  }
  return s;
}

// The grown lattice is right up to a unimodular change of basis: under
// strong perspective the shortest neighbour vectors can be a grid axis and a
// diagonal, which labels a rectangular grid as a parallelogram. Of the integer
// bases with entries in [−2, 2] and determinant ±1, take the one whose cells
// have the smallest bounding box — the grid's own rows and columns.
void Unskew(Lattice* lattice) {
  std::array<int, 4> best{1, 0, 0, 1};
  long best_area = std::numeric_limits<long>::max();
  int best_distance = 0;
  for (int a = -2; a <= 2; ++a) {
    for (int b = -2; b <= 2; ++b) {
      for (int c = -2; c <= 2; ++c) {
        for (int d = -2; d <= 2; ++d) {
          if (std::abs(a * d - b * c) != 1) continue;
          int i0 = std::numeric_limits<int>::max(), i1 = std::numeric_limits<int>::min(), j0 = i0, j1 = i1;
          for (const auto& [cell, k] : lattice->cells) {
            const int i = a * cell.first + b * cell.second, j = c * cell.first + d * cell.second;
            i0 = std::min(i0, i);
            i1 = std::max(i1, i);
            j0 = std::min(j0, j);
            j1 = std::max(j1, j);
          }
          const long area = static_cast<long>(i1 - i0 + 1) * (j1 - j0 + 1);
          const int distance = std::abs(a - 1) + std::abs(b) + std::abs(c) + std::abs(d - 1);  // prefer identity
          if (area < best_area || (area == best_area && distance < best_distance)) {
            best_area = area;
            best_distance = distance;
            best = {a, b, c, d};
          }
        }
      }
    }
  }
  std::map<Cell, int> cells;
  for (const auto& [cell, k] : lattice->cells) {
    cells[{best[0] * cell.first + best[1] * cell.second, best[2] * cell.first + best[3] * cell.second}] = k;
  }
  lattice->cells = std::move(cells);
}

// Adds blobs at homography-predicted cells inside the span grown by one.
void FillFromHomography(const std::vector<Blob>& blobs, double tolerance, Lattice* lattice) {
  for (int pass = 0; pass < 3; ++pass) {
    if (lattice->cells.size() < 4) return;
    const Eigen::Matrix3d H = FitHomography(blobs, lattice->cells);
    const Span s = SpanOf(lattice->cells);
    bool added = false;
    for (int i = s.i0 - 1; i <= s.i1 + 1; ++i) {
      for (int j = s.j0 - 1; j <= s.j1 + 1; ++j) {
        if (lattice->cells.count({i, j})) continue;
        const Eigen::Vector2d q = Apply(H, i, j);
        const double local = std::min((Apply(H, i + 1, j) - q).norm(), (Apply(H, i, j + 1) - q).norm());
        const int k = NearestFree(blobs, lattice->cell_of, q, tolerance * local);
        if (k < 0) continue;
        lattice->cells[{i, j}] = k;
        lattice->cell_of[k] = 1;
        added = true;
      }
    }
    if (!added) return;
  }
}

}  // namespace

OptionGroup DescribeDotGridOptions(DotGridOptions& o) {
  return OptionGroup{"dot_grid",
                     {IntegerField("rows", o.rows, 2, 1000, "rows of dots (Figure 4-8: 5)"),
                      IntegerField("cols", o.cols, 2, 1000, "columns of dots (Figure 4-8: 5)"),
                      NumberField("spacing_m", o.spacing_m, 1e-6, 10.0, "m", "dot spacing (§4.3.3: 20 mm)"),
                      NumberField("dot_diameter_m", o.dot_diameter_m, 1e-6, 10.0, "m", "dot diameter (§4.3.3: 2 mm)"),
                      NumberField("origin_x_m", o.origin_x_m, -100.0, 100.0, "m", "target-frame x of dot (0, 0)"),
                      NumberField("origin_y_m", o.origin_y_m, -100.0, 100.0, "m", "target-frame y of dot (0, 0)"),
                      IntegerField("min_red", o.min_red, 0, 255, "red threshold: smallest R of a dot pixel"),
                      IntegerField("min_red_margin", o.min_red_margin, 0, 255, "red threshold: smallest R - max(G, B)"),
                      IntegerField("min_area_px", o.min_area_px, 1, 100000000, "smallest blob area in pixels"),
                      IntegerField("max_area_px", o.max_area_px, 1, 100000000, "largest blob area in pixels"),
                      NumberField("lattice_tolerance", o.lattice_tolerance, 0.01, 0.49, "",
                                  "match radius around a predicted dot, as a fraction of the local spacing")}};
}

Eigen::Vector3d DotPosition(const DotGridOptions& grid, int row, int col) {
  return {grid.origin_x_m + col * grid.spacing_m, grid.origin_y_m + row * grid.spacing_m, 0.0};
}

GridDetection DetectDotGrid(const cv::Mat& image, const DotGridOptions& o) {
  GridDetection out;
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1)) {
    throw InvalidArgumentError("DetectDotGrid: expected a non-empty 8-bit BGR image");
  }
  if (o.rows < 2 || o.cols < 2) {
    throw InvalidArgumentError(fmt::format("dot_grid: {} x {} dots: expected at least 2 x 2", o.cols, o.rows));
  }
  const std::vector<Blob> blobs = FindRedBlobs(image, o, &out.rejected);
  out.blobs = static_cast<int>(blobs.size() + out.rejected.size());
  const int expected = o.rows * o.cols;
  if (blobs.size() < 6) {
    out.failure = fmt::format(
        "found {} red blobs of a plausible size; a {} x {} dot grid needs at least 6 of its {} "
        "dots (check the red threshold: min_red {}, min_red_margin {})",
        blobs.size(), o.cols, o.rows, expected, o.min_red, o.min_red_margin);
    return out;
  }

  const std::size_t too_many = static_cast<std::size_t>(20 * expected + 100);  // keeps the O(n²) search bounded
  if (blobs.size() > too_many) {
    out.failure = fmt::format(
        "found {} red blobs, far more than the {} dots of the grid: the image is not of the "
        "target or the red threshold is too low (min_red {}, min_red_margin {})",
        blobs.size(), expected, o.min_red, o.min_red_margin);
    return out;
  }
  // Seeds: blobs in order of their summed distance to all others (the middle first).
  std::vector<std::pair<double, int>> centrality;
  for (int k = 0; k < static_cast<int>(blobs.size()); ++k) {
    double sum = 0.0;
    for (const auto& other : blobs) sum += (other.centroid - blobs[k].centroid).norm();
    centrality.emplace_back(sum, k);
  }
  std::sort(centrality.begin(), centrality.end());
  // A seed may be a stray blob (even one between the dots, which seeds a
  // lattice turned by 45°): try several, preferring a lattice of the expected
  // extent, then the most dots.
  const auto fits_extent = [&](const Lattice& l) {
    if (l.cells.empty()) return false;
    const Span s = SpanOf(l.cells);
    return (s.Width() == o.cols && s.Height() == o.rows) || (s.Width() == o.rows && s.Height() == o.cols);
  };
  Lattice best;
  bool best_fits = false;
  for (std::size_t s = 0; s < std::min<std::size_t>(centrality.size(), 8); ++s) {
    Lattice lattice = GrowLattice(blobs, centrality[s].second, o.lattice_tolerance);
    if (lattice.cells.empty()) continue;
    Unskew(&lattice);
    FillFromHomography(blobs, o.lattice_tolerance, &lattice);
    const bool fits = fits_extent(lattice);
    if ((fits && !best_fits) || (fits == best_fits && lattice.cells.size() > best.cells.size())) {
      best = std::move(lattice);
      best_fits = fits;
    }
    if (best_fits && static_cast<int>(best.cells.size()) >= expected) break;
  }
  if (best.cells.size() < 6) {
    out.failure = fmt::format("{} red blobs but no lattice of at least 6 dots among them", blobs.size());
    return out;
  }
  const Span span = SpanOf(best.cells);
  const bool fits =
      (span.Width() == o.cols && span.Height() == o.rows) || (span.Width() == o.rows && span.Height() == o.cols);
  if (!fits) {
    out.failure = fmt::format("the dots form a lattice of {} x {}; expected {} x {} ({})", span.Width(), span.Height(),
                              o.cols, o.rows,
                              span.Width() * span.Height() > expected
                                  ? "red blobs outside the target line up with it"
                                  : "a whole edge row or column is missing, or the grid is partly outside the image");
    return out;
  }

  // Labelling: column axis closest to image +X, rows growing up the image
  // (so that (c, r, z) is right-handed with z towards the camera).
  const Eigen::Matrix3d H = FitHomography(blobs, best.cells);
  const double ic = 0.5 * (span.i0 + span.i1), jc = 0.5 * (span.j0 + span.j1);
  const Eigen::Vector2d centre = Apply(H, ic, jc);
  Eigen::Vector2d di = (Apply(H, ic + 1, jc) - centre).normalized();
  Eigen::Vector2d dj = (Apply(H, ic, jc + 1) - centre).normalized();
  int j_sign = 1;
  if (Cross(di, dj) > 0.0) {  // image y runs down: right-handed with z to the camera needs cross < 0
    j_sign = -1;
    dj = -dj;
  }
  // Candidates: column axis = +i, +j, −i, −j; the row axis follows (see header).
  struct Labelling {
    Eigen::Vector2d column_direction;
    int ci, cj, ri, rj;  // c = ci·i + cj·j', r = ri·i + rj·j'  (j' = j_sign·j)
    int width, height;   // spans along c and r
  };
  const int w = span.Width(), h = span.Height();
  const std::array<Labelling, 4> candidates = {
      {{di, 1, 0, 0, 1, w, h}, {dj, 0, 1, -1, 0, h, w}, {-di, -1, 0, 0, -1, w, h}, {-dj, 0, -1, 1, 0, h, w}}};
  int chosen = -1;
  double best_x = -2.0, second_x = -2.0;
  for (int k = 0; k < 4; ++k) {
    if (candidates[k].width != o.cols || candidates[k].height != o.rows) continue;
    const double x = candidates[k].column_direction.x();
    if (x > best_x) {
      second_x = best_x;
      best_x = x;
      chosen = k;
    } else if (x > second_x) {
      second_x = x;
    }
  }
  GRASP_CHECK(chosen >= 0, "a lattice of the right extent has a labelling");
  // Two labellings a quarter turn apart score cos α and sin α: within 10° of 45°
  // they differ by less than cos 35° − sin 35°.
  const double kAmbiguity = std::cos(35.0 * M_PI / 180.0) - std::sin(35.0 * M_PI / 180.0);
  out.ambiguous_orientation = second_x > -2.0 && (best_x - second_x) < kAmbiguity;
  const Labelling& L = candidates[chosen];

  std::map<Cell, int> labelled;  // (row, col) → blob
  int c_min = std::numeric_limits<int>::max(), r_min = std::numeric_limits<int>::max();
  for (const auto& [cell, k] : best.cells) {
    const int i = cell.first, j = j_sign * cell.second;
    c_min = std::min(c_min, L.ci * i + L.cj * j);
    r_min = std::min(r_min, L.ri * i + L.rj * j);
  }
  for (const auto& [cell, k] : best.cells) {
    const int i = cell.first, j = j_sign * cell.second;
    labelled[{L.ri * i + L.rj * j - r_min, L.ci * i + L.cj * j - c_min}] = k;
  }
  for (int r = 0; r < o.rows; ++r) {
    for (int c = 0; c < o.cols; ++c) {
      const auto it = labelled.find({r, c});
      if (it == labelled.end()) {
        out.missing.push_back({r, c});
        continue;
      }
      Correspondence corr;
      corr.p_W = DotPosition(o, r, c);
      corr.pixel = blobs[it->second].centroid;
      out.correspondences.push_back(corr);
      out.indices.push_back({r, c});
    }
  }
  for (int k = 0; k < static_cast<int>(blobs.size()); ++k) {
    if (!best.cell_of[k]) out.rejected.push_back(blobs[k].centroid);
  }
  return out;
}

GridDetection DetectChessboard(const cv::Mat& image, int cols, int rows, double square_m) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1)) {
    throw InvalidArgumentError("DetectChessboard: expected a non-empty 8-bit grey or BGR image");
  }
  if (cols < 2 || rows < 2 || !(square_m > 0.0)) {
    throw InvalidArgumentError(
        fmt::format("chessboard {} x {} inner corners, square {} m: expected at least 2 x 2 and a positive size", cols,
                    rows, square_m));
  }
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = image;
  std::vector<cv::Point2f> corners;
  GridDetection out;
  const bool found =
      cv::findChessboardCorners(gray, cv::Size(cols, rows), corners,
                                cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_FAST_CHECK | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found) {
    out.failure = fmt::format("no chessboard of {} x {} inner corners found", cols, rows);
    return out;
  }
  // As OpenCV's calibration sample: an 11 × 11 window, 30 iterations or 1e-4 px.
  cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
  // OpenCV orders the corners row by row. Make (x, y, z) right-handed with z
  // towards the camera, as for the dot grid: if the image directions of +c and
  // +r turn clockwise (image y down), z = c × r points away and y is mirrored.
  const auto at = [&](int r, int c) {
    const cv::Point2f& q = corners[static_cast<std::size_t>(r * cols + c)];
    return Eigen::Vector2d(q.x, q.y);
  };
  const Eigen::Vector2d dc = at(0, cols - 1) - at(0, 0), dr = at(rows - 1, 0) - at(0, 0);
  const bool mirror = Cross(dc, dr) > 0.0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const cv::Point2f& q = corners[static_cast<std::size_t>(r * cols + c)];
      Correspondence corr;
      corr.p_W = Eigen::Vector3d(c * square_m, (mirror ? rows - 1 - r : r) * square_m, 0.0);
      corr.pixel = Eigen::Vector2d(q.x, q.y);
      out.correspondences.push_back(corr);
      out.indices.push_back({r, c});
    }
  }
  out.blobs = rows * cols;
  return out;
}

cv::Mat DrawDotGridImage(const TsaiCamera& camera, const DotGridOptions& grid, const DotGridRenderOptions& render,
                         Rng* rng) {
  const int width = camera.sensor.width_px, height = camera.sensor.height_px;
  if (width <= 0 || height <= 0) {
    throw InvalidArgumentError("DrawDotGridImage: the camera's sensor needs width_px and height_px");
  }
  if (render.supersample < 1 || render.supersample > 64 || render.outline_points < 8) {
    throw InvalidArgumentError(fmt::format("DrawDotGridImage: supersample {} (1–64), outline_points {} (>= 8)",
                                           render.supersample, render.outline_points));
  }
  if (render.noise_stddev > 0.0 && rng == nullptr) {
    throw InvalidArgumentError("DrawDotGridImage: noise_stddev > 0 needs an Rng");
  }
  cv::Mat image(height, width, CV_64FC3,
                cv::Scalar(render.background_bgr.x(), render.background_bgr.y(), render.background_bgr.z()));
  const int k = render.supersample;
  constexpr int kShift = 8;  // fillPoly sub-pixel bits
  const double radius = 0.5 * grid.dot_diameter_m;
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      if (std::find(render.omit.begin(), render.omit.end(), GridIndex{r, c}) != render.omit.end()) continue;
      const Eigen::Vector3d centre = DotPosition(grid, r, c);
      std::vector<Eigen::Vector2d> outline;
      bool visible = true;
      for (int s = 0; s < render.outline_points && visible; ++s) {
        const double a = 2.0 * M_PI * s / render.outline_points;
        const auto pixel = camera.Project(centre + radius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
        if (pixel)
          outline.push_back(*pixel);
        else
          visible = false;
      }
      if (!visible) continue;
      double x_min = 1e300, x_max = -1e300, y_min = 1e300, y_max = -1e300;
      for (const auto& p : outline) {
        x_min = std::min(x_min, p.x());
        x_max = std::max(x_max, p.x());
        y_min = std::min(y_min, p.y());
        y_max = std::max(y_max, p.y());
      }
      const int x0 = std::max(0, static_cast<int>(std::floor(x_min)) - 1);
      const int y0 = std::max(0, static_cast<int>(std::floor(y_min)) - 1);
      const int x1 = std::min(width - 1, static_cast<int>(std::ceil(x_max)) + 1);
      const int y1 = std::min(height - 1, static_cast<int>(std::ceil(y_max)) + 1);
      if (x1 < x0 || y1 < y0) continue;  // outside the image
      // Coverage of the dot over its box, from a k× supersampled mask.
      cv::Mat fine = cv::Mat::zeros((y1 - y0 + 1) * k, (x1 - x0 + 1) * k, CV_8UC1);
      std::vector<cv::Point> polygon;
      for (const auto& p : outline) {
        // Coarse pixel centres are integers; fine pixel (u, v) covers coarse
        // [x0 + u/k − ½, x0 + (u+1)/k − ½), so its centre is at x0 + (u + ½)/k − ½.
        const double fx = (p.x() - x0 + 0.5) * k - 0.5, fy = (p.y() - y0 + 0.5) * k - 0.5;
        polygon.emplace_back(static_cast<int>(std::lround(fx * (1 << kShift))),
                             static_cast<int>(std::lround(fy * (1 << kShift))));
      }
      const cv::Point* pts = polygon.data();
      const int npts = static_cast<int>(polygon.size());
      cv::fillPoly(fine, &pts, &npts, 1, cv::Scalar(255), cv::LINE_8, kShift);
      cv::Mat coverage;
      cv::resize(fine, coverage, cv::Size(x1 - x0 + 1, y1 - y0 + 1), 0, 0, cv::INTER_AREA);
      for (int y = y0; y <= y1; ++y) {
        auto* row = image.ptr<cv::Vec3d>(y);
        const auto* cov = coverage.ptr<std::uint8_t>(y - y0);
        for (int x = x0; x <= x1; ++x) {
          const double alpha = cov[x - x0] / 255.0;
          for (int ch = 0; ch < 3; ++ch) {
            row[x][ch] = (1.0 - alpha) * row[x][ch] + alpha * render.dot_bgr(ch);
          }
        }
      }
    }
  }
  if (render.noise_stddev > 0.0) {
    for (int y = 0; y < height; ++y) {
      auto* row = image.ptr<cv::Vec3d>(y);
      for (int x = 0; x < width; ++x) {
        for (int ch = 0; ch < 3; ++ch) row[x][ch] += rng->Normal(0.0, render.noise_stddev);
      }
    }
  }
  cv::Mat out;
  image.convertTo(out, CV_8UC3);  // rounds and saturates to 0–255
  return out;
}

namespace {

// The most pixels an image file may declare: 64 MP (8000 x 8000), far above
// any camera of the workcell (648 x 488) and below what 24 GB holds decoded.
constexpr std::uint64_t kMaxImagePixels = std::uint64_t{64} << 20;

std::uint32_t BigEndian32(std::string_view b, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at])} << 24) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 2])} << 8) | std::uint32_t{static_cast<unsigned char>(b[at + 3])};
}

// Width and height a PNG or JPEG header declares; {0, 0} for other formats
// or when the header gives none (the decoder then decides).
std::pair<std::uint64_t, std::uint64_t> DeclaredSize(std::string_view b) {
  if (b.size() >= 24 && b.substr(0, 8) == "\x89PNG\r\n\x1a\n" && b.substr(12, 4) == "IHDR") {
    return {BigEndian32(b, 16), BigEndian32(b, 20)};
  }
  if (b.size() >= 4 && static_cast<unsigned char>(b[0]) == 0xFF && static_cast<unsigned char>(b[1]) == 0xD8) {
    std::size_t i = 2;
    while (i + 9 < b.size()) {
      if (static_cast<unsigned char>(b[i]) != 0xFF) return {0, 0};
      const auto marker = static_cast<unsigned char>(b[i + 1]);
      const std::size_t length = (std::size_t{static_cast<unsigned char>(b[i + 2])} << 8) | static_cast<unsigned char>(b[i + 3]);
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof) {
        const std::uint64_t h = (std::uint64_t{static_cast<unsigned char>(b[i + 5])} << 8) | static_cast<unsigned char>(b[i + 6]);
        const std::uint64_t w = (std::uint64_t{static_cast<unsigned char>(b[i + 7])} << 8) | static_cast<unsigned char>(b[i + 8]);
        return {w, h};
      }
      if (length < 2) return {0, 0};
      i += 2 + length;
    }
  }
  return {0, 0};
}

// Silences the codec libraries' own stderr lines (libpng's warnings) while
// OpenCV decodes or encodes: our one-line error is the only message. Process-
// wide (file descriptor 2), so serialised.
class QuietStderr {
 public:
  QuietStderr() : lock_(Mutex()) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& Mutex() {
    static std::mutex mutex;
    return mutex;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

}  // namespace

cv::Mat LoadImageFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(fmt::format("{}: no such image file", path));
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw FileError(fmt::format("{}: not an image file (a directory or a device)", path));
  }
  const std::string bytes = ReadFileBytes(path, "image");
  const auto [width, height] = DeclaredSize(bytes);
  if (width * height > kMaxImagePixels) {
    throw FileError(fmt::format("{}: the image declares {} x {} pixels; at most {} pixels are read", path, width,
                                height, kMaxImagePixels));
  }
  cv::Mat image;
  try {
    const QuietStderr quiet;
    const cv::Mat buffer(1, static_cast<int>(std::min<std::size_t>(bytes.size(), INT32_MAX)), CV_8UC1,
                         const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    image.release();  // OpenCV's own size limit or a corrupt stream: our message below
  }
  if (image.empty()) throw FileError(fmt::format("{}: cannot read the image (not a PNG, JPEG or other image OpenCV decodes, or corrupt)", path));
  return image;
}

void SaveImageFile(const std::string& path, const cv::Mat& image) {
  std::vector<std::uint8_t> encoded;
  bool ok = false;
  try {
    const QuietStderr quiet;
    ok = cv::imencode(std::filesystem::path(path).extension().string(), image, encoded);
  } catch (const cv::Exception&) {
    throw FileError(fmt::format("{}: cannot encode the image (is the extension .png?)", path));
  }
  if (!ok) throw FileError(fmt::format("{}: cannot encode the image (is the extension .png?)", path));
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()), "image");
}

}  // namespace grasp
