// The laser stripe and its points (thesis §5.3.2 steps 3–6, §5.3.3); the
// cookie cutter and the options are in laser_refinement.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/core/hal/intrin.hpp>

#include "grasp/carving/laser_refinement.hpp"
#include "grasp/core/error.hpp"

namespace grasp {

namespace {

/// A peak excess this high is taken as a clipped (flat-topped) profile: R saturates at 255 and G, B carry the
/// background and its noise (a few grey levels), so a saturated stripe's excess is 240 … 255. [grey levels]
constexpr int kClippedExcess = 235;

void CheckRgbImage(const Image& image, const char* what) {
  if (image.height > 65535) {
    throw InvalidArgumentError(fmt::format("{}: an image {} rows tall; at most 65535", what, image.height));
  }
  if (image.channels != 3 || image.width <= 0 || image.height <= 0 ||
      image.data.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3U) {
    throw InvalidArgumentError(
        fmt::format("{}: a {} × {} image with {} channels and {} samples; expected R, G, B "
                    "with width × height × 3 samples",
                    what, image.width, image.height, image.channels, image.data.size()));
  }
}

}  // namespace

const char* LaserPointKindName(LaserPointKind kind) {
  switch (kind) {
    case LaserPointKind::kObject:
      return "object";
    case LaserPointKind::kTable:
      return "table";
    case LaserPointKind::kUpperBound:
      return "upper_bound";
  }
  return "unknown";
}

std::vector<StripePeak> ExtractStripe(const Image& image, const StripeOptions& options) {
  CheckRgbImage(image, "ExtractStripe");
  LaserRefinementOptions check;
  check.stripe = options;
  ValidateLaserRefinementOptions(check);

  const auto width = static_cast<std::size_t>(image.width);
  const auto height = static_cast<std::size_t>(image.height);
  const std::uint8_t* data = image.data.data();
  const auto excess_at = [&](std::size_t x, std::size_t y) {
    const std::uint8_t* p = data + 3 * (width * y + x);
    const int gb = std::max(p[1], p[2]);
    return p[0] > gb ? p[0] - gb : 0;
  };
  // The search: one row-major pass over every search_row_step-th row for each column's strongest red excess
  // e = R − max(G, B) (0 where negative) and its first row, 16 columns at a time; then each column's maximum is
  // refined over the rows around it. The pass is what costs (the whole image is read); the stripe is several
  // rows tall, so a step of 2 still samples its upper half.
  const auto step = static_cast<std::size_t>(options.search_row_step);
  std::vector<std::uint8_t> best(width, 0);
  std::vector<std::uint16_t> best_row(width, 0);
  for (std::size_t y = 0; y < height; y += step) {
    const std::uint8_t* p = data + 3 * width * y;
    std::size_t x = 0;
#if CV_SIMD128
    const cv::v_uint16x8 row_vector = cv::v_setall_u16(static_cast<std::uint16_t>(y));
    const cv::v_uint16x8 zero = cv::v_setzero_u16();
    for (; x + 16 <= width; x += 16) {
      cv::v_uint8x16 r;
      cv::v_uint8x16 g;
      cv::v_uint8x16 b;
      cv::v_load_deinterleave(p + 3 * x, r, g, b);
      const cv::v_uint8x16 e = r - cv::v_max(g, b);  // saturating: 0 where G or B is larger
      const cv::v_uint8x16 old = cv::v_load(best.data() + x);
      const cv::v_uint8x16 greater = e > old;
      cv::v_store(best.data() + x, cv::v_max(e, old));
      cv::v_uint16x8 greater_lo;
      cv::v_uint16x8 greater_hi;
      cv::v_expand(greater, greater_lo, greater_hi);  // 0xFF → 0x00FF
      const cv::v_uint16x8 rows_lo = cv::v_load(best_row.data() + x);
      const cv::v_uint16x8 rows_hi = cv::v_load(best_row.data() + x + 8);
      cv::v_store(best_row.data() + x, cv::v_select(greater_lo != zero, row_vector, rows_lo));
      cv::v_store(best_row.data() + x + 8, cv::v_select(greater_hi != zero, row_vector, rows_hi));
    }
#endif
    for (; x < width; ++x) {
      const int e = excess_at(x, y);
      if (e > best[x]) {
        best[x] = static_cast<std::uint8_t>(e);
        best_row[x] = static_cast<std::uint16_t>(y);
      }
    }
  }

  std::vector<StripePeak> peaks;
  peaks.reserve(width);
  for (std::size_t x = 0; x < width; ++x) {
    if (best[x] == 0) continue;
    // The true maximum within a search step of the sampled one.
    std::int64_t centre = best_row[x];
    int peak = best[x];
    const auto refine_lo =
        static_cast<std::size_t>(std::max<std::int64_t>(0, centre - static_cast<std::int64_t>(step) + 1));
    const std::size_t refine_hi = std::min(height - 1, static_cast<std::size_t>(centre) + step - 1);
    for (std::size_t y = refine_lo; y <= refine_hi; ++y) {
      const int e = excess_at(x, y);
      if (e > peak) {
        peak = e;
        centre = static_cast<std::int64_t>(y);
      }
    }
    if (peak < options.min_peak_excess) continue;
    // The run: contiguous rows around the strongest pixel with excess ≥ fraction · peak.
    const double level = options.run_fraction * peak;
    auto at = [&](std::int64_t row) { return static_cast<double>(excess_at(x, static_cast<std::size_t>(row))); };
    const auto rows = static_cast<std::int64_t>(height);
    std::int64_t top = centre;
    std::int64_t bottom = centre;
    while (top > 0 && at(top - 1) >= level) --top;
    while (bottom + 1 < rows && at(bottom + 1) >= level) ++bottom;
    const int run = static_cast<int>(bottom - top + 1);
    if (run > options.max_run_px || run < options.min_run_px) continue;
    double row_px = static_cast<double>(centre);
    const double near_peak = 0.98 * peak;
    const bool plateau = peak >= kClippedExcess || (centre > 0 && at(centre - 1) >= near_peak) ||
                         (centre + 1 < rows && at(centre + 1) >= near_peak);
    if (!plateau && centre > 0 && centre + 1 < rows && at(centre - 1) > 0.0 && at(centre + 1) > 0.0) {
      // A Gaussian through the peak and its two neighbours (exact for a Gaussian profile).
      const double a = std::log(at(centre - 1));
      const double b = std::log(at(centre));
      const double c = std::log(at(centre + 1));
      const double curvature = a - 2.0 * b + c;
      if (curvature < 0.0) row_px += std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
    } else {
      // A flat (saturated) top: the midpoint of the two crossings of `level`, each interpolated linearly.
      const double upper = top > 0 ? top - (at(top) - level) / std::max(1e-9, at(top) - at(top - 1)) : top - 0.5;
      const double lower = bottom + 1 < rows
                               ? bottom + (at(bottom) - level) / std::max(1e-9, at(bottom) - at(bottom + 1))
                               : bottom + 0.5;
      row_px = 0.5 * (upper + lower);
    }
    peaks.push_back(StripePeak{static_cast<double>(x), row_px, peak, run});
  }
  return peaks;
}

std::vector<LaserPoint> TriangulateStripe(std::span<const StripePeak> peaks, const LaserPlaneCalibration& calibration,
                                          const Eigen::Vector3d& displacement_W, int frame) {
  if (!displacement_W.allFinite()) {
    throw InvalidArgumentError(fmt::format("TriangulateStripe: frame {}'s displacement is not finite", frame));
  }
  std::vector<LaserPoint> points;
  points.reserve(peaks.size());
  for (const StripePeak& peak : peaks) {
    const auto p_W = calibration.PixelToWorld(Eigen::Vector2d(peak.column_px, peak.row_px), displacement_W);
    if (!p_W || !p_W->allFinite()) continue;
    points.push_back(LaserPoint{*p_W, LaserPointKind::kObject, frame, peak.column_px});
  }
  return points;
}

bool InsideBeamModel(const BeamModel& model, const Eigen::Vector3d& p_W, double margin_m) {
  const BeamStack& stack = model.along_x;
  if (stack.beams.empty() || !p_W.allFinite()) return false;
  const double pitch = stack.pitch_m;
  const double u = p_W.y();
  const double z = p_W.z();
  // Cells whose square section, grown by the margin, contains (u, z).
  const auto first = [&](double value, double origin) {
    return static_cast<int>(std::ceil((value - margin_m - origin) / pitch - 0.5));
  };
  const auto last = [&](double value, double origin) {
    return static_cast<int>(std::floor((value + margin_m - origin) / pitch + 0.5));
  };
  const int u_lo = std::max(0, first(u, stack.origin.x()));
  const int u_hi = std::min(stack.count_u - 1, last(u, stack.origin.x()));
  const int z_lo = std::max(0, first(z, stack.origin.y()));
  const int z_hi = std::min(stack.count_z - 1, last(z, stack.origin.y()));
  for (int i_z = z_lo; i_z <= z_hi; ++i_z) {
    for (int i_u = u_lo; i_u <= u_hi; ++i_u) {
      const Beam& beam = stack.beams[stack.Index(i_u, i_z)];
      if (beam.exists && p_W.x() >= beam.lo - margin_m && p_W.x() <= beam.hi + margin_m) return true;
    }
  }
  return false;
}

void SelectObjectPoints(std::vector<LaserPoint>& frame_points, const BeamModel* silhouette,
                        const ObjectSelectionOptions& options) {
  LaserRefinementOptions check;
  check.selection = options;
  ValidateLaserRefinementOptions(check);
  for (LaserPoint& point : frame_points) {
    const bool above = point.p_W.z() > options.table_z_m + options.min_height_m;
    const bool inside = silhouette == nullptr || InsideBeamModel(*silhouette, point.p_W, options.footprint_margin_m);
    point.kind = above && inside ? LaserPointKind::kObject : LaserPointKind::kTable;
  }
  // §5.3.3: between two object points of the frame, every column without an object point gets an upper bound. With
  // fill_object_edges, also between an object point and the nearest table point beyond a break next to it: the
  // break is the object's laser shadow (or its occlusion of the stripe), and the line from the object's edge to the
  // first lit table point is the shadow's ray, above which the surface would have been lit.
  std::vector<LaserPoint> filled;
  const auto fill = [&](const LaserPoint& a, const LaserPoint& b) {
    const double columns = b.column_px - a.column_px;
    if (!(columns > 1.5) || std::abs(b.p_W.y() - a.p_W.y()) > options.max_gap_m) return;
    for (double column = std::floor(a.column_px) + 1.0; column < b.column_px - 0.5; column += 1.0) {
      const double t = (column - a.column_px) / columns;
      filled.push_back(LaserPoint{(1.0 - t) * a.p_W + t * b.p_W, LaserPointKind::kUpperBound, b.frame, column});
    }
  };
  std::size_t first = frame_points.size();
  std::size_t last = 0;
  const LaserPoint* previous_object = nullptr;
  for (std::size_t i = 0; i < frame_points.size(); ++i) {
    const LaserPoint& point = frame_points[i];
    if (point.kind != LaserPointKind::kObject) continue;
    if (previous_object != nullptr) fill(*previous_object, point);
    previous_object = &point;
    first = std::min(first, i);
    last = i;
  }
  if (options.fill_object_edges && first < frame_points.size()) {
    if (first > 0) fill(frame_points[first - 1], frame_points[first]);  // the table point before the object
    if (last + 1 < frame_points.size()) fill(frame_points[last], frame_points[last + 1]);
  }
  frame_points.insert(frame_points.end(), filled.begin(), filled.end());
  std::stable_sort(frame_points.begin(), frame_points.end(),
                   [](const LaserPoint& a, const LaserPoint& b) { return a.column_px < b.column_px; });
}

LaserMeasurement MeasureLaserScan(const LaserScan& scan, const BeamModel* silhouette,
                                  const LaserRefinementOptions& options) {
  ValidateLaserRefinementOptions(options);
  LaserMeasurement out;
  out.stripe_points_per_frame.reserve(scan.frames.size());
  // At most one measured point per column and frame, plus the upper bounds of the breaks: reserve once (growing a
  // vector of ~10⁵ points costs more than the triangulation).
  if (!scan.frames.empty()) {
    out.points.reserve(scan.frames.size() * static_cast<std::size_t>(std::max(0, scan.frames.front().image.width)) * 5 /
                       4);
  }
  for (std::size_t k = 0; k < scan.frames.size(); ++k) {
    const LaserFrame& frame = scan.frames[k];
    const std::vector<StripePeak> peaks = ExtractStripe(frame.image, options.stripe);
    out.stripe_points_per_frame.push_back(peaks.size());
    std::vector<LaserPoint> points =
        TriangulateStripe(peaks, scan.calibration, frame.displacement_W, static_cast<int>(k));
    SelectObjectPoints(points, silhouette, options.selection);
    out.points.insert(out.points.end(), points.begin(), points.end());
  }
  for (const LaserPoint& point : out.points) {
    switch (point.kind) {
      case LaserPointKind::kObject:
        ++out.object_points;
        break;
      case LaserPointKind::kTable:
        ++out.table_points;
        break;
      case LaserPointKind::kUpperBound:
        ++out.upper_bound_points;
        break;
    }
  }
  return out;
}

PointCloud LaserModelCloud(std::span<const LaserPoint> points) {
  std::vector<Eigen::Vector3d> kept;
  for (const LaserPoint& point : points) {
    if (point.kind != LaserPointKind::kTable) kept.push_back(point.p_W);
  }
  PointCloud cloud;
  cloud.points.resize(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) cloud.points.col(static_cast<Eigen::Index>(i)) = kept[i];
  return cloud;
}

}  // namespace grasp
