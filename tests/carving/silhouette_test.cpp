#include "grasp/carving/silhouette.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/expect_error.hpp"

namespace grasp {
namespace {

// A 648 × 488 grey scene like the rendered workcell's: black cloth (5 grey levels), the playfield's shaded bumps
// slightly lighter (up to 10, smooth as a sphere under the ring light), 2-grey-level noise, and the given light
// shapes (128).
cv::Mat Scene(const std::vector<cv::Rect>& objects, double object_grey = 128.0, std::uint64_t seed = 7) {
  cv::Mat bumps = cv::Mat::zeros(488, 648, CV_32F);
  for (int y = 20; y < 488; y += 40) {
    for (int x = 20; x < 648; x += 40) cv::circle(bumps, cv::Point(x, y), 12, cv::Scalar(5.0), cv::FILLED);
  }
  cv::GaussianBlur(bumps, bumps, cv::Size(0, 0), 5.0);
  cv::Mat grey;
  bumps += 5.0;
  bumps.convertTo(grey, CV_8UC1);
  for (const cv::Rect& r : objects) cv::rectangle(grey, r, cv::Scalar(object_grey), cv::FILLED);
  cv::Mat noise(grey.size(), CV_16S);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
  cv::Mat sum;
  grey.convertTo(sum, CV_16S);
  sum += noise;
  sum.convertTo(grey, CV_8UC1);
  return grey;
}

Image ToImage(const cv::Mat& grey) {
  cv::Mat rgb;
  cv::cvtColor(grey, rgb, cv::COLOR_GRAY2RGB);
  Image image;
  image.width = rgb.cols;
  image.height = rgb.rows;
  image.channels = 3;
  image.data.assign(rgb.data, rgb.data + rgb.total() * 3);
  return image;
}

// Tolerances: on these hard, full-contrast steps the default threshold (5 % of the strongest edge) keeps a Sobel
// band ≈ 3 px wide outside the edge, and shrink_px = 2 leaves the rim up to one pixel outside (on the rendered,
// anti-aliased objects it is within 2 % of the true area: carving_sim_test.cpp). A one-pixel ring of a 120 × 80 box
// is 4 % of its area.
constexpr double kMinIou = 0.95;
double RingArea(double w, double h) { return 2.0 * (w + h) + 4.0; }

double Iou(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a & b)) / std::max(1, cv::countNonZero(a | b));
}

TEST(Silhouette, LightObjectOnThePlayfieldIsOneBlobWithoutTheBumps) {
  const cv::Rect object(250, 180, 120, 80);
  const Silhouette s = ComputeSilhouette(ToImage(Scene({object})));
  EXPECT_EQ(s.status, SilhouetteStatus::kOk) << s.reason;
  cv::Mat truth = cv::Mat::zeros(488, 648, CV_8UC1);
  cv::rectangle(truth, object, cv::Scalar(255), cv::FILLED);
  EXPECT_GE(Iou(s.mask, truth), kMinIou);
  EXPECT_NEAR(s.area_px, 120.0 * 80.0, RingArea(120, 80));
  EXPECT_EQ(s.blobs, 1);  // no bump reached the edge threshold
  EXPECT_EQ(s.edges.type(), CV_16UC1);
  EXPECT_GT(s.edge_threshold, SilhouetteOptions{}.min_edge);  // relative to the object's edge
  EXPECT_EQ(s.mask.at<std::uint8_t>(20, 20), 0);              // a bump
}

TEST(Silhouette, DimObjectIsStillFoundAndAnEmptySceneIsNot) {
  const Silhouette dim = ComputeSilhouetteFromGrey(Scene({cv::Rect(300, 200, 60, 60)}, 45.0));
  EXPECT_EQ(dim.status, SilhouetteStatus::kOk) << dim.reason;
  EXPECT_NEAR(dim.area_px, 3600.0, RingArea(60, 60));
  const Silhouette none = ComputeSilhouetteFromGrey(Scene({}));
  EXPECT_EQ(none.status, SilhouetteStatus::kNoObject) << none.reason << " thr " << none.edge_threshold;
  EXPECT_TRUE(none.mask.empty());
  EXPECT_NE(none.reason.find("no edge blob"), std::string::npos);
}

TEST(Silhouette, ObjectAtTheBorderAndTwoObjectsAreFlagged) {
  const Silhouette border = ComputeSilhouetteFromGrey(Scene({cv::Rect(0, 200, 80, 60)}));
  EXPECT_EQ(border.status, SilhouetteStatus::kTouchesBorder) << border.reason;
  const Silhouette two = ComputeSilhouetteFromGrey(Scene({cv::Rect(100, 100, 80, 60), cv::Rect(400, 250, 70, 60)}));
  EXPECT_EQ(two.status, SilhouetteStatus::kSeveralBlobs) << two.reason;
  EXPECT_EQ(two.blobs, 2);
  EXPECT_NEAR(two.area_px, 80.0 * 60.0, RingArea(80, 60));  // the mask is the largest
  // A small second object (below several_blobs_ratio) is ignored.
  const Silhouette speck = ComputeSilhouetteFromGrey(Scene({cv::Rect(100, 100, 80, 60), cv::Rect(400, 250, 20, 20)}));
  EXPECT_EQ(speck.status, SilhouetteStatus::kOk) << speck.reason;
  EXPECT_EQ(speck.blobs, 2);
}

TEST(Silhouette, HoleInTheObjectIsFilled) {
  cv::Mat grey = Scene({cv::Rect(250, 180, 120, 120)});
  cv::circle(grey, cv::Point(310, 240), 20, cv::Scalar(5), cv::FILLED);  // a bore showing the cloth
  const Silhouette s = ComputeSilhouetteFromGrey(grey);
  EXPECT_EQ(s.status, SilhouetteStatus::kOk);
  EXPECT_EQ(s.mask.at<std::uint8_t>(240, 310), 255);
  EXPECT_NEAR(s.area_px, 120.0 * 120.0, RingArea(120, 120));
}

TEST(Silhouette, OptionsAreValidatedByName) {
  SilhouetteOptions bad;
  bad.edge_fraction = 1.5;
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { ValidateSilhouetteOptions(bad); },
                                                                      "silhouette.edge_fraction"));
  Image wrong;
  wrong.width = 4;
  wrong.height = 4;
  wrong.channels = 2;
  wrong.data.assign(32, 0);
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { ComputeSilhouette(wrong); }, "channels"));
  SilhouetteOptions o;
  EXPECT_EQ(DescribeSilhouetteOptions(o).fields.size(), 8u);
  EXPECT_STREQ(SilhouetteStatusName(SilhouetteStatus::kSeveralBlobs), "several_blobs");
}

}  // namespace
}  // namespace grasp
