// The laser stripe and its points (thesis §5.3.2 steps 3–6, §5.3.3); the
// cookie cutter and the options are in laser_refinement.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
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

std::size_t StripeRegion::Area(int width, int height) const {
  const auto span = [](int begin, int end, int size) {
    return static_cast<std::size_t>(std::max(0, std::min(end, size) - std::max(begin, 0)));
  };
  return span(x_begin, x_end, width) * span(y_begin, y_end, height);
}

std::vector<StripePeak> ExtractStripe(const Image& image, const StripeOptions& options, const StripeRegion& region) {
  CheckRgbImage(image, "ExtractStripe");
  LaserRefinementOptions check;
  check.stripe = options;
  ValidateLaserRefinementOptions(check);

  const auto width = static_cast<std::size_t>(image.width);
  const auto height = static_cast<std::size_t>(image.height);
  // The region, clipped to the image: columns [x0, x1), rows [y0, y1).
  const auto x0 = static_cast<std::size_t>(std::clamp(region.x_begin, 0, image.width));
  const auto x1 = static_cast<std::size_t>(std::clamp(region.x_end, static_cast<int>(x0), image.width));
  const auto y0 = static_cast<std::size_t>(std::clamp(region.y_begin, 0, image.height));
  const auto y1 = static_cast<std::size_t>(std::clamp(region.y_end, static_cast<int>(y0), image.height));
  if (x0 >= x1 || y0 >= y1) return {};
  const std::uint8_t* data = image.data.data();
  const auto excess_at = [&](std::size_t x, std::size_t y) {
    const std::uint8_t* p = data + 3 * (width * y + x);
    const int gb = std::max(p[1], p[2]);
    return p[0] > gb ? p[0] - gb : 0;
  };
  // The search: one row-major pass over every search_row_step-th row for each column's strongest red excess
  // e = R − max(G, B) (0 where negative) and its first row, 16 columns at a time; then each column's maximum is
  // refined over the rows around it. The pass is what costs (the whole region is read); the stripe is several
  // rows tall, so a step of 2 still samples its upper half.
  const auto step = static_cast<std::size_t>(options.search_row_step);
  // The sampled rows are the whole image's (multiples of the step) within the region, so a region around the
  // stripe finds what the whole image does; a region thinner than the step samples its first row.
  std::vector<std::uint8_t> best(width, 0);
  std::vector<std::uint16_t> best_row(width, 0);
  std::size_t first_row = (y0 + step - 1) / step * step;
  if (first_row >= y1) first_row = y0;
  for (std::size_t y = first_row; y < y1; y += step) {
    const std::uint8_t* p = data + 3 * width * y;
    std::size_t x = x0;
#if CV_SIMD128
    const cv::v_uint16x8 row_vector = cv::v_setall_u16(static_cast<std::uint16_t>(y));
    const cv::v_uint16x8 zero = cv::v_setzero_u16();
    for (; x + 16 <= x1; x += 16) {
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
    for (; x < x1; ++x) {
      const int e = excess_at(x, y);
      if (e > best[x]) {
        best[x] = static_cast<std::uint8_t>(e);
        best_row[x] = static_cast<std::uint16_t>(y);
      }
    }
  }

  std::vector<StripePeak> peaks;
  peaks.reserve(x1 - x0);
  for (std::size_t x = x0; x < x1; ++x) {
    if (best[x] == 0) continue;
    // The true maximum within a search step of the sampled one (and within the region).
    std::int64_t centre = best_row[x];
    int peak = best[x];
    const auto refine_lo = static_cast<std::size_t>(
        std::max<std::int64_t>(static_cast<std::int64_t>(y0), centre - static_cast<std::int64_t>(step) + 1));
    const std::size_t refine_hi = std::min(y1 - 1, static_cast<std::size_t>(centre) + step - 1);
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

StripeRegion StripeRegionOfBox(const LaserPlaneCalibration& calibration, const Eigen::Vector3d& displacement_W,
                               const Eigen::AlignedBox3d& box_W, double margin_m, int width, int height) {
  if (box_W.isEmpty() || !box_W.min().allFinite() || !box_W.max().allFinite() || !displacement_W.allFinite()) {
    throw InvalidArgumentError("StripeRegionOfBox: the box (and the displacement) must be finite and not empty");
  }
  if (!(margin_m >= 0.0 && std::isfinite(margin_m)) || width <= 0 || height <= 0) {
    throw InvalidArgumentError(fmt::format(
        "StripeRegionOfBox: margin {} m and image {} × {} px; expected a finite margin ≥ 0 and a size > 0", margin_m,
        width, height));
  }
  const StripeRegion whole;
  // At the calibration pose (camera and laser move together, so the camera's pose relative to the plane is the
  // calibration's): the frame's box moved back by the displacement, and the plane through o with normal n, spanned
  // by the horizontal e_h and e_v (upwards for a vertical plane).
  const TsaiCamera camera = calibration.CameraInWorld();
  const Eigen::Vector3d o = calibration.X_WP.translation();
  const Eigen::Vector3d n = calibration.X_WP.linear().col(2);
  Eigen::Vector3d e_h = n.cross(Eigen::Vector3d::UnitZ());
  if (e_h.norm() < 1e-6) return whole;  // a horizontal plane: no lateral direction
  e_h.normalize();
  const Eigen::Vector3d e_v = n.cross(e_h);
  Eigen::AlignedBox3d grown = box_W;
  grown.min() -= Eigen::Vector3d::Constant(margin_m) + displacement_W;
  grown.max() += Eigen::Vector3d::Constant(margin_m) - displacement_W;
  std::array<Eigen::Vector3d, 8> corners;
  std::array<double, 8> side;  // signed distance to the plane
  double side_lo = std::numeric_limits<double>::infinity();
  double side_hi = -side_lo;
  for (int k = 0; k < 8; ++k) {
    const auto index = static_cast<std::size_t>(k);
    corners[index] = grown.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
    side[index] = n.dot(corners[index] - o);
    side_lo = std::min(side_lo, side[index]);
    side_hi = std::max(side_hi, side[index]);
  }
  if (side_lo > 0.0 || side_hi < 0.0) return StripeRegion{0, 0, 0, 0};  // the plane misses the box
  // The plane's section of the box, in (h, v): where its 12 edges cross the plane.
  Eigen::AlignedBox2d section;
  const auto plane_coordinates = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector2d(e_h.dot(p - o), e_v.dot(p - o));
  };
  for (int a = 0; a < 8; ++a) {
    for (int b = a + 1; b < 8; ++b) {
      if (std::popcount(static_cast<unsigned>(a ^ b)) != 1) continue;  // not an edge
      const double sa = side[static_cast<std::size_t>(a)];
      const double sb = side[static_cast<std::size_t>(b)];
      if (sa * sb > 0.0) continue;
      const Eigen::Vector3d& p = corners[static_cast<std::size_t>(a)];
      const Eigen::Vector3d& q = corners[static_cast<std::size_t>(b)];
      section.extend(plane_coordinates(sa == sb ? p : Eigen::Vector3d(p + sa / (sa - sb) * (q - p))));
      if (sa == sb) section.extend(plane_coordinates(q));
    }
  }
  // The stripe the box hides from the camera lies beside the section: widen it sideways (only: the stripe is on a
  // surface between the table and the box's top) to the corners projected from the camera's centre onto the plane.
  const Eigen::Vector3d c = camera.X_WC().translation();
  const double side_c = n.dot(c - o);
  if (side_c == 0.0) return whole;
  for (std::size_t k = 0; k < 8; ++k) {
    if (side[k] * side_c > 0.0 && std::abs(side[k]) >= std::abs(side_c)) return whole;  // at or behind the camera
    const double t = side_c / (side_c - side[k]);
    const double h = e_h.dot(c + t * (corners[k] - c) - o);
    section.extend(Eigen::Vector2d(h, section.min().y()));
  }
  // The rectangle's border, projected (the distortion bends its sides: 8 samples a side), plus 3 px.
  double u0 = std::numeric_limits<double>::infinity();
  double v0 = u0;
  double u1 = -u0;
  double v1 = -u0;
  constexpr int kSamples = 8;
  const Eigen::Vector2d lo = section.min();
  const Eigen::Vector2d hi = section.max();
  for (int edge = 0; edge < 4; ++edge) {
    for (int k = 0; k <= kSamples; ++k) {
      const double f = static_cast<double>(k) / kSamples;
      const Eigen::Vector2d hv = edge == 0   ? Eigen::Vector2d(lo.x() + f * (hi.x() - lo.x()), lo.y())
                                 : edge == 1 ? Eigen::Vector2d(lo.x() + f * (hi.x() - lo.x()), hi.y())
                                 : edge == 2 ? Eigen::Vector2d(lo.x(), lo.y() + f * (hi.y() - lo.y()))
                                             : Eigen::Vector2d(hi.x(), lo.y() + f * (hi.y() - lo.y()));
      const std::optional<Eigen::Vector2d> px = camera.Project(o + hv.x() * e_h + hv.y() * e_v);
      if (!px || !px->allFinite()) return whole;
      u0 = std::min(u0, px->x());
      u1 = std::max(u1, px->x());
      v0 = std::min(v0, px->y());
      v1 = std::max(v1, px->y());
    }
  }
  constexpr double kMarginPx = 3.0;
  const auto clamp_px = [](double v, int size) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(size)));
  };
  StripeRegion region;
  region.x_begin = clamp_px(std::floor(u0 - kMarginPx), width);
  region.x_end = clamp_px(std::ceil(u1 + kMarginPx) + 1.0, width);
  region.y_begin = clamp_px(std::floor(v0 - kMarginPx), height);
  region.y_end = clamp_px(std::ceil(v1 + kMarginPx) + 1.0, height);
  return region;
}

Eigen::AlignedBox3d BeamModelBox(const BeamModel& model, double table_z_m) {
  Eigen::AlignedBox3d box;
  for (const BeamStack* stack : {&model.along_x, &model.along_y}) {
    const double h = 0.5 * stack->pitch_m;
    const int u_axis = stack->axis == 0 ? 1 : 0;
    for (std::size_t i = 0; i < stack->beams.size(); ++i) {
      const Beam& beam = stack->beams[i];
      if (!beam.exists) continue;
      const Eigen::Vector2d uz = stack->CellCentre(i);
      Eigen::Vector3d lo;
      Eigen::Vector3d hi;
      lo[stack->axis] = beam.lo;
      hi[stack->axis] = beam.hi;
      lo[u_axis] = uz.x() - h;
      hi[u_axis] = uz.x() + h;
      lo.z() = uz.y() - h;
      hi.z() = uz.y() + h;
      box.extend(lo);
      box.extend(hi);
    }
  }
  if (!box.isEmpty()) box.min().z() = std::min(box.min().z(), table_z_m);
  return box;
}

std::vector<StripeRegion> StripeRegionsOfModel(const LaserScan& scan, const BeamModel& silhouette, double margin_m,
                                               double table_z_m) {
  const Eigen::AlignedBox3d box = BeamModelBox(silhouette, table_z_m);
  std::vector<StripeRegion> regions;
  regions.reserve(scan.frames.size());
  for (const LaserFrame& frame : scan.frames) {
    regions.push_back(box.isEmpty() ? StripeRegion{0, 0, 0, 0}
                                    : StripeRegionOfBox(scan.calibration, frame.displacement_W, box, margin_m,
                                                        std::max(1, frame.image.width),
                                                        std::max(1, frame.image.height)));
  }
  return regions;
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
                                  const LaserRefinementOptions& options, std::span<const StripeRegion> regions) {
  ValidateLaserRefinementOptions(options);
  if (!regions.empty() && regions.size() != scan.frames.size()) {
    throw InvalidArgumentError(fmt::format("MeasureLaserScan: {} stripe regions for {} frames; expected none or one "
                                           "per frame",
                                           regions.size(), scan.frames.size()));
  }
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
    const std::vector<StripePeak> peaks =
        ExtractStripe(frame.image, options.stripe, regions.empty() ? StripeRegion{} : regions[k]);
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
