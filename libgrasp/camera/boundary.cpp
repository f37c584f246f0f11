#include "grasp/camera/boundary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <opencv2/imgproc.hpp>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

// Table 7-5: 0 left, then clockwise (rows grow downwards).
const std::array<cv::Point, 8> kOffsets = {cv::Point(-1, 0), cv::Point(-1, -1), cv::Point(0, -1), cv::Point(1, -1),
                                           cv::Point(1, 0),  cv::Point(1, 1),   cv::Point(0, 1),  cv::Point(-1, 1)};

void CheckMask(const cv::Mat& mask, const char* what) {
  if (mask.empty() || mask.type() != CV_8UC1) {
    throw InvalidArgumentError(fmt::format("{}: the mask must be a non-empty CV_8UC1 image (type {} given)", what,
                                           mask.empty() ? -1 : mask.type()));
  }
}

bool Inside(const cv::Mat& mask, cv::Point p) { return p.x >= 0 && p.y >= 0 && p.x < mask.cols && p.y < mask.rows; }

bool Foreground(const cv::Mat& mask, cv::Point p) { return Inside(mask, p) && mask.at<std::uint8_t>(p) != 0; }

// The first foreground direction searching counter-clockwise (decreasing) from `start`, or −1.
int Search(const cv::Mat& mask, cv::Point p, int start) {
  for (int k = 0; k < 8; ++k) {
    const int d = (start - k + 16) % 8;
    if (Foreground(mask, p + kOffsets[static_cast<std::size_t>(d)])) return d;
  }
  return -1;
}

// Writes 255 on and inside `boundary` into `out` (CV_8UC1, the mask's size), working in its box only.
void FillInto(const Boundary& boundary, cv::Mat& out) {
  const cv::Rect box = boundary.box;
  // The box with a one-pixel frame of outside around it; 1 = boundary, 2 = reached from outside.
  cv::Mat work = cv::Mat::zeros(box.height + 2, box.width + 2, CV_8UC1);
  for (const cv::Point& p : boundary.pixels) work.at<std::uint8_t>(p.y - box.y + 1, p.x - box.x + 1) = 1;
  cv::floodFill(work, cv::Point(0, 0), cv::Scalar(2), nullptr, cv::Scalar(0), cv::Scalar(0), 4);
  for (int y = 0; y < box.height; ++y) {
    const std::uint8_t* w = work.ptr<std::uint8_t>(y + 1) + 1;
    std::uint8_t* o = out.ptr<std::uint8_t>(y + box.y) + box.x;
    for (int x = 0; x < box.width; ++x) {
      if (w[x] != 2) o[x] = 255;
    }
  }
}

}  // namespace

const char* BoundaryStopName(BoundaryStop stop) {
  switch (stop) {
    case BoundaryStop::kClosed:
      return "closed";
    case BoundaryStop::kClosedGeneral:
      return "closed_general";
    case BoundaryStop::kIsolatedPixel:
      return "isolated_pixel";
    case BoundaryStop::kStepLimit:
      return "step_limit";
  }
  return "?";
}

cv::Point BoundaryDirectionOffset(int v) { return kOffsets[static_cast<std::size_t>(((v % 8) + 8) % 8)]; }

std::optional<cv::Point> FindBoundaryStart(const cv::Mat& mask, cv::Point from) {
  CheckMask(mask, "FindBoundaryStart");
  if (!Inside(mask, from)) {
    throw InvalidArgumentError(fmt::format("FindBoundaryStart: from = ({}, {}) lies outside the {} × {} mask", from.x,
                                           from.y, mask.cols, mask.rows));
  }
  for (int y = from.y; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    for (int x = y == from.y ? from.x : 0; x < mask.cols; ++x) {
      if (row[x] != 0) return cv::Point(x, y);
    }
  }
  return std::nullopt;
}

Boundary TraceBoundary(const cv::Mat& mask, cv::Point start) {
  CheckMask(mask, "TraceBoundary");
  if (!Foreground(mask, start) || Foreground(mask, start + kOffsets[0])) {
    throw InvalidArgumentError(
        fmt::format("TraceBoundary: start ({}, {}) must be a foreground pixel of the {} × {} "
                    "mask whose left neighbour is background",
                    start.x, start.y, mask.cols, mask.rows));
  }
  Boundary b;
  b.pixels.push_back(start);
  // V_{−1} = 4: the first search starts at V_{−1} + 3 = 7.
  const int first = Search(mask, start, 7);
  if (first < 0) {
    b.stop = BoundaryStop::kIsolatedPixel;  // rule 2
  } else {
    b.directions.push_back(first);
    const std::size_t limit = 4 * mask.total() + 8;
    cv::Point current = start;
    int v = first;
    for (std::size_t step = 1;; ++step) {
      current += kOffsets[static_cast<std::size_t>(v)];
      const int search_start = (v + 3) % 8;
      const int next = Search(mask, current, search_start);  // ≥ 0: we came from a foreground pixel
      if (current == start && next == first) {
        // Rule 1 (search starts at 2 or 3: entered from the right neighbour) or its general form.
        b.stop = search_start == 2 || search_start == 3 ? BoundaryStop::kClosed : BoundaryStop::kClosedGeneral;
        break;
      }
      if (step > limit) {
        b.stop = BoundaryStop::kStepLimit;
        break;
      }
      b.pixels.push_back(current);
      b.directions.push_back(next);
      v = next;
    }
  }
  int x0 = start.x, x1 = start.x, y0 = start.y, y1 = start.y;
  for (const cv::Point& p : b.pixels) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  b.box = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  b.touches_border = x0 == 0 || y0 == 0 || x1 == mask.cols - 1 || y1 == mask.rows - 1;
  return b;
}

std::vector<Boundary> TraceOuterBoundaries(const cv::Mat& mask, int min_pixels) {
  CheckMask(mask, "TraceOuterBoundaries");
  std::vector<Boundary> result;
  cv::Mat covered = cv::Mat::zeros(mask.size(), CV_8UC1);  // filled outer boundaries traced so far
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    const std::uint8_t* done = covered.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (row[x] == 0 || done[x] != 0) continue;
      // The first pixel of an untraced blob in scan order: its left neighbour is background or covered
      // background (a covered foreground pixel would be the same blob's).
      Boundary b = TraceBoundary(mask, cv::Point(x, y));
      FillInto(b, covered);
      if (static_cast<int>(b.pixels.size()) >= min_pixels) result.push_back(std::move(b));
    }
  }
  return result;
}

cv::Mat FillBoundary(const Boundary& boundary, cv::Size size) {
  if (boundary.pixels.empty()) throw InvalidArgumentError("FillBoundary: the boundary has no pixels");
  for (const cv::Point& p : boundary.pixels) {
    if (p.x < 0 || p.y < 0 || p.x >= size.width || p.y >= size.height) {
      throw InvalidArgumentError(fmt::format("FillBoundary: boundary pixel ({}, {}) lies outside the {} × {} image",
                                             p.x, p.y, size.width, size.height));
    }
  }
  Boundary copy = boundary;
  int x0 = size.width, y0 = size.height, x1 = -1, y1 = -1;
  for (const cv::Point& p : boundary.pixels) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  copy.box = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  cv::Mat out = cv::Mat::zeros(size, CV_8UC1);
  FillInto(copy, out);
  return out;
}

}  // namespace grasp
