#include "grasp/evaluation/target_detection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <opencv2/imgproc.hpp>

#include "grasp/camera/boundary.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/ring_targets.hpp"

namespace grasp {
namespace internal {

/// One threshold set in the integer form the per-pixel test uses (see SegmentTargets).
struct PixelThresholds {
  float hue_above = 0.0F;
  float hue_below = 0.0F;
  float s_min = 0.0F;
  float s_max = 0.0F;
  int v_min = 0;  ///< V > v_min
  int v_max = 0;  ///< V ≤ v_max
};

/// H · Δ, H the hue in degrees [0, 360) of one BGR pixel with largest channel v and Δ = v − the smallest, as
/// cv::cvtColor(COLOR_BGR2HSV) computes H on floats — 60 · (G − B) / Δ when R is the largest, 120 + 60 · (B − R) / Δ
/// when G, 240 + 60 · (R − G) / Δ when B, + 360 when negative — but times Δ, so that the hue tests need no division:
/// H > a ⇔ H·Δ > a·Δ for Δ > 0 (Δ = 0 means S = 0, which no set accepts).
inline float HueTimesDelta(int b, int g, int r, int v, float delta) {
  float hd = 0.0F;
  if (v == r) {
    hd = 60.0F * static_cast<float>(g - b);
  } else if (v == g) {
    hd = 120.0F * delta + 60.0F * static_cast<float>(b - r);
  } else {
    hd = 240.0F * delta + 60.0F * static_cast<float>(r - g);
  }
  return hd < 0.0F ? hd + 360.0F * delta : hd;
}

}  // namespace internal

namespace {

constexpr const char* kGroup = "targets";

std::string SetName(std::size_t index) {
  if (index == 0) return "front";
  if (index == 1) return "side";
  return fmt::format("set{}", index);
}

void RequireBgr(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw InvalidArgumentError(
        fmt::format("target detection: the image must be a non-empty CV_8UC3 (BGR) image, got "
                    "{}x{} of type {}",
                    bgr.cols, bgr.rows, bgr.type()));
  }
}

/// The mask after the thresholds, before the morphology.
void ThresholdTargets(const cv::Mat& bgr, const TargetDetectionOptions& options, cv::Mat& out) {
  std::vector<internal::PixelThresholds> sets;
  int v_floor = 255;
  for (const HsvThresholds& t : options.thresholds) {
    internal::PixelThresholds p;
    p.hue_above = static_cast<float>(t.hue_above_deg);
    p.hue_below = static_cast<float>(t.hue_below_deg);
    p.s_min = static_cast<float>(t.s_min);
    p.s_max = static_cast<float>(t.s_max);
    // V is an integer: v_min < V ⇔ V ≥ floor(v_min) + 1; V ≤ v_max ⇔ V ≤ floor(v_max).
    p.v_min = static_cast<int>(std::floor(t.v_min));
    p.v_max = static_cast<int>(std::floor(t.v_max));
    v_floor = std::min(v_floor, p.v_min);  // no set accepts V ≤ v_floor
    sets.push_back(p);
  }
  // Every hue the sets accept lies in (240°, 360) ∪ [0, 60) — the reds and magentas — exactly when R > G: then the
  // per-pixel division is needed only for pixels with R > G.
  const bool reds_only = std::all_of(sets.begin(), sets.end(), [](const internal::PixelThresholds& t) {
    return t.hue_above >= 240.0F && t.hue_below <= 60.0F;
  });
  out.create(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* px = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, px += 3) {
      const int b = px[0], g = px[1], r = px[2];
      const int v = std::max(r, std::max(g, b));
      o[x] = 0;
      // Most pixels fail V alone (the dark cloth) or are not red-to-magenta. Cheap tests first.
      if (v <= v_floor || (reds_only && r <= g)) continue;
      // S = Δ / V and H as HueTimesDelta: every test multiplied through by V or Δ, no division.
      const int lo = std::min(r, std::min(g, b));
      const float delta = static_cast<float>(v - lo);
      const float vf = static_cast<float>(v);
      const float hd = internal::HueTimesDelta(b, g, r, v, delta);
      for (const internal::PixelThresholds& t : sets) {
        if (v > t.v_min && v <= t.v_max && delta > t.s_min * vf && delta < t.s_max * vf &&
            (hd > t.hue_above * delta || hd < t.hue_below * delta)) {
          o[x] = 255;
          break;
        }
      }
    }
  }
}

/// Whether (x, y) lies in the mask and is set.
bool Set(const cv::Mat& mask, int x, int y) {
  return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<std::uint8_t>(y, x) != 0;
}

/// The fill of `boundary` in its own box (one pixel of frame around it): the CV_8UC1 fill and its origin in the image.
struct LocalFill {
  cv::Mat fill;
  cv::Point origin;
};

LocalFill FillInBox(const Boundary& boundary) {
  LocalFill local;
  local.origin = cv::Point(boundary.box.x - 1, boundary.box.y - 1);
  Boundary shifted = boundary;
  for (cv::Point& p : shifted.pixels) p -= local.origin;
  shifted.box.x = 1;
  shifted.box.y = 1;
  local.fill = FillBoundary(shifted, cv::Size(boundary.box.width + 2, boundary.box.height + 2));
  return local;
}

/// Distance from the centroid c to the edge of the fill along the axis direction (dx, dy) ∈ {(±1, 0), (0, ±1)}: walk
/// the row (column) through the pixel holding c until the fill ends; the edge is half a pixel beyond the last pixel
/// inside. [px]
double ExtentAlong(const LocalFill& local, const Eigen::Vector2d& c, int dx, int dy) {
  const int x0 = static_cast<int>(std::lround(c.x())) - local.origin.x;
  const int y0 = static_cast<int>(std::lround(c.y())) - local.origin.y;
  int x = x0, y = y0;
  while (Set(local.fill, x + dx, y + dy)) {
    x += dx;
    y += dy;
  }
  const double last = dx != 0 ? x + local.origin.x : y + local.origin.y;
  const double from = dx != 0 ? c.x() : c.y();
  const int sign = dx != 0 ? dx : dy;
  return std::max(0.5, sign * (last - from) + 0.5);
}

}  // namespace

HsvThresholds FrontTargetThresholds() { return HsvThresholds{280.0, 15.0, 0.4, 0.87, 100.0, 255.0}; }

HsvThresholds SideTargetThresholds() { return HsvThresholds{280.0, 5.0, 0.25, 0.7, 25.0, 120.0}; }

OptionGroup DescribeTargetDetectionOptions(TargetDetectionOptions& o) {
  OptionGroup group{kGroup, {}};
  for (std::size_t i = 0; i < o.thresholds.size(); ++i) {
    HsvThresholds& t = o.thresholds[i];
    const std::string set = SetName(i);
    const std::string table = i == 0 ? "Table 7-2" : i == 1 ? "Table 7-3" : "ours";
    group.fields.push_back(NumberField(set + "_hue_above_deg", t.hue_above_deg, 0.0, 360.0, "deg",
                                       fmt::format("{} set: a target pixel has H above this ... ({})", set, table)));
    group.fields.push_back(NumberField(set + "_hue_below_deg", t.hue_below_deg, 0.0, 360.0, "deg",
                                       fmt::format("... or H below this, the wrap at 360 deg ({})", table)));
    group.fields.push_back(
        NumberField(set + "_s_min", t.s_min, 0.0, 1.0, "", fmt::format("{} set: S above this ({})", set, table)));
    group.fields.push_back(
        NumberField(set + "_s_max", t.s_max, 0.0, 1.0, "", fmt::format("{} set: S below this ({})", set, table)));
    group.fields.push_back(NumberField(set + "_v_min", t.v_min, 0.0, 255.0, "",
                                       fmt::format("{} set: V above this, grey levels ({})", set, table)));
    group.fields.push_back(NumberField(set + "_v_max", t.v_max, 0.0, 255.0, "",
                                       fmt::format("{} set: V at most this, grey levels ({})", set, table)));
  }
  group.fields.push_back(IntegerField("morphology_size_px", o.morphology_size_px, 1, 31,
                                      "side of the square element of the open and the close, odd, 1 = none "
                                      "(Table 7-4; ours 3)"));
  group.fields.push_back(NumberField("min_boundary_px", o.min_boundary_px, 0.0, 1e9, "px",
                                     "shortest target boundary (7.6.2.2: 170 for the thesis's camera)"));
  group.fields.push_back(NumberField("max_boundary_px", o.max_boundary_px, 0.0, 1e9, "px",
                                     "longest target boundary (7.6.2.2: 280 for the thesis's camera)"));
  group.fields.push_back(NumberField("min_extent_px", o.min_extent_px, 0.0, 1e9, "px",
                                     "the larger of a target's width and height is at least this (7.6.2.2: 20)"));
  group.fields.push_back(IntegerField("rings", o.rings, 1, kMaxTargetRings, "rings per target (7.6.2.3: 5)"));
  return group;
}

void ValidateTargetDetectionOptions(const TargetDetectionOptions& options) {
  if (options.thresholds.empty()) {
    throw InvalidArgumentError("targets.thresholds: expected at least one HSV threshold set, got none");
  }
  TargetDetectionOptions copy = options;
  const OptionGroup group = DescribeTargetDetectionOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
  for (std::size_t i = 0; i < options.thresholds.size(); ++i) {
    const HsvThresholds& t = options.thresholds[i];
    const std::string set = SetName(i);
    if (!(t.s_min < t.s_max)) {
      throw InvalidArgumentError(
          fmt::format("{}.{}_s_min = {}: expected below {}_s_max = {}", kGroup, set, t.s_min, set, t.s_max));
    }
    if (!(t.v_min < t.v_max)) {
      throw InvalidArgumentError(
          fmt::format("{}.{}_v_min = {}: expected below {}_v_max = {}", kGroup, set, t.v_min, set, t.v_max));
    }
  }
  if (options.morphology_size_px % 2 == 0) {
    throw InvalidArgumentError(
        fmt::format("{}.morphology_size_px = {}: expected an odd size", kGroup, options.morphology_size_px));
  }
  if (!(options.min_boundary_px > 0.0)) {
    throw InvalidArgumentError(
        fmt::format("{}.min_boundary_px = {}: expected a value > 0 px", kGroup, options.min_boundary_px));
  }
  if (!(options.min_boundary_px < options.max_boundary_px)) {
    throw InvalidArgumentError(fmt::format("{}.max_boundary_px = {}: expected above min_boundary_px = {}", kGroup,
                                           options.max_boundary_px, options.min_boundary_px));
  }
}

TargetDetectionOptions ScaledTargetFilter(const TargetDetectionOptions& options, double frontal_diameter_px) {
  if (!(std::isfinite(frontal_diameter_px) && frontal_diameter_px > 0.0)) {
    throw InvalidArgumentError(
        fmt::format("frontal target diameter {} px: expected a finite value > 0", frontal_diameter_px));
  }
  const double k = frontal_diameter_px / kThesisTargetDiameterPx;
  TargetDetectionOptions scaled = options;
  scaled.min_boundary_px *= k;
  scaled.max_boundary_px *= k;
  scaled.min_extent_px *= k;
  // The element scales with the target too, rounded down to an odd side (never larger, relative to the target, than
  // the given one): an open erases every ring segment narrower than the element, and a tilted target's outer ring is
  // narrowest (6.8 px · cos tilt on our camera, less its anti-aliased edge pixels) where the reading needs it.
  const int side = static_cast<int>(std::floor(options.morphology_size_px * k));
  scaled.morphology_size_px = std::clamp(side % 2 == 1 ? side : side - 1, 1, 31);
  return scaled;
}

const char* BlobRejectionName(BlobRejection reason) {
  switch (reason) {
    case BlobRejection::kBoundaryTooShort:
      return "boundary_too_short";
    case BlobRejection::kBoundaryTooLong:
      return "boundary_too_long";
    case BlobRejection::kTooSmall:
      return "too_small";
    case BlobRejection::kTouchesBorder:
      return "touches_border";
    case BlobRejection::kOpenBoundary:
      return "open_boundary";
    case BlobRejection::kOuterRingUnpainted:
      return "outer_ring_unpainted";
    case BlobRejection::kDuplicateId:
      return "duplicate_id";
  }
  return "?";
}

cv::Mat SegmentTargets(const cv::Mat& bgr, const TargetDetectionOptions& options) {
  RequireBgr(bgr);
  ValidateTargetDetectionOptions(options);
  cv::Mat mask;
  ThresholdTargets(bgr, options, mask);
  if (options.morphology_size_px > 1) {
    const cv::Mat element =
        cv::getStructuringElement(cv::MORPH_RECT, cv::Size(options.morphology_size_px, options.morphology_size_px));
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  return mask;
}

TargetDetection DetectTargets(const cv::Mat& bgr, const TargetDetectionOptions& options) {
  TargetDetection out;
  out.mask = SegmentTargets(bgr, options);
  const cv::Mat& mask = out.mask;
  const int rings = options.rings;

  // The targets read, kept until every id is known so that duplicates can be rejected.
  std::vector<DetectedTarget> candidates;
  for (const Boundary& boundary : TraceOuterBoundaries(mask, 1)) {
    RejectedBlob rejected;
    rejected.box = boundary.box;
    rejected.boundary_px = static_cast<int>(boundary.pixels.size());
    const double length = static_cast<double>(boundary.pixels.size());
    const double extent = std::max(boundary.box.width, boundary.box.height);
    auto reject = [&](BlobRejection reason, const Eigen::Vector2d& centroid) {
      rejected.reason = reason;
      rejected.centroid_px = centroid;
      out.rejected.push_back(rejected);
    };
    const Eigen::Vector2d box_centre(boundary.box.x + (boundary.box.width - 1) / 2.0,
                                     boundary.box.y + (boundary.box.height - 1) / 2.0);
    // §7.6.2.2's filters first (cheap, and most noise fails them), then what makes a blob unreadable.
    if (!boundary.Closed()) {
      reject(BlobRejection::kOpenBoundary, box_centre);
      continue;
    }
    if (length < options.min_boundary_px) {
      reject(BlobRejection::kBoundaryTooShort, box_centre);
      continue;
    }
    if (length > options.max_boundary_px) {
      reject(BlobRejection::kBoundaryTooLong, box_centre);
      continue;
    }
    if (extent < options.min_extent_px) {
      reject(BlobRejection::kTooSmall, box_centre);
      continue;
    }
    // The centroid of the filled outer boundary (the ellipse's area centroid).
    const LocalFill local = FillInBox(boundary);
    const cv::Moments m = cv::moments(local.fill, true);
    if (m.m00 <= 0.0) {
      reject(BlobRejection::kTooSmall, box_centre);
      continue;
    }
    const Eigen::Vector2d c(local.origin.x + m.m10 / m.m00, local.origin.y + m.m01 / m.m00);
    if (boundary.touches_border) {
      reject(BlobRejection::kTouchesBorder, c);
      continue;
    }

    // §7.6.2.3: ring 0 at the centre; ring i (1 … rings − 1) at its mid radius (i + ½) / rings of the target's extent
    // along each of the four rays, X samples weighted by the box's width, Y samples by its height.
    DetectedTarget target;
    target.centroid_px = c;
    target.box = boundary.box;
    target.boundary_px = rejected.boundary_px;
    target.ring_margin.assign(static_cast<std::size_t>(rings), 0.0);
    std::vector<bool> painted(static_cast<std::size_t>(rings), false);
    const bool centre_set = Set(mask, static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())));
    target.ring_margin[0] = centre_set ? 1.0 : -1.0;
    painted[0] = centre_set;
    constexpr std::array<std::array<int, 2>, 4> kRays{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
    std::array<double, 4> reach{};
    for (std::size_t d = 0; d < kRays.size(); ++d) reach[d] = ExtentAlong(local, c, kRays[d][0], kRays[d][1]);
    for (int ring = 1; ring < rings; ++ring) {
      const double fraction = (ring + 0.5) / rings;
      double vote = 0.0, total = 0.0;
      for (std::size_t d = 0; d < kRays.size(); ++d) {
        const double weight = kRays[d][0] != 0 ? boundary.box.width : boundary.box.height;
        const Eigen::Vector2d p = c + fraction * reach[d] * Eigen::Vector2d(kRays[d][0], kRays[d][1]);
        const bool on = Set(mask, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
        vote += on ? weight : -weight;
        total += weight;
      }
      target.ring_margin[static_cast<std::size_t>(ring)] = vote / total;
      // A tie (equal weights split two against two) reads as unpainted.
      painted[static_cast<std::size_t>(ring)] = vote > 0.0;
    }
    target.id = RingTargetId(painted);
    if (!painted.back()) {
      rejected.id = target.id;
      reject(BlobRejection::kOuterRingUnpainted, c);
      continue;
    }
    candidates.push_back(std::move(target));
  }

  std::map<int, int> count;
  for (const DetectedTarget& t : candidates) ++count[t.id];
  for (DetectedTarget& t : candidates) {
    if (count[t.id] == 1) {
      out.targets.push_back(std::move(t));
      continue;
    }
    RejectedBlob rejected;
    rejected.box = t.box;
    rejected.boundary_px = t.boundary_px;
    rejected.centroid_px = t.centroid_px;
    rejected.reason = BlobRejection::kDuplicateId;
    rejected.id = t.id;
    out.rejected.push_back(rejected);
  }
  return out;
}

}  // namespace grasp
