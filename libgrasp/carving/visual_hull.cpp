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
    cv::Mat outside = mask(roi_) == 0;
    cv::distanceTransform(outside, distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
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

  // Whether the undistorted pixel q is inside the silhouette (the stepped predicate, through the interpolated
  // distortion map), and a distance [px] it is safe to move before that can change.
  bool Inside(const Eigen::Vector2d& q, double& safe_px) const {
    safe_px = 0.0;
    const double gi = (q.x() - u0_) / kGrid, gj = (q.y() - v0_) / kGrid;
    if (!(gi >= 0.0 && gj >= 0.0 && gi < nu_ - 1 && gj < nv_ - 1)) return false;
    const int i = static_cast<int>(gi), j = static_cast<int>(gj);
    const float fu = static_cast<float>(gi - i), fv = static_cast<float>(gj - j);
    const std::size_t k = static_cast<std::size_t>(i + nu_ * j);
    const Eigen::Vector2f d = (1.0f - fv) * ((1.0f - fu) * map_[k] + fu * map_[k + 1]) +
                              fv * ((1.0f - fu) * map_[k + nu_] + fu * map_[k + nu_ + 1]);
    const double rx = std::floor(d.x() + 0.5), ry = std::floor(d.y() + 0.5);
    const int x = static_cast<int>(rx) - roi_.x, y = static_cast<int>(ry) - roi_.y;
    if (!(rx == rx && ry == ry) || x < 0 || y < 0 || x >= roi_.width || y >= roi_.height) return false;
    if (view_.mask.at<std::uint8_t>(y + roi_.y, x + roi_.x) != 0) return true;
    // Rounding moves a point by ≤ 0.71 px on each side; the distortion stretches by < 5 %.
    safe_px = std::max(0.0, (distance_.at<float>(y, x) - 1.5) / 1.05);
    return false;
  }

 private:
  static constexpr double kGrid = 4.0;
  const SilhouetteView& view_;
  bool empty_ = true;
  double fx_ = 0.0, fy_ = 0.0;
  cv::Rect roi_;
  cv::Mat distance_;
  double u0_ = 0.0, v0_ = 0.0, u1_ = 0.0, v1_ = 0.0;
  int nu_ = 0, nv_ = 0;
  std::vector<Eigen::Vector2f> map_;
};

// Perspective-correct: the beam fraction t of the image fraction s between end points at depths za, zb.
double BeamFraction(double s, double za, double zb) { return s * za / ((1.0 - s) * zb + s * za); }

// Walks from s_from towards s_to (either direction) to the first inside sample; returns its s, or NaN.
// `outside_s` is the last outside sample before it (or s_from if that is inside).
double Walk(const ExactView& ev, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double s_from, double s_to,
            double& outside_s) {
  const double length_px = (b - a).norm();
  const double direction = s_to >= s_from ? 1.0 : -1.0;
  constexpr double kMinStepPx = 0.25;  // 0.5 px steps over one-pixel slivers of the L's notch (tested)
  double s = s_from;
  outside_s = s_from;
  for (;;) {
    double safe = 0.0;
    if (ev.Inside(a + s * (b - a), safe)) return s;
    outside_s = s;
    if (s == s_to) return std::numeric_limits<double>::quiet_NaN();
    const double step = std::max(kMinStepPx, safe) / std::max(length_px, 1e-9);
    s += direction * step;
    if ((s - s_to) * direction > 0.0) s = s_to;
  }
}

// The exact mode for one beam; returns false if the beam is to be removed. lo, hi are updated.
bool CarveBeamExact(const ExactView& ev, const SilhouetteView& view, const BeamStack& stack, std::size_t index,
                    double b_short, double& lo, double& hi, bool& fallback) {
  const Eigen::Vector3d a_C = view.camera.WorldToCamera(stack.PointAt(index, lo));
  const Eigen::Vector3d b_C = view.camera.WorldToCamera(stack.PointAt(index, hi));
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
    for (std::size_t i = 0; i < stack->beams.size(); ++i) {
      Beam& beam = stack->beams[i];
      if (!beam.exists) continue;
      double lo = beam.lo, hi = beam.hi;
      bool keep = true;
      if (exact) {
        bool fallback = false;
        keep = !exact->Empty() && CarveBeamExact(*exact, view, *stack, i, b_short, lo, hi, fallback);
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
