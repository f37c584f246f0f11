// Target detection (thesis §7.6.1–7.6.2) on drawn images: ring targets drawn
// as nested anti-aliased ellipses (a disc tilted by θ about an axis is an
// ellipse with semi-axes R and R cos θ), every id, tilts, rotations, noise,
// the hue wrap, bad input and every rejection reason. Rendered images:
// target_detection_sim_test.cpp.
#include "grasp/evaluation/target_detection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <span>
#include <string>
#include <vector>

#include "common/expect_error.hpp"
#include "grasp/camera/boundary.hpp"
#include "grasp/core/ring_targets.hpp"

namespace grasp {
namespace {

using testing::ThrowsWithMessage;

const cv::Scalar kBackground(90, 120, 130);  // BGR: a light brown, H ≈ 30°
const cv::Scalar kPaint(50, 40, 200);        // BGR: H ≈ 356°, S = 0.8, V = 200 (Table 7-2)

/// Draws a target of `id` (5 rings) centred on `centre` with semi-axes (r, r cos tilt), the long axis at
/// `angle_deg` from the image's x axis (the tilt axis), anti-aliased to 1/16 px.
void DrawTarget(cv::Mat& bgr, int id, const cv::Point2d& centre, double r, double tilt_deg, double angle_deg,
                const cv::Scalar& paint = kPaint, const cv::Scalar& background = kBackground) {
  constexpr int kShift = 4;
  const double s = 1 << kShift;
  const double c = std::cos(tilt_deg * std::numbers::pi / 180.0);
  for (int ring = 4; ring >= 0; --ring) {
    const double f = (ring + 1) / 5.0;
    const cv::Point p(static_cast<int>(std::lround(centre.x * s)), static_cast<int>(std::lround(centre.y * s)));
    const cv::Size axes(static_cast<int>(std::lround(f * r * s)), static_cast<int>(std::lround(f * r * c * s)));
    cv::ellipse(bgr, p, axes, angle_deg, 0, 360, RingIsPainted(id, ring) ? paint : background, cv::FILLED, cv::LINE_AA,
                kShift);
  }
}

cv::Mat Canvas(int width = 400, int height = 300) { return cv::Mat(height, width, CV_8UC3, kBackground); }

void AddNoise(cv::Mat& bgr, double stddev, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(bgr.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, stddev);
  cv::Mat wide;
  bgr.convertTo(wide, CV_16SC3);
  wide += noise;
  wide.convertTo(bgr, CV_8UC3);  // saturating
}

/// Our camera's scale: 68 px targets.
TargetDetectionOptions Options68() { return ScaledTargetFilter({}, 68.0); }

TEST(TargetDetection, ThresholdSetsAreTheThesisTables) {
  const HsvThresholds front = FrontTargetThresholds();
  EXPECT_EQ(front.hue_above_deg, 280.0);
  EXPECT_EQ(front.hue_below_deg, 15.0);
  EXPECT_EQ(front.s_min, 0.4);
  EXPECT_EQ(front.s_max, 0.87);
  EXPECT_EQ(front.v_min, 100.0);
  EXPECT_EQ(front.v_max, 255.0);
  const HsvThresholds side = SideTargetThresholds();
  EXPECT_EQ(side.hue_above_deg, 280.0);
  EXPECT_EQ(side.hue_below_deg, 5.0);
  EXPECT_EQ(side.s_min, 0.25);
  EXPECT_EQ(side.s_max, 0.7);
  EXPECT_EQ(side.v_min, 25.0);
  EXPECT_EQ(side.v_max, 120.0);
  const TargetDetectionOptions options;
  ASSERT_EQ(options.thresholds.size(), 2U);
  EXPECT_EQ(options.thresholds[1].s_max, 0.7);
}

TEST(TargetDetection, RejectionNames) {
  EXPECT_STREQ(BlobRejectionName(BlobRejection::kBoundaryTooShort), "boundary_too_short");
  EXPECT_STREQ(BlobRejectionName(BlobRejection::kBoundaryTooLong), "boundary_too_long");
  EXPECT_STREQ(BlobRejectionName(BlobRejection::kTooSmall), "too_small");
  EXPECT_STREQ(BlobRejectionName(BlobRejection::kTouchesBorder), "touches_border");
  EXPECT_STREQ(BlobRejectionName(BlobRejection::kOpenBoundary), "open_boundary");
  EXPECT_STREQ(BlobRejectionName(BlobRejection::kOuterRingUnpainted), "outer_ring_unpainted");
  EXPECT_STREQ(BlobRejectionName(BlobRejection::kDuplicateId), "duplicate_id");
}

TEST(TargetDetection, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(ValidateTargetDetectionOptions({}));
  auto bad = [](auto edit, const char* text) {
    TargetDetectionOptions o;
    edit(o);
    return ThrowsWithMessage<InvalidArgumentError>([&] { ValidateTargetDetectionOptions(o); }, text);
  };
  EXPECT_TRUE(bad([](auto& o) { o.thresholds.clear(); }, "targets.thresholds"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds[0].hue_above_deg = 400.0; }, "targets.front_hue_above_deg"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds[1].hue_below_deg = -1.0; }, "targets.side_hue_below_deg"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds[0].s_min = 0.9; }, "targets.front_s_min"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds[1].s_max = 1.5; }, "targets.side_s_max"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds[0].v_min = std::nan(""); }, "targets.front_v_min"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds[1].v_min = 200.0; }, "targets.side_v_min"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds[0].v_max = 256.0; }, "targets.front_v_max"));
  EXPECT_TRUE(bad([](auto& o) { o.thresholds.push_back({.s_min = 0.5, .s_max = 0.2}); }, "targets.set2_s_min"));
  EXPECT_TRUE(bad([](auto& o) { o.morphology_size_px = 4; }, "targets.morphology_size_px"));
  EXPECT_TRUE(bad([](auto& o) { o.morphology_size_px = 33; }, "targets.morphology_size_px"));
  EXPECT_TRUE(bad([](auto& o) { o.morphology_size_px = 0; }, "targets.morphology_size_px"));
  EXPECT_TRUE(bad([](auto& o) { o.min_boundary_px = 0.0; }, "targets.min_boundary_px"));
  EXPECT_TRUE(bad([](auto& o) { o.max_boundary_px = 100.0; }, "targets.max_boundary_px"));
  EXPECT_TRUE(bad([](auto& o) { o.min_extent_px = -1.0; }, "targets.min_extent_px"));
  EXPECT_TRUE(bad([](auto& o) { o.rings = 0; }, "targets.rings"));
  EXPECT_TRUE(bad([](auto& o) { o.rings = kMaxTargetRings + 1; }, "targets.rings"));
  // DetectTargets validates too.
  TargetDetectionOptions o;
  o.rings = 0;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { (void)DetectTargets(Canvas(), o); }, "targets.rings"));
}

TEST(TargetDetection, OptionGroupLoadsFromYaml) {
  TargetDetectionOptions o;
  const OptionGroup group = DescribeTargetDetectionOptions(o);
  EXPECT_EQ(group.name, "targets");
  LoadOptionsYamlString(
      "targets:\n  side_s_max: 0.65\n  front_hue_below_deg: 12\n  morphology_size_px: 5\n  rings: 4\n", "test",
      std::span<const OptionGroup>(&group, 1));
  EXPECT_EQ(o.thresholds[1].s_max, 0.65);
  EXPECT_EQ(o.thresholds[0].hue_below_deg, 12.0);
  EXPECT_EQ(o.morphology_size_px, 5);
  EXPECT_EQ(o.rings, 4);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { LoadOptionsYamlString("targets:\n  front_s_max: 2\n", "test", std::span<const OptionGroup>(&group, 1)); },
      "targets.front_s_max"));
}

TEST(TargetDetection, ScaledFilterScalesLimitsAndElement) {
  const TargetDetectionOptions thesis;
  const TargetDetectionOptions same = ScaledTargetFilter(thesis, kThesisTargetDiameterPx);
  EXPECT_DOUBLE_EQ(same.min_boundary_px, 170.0);
  EXPECT_DOUBLE_EQ(same.max_boundary_px, 280.0);
  EXPECT_DOUBLE_EQ(same.min_extent_px, 20.0);
  EXPECT_EQ(same.morphology_size_px, 3);
  const TargetDetectionOptions ours = ScaledTargetFilter(thesis, 68.0);
  EXPECT_NEAR(ours.min_boundary_px, 170.0 * 68.0 / 89.1, 1e-9);
  EXPECT_NEAR(ours.max_boundary_px, 280.0 * 68.0 / 89.1, 1e-9);
  EXPECT_NEAR(ours.min_extent_px, 20.0 * 68.0 / 89.1, 1e-9);
  EXPECT_EQ(ours.morphology_size_px, 1);                               // 3 · 0.76 = 2.3 → 1
  EXPECT_EQ(ScaledTargetFilter(thesis, 180.0).morphology_size_px, 5);  // 3 · 2.02 = 6.06 → 5
  EXPECT_EQ(ours.thresholds[0].s_max, thesis.thresholds[0].s_max);
  // The derivation: a frontal circle's boundary ≈ π d, so 280 px ↔ 89.1 px and 170 px ↔ cos 72° of the area…
  EXPECT_NEAR(280.0 / std::numbers::pi, kThesisTargetDiameterPx, 0.05);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { (void)ScaledTargetFilter(thesis, 0.0); }, "0 px"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { (void)ScaledTargetFilter(thesis, std::nan("")); },
                                                      "expected a finite value > 0"));
}

TEST(TargetDetection, BadImagesThrow) {
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([] { (void)DetectTargets(cv::Mat()); }, "CV_8UC3"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [] { (void)SegmentTargets(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))); }, "CV_8UC3"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [] { (void)DetectTargets(cv::Mat(10, 10, CV_32FC3, cv::Scalar(0, 0, 0))); }, "CV_8UC3"));
}

/// Whether a pixel is within a threshold set by OpenCV's float HSV (H in degrees, S and V in [0, 1]).
bool InSet(const cv::Vec3f& hsv, const HsvThresholds& t) {
  const double h = hsv[0], s = hsv[1], v = hsv[2] * 255.0;
  return v > t.v_min && v <= t.v_max && s > t.s_min && s < t.s_max && (h > t.hue_above_deg || h < t.hue_below_deg);
}

/// Whether a pixel's S or H is within a rounding error of a threshold (the two conversions may disagree there).
bool NearLimit(const cv::Vec3f& hsv, const HsvThresholds& t) {
  const double h = hsv[0], s = hsv[1], v = hsv[2] * 255.0;
  return std::abs(v - t.v_min) < 1e-3 || std::abs(v - t.v_max) < 1e-3 || std::abs(s - t.s_min) < 1e-4 ||
         std::abs(s - t.s_max) < 1e-4 || std::abs(h - t.hue_above_deg) < 1e-3 || std::abs(h - t.hue_below_deg) < 1e-3;
}

TEST(TargetDetection, SegmentationAgreesWithOpenCvHsvOnRandomPixels) {
  cv::Mat bgr(256, 512, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  // Reddish pixels are rare among uniform ones: make a third of them red-to-magenta so both sets are exercised.
  for (int y = 0; y < bgr.rows; y += 3) {
    for (int x = 0; x < bgr.cols; ++x) {
      cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      p[2] = static_cast<std::uint8_t>(std::max<int>(p[2], std::max(p[0], p[1]) + 10) % 256);
    }
  }
  TargetDetectionOptions options;
  options.morphology_size_px = 1;
  const cv::Mat mask = SegmentTargets(bgr, options);
  cv::Mat hsv;
  cv::Mat f;
  bgr.convertTo(f, CV_32F, 1.0 / 255.0);
  cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);
  int positives = 0, front_only = 0, side_only = 0, compared = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3f p = hsv.at<cv::Vec3f>(y, x);
      if (NearLimit(p, options.thresholds[0]) || NearLimit(p, options.thresholds[1])) continue;
      const bool front = InSet(p, options.thresholds[0]), side = InSet(p, options.thresholds[1]);
      ++compared;
      positives += front || side ? 1 : 0;
      front_only += front && !side ? 1 : 0;
      side_only += side && !front ? 1 : 0;
      ASSERT_EQ(mask.at<std::uint8_t>(y, x) != 0, front || side)
          << "pixel " << x << "," << y << " H " << p[0] << " S " << p[1] << " V " << p[2] * 255;
    }
  }
  EXPECT_GT(compared, 120000);
  EXPECT_GT(front_only, 1000);
  EXPECT_GT(side_only, 300);
  EXPECT_GT(positives, 2000);
}

TEST(TargetDetection, HueWrapsAtThreeSixty) {
  // One pixel per row: BGR values with known H, S, V.
  struct Case {
    cv::Vec3b bgr;
    bool target;
  };
  const std::vector<Case> cases = {
      {{40, 40, 200}, true},    // H 0°, S 0.8, V 200: front
      {{40, 80, 200}, false},   // H = 60 · 40 / 160 = 15° exactly: not < 15; V 200 is above the side set
      {{40, 70, 200}, true},    // H 11.25°: front
      {{90, 40, 200}, true},    // H −18.75° = 341.25°: front, across the wrap
      {{200, 40, 100}, false},  // H 262.5° (B largest): neither
      {{200, 40, 185}, true},   // H 294.4° (B largest, > 280): front
      {{40, 200, 200}, false},  // H 60°: yellow
      {{30, 32, 80}, true},     // H 2.4°, S 0.625, V 80: side only (front needs V > 100)
      {{30, 34, 80}, true},     // H 4.8° < 5: side
      {{30, 36, 80}, false},    // H 7.2°: neither
      {{36, 30, 80}, true},     // H −7.2° = 352.8°: side, across the wrap
      {{30, 30, 30}, false},    // grey: S 0
      {{0, 0, 0}, false},       // black
  };
  cv::Mat bgr(static_cast<int>(cases.size()), 1, CV_8UC3);
  for (std::size_t i = 0; i < cases.size(); ++i) bgr.at<cv::Vec3b>(static_cast<int>(i), 0) = cases[i].bgr;
  TargetDetectionOptions options;
  options.morphology_size_px = 1;
  const cv::Mat mask = SegmentTargets(bgr, options);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(mask.at<std::uint8_t>(static_cast<int>(i), 0) != 0, cases[i].target) << "case " << i;
  }
}

TEST(TargetDetection, ReadsEveryIdAtTiltsAndRotations) {
  const TargetDetectionOptions options = Options68();
  int read = 0;
  for (int id = 16; id < 32; ++id) {
    for (const double tilt : {0.0, 30.0, 50.0, 60.0, 65.0}) {
      for (const double angle : {0.0, 20.0, 45.0, 70.0, 110.0, 160.0}) {
        cv::Mat bgr = Canvas(200, 160);
        const cv::Point2d centre(97.3 + 0.1 * id, 81.6 - 0.05 * id);
        DrawTarget(bgr, id, centre, 34.0, tilt, angle);
        AddNoise(bgr, 3.0, static_cast<std::uint64_t>(id * 1000 + tilt * 10 + angle));
        const TargetDetection found = DetectTargets(bgr, options);
        ASSERT_EQ(found.targets.size(), 1U) << "id " << id << " tilt " << tilt << " angle " << angle;
        const DetectedTarget& t = found.targets[0];
        EXPECT_EQ(t.id, id) << "tilt " << tilt << " angle " << angle;
        EXPECT_LT((t.centroid_px - Eigen::Vector2d(centre.x, centre.y)).norm(), 0.3)
            << "id " << id << " tilt " << tilt << " angle " << angle;
        EXPECT_TRUE(found.rejected.empty());
        ASSERT_EQ(t.ring_margin.size(), 5U);
        for (int ring = 0; ring < 5; ++ring) {
          EXPECT_EQ(t.ring_margin[static_cast<std::size_t>(ring)] > 0.0, RingIsPainted(id, ring));
        }
        read += t.id == id ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(read, 16 * 5 * 6);
}

TEST(TargetDetection, FrontalMarginsAreUnanimous) {
  cv::Mat bgr = Canvas();
  DrawTarget(bgr, 21, {200.0, 150.0}, 34.0, 0.0, 0.0);
  const TargetDetection found = DetectTargets(bgr, Options68());
  ASSERT_EQ(found.targets.size(), 1U);
  EXPECT_EQ(found.targets[0].id, 21);  // Figure 7-13's first target: 2^0 + 2^2 + 2^4
  for (const double m : found.targets[0].ring_margin) EXPECT_EQ(std::abs(m), 1.0);
  // The box is the outer boundary's: 69 px (2 · 34 + 1) wide and high, the §7.6.2.3 weights.
  EXPECT_NEAR(found.targets[0].box.width, 69, 1);
  EXPECT_NEAR(found.targets[0].box.height, 69, 1);
}

TEST(TargetDetection, ThesisScaleWithTheSquareElement) {
  // The thesis's own scale (89 px targets, 3 × 3 open-close) reads every id to 60° under noise.
  const TargetDetectionOptions options;  // 170 … 280 px, 3 × 3
  for (int id = 16; id < 32; ++id) {
    for (const double tilt : {0.0, 45.0, 60.0}) {
      cv::Mat bgr = Canvas(240, 200);
      DrawTarget(bgr, id, {120.4, 99.7}, kThesisTargetDiameterPx / 2, tilt, 30.0 + id);
      AddNoise(bgr, 3.0, static_cast<std::uint64_t>(id + 100 * tilt));
      const TargetDetection found = DetectTargets(bgr, options);
      ASSERT_EQ(found.targets.size(), 1U) << "id " << id << " tilt " << tilt;
      EXPECT_EQ(found.targets[0].id, id) << "tilt " << tilt;
    }
  }
}

TEST(TargetDetection, TargetsComeInScanOrder) {
  cv::Mat bgr = Canvas(400, 300);
  DrawTarget(bgr, 17, {300.0, 60.0}, 34.0, 0.0, 0.0);
  DrawTarget(bgr, 26, {80.0, 150.0}, 34.0, 40.0, 30.0);
  DrawTarget(bgr, 31, {250.0, 230.0}, 34.0, 20.0, 90.0);
  const TargetDetection found = DetectTargets(bgr, Options68());
  ASSERT_EQ(found.targets.size(), 3U);
  EXPECT_EQ(found.targets[0].id, 17);
  EXPECT_EQ(found.targets[1].id, 26);
  EXPECT_EQ(found.targets[2].id, 31);
  EXPECT_TRUE(found.rejected.empty());
}

const RejectedBlob* FindReason(const TargetDetection& found, BlobRejection reason) {
  for (const RejectedBlob& r : found.rejected) {
    if (r.reason == reason) return &r;
  }
  return nullptr;
}

TEST(TargetDetection, EveryRejectionHasItsReason) {
  cv::Mat bgr = Canvas(600, 400);
  cv::circle(bgr, {60, 60}, 8, kPaint, cv::FILLED);     // boundary ≈ 50 px: too short
  cv::circle(bgr, {420, 250}, 90, kPaint, cv::FILLED);  // ≈ 500 px: too long
  DrawTarget(bgr, 19, {150.0, 300.0}, 34.0, 0.0, 0.0);  // a target
  DrawTarget(bgr, 24, {300.0, 60.0}, 34.0, 10.0, 0.0);  // id 24 twice: both duplicates
  DrawTarget(bgr, 24, {150.0, 150.0}, 34.0, 30.0, 50.0);
  DrawTarget(bgr, 29, {-10.0, 200.0}, 34.0, 0.0, 0.0);    // cut by the left border
  cv::circle(bgr, {520, 70}, 33, kPaint, 2, cv::LINE_8);  // a thin circle: its outer ring reads unpainted
  const TargetDetection found = DetectTargets(bgr, Options68());
  ASSERT_EQ(found.targets.size(), 1U);
  EXPECT_EQ(found.targets[0].id, 19);
  EXPECT_NE(FindReason(found, BlobRejection::kBoundaryTooShort), nullptr);
  EXPECT_NE(FindReason(found, BlobRejection::kBoundaryTooLong), nullptr);
  const RejectedBlob* border = FindReason(found, BlobRejection::kTouchesBorder);
  ASSERT_NE(border, nullptr);
  EXPECT_EQ(border->box.x, 0);
  EXPECT_EQ(border->id, -1);
  const RejectedBlob* ring = FindReason(found, BlobRejection::kOuterRingUnpainted);
  ASSERT_NE(ring, nullptr);
  EXPECT_NEAR(ring->centroid_px.x(), 520.0, 0.5);
  EXPECT_NEAR(ring->centroid_px.y(), 70.0, 0.5);
  EXPECT_EQ(ring->id, 0);
  int duplicates = 0;
  for (const RejectedBlob& r : found.rejected) {
    if (r.reason != BlobRejection::kDuplicateId) continue;
    ++duplicates;
    EXPECT_EQ(r.id, 24);
  }
  EXPECT_EQ(duplicates, 2);
  // Every blob is accounted for: as many outcomes as outer boundaries in the mask.
  EXPECT_EQ(found.targets.size() + found.rejected.size(), TraceOuterBoundaries(found.mask).size());
  EXPECT_EQ(found.rejected.size(), 6U);
}

TEST(TargetDetection, TooSmallIsTheExtentFilter) {
  cv::Mat bgr = Canvas();
  DrawTarget(bgr, 30, {200.0, 150.0}, 34.0, 0.0, 0.0);
  TargetDetectionOptions options = Options68();
  options.min_extent_px = 80.0;  // the target is 69 px across
  const TargetDetection found = DetectTargets(bgr, options);
  EXPECT_TRUE(found.targets.empty());
  ASSERT_EQ(found.rejected.size(), 1U);
  EXPECT_EQ(found.rejected[0].reason, BlobRejection::kTooSmall);
  EXPECT_NEAR(found.rejected[0].box.width, 69, 1);
}

TEST(TargetDetection, MorphologyRemovesSpeckleButKeepsTargets) {
  cv::Mat bgr = Canvas(300, 200);
  DrawTarget(bgr, 22, {150.0, 100.0}, kThesisTargetDiameterPx / 2, 0.0, 0.0);
  // Isolated red pixels, like Figure 7-7's false positives.
  cv::RNG rng(3);
  for (int i = 0; i < 300; ++i) bgr.at<cv::Vec3b>(rng.uniform(0, 200), rng.uniform(0, 40)) = cv::Vec3b(50, 40, 200);
  TargetDetectionOptions raw;
  raw.morphology_size_px = 1;
  const TargetDetection noisy = DetectTargets(bgr, raw);
  const TargetDetection clean = DetectTargets(bgr, {});
  EXPECT_GT(noisy.rejected.size(), 100U);
  EXPECT_TRUE(clean.rejected.empty());
  ASSERT_EQ(clean.targets.size(), 1U);
  EXPECT_EQ(clean.targets[0].id, 22);
  ASSERT_EQ(noisy.targets.size(), 1U);
  EXPECT_EQ(noisy.targets[0].id, 22);
}

TEST(TargetDetection, EmptySceneFindsNothing) {
  const TargetDetection found = DetectTargets(Canvas());
  EXPECT_TRUE(found.targets.empty());
  EXPECT_TRUE(found.rejected.empty());
  EXPECT_EQ(cv::countNonZero(found.mask), 0);
  EXPECT_EQ(found.mask.type(), CV_8UC1);
}

}  // namespace
}  // namespace grasp
