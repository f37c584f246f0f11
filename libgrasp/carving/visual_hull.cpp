#include "grasp/carving/visual_hull.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "grasp/core/error.hpp"

namespace grasp {

OptionGroup DescribeCarveOptions(CarveOptions& o) {
  return OptionGroup{
      "carving",
      {NumberField("b_short_m", o.b_short_m, 1e-6, 0.01, "m",
                   "b_short: the beam shortening distance (Table 5-1: 0.25 mm)"),
       NumberField("pitch_m", o.pitch_m, 1e-4, 0.05, "m", "side of a beam's square section (ours)"),
       NumberField("max_object_height_m", o.max_object_height_m, 1e-3, 1.0, "m",
                   "height of the starting block above the table (ours)"),
       NumberField("block_margin_m", o.block_margin_m, 0.0, 0.5, "m",
                   "added to the overhead footprint on every horizontal side (ours)"),
       ChoiceField(
           "mode", o.mode, {"stepped", "exact"},
           "stepped: Figure 5-7's b_short steps (the thesis); exact: the undistorted segment, same within b_short")}};
}

void ValidateCarveOptions(const CarveOptions& options) {
  CarveOptions copy = options;
  const OptionGroup group = DescribeCarveOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
}

const char* CarveModeName(CarveMode mode) { return mode == CarveMode::kStepped ? "stepped" : "exact"; }

namespace {

void CheckView(const SilhouetteView& view, const char* what) {
  ValidateTsaiCamera(view.camera);
  if (view.mask.empty() || view.mask.type() != CV_8UC1 || view.mask.cols != view.camera.sensor.width_px ||
      view.mask.rows != view.camera.sensor.height_px) {
    throw InvalidArgumentError(
        fmt::format("{}: view '{}': the mask must be CV_8UC1 of the camera's {} × {} image "
                    "({} × {}, type {} given)",
                    what, view.name, view.camera.sensor.width_px, view.camera.sensor.height_px, view.mask.cols,
                    view.mask.rows, view.mask.empty() ? -1 : view.mask.type()));
  }
}

bool MaskAt(const cv::Mat& mask, double x, double y) {
  const double rx = std::floor(x + 0.5), ry = std::floor(y + 0.5);
  if (!(rx >= 0.0 && ry >= 0.0 && rx < mask.cols && ry < mask.rows)) return false;  // also NaN
  return mask.at<std::uint8_t>(static_cast<int>(ry), static_cast<int>(rx)) != 0;
}

// The stepped mode's predicate: the full Tsai projection, rounded to the nearest pixel.
bool InsideStepped(const SilhouetteView& view, const Eigen::Vector3d& p_W) {
  const std::optional<Eigen::Vector2d> px = view.camera.Project(p_W);
  return px && MaskAt(view.mask, px->x(), px->y());
}

// A lower bound on each pixel's Euclidean distance to the nearest nonzero pixel of `mask` (0 on those), CV_32F: the
// two-pass 3 × 3 chamfer transform with the weights a = cos 22.5°, b = a + sin 22.5° (the largest with a path
// length never above the Euclidean distance: a cos θ + (b − a) sin θ ≤ 1), within 7.6 % of it. Pixels with no
// nonzero pixel in the mask get a large value.
cv::Mat LowerBoundDistance(const cv::Mat& mask) {
  constexpr float kA = 0.92387953f, kB = 0.92387953f + 0.38268343f, kFar = 1e6f;
  const int w = mask.cols, h = mask.rows;
  cv::Mat d(h, w, CV_32F);
  // Each pass: the three neighbours of the previous row (a loop without branches, which the compiler vectorises),
  // then the one before in the row (sequential).
  const auto from_row = [w](float* row, const float* other) {
    row[0] = std::min(row[0], std::min(other[0] + kA, w > 1 ? other[1] + kB : kFar));
    for (int x = 1; x + 1 < w; ++x) {
      row[x] = std::min(row[x], std::min(other[x] + kA, std::min(other[x - 1], other[x + 1]) + kB));
    }
    if (w > 1) row[w - 1] = std::min(row[w - 1], std::min(other[w - 1] + kA, other[w - 2] + kB));
  };
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    float* row = d.ptr<float>(y);
    for (int x = 0; x < w; ++x) row[x] = m[x] != 0 ? 0.0f : kFar;
    if (y > 0) from_row(row, d.ptr<float>(y - 1));
    for (int x = 1; x < w; ++x) row[x] = std::min(row[x], row[x - 1] + kA);
  }
  for (int y = h - 1; y >= 0; --y) {
    float* row = d.ptr<float>(y);
    if (y + 1 < h) from_row(row, d.ptr<float>(y + 1));
    for (int x = w - 2; x >= 0; --x) row[x] = std::min(row[x], row[x + 1] + kA);
  }
  return d;
}

// Per-view tables of the exact mode (see the overview).
class ExactView {
 public:
  explicit ExactView(const SilhouetteView& view) : view_(view) {
    const TsaiCamera& cam = view.camera;
    fx_ = cam.FocalLengthXPx();
    fy_ = cam.FocalLengthYPx();
    const cv::Mat& mask = view.mask;
    const cv::Rect box = cv::boundingRect(mask);  // of the nonzero pixels
    if (box.empty()) return;
    empty_ = false;
    constexpr int kMargin = 3;
    roi_ = cv::Rect(box.x - kMargin, box.y - kMargin, box.width + 2 * kMargin, box.height + 2 * kMargin) &
           cv::Rect(0, 0, mask.cols, mask.rows);
    mask_roi_ = mask(roi_);
    distance_ = LowerBoundDistance(mask_roi_);
    // The undistorted image of the ROI: bounded by the undistorted image of its border.
    u0_ = v0_ = std::numeric_limits<double>::infinity();
    u1_ = v1_ = -std::numeric_limits<double>::infinity();
    auto extend = [&](double x, double y) {
      const Eigen::Vector2d u = cam.UndistortPixel(Eigen::Vector2d(x, y));
      u0_ = std::min(u0_, u.x());
      u1_ = std::max(u1_, u.x());
      v0_ = std::min(v0_, u.y());
      v1_ = std::max(v1_, u.y());
    };
    const double xa = roi_.x - 0.5, xb = roi_.x + roi_.width - 0.5, ya = roi_.y - 0.5, yb = roi_.y + roi_.height - 0.5;
    for (double x = xa; x < xb + 2.0; x += 2.0) {
      extend(std::min(x, xb), ya);
      extend(std::min(x, xb), yb);
    }
    for (double y = ya; y < yb + 2.0; y += 2.0) {
      extend(xa, std::min(y, yb));
      extend(xb, std::min(y, yb));
    }
    u0_ -= 1.0;
    v0_ -= 1.0;
    u1_ += 1.0;
    v1_ += 1.0;
    // The distortion map on a kGrid-pixel grid over [u0, u1] × [v0, v1].
    nu_ = static_cast<int>(std::ceil((u1_ - u0_) / kGrid)) + 2;
    nv_ = static_cast<int>(std::ceil((v1_ - v0_) / kGrid)) + 2;
    map_.resize(static_cast<std::size_t>(nu_) * static_cast<std::size_t>(nv_));
    for (int j = 0; j < nv_; ++j) {
      for (int i = 0; i < nu_; ++i) {
        const std::optional<Eigen::Vector2d> d = cam.DistortPixel(Eigen::Vector2d(u0_ + kGrid * i, v0_ + kGrid * j));
        map_[static_cast<std::size_t>(i + nu_ * j)] =
            d ? Eigen::Vector2f(static_cast<float>(d->x()), static_cast<float>(d->y()))
              : Eigen::Vector2f::Constant(std::numeric_limits<float>::quiet_NaN());
      }
    }
  }

  [[nodiscard]] bool Empty() const { return empty_; }

  // The undistorted pixel of a camera-frame point (the ideal pinhole of the same f, s_x, C_x, C_y).
  [[nodiscard]] Eigen::Vector2d Pinhole(const Eigen::Vector3d& p_C) const {
    return {fx_ * p_C.x() / p_C.z() + view_.camera.cx_px, fy_ * p_C.y() / p_C.z() + view_.camera.cy_px};
  }

  // Clips the segment a + s (b − a), s ∈ [0, 1], to the undistorted box; false if it misses.
  bool Clip(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double& s0, double& s1) const {
    s0 = 0.0;
    s1 = 1.0;
    const double lo[2] = {u0_, v0_}, hi[2] = {u1_, v1_};
    for (int k = 0; k < 2; ++k) {
      const double d = b[k] - a[k];
      if (std::abs(d) < 1e-12) {
        if (a[k] < lo[k] || a[k] > hi[k]) return false;
        continue;
      }
      double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
      if (ta > tb) std::swap(ta, tb);
      s0 = std::max(s0, ta);
      s1 = std::min(s1, tb);
    }
    return s0 <= s1;
  }

  // The distorted pixel of the undistorted pixel q, through the interpolated distortion map; false outside the map.
  bool Distort(const Eigen::Vector2d& q, Eigen::Vector2d& d) const {
    const double gi = (q.x() - u0_) / kGrid, gj = (q.y() - v0_) / kGrid;
    if (!(gi >= 0.0 && gj >= 0.0 && gi < nu_ - 1 && gj < nv_ - 1)) return false;
    const int i = static_cast<int>(gi), j = static_cast<int>(gj);
    const float fu = static_cast<float>(gi - i), fv = static_cast<float>(gj - j);
    const std::size_t k = static_cast<std::size_t>(i + nu_ * j);
    const Eigen::Vector2f m = (1.0f - fv) * ((1.0f - fu) * map_[k] + fu * map_[k + 1]) +
                              fv * ((1.0f - fu) * map_[k + nu_] + fu * map_[k + nu_ + 1]);
    d = m.cast<double>();
    return d.allFinite();
  }

  // Whether the undistorted pixel q is inside the silhouette (the stepped predicate, through the interpolated
  // distortion map), and a distance [px] it is safe to move before that can change.
  bool Inside(const Eigen::Vector2d& q, double& safe_px) const {
    safe_px = 0.0;
    Eigen::Vector2d d;
    if (!Distort(q, d)) return false;
    return InsideDistorted(d, safe_px);
  }

  // Inside for the distorted pixel d of q.
  bool InsideDistorted(const Eigen::Vector2d& d, double& safe_px) const {
    safe_px = 0.0;
    const double rx = std::floor(d.x() + 0.5), ry = std::floor(d.y() + 0.5);
    const int x = static_cast<int>(rx) - roi_.x, y = static_cast<int>(ry) - roi_.y;
    if (x < 0 || y < 0 || x >= roi_.width || y >= roi_.height) return false;
    if (mask_roi_.at<std::uint8_t>(y, x) != 0) return true;
    // Rounding moves a point by ≤ 0.71 px on each side; the distortion stretches by < 5 %.
    safe_px = std::max(0.0, (distance_.at<float>(y, x) - 1.5) / 1.05);
    return false;
  }

  // The pixels the straight distorted segment d0 → d1 crosses, in order (Amanatides–Woo on the rounding grid:
  // pixel (x, y) holds [x − ½, x + ½) × [y − ½, y + ½)): the fraction of the segment where it first enters a
  // silhouette pixel (0 if d0's is one), or a negative value if it enters none.
  [[nodiscard]] double FirstInsideFraction(const Eigen::Vector2d& d0, const Eigen::Vector2d& d1) const {
    const Eigen::Vector2d g0 = d0 + Eigen::Vector2d::Constant(0.5), delta = d1 - d0;
    int cx = static_cast<int>(std::floor(g0.x())), cy = static_cast<int>(std::floor(g0.y()));
    const Eigen::Vector2d g1 = d1 + Eigen::Vector2d::Constant(0.5);
    const int ex = static_cast<int>(std::floor(g1.x())), ey = static_cast<int>(std::floor(g1.y()));
    const int step_x = delta.x() > 0.0 ? 1 : -1, step_y = delta.y() > 0.0 ? 1 : -1;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double dt_x = delta.x() != 0.0 ? 1.0 / std::abs(delta.x()) : kInf;
    const double dt_y = delta.y() != 0.0 ? 1.0 / std::abs(delta.y()) : kInf;
    double next_x = delta.x() != 0.0 ? ((step_x > 0 ? cx + 1 - g0.x() : g0.x() - cx) * dt_x) : kInf;
    double next_y = delta.y() != 0.0 ? ((step_y > 0 ? cy + 1 - g0.y() : g0.y() - cy) * dt_y) : kInf;
    double t = 0.0;
    const int steps = std::abs(ex - cx) + std::abs(ey - cy);
    for (int n = 0;; ++n) {
      const int x = cx - roi_.x, y = cy - roi_.y;
      if (x >= 0 && y >= 0 && x < roi_.width && y < roi_.height && mask_roi_.at<std::uint8_t>(y, x) != 0) return t;
      if (n >= steps) return -1.0;
      if (next_x < next_y) {
        t = next_x;
        next_x += dt_x;
        cx += step_x;
      } else {
        t = next_y;
        next_y += dt_y;
        cy += step_y;
      }
      if (t > 1.0) return -1.0;
    }
  }

 private:
  static constexpr double kGrid = 4.0;
  const SilhouetteView& view_;
  bool empty_ = true;
  double fx_ = 0.0, fy_ = 0.0;
  cv::Rect roi_;
  cv::Mat mask_roi_;  // the mask's ROI (a view, no copy)
  cv::Mat distance_;
  double u0_ = 0.0, v0_ = 0.0, u1_ = 0.0, v1_ = 0.0;
  int nu_ = 0, nv_ = 0;
  std::vector<Eigen::Vector2f> map_;
};

// Perspective-correct: the beam fraction t of the image fraction s between end points at depths za, zb.
double BeamFraction(double s, double za, double zb) { return s * za / ((1.0 - s) * zb + s * za); }

// Walks from s_from towards s_to (either direction) to the first inside point; returns its s, or NaN.
// `outside_s` is an outside point just before it (or s_from if that is inside). Far from the silhouette the walk
// jumps by the distance transform's bound; within kTracePx of it, it follows the pixels the segment crosses
// (FirstInsideFraction on distorted chords of kTracePx of the segment), so it finds the first inside pixel however
// thin the sliver of it the segment crosses, to kEntryPx.
double Walk(const ExactView& ev, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double s_from, double s_to,
            double& outside_s) {
  const double length_px = std::max((b - a).norm(), 1e-9);
  const double direction = s_to >= s_from ? 1.0 : -1.0;
  const double per_px = direction / length_px;  // Δs of one pixel towards s_to
  constexpr double kTracePx = 8.0;   // the chord: the distortion bends 8 px of a segment by < 0.001 px
  constexpr double kEntryPx = 1e-3;  // past a crossing into an inside pixel, where the predicate is checked
  constexpr double kOffMapStepPx = 0.25;
  const auto clamp = [&](double s) { return (s - s_to) * direction > 0.0 ? s_to : s; };
  const auto at = [&](double s) -> Eigen::Vector2d { return a + s * (b - a); };
  double s = s_from;
  outside_s = s_from;
  Eigen::Vector2d d;
  bool mapped = ev.Distort(at(s), d);  // d: the distorted pixel of s, when mapped
  for (;;) {
    double safe = 0.0;
    if (mapped && ev.InsideDistorted(d, safe)) return s;
    outside_s = s;
    if (s == s_to) return std::numeric_limits<double>::quiet_NaN();
    if (!mapped) {
      // Off the distortion map (outside the silhouette's box): sample every 0.25 px.
      s = clamp(s + kOffMapStepPx * per_px);
      mapped = ev.Distort(at(s), d);
      continue;
    }
    if (safe >= kTracePx) {
      s = clamp(s + safe * per_px);
      mapped = ev.Distort(at(s), d);
      continue;
    }
    // No inside pixel within `safe` of s: the chord starts there.
    const double s_start = clamp(s + safe * per_px);
    const double s_next = clamp(s_start + kTracePx * per_px);
    Eigen::Vector2d d0 = d, d1;
    if ((safe > 0.0 && !ev.Distort(at(s_start), d0)) || !ev.Distort(at(s_next), d1)) {
      s = clamp(s + kOffMapStepPx * per_px);
      mapped = ev.Distort(at(s), d);
      continue;
    }
    const double f = ev.FirstInsideFraction(d0, d1);
    if (f < 0.0) {
      // The chord's pixels are all outside, its end's included.
      s = s_next;
      d = d1;
      if (s == s_to) return std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    // The chord enters an inside pixel at s_entry: check the predicate just past it.
    const double s_entry = s_start + f * (s_next - s_start);
    const double s_in = clamp(s_entry + kEntryPx * per_px);
    Eigen::Vector2d d_in;
    double unused = 0.0;
    if (ev.Distort(at(s_in), d_in) && ev.InsideDistorted(d_in, unused)) {
      const double s_out = s_entry - kEntryPx * per_px;
      if ((s_out - s) * direction > 0.0) outside_s = s_out;
      return s_in;
    }
    // The bent segment misses the corner the chord clips: walk on from just past it.
    s = s_in;
    mapped = ev.Distort(at(s), d);
  }
}

// The exact mode for one beam; returns false if the beam is to be removed. lo, hi are updated.
// `uz` is the beam's CellCentre (BeamStack::PointAt's, without its division by count_u).
bool CarveBeamExact(const ExactView& ev, const SilhouetteView& view, const BeamStack& stack, const Eigen::Vector2d& uz,
                    double b_short, double& lo, double& hi, bool& fallback) {
  const auto point_at = [&](double t) {
    return stack.axis == 0 ? Eigen::Vector3d(t, uz.x(), uz.y()) : Eigen::Vector3d(uz.x(), t, uz.y());
  };
  const Eigen::Vector3d a_C = view.camera.WorldToCamera(point_at(lo));
  const Eigen::Vector3d b_C = view.camera.WorldToCamera(point_at(hi));
  if (!(a_C.z() > 1e-6 && b_C.z() > 1e-6)) {
    fallback = true;
    return true;
  }
  const Eigen::Vector2d a = ev.Pinhole(a_C), b = ev.Pinhole(b_C);
  double s0 = 0.0, s1 = 1.0;
  if (!ev.Clip(a, b, s0, s1)) return false;
  const double length = hi - lo;
  auto refine = [&](double s_out, double s_in) {
    // Bisect on s until the beam fractions are b_short/16 apart; returns the inside end's t.
    double t_out = BeamFraction(s_out, a_C.z(), b_C.z()), t_in = BeamFraction(s_in, a_C.z(), b_C.z());
    double safe = 0.0;
    while (std::abs(t_in - t_out) * length > b_short / 16.0) {
      const double s_mid = 0.5 * (s_out + s_in);
      if (ev.Inside(a + s_mid * (b - a), safe)) {
        s_in = s_mid;
        t_in = BeamFraction(s_in, a_C.z(), b_C.z());
      } else {
        s_out = s_mid;
        t_out = BeamFraction(s_out, a_C.z(), b_C.z());
      }
    }
    return t_in;
  };
  double outside_s = 0.0;
  const double s_lo = Walk(ev, a, b, s0, s1, outside_s);
  if (std::isnan(s_lo)) return false;
  const double t_lo = s_lo == 0.0 ? 0.0 : refine(outside_s, s_lo);
  const double s_hi = Walk(ev, a, b, s1, s_lo, outside_s);
  const double t_hi = s_hi == 1.0 ? 1.0 : refine(outside_s, s_hi);
  const double new_lo = lo + t_lo * length, new_hi = lo + t_hi * length;
  lo = new_lo;
  hi = std::max(new_lo, new_hi);
  return true;
}

// The stepped mode for one beam (Figure 5-7); returns false if the beam is to be removed.
bool CarveBeamStepped(const SilhouetteView& view, const BeamStack& stack, std::size_t index, double b_short, double& lo,
                      double& hi) {
  while (lo <= hi && !InsideStepped(view, stack.PointAt(index, lo))) lo += b_short;
  if (lo > hi) return false;
  while (hi > lo && !InsideStepped(view, stack.PointAt(index, hi))) hi -= b_short;
  hi = std::max(hi, lo);
  return true;
}

}  // namespace

Eigen::AlignedBox3d StartingBlock(const SilhouetteView& overhead, const CarveOptions& options) {
  ValidateCarveOptions(options);
  CheckView(overhead, "StartingBlock");
  const cv::Rect box = cv::boundingRect(overhead.mask);  // of the nonzero pixels
  if (box.empty()) {
    throw InvalidArgumentError(
        fmt::format("StartingBlock: the overhead view '{}' has an empty silhouette", overhead.name));
  }
  Eigen::AlignedBox2d footprint;
  // The box's border, every pixel, at the pixels' outer edges, on z = 0 and z = max height.
  const double xa = box.x - 0.5, xb = box.x + box.width - 0.5, ya = box.y - 0.5, yb = box.y + box.height - 0.5;
  std::vector<Eigen::Vector2d> border;
  for (double x = xa; x <= xb + 1e-9; x += 1.0) {
    border.emplace_back(std::min(x, xb), ya);
    border.emplace_back(std::min(x, xb), yb);
  }
  for (double y = ya; y <= yb + 1e-9; y += 1.0) {
    border.emplace_back(xa, std::min(y, yb));
    border.emplace_back(xb, std::min(y, yb));
  }
  for (const Eigen::Vector2d& px : border) {
    for (double z : {0.0, options.max_object_height_m}) {
      const std::optional<Eigen::Vector3d> p = overhead.camera.IntersectPixelRayWithPlaneZ(px, z);
      if (!p) {
        throw InvalidArgumentError(
            fmt::format("StartingBlock: the ray of overhead pixel ({}, {}) misses the plane "
                        "z_w = {} m (is '{}' an overhead view?)",
                        px.x(), px.y(), z, overhead.name));
      }
      footprint.extend(p->head<2>());
    }
  }
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(options.block_margin_m);
  return Eigen::AlignedBox3d(
      Eigen::Vector3d(footprint.min().x() - margin.x(), footprint.min().y() - margin.y(), 0.0),
      Eigen::Vector3d(footprint.max().x() + margin.x(), footprint.max().y() + margin.y(), options.max_object_height_m));
}

CarveViewDiagnostics CarveView(BeamModel& model, const SilhouetteView& view, const CarveOptions& options) {
  ValidateCarveOptions(options);
  CheckView(view, "CarveView");
  const auto started = std::chrono::steady_clock::now();
  CarveViewDiagnostics d;
  d.name = view.name;
  const double b_short = options.b_short_m;
  std::optional<ExactView> exact;
  if (options.mode == CarveMode::kExact) exact.emplace(view);
  for (BeamStack* stack : {&model.along_x, &model.along_y}) {
    int i_u = -1, i_z = 0;  // of beam i, counted along (BeamStack::Index)
    for (std::size_t i = 0; i < stack->beams.size(); ++i) {
      if (++i_u == stack->count_u) {
        i_u = 0;
        ++i_z;
      }
      Beam& beam = stack->beams[i];
      if (!beam.exists) continue;
      double lo = beam.lo, hi = beam.hi;
      bool keep = true;
      if (exact) {
        bool fallback = false;
        const Eigen::Vector2d uz = stack->origin + stack->pitch_m * Eigen::Vector2d(i_u, i_z);  // CellCentre(i)
        keep = !exact->Empty() && CarveBeamExact(*exact, view, *stack, uz, b_short, lo, hi, fallback);
        if (fallback) keep = CarveBeamStepped(view, *stack, i, b_short, lo, hi);
      } else {
        keep = CarveBeamStepped(view, *stack, i, b_short, lo, hi);
      }
      if (!keep) {
        beam.Remove();
        ++d.beams_removed;
      } else if (lo != beam.lo || hi != beam.hi) {
        beam.lo = lo;
        beam.hi = hi;
        ++d.beams_shortened;
      }
    }
  }
  d.volume_m3 = model.Volume();
  d.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return d;
}

CarveResult CarveVisualHull(std::span<const SilhouetteView> views, const CarveOptions& options) {
  ValidateCarveOptions(options);
  if (views.empty()) throw InvalidArgumentError("CarveVisualHull: no views (the first must be the overhead view)");
  CarveResult result;
  result.model = MakeBeamModel(StartingBlock(views[0], options), options.pitch_m);
  for (const SilhouetteView& view : views) result.views.push_back(CarveView(result.model, view, options));
  return result;
}

}  // namespace grasp
