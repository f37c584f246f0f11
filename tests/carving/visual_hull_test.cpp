#include "grasp/carving/visual_hull.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "carving/synthetic_views.hpp"
#include "common/expect_error.hpp"

namespace grasp {
namespace {

using testing::OrientedBox;

const Eigen::Vector2d kCentre(-0.545, 0.01);

OrientedBox Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw) {
  OrientedBox box;
  box.X_WB.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.X_WB.translation() = centre;
  box.half_m = 0.5 * size;
  return box;
}

// The thesis block (60 × 40 × 25 mm, turned 0.4 rad) and an L of two boxes, resting on the table.
std::vector<OrientedBox> Block() {
  return {Box(Eigen::Vector3d(kCentre.x(), kCentre.y(), 0.0125), Eigen::Vector3d(0.06, 0.04, 0.025), 0.4)};
}
std::vector<OrientedBox> LBlock() {
  const double yaw = -0.3;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d c(kCentre.x(), kCentre.y(), 0.0125);
  return {Box(c + R * Eigen::Vector3d(0.0, -0.0125, 0.0), Eigen::Vector3d(0.075, 0.025, 0.025), yaw),
          Box(c + R * Eigen::Vector3d(-0.025, 0.0225, 0.0), Eigen::Vector3d(0.025, 0.045, 0.025), yaw)};
}

std::vector<SilhouetteView> Views(const std::vector<OrientedBox>& boxes) {
  std::vector<SilhouetteView> views;
  const std::vector<TsaiCamera> cameras = testing::ThesisViewCameras(kCentre);
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    views.push_back(
        {k == 0 ? "overhead" : "slanted_" + std::to_string(k), testing::BoxesMask(cameras[k], boxes), cameras[k]});
  }
  return views;
}

double BoxesVolume(const std::vector<OrientedBox>& boxes) {
  double v = 0.0;
  for (const OrientedBox& b : boxes) v += 8.0 * b.half_m.prod();
  return v;  // the L's boxes do not overlap
}

// Containment: with exact calibrations no true surface point lies more than b_short + pitch outside either stack
// (a beam whose centre line leaves the cone goes, though its section may overlap the object by pitch/2; an end may
// stop up to b_short inside the cone, and pixel rounding moves the cone by ≤ 0.5 px ≈ 0.2 mm).
void ExpectContains(const CarveResult& hull, const std::vector<OrientedBox>& boxes, const CarveOptions& options) {
  const double tolerance = options.b_short_m + options.pitch_m;
  double worst_x = 0.0, worst_y = 0.0;
  for (const Eigen::Vector3d& p : testing::BoxSurfacePoints(boxes, 0.002)) {
    worst_x = std::max(worst_x, testing::DistanceOutsideStack(hull.model.along_x, p, 2 * tolerance));
    worst_y = std::max(worst_y, testing::DistanceOutsideStack(hull.model.along_y, p, 2 * tolerance));
  }
  EXPECT_LE(worst_x, tolerance);
  EXPECT_LE(worst_y, tolerance);
}

// Stepped and exact. Where the inside of a beam's projection is one interval near each end, the two modes' ends are
// within b_short (+ the exact mode's b_short/16 bisection). A beam grazing the silhouette's edge sees the pixel
// staircase as slivers of inside narrower than the stepped mode's b_short grid, which the exact walk (0.25 px steps)
// may find and the grid may step over (or the reverse): those ends differ by up to a pixel's footprint along the
// beam, ≈ 0.4 mm at 0.3 m, more for an oblique beam. Measured: ≈ 1 % of the ends, at most 0.9 mm (block), 1.5 mm (L).
// A beam one mode removed has at most 4 b_short left in the other.
constexpr double kAgreeingFraction = 0.97;
constexpr double kGrazingToleranceM = 0.002;

void ExpectModesAgree(const BeamModel& stepped, const BeamModel& exact, double b_short) {
  const double tolerance = b_short * (1.0 + 1.0 / 16.0) + 1e-9;
  std::size_t ends = 0, agreeing = 0, one_sided = 0;
  double worst = 0.0;
  for (int s = 0; s < 2; ++s) {
    const BeamStack& a = s == 0 ? stepped.along_x : stepped.along_y;
    const BeamStack& b = s == 0 ? exact.along_x : exact.along_y;
    ASSERT_EQ(a.beams.size(), b.beams.size());
    for (std::size_t i = 0; i < a.beams.size(); ++i) {
      const Beam &p = a.beams[i], &q = b.beams[i];
      if (p.exists && q.exists) {
        for (double d : {std::abs(p.lo - q.lo), std::abs(p.hi - q.hi)}) {
          ++ends;
          agreeing += d <= tolerance ? 1 : 0;
          worst = std::max(worst, d);
        }
      } else if (p.exists != q.exists) {
        ++one_sided;
        EXPECT_LE(std::max(p.Length(), q.Length()), 4.0 * b_short) << "stack " << s << " beam " << i;
      }
    }
  }
  ASSERT_GT(ends, 2000u);
  EXPECT_GE(static_cast<double>(agreeing) / static_cast<double>(ends), kAgreeingFraction)
      << agreeing << " of " << ends << " ends within " << tolerance << " m";
  EXPECT_LE(worst, kGrazingToleranceM);
  EXPECT_LE(one_sided, ends / 100);
  std::printf("modes agree: %zu of %zu ends within %.3g m, worst %.3g m, %zu beams in one mode only\n", agreeing, ends,
              tolerance, worst, one_sided);
}

TEST(VisualHull, StartingBlockHoldsTheObject) {
  const std::vector<SilhouetteView> views = Views(Block());
  const Eigen::AlignedBox3d block = StartingBlock(views[0]);
  for (const Eigen::Vector3d& p : testing::BoxSurfacePoints(Block(), 0.005)) EXPECT_TRUE(block.contains(p));
  EXPECT_DOUBLE_EQ(block.min().z(), 0.0);
  EXPECT_DOUBLE_EQ(block.max().z(), 0.15);
  // Not much larger than the block's footprint (its diagonal is 72 mm) plus the 5 mm margins.
  EXPECT_LT(block.sizes().x(), 0.10);
  EXPECT_LT(block.sizes().y(), 0.10);
}

TEST(VisualHull, BlockIsContainedAndBothModesAgree) {
  const std::vector<OrientedBox> boxes = Block();
  const std::vector<SilhouetteView> views = Views(boxes);
  CarveOptions options;
  options.mode = CarveMode::kStepped;
  const CarveResult stepped = CarveVisualHull(views, options);
  options.mode = CarveMode::kExact;
  const CarveResult exact = CarveVisualHull(views, options);
  ExpectContains(stepped, boxes, options);
  ExpectContains(exact, boxes, options);
  ExpectModesAgree(stepped.model, exact.model, options.b_short_m);
  ASSERT_EQ(stepped.views.size(), 9u);
  EXPECT_EQ(stepped.views[0].name, "overhead");
  for (std::size_t k = 1; k < stepped.views.size(); ++k) {
    EXPECT_LE(stepped.views[k].volume_m3, stepped.views[k - 1].volume_m3);
  }
  EXPECT_GT(stepped.views[0].beams_removed + stepped.views[0].beams_shortened, 0u);
  // The top's excess cones (§5.2.4) make the hull larger than the block, but not by much with nine views.
  const double ratio = stepped.model.Volume() / BoxesVolume(boxes);
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 1.6);
  EXPECT_NEAR(exact.model.Volume(), stepped.model.Volume(), 0.02 * stepped.model.Volume());
}

TEST(VisualHull, LBlockIsContainedAndBothModesAgree) {
  const std::vector<OrientedBox> boxes = LBlock();
  const std::vector<SilhouetteView> views = Views(boxes);
  CarveOptions options;
  options.pitch_m = 0.0015;
  options.mode = CarveMode::kStepped;
  const CarveResult stepped = CarveVisualHull(views, options);
  options.mode = CarveMode::kExact;
  const CarveResult exact = CarveVisualHull(views, options);
  ExpectContains(stepped, boxes, options);
  ExpectContains(exact, boxes, options);
  ExpectModesAgree(stepped.model, exact.model, options.b_short_m);
  const double ratio = exact.model.Volume() / BoxesVolume(boxes);
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 2.0);
}

// The exact mode reads the distortion from a map interpolated on a 4 px grid: its pixels are within 0.01 px of
// Project's.
constexpr double kMapTolerancePx = 0.01;

TEST(VisualHull, PointsOutsideTheImageAreOutsideTheSilhouette) {
  // A silhouette covering the whole image: only the camera's field of view carves.
  const std::vector<TsaiCamera> cameras = testing::ThesisViewCameras(kCentre);
  const SilhouetteView full{"overhead", cv::Mat(488, 648, CV_8UC1, cv::Scalar(255)), cameras[0]};
  for (CarveMode mode : {CarveMode::kStepped, CarveMode::kExact}) {
    CarveOptions options;
    options.mode = mode;
    options.pitch_m = 0.004;
    BeamModel model = MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d(kCentre.x() - 0.3, -0.3, 0.0),
                                                        Eigen::Vector3d(kCentre.x() + 0.3, 0.3, 0.1)),
                                    options.pitch_m);
    const CarveViewDiagnostics d = CarveView(model, full, options);
    EXPECT_GT(d.beams_removed + d.beams_shortened, 0u) << CarveModeName(mode);
    const PointCloud cloud = model.EndPoints();
    for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
      const std::optional<Eigen::Vector2d> px = cameras[0].Project(cloud.points.col(i));
      ASSERT_TRUE(px.has_value());
      EXPECT_GE(px->x(), -0.5 - kMapTolerancePx);
      EXPECT_LT(px->x(), 647.5 + kMapTolerancePx);
      EXPECT_GE(px->y(), -0.5 - kMapTolerancePx);
      EXPECT_LT(px->y(), 487.5 + kMapTolerancePx);
    }
  }
}

// The exact mode's ends are the first inside points of each beam (within its b_short/16 bisection): against the
// stepped predicate (the full projection, rounded) sampled every b_short/32 along the uncarved beam, one slanted view
// of the L (whose notch and edges make slivers of inside a fraction of a pixel wide). The exact mode reads the
// distortion from its 4 px map (within 0.01 px) and finds slivers thinner than the sampling, so a few ends differ.
TEST(VisualHull, ExactEndsAreTheFirstInsidePointsOfTheSegment) {
  const std::vector<SilhouetteView> views = Views(LBlock());
  CarveOptions options;
  options.pitch_m = 0.0015;
  const BeamModel start = MakeBeamModel(StartingBlock(views[0], options), options.pitch_m);
  const double delta = options.b_short_m / 32.0;
  for (std::size_t v : {1u, 6u}) {
    BeamModel model = start;
    CarveView(model, views[v], options);
    std::size_t ends = 0, first = 0, removed_agree = 0, removed = 0;
    double worst = 0.0;
    for (int s = 0; s < 2; ++s) {
      const BeamStack& before = s == 0 ? start.along_x : start.along_y;
      const BeamStack& after = s == 0 ? model.along_x : model.along_y;
      for (std::size_t i = 0; i < before.beams.size(); i += 11) {  // every 11th beam: the test's time
        const Beam& b0 = before.beams[i];
        const auto inside = [&](double t) {
          const std::optional<Eigen::Vector2d> px = views[v].camera.Project(before.PointAt(i, t));
          if (!px) return false;
          const int x = static_cast<int>(std::floor(px->x() + 0.5)), y = static_cast<int>(std::floor(px->y() + 0.5));
          return x >= 0 && y >= 0 && x < views[v].mask.cols && y < views[v].mask.rows &&
                 views[v].mask.at<std::uint8_t>(y, x) != 0;
        };
        double t_lo = std::numeric_limits<double>::quiet_NaN(), t_hi = t_lo;
        for (double t = b0.lo; t <= b0.hi; t += delta) {
          if (inside(t)) {
            t_lo = t;
            break;
          }
        }
        for (double t = b0.hi; t >= b0.lo; t -= delta) {
          if (inside(t)) {
            t_hi = t;
            break;
          }
        }
        const Beam& b1 = after.beams[i];
        if (!b1.exists) {
          ++removed;
          removed_agree += std::isnan(t_lo) ? 1 : 0;
          continue;
        }
        if (std::isnan(t_lo)) continue;
        for (double e : {b1.lo - t_lo, t_hi - b1.hi}) {
          ++ends;
          // The end is at most b_short/16 inside the first sample found inside, and not outside it by more than a
          // sampling step (a sliver between two samples).
          first += e >= -delta - 1e-9 && e <= options.b_short_m / 16.0 + 1e-9 ? 1 : 0;
          worst = std::max(worst, std::abs(e));
        }
      }
    }
    std::printf("%s: %zu of %zu ends at the first inside point, worst %.3g m; %zu of %zu removed beams have no "
                "inside sample\n",
                views[v].name.c_str(), first, ends, worst, removed_agree, removed);
    ASSERT_GT(ends, 1000u);
    EXPECT_GE(static_cast<double>(first), 0.995 * static_cast<double>(ends)) << views[v].name;
    EXPECT_GE(static_cast<double>(removed_agree), 0.99 * static_cast<double>(removed)) << views[v].name;
  }
}

TEST(VisualHull, EmptySilhouetteRemovesEveryBeam) {
  const std::vector<TsaiCamera> cameras = testing::ThesisViewCameras(kCentre);
  const SilhouetteView empty{"slanted_1", cv::Mat::zeros(488, 648, CV_8UC1), cameras[1]};
  for (CarveMode mode : {CarveMode::kStepped, CarveMode::kExact}) {
    BeamModel model = MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d(kCentre.x() - 0.02, -0.02, 0.0),
                                                        Eigen::Vector3d(kCentre.x() + 0.02, 0.02, 0.03)),
                                    0.002);
    CarveOptions options;
    options.mode = mode;
    const CarveViewDiagnostics d = CarveView(model, empty, options);
    EXPECT_EQ(model.ExistingBeams(), 0u);
    EXPECT_EQ(d.beams_removed, 20u * 15u * 2u);
    EXPECT_EQ(d.volume_m3, 0.0);
  }
}

TEST(VisualHull, RejectsBadOptionsAndViews) {
  CarveOptions bad;
  bad.b_short_m = 0.0;
  EXPECT_TRUE(
      testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { ValidateCarveOptions(bad); }, "carving.b_short_m"));
  const std::vector<TsaiCamera> cameras = testing::ThesisViewCameras(kCentre);
  const SilhouetteView small{"overhead", cv::Mat::zeros(10, 10, CV_8UC1), cameras[0]};
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { StartingBlock(small); }, "'overhead'"));
  const SilhouetteView empty{"overhead", cv::Mat::zeros(488, 648, CV_8UC1), cameras[0]};
  EXPECT_TRUE(
      testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { StartingBlock(empty); }, "empty silhouette"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { CarveVisualHull(std::span<const SilhouetteView>(), {}); }, "no views"));
  CarveOptions o;
  EXPECT_EQ(DescribeCarveOptions(o).fields.size(), 5u);
}

}  // namespace
}  // namespace grasp
