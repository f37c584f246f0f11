#include "grasp/camera/boundary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "common/expect_error.hpp"

namespace grasp {
namespace {

// A mask from rows of '#' (foreground) and '.'.
cv::Mat MaskFrom(const std::vector<std::string>& rows) {
  cv::Mat mask = cv::Mat::zeros(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8UC1);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) mask.at<std::uint8_t>(y, x) = rows[y][x] == '#' ? 255 : 0;
  }
  return mask;
}

bool Contains(const Boundary& b, cv::Point p) {
  return std::find(b.pixels.begin(), b.pixels.end(), p) != b.pixels.end();
}

TEST(Boundary, RectangleIsTracedCounterClockwiseAndClosesByRuleOne) {
  const cv::Mat mask = MaskFrom({"......",  //
                                 ".####.",  //
                                 ".####.",  //
                                 ".####.",  //
                                 "......"});
  const std::optional<cv::Point> p0 = FindBoundaryStart(mask);
  ASSERT_TRUE(p0.has_value());
  EXPECT_EQ(*p0, cv::Point(1, 1));
  const Boundary b = TraceBoundary(mask, *p0);
  EXPECT_EQ(b.stop, BoundaryStop::kClosed);  // re-entered P0 from its right neighbour
  ASSERT_EQ(b.pixels.size(), 10u);           // the 4 × 3 rectangle's rim
  EXPECT_EQ(b.pixels[1], cv::Point(1, 2));   // down the left side first (counter-clockwise on screen)
  EXPECT_EQ(b.pixels.back(), cv::Point(2, 1));
  EXPECT_EQ(b.directions.front(), 6);
  EXPECT_EQ(b.directions.back(), 0);
  EXPECT_FALSE(b.touches_border);
  EXPECT_EQ(b.box, cv::Rect(1, 1, 4, 3));
  for (std::size_t i = 0; i < b.pixels.size(); ++i) {
    EXPECT_EQ(b.pixels[i] + BoundaryDirectionOffset(b.directions[i]), b.pixels[(i + 1) % b.pixels.size()]);
  }
}

TEST(Boundary, PeninsulaAtTheStartDoesNotEndTheTrace) {
  // Figure 7-10: P0 = (1, 0) with a one-pixel dead end P1 = (0, 1); the trace passes P0 → P1 → P0 and goes on.
  const cv::Mat mask = MaskFrom({".#...",  //
                                 "#.##.",  //
                                 "..##.",  //
                                 "....."});
  const Boundary b = TraceBoundary(mask, *FindBoundaryStart(mask));
  ASSERT_GE(b.pixels.size(), 4u);
  EXPECT_EQ(b.pixels[0], cv::Point(1, 0));
  EXPECT_EQ(b.pixels[1], cv::Point(0, 1));
  EXPECT_EQ(b.pixels[2], cv::Point(1, 0));  // back at P0, but entered from below-left: search starts at 6
  EXPECT_TRUE(Contains(b, cv::Point(3, 2)));
  EXPECT_TRUE(Contains(b, cv::Point(2, 2)));
  EXPECT_TRUE(b.Closed());
  EXPECT_EQ(std::count(b.pixels.begin(), b.pixels.end(), cv::Point(1, 0)), 2);
}

TEST(Boundary, SpikeWithoutARightNeighbourClosesByTheGeneralRule) {
  const cv::Mat mask = MaskFrom({"..#..",  //
                                 "..#..",  //
                                 ".###.",  //
                                 "....."});
  const Boundary b = TraceBoundary(mask, *FindBoundaryStart(mask));
  EXPECT_EQ(b.stop, BoundaryStop::kClosedGeneral);  // P0 has no right neighbour: rule 1 cannot fire
  EXPECT_EQ(b.pixels.size(), 6u);                   // (2,0) (2,1) (1,2) (2,2) (3,2) (2,1)
  EXPECT_EQ(std::count(b.pixels.begin(), b.pixels.end(), cv::Point(2, 1)), 2);
}

TEST(Boundary, IsolatedPixelStopsByRuleTwo) {
  const cv::Mat mask = MaskFrom({"...", ".#.", "..."});
  const Boundary b = TraceBoundary(mask, cv::Point(1, 1));
  EXPECT_EQ(b.stop, BoundaryStop::kIsolatedPixel);
  ASSERT_EQ(b.pixels.size(), 1u);
  EXPECT_TRUE(b.directions.empty());
  EXPECT_STREQ(BoundaryStopName(b.stop), "isolated_pixel");
}

TEST(Boundary, HolesAreIgnoredAndTheFillClosesThem) {
  cv::Mat mask = cv::Mat::zeros(40, 50, CV_8UC1);
  cv::rectangle(mask, cv::Rect(5, 5, 30, 25), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(12, 12, 10, 8), cv::Scalar(0), cv::FILLED);   // a hole
  cv::rectangle(mask, cv::Rect(15, 14, 3, 3), cv::Scalar(255), cv::FILLED);  // an island in the hole
  cv::circle(mask, cv::Point(44, 34), 2, cv::Scalar(255), cv::FILLED);       // a second blob
  const std::vector<Boundary> outer = TraceOuterBoundaries(mask);
  ASSERT_EQ(outer.size(), 2u);  // the island is inside the first blob's fill
  EXPECT_EQ(outer[0].box, cv::Rect(5, 5, 30, 25));
  EXPECT_EQ(outer[0].pixels.size(), 2u * (30 + 25) - 4u);  // the outer rim only, not the hole's
  const cv::Mat fill = FillBoundary(outer[0], mask.size());
  EXPECT_EQ(cv::countNonZero(fill), 30 * 25);
  EXPECT_EQ(TraceOuterBoundaries(mask, 20).size(), 1u);  // the small blob's rim is below 20 pixels
}

TEST(Boundary, TouchingTheBorderIsReported) {
  cv::Mat mask = cv::Mat::zeros(20, 20, CV_8UC1);
  cv::rectangle(mask, cv::Rect(10, 5, 10, 5), cv::Scalar(255), cv::FILLED);  // reaches the last column
  const Boundary b = TraceBoundary(mask, *FindBoundaryStart(mask));
  EXPECT_TRUE(b.touches_border);
  EXPECT_TRUE(b.Closed());
  EXPECT_EQ(b.pixels.size(), 2u * (10 + 5) - 4u);
}

TEST(Boundary, DiskBoundaryMatchesOpenCvsOuterContour) {
  // Two independent methods: our follower and cv::findContours (Suzuki) on the same blob.
  cv::Mat mask = cv::Mat::zeros(100, 120, CV_8UC1);
  cv::ellipse(mask, cv::Point(60, 50), cv::Size(35, 22), 20.0, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::circle(mask, cv::Point(60, 50), 8, cv::Scalar(0), cv::FILLED);
  const Boundary b = TraceBoundary(mask, *FindBoundaryStart(mask));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(contours.size(), 1u);
  std::vector<cv::Point> ours = b.pixels, theirs = contours[0];
  auto less = [](const cv::Point& a, const cv::Point& c) { return a.y != c.y ? a.y < c.y : a.x < c.x; };
  std::sort(ours.begin(), ours.end(), less);
  ours.erase(std::unique(ours.begin(), ours.end()), ours.end());
  std::sort(theirs.begin(), theirs.end(), less);
  theirs.erase(std::unique(theirs.begin(), theirs.end()), theirs.end());
  EXPECT_EQ(ours, theirs);
  cv::Mat hole = cv::Mat::zeros(mask.size(), CV_8UC1);
  cv::circle(hole, cv::Point(60, 50), 8, cv::Scalar(255), cv::FILLED);
  EXPECT_EQ(cv::countNonZero(FillBoundary(b, mask.size())), cv::countNonZero(mask) + cv::countNonZero(hole));
}

TEST(Boundary, RejectsBadMasksAndStarts) {
  const cv::Mat mask = MaskFrom({"...", ".##", "..."});
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { TraceBoundary(mask, cv::Point(2, 1)); },
                                                                      "left neighbour"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { FindBoundaryStart(cv::Mat::zeros(3, 3, CV_32F)); }, "CV_8UC1"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] {
        FindBoundaryStart(mask, {5, 0});
      },
      "outside"));
  EXPECT_FALSE(FindBoundaryStart(cv::Mat::zeros(3, 3, CV_8UC1)).has_value());
  EXPECT_EQ(*FindBoundaryStart(mask, {2, 1}), cv::Point(2, 1));
}

}  // namespace
}  // namespace grasp
