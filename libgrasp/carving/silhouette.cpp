#include "grasp/carving/silhouette.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <span>

#include "grasp/core/error.hpp"

namespace grasp {

OptionGroup DescribeSilhouetteOptions(SilhouetteOptions& o) {
  return OptionGroup{
      "silhouette",
      {NumberField("blur_sigma_px", o.blur_sigma_px, 0.0, 10.0, "px",
                   "sigma of a Gaussian blur before the Sobel filter, 0 = none (ours)"),
       NumberField("edge_fraction", o.edge_fraction, 0.0, 1.0, "",
                   "edge threshold as a fraction of the strongest Sobel edge (ours)"),
       NumberField("min_edge", o.min_edge, 0.0, 2040.0, "", "floor of the edge threshold, grey levels (ours)"),
       IntegerField("close_px", o.close_px, 0, 10,
                    "iterations of a 3x3 closing of the thresholded edges, bridging dim parts of the rim (ours)"),
       IntegerField("min_boundary_px", o.min_boundary_px, 1, 1'000'000,
                    "blobs with fewer boundary pixels are noise (ours)"),
       IntegerField("min_area_px", o.min_area_px, 0, 100'000'000, "blobs with a smaller fill are noise (ours)"),
       NumberField("several_blobs_ratio", o.several_blobs_ratio, 0.0, 1.0, "",
                   "second blob / largest blob area that makes a view several_blobs (ours)"),
       IntegerField("shrink_px", o.shrink_px, 0, 10, "pixels removed from the fill's rim (ours)")}};
}

void ValidateSilhouetteOptions(const SilhouetteOptions& options) {
  SilhouetteOptions copy = options;
  const OptionGroup group = DescribeSilhouetteOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
}

const char* SilhouetteStatusName(SilhouetteStatus status) {
  switch (status) {
    case SilhouetteStatus::kOk:
      return "ok";
    case SilhouetteStatus::kNoObject:
      return "no_object";
    case SilhouetteStatus::kTouchesBorder:
      return "touches_border";
    case SilhouetteStatus::kSeveralBlobs:
      return "several_blobs";
  }
  return "?";
}

Silhouette ComputeSilhouetteFromGrey(const cv::Mat& grey, const SilhouetteOptions& options) {
  ValidateSilhouetteOptions(options);
  if (grey.empty() || grey.type() != CV_8UC1) {
    throw InvalidArgumentError("silhouette: the grey image must be a non-empty CV_8UC1 image");
  }
  Silhouette s;
  // Scratch images reused by the thread's next call: fresh large buffers cost a page fault per 4 kB.
  thread_local cv::Mat blurred, gx, gy;
  cv::Mat source = grey;
  if (options.blur_sigma_px > 0.0) {
    cv::GaussianBlur(grey, blurred, cv::Size(0, 0), options.blur_sigma_px);
    source = blurred;
  }
  // Step 2: Sobel, |G_x| + |G_y| (at most 8 · 255 = 2040).
  cv::Sobel(source, gx, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(source, gy, CV_16S, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  s.edges.create(grey.size(), CV_16UC1);
  std::uint16_t strongest = 0;
  for (int y = 0; y < grey.rows; ++y) {
    const std::int16_t* a = gx.ptr<std::int16_t>(y);
    const std::int16_t* b = gy.ptr<std::int16_t>(y);
    std::uint16_t* e = s.edges.ptr<std::uint16_t>(y);
    for (int x = 0; x < grey.cols; ++x) {
      e[x] = static_cast<std::uint16_t>(std::abs(a[x]) + std::abs(b[x]));
      strongest = std::max(strongest, e[x]);
    }
  }
  // Step 3.
  s.edge_threshold = std::max(options.min_edge, options.edge_fraction * strongest);
  s.thresholded.create(grey.size(), CV_8UC1);
  for (int y = 0; y < grey.rows; ++y) {
    const std::uint16_t* e = s.edges.ptr<std::uint16_t>(y);
    std::uint8_t* t = s.thresholded.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x) t[x] = e[x] >= s.edge_threshold ? 255 : 0;
  }
  if (options.close_px > 0) {
    cv::morphologyEx(s.thresholded, s.thresholded, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)), cv::Point(-1, -1), options.close_px);
  }
  // Step 4.
  std::vector<Boundary> boundaries = TraceOuterBoundaries(s.thresholded, options.min_boundary_px);
  // Step 5: areas of the fills, noise dropped, largest first.
  std::vector<std::pair<double, std::size_t>> areas;
  std::vector<cv::Mat> fills;
  fills.resize(boundaries.size());
  for (std::size_t i = 0; i < boundaries.size(); ++i) {
    if (boundaries[i].box.area() < options.min_area_px) continue;  // the fill lies in the box
    fills[i] = FillBoundary(boundaries[i], grey.size());
    const double area = cv::countNonZero(fills[i]);
    if (area >= options.min_area_px) areas.emplace_back(area, i);
  }
  s.blobs = static_cast<int>(areas.size());
  if (areas.empty()) {
    s.status = SilhouetteStatus::kNoObject;
    s.reason =
        fmt::format("no edge blob with {} boundary pixels and {} px at edge threshold {:.0f} (strongest edge {})",
                    options.min_boundary_px, options.min_area_px, s.edge_threshold, strongest);
    return s;
  }
  std::sort(areas.begin(), areas.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const std::size_t best = areas[0].second;
  s.boundary = boundaries[best];
  s.mask = fills[best];
  // Step 6.
  if (options.shrink_px > 0) {
    const cv::Mat element = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
    cv::erode(s.mask, s.mask, element, cv::Point(-1, -1), options.shrink_px, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  s.area_px = cv::countNonZero(s.mask);
  const double second = areas.size() > 1 ? areas[1].first : 0.0;
  if (second >= options.several_blobs_ratio * areas[0].first) {
    s.status = SilhouetteStatus::kSeveralBlobs;
    s.reason =
        fmt::format("{} blobs: the second largest fills {:.0f} px, {:.2f} of the largest ({:.0f} px; limit {:.2f})",
                    s.blobs, second, second / areas[0].first, areas[0].first, options.several_blobs_ratio);
  } else if (s.boundary.touches_border) {
    s.status = SilhouetteStatus::kTouchesBorder;
    s.reason = fmt::format("the object's boundary (box {} × {} px at ({}, {})) reaches the image border",
                           s.boundary.box.width, s.boundary.box.height, s.boundary.box.x, s.boundary.box.y);
  } else {
    s.status = SilhouetteStatus::kOk;
    s.reason = fmt::format("one object of {:.0f} px ({} blobs, the next {:.0f} px)", s.area_px, s.blobs, second);
  }
  return s;
}

Silhouette ComputeSilhouette(const Image& image, const SilhouetteOptions& options) {
  if (image.IsEmpty() || image.width <= 0 || image.height <= 0 || (image.channels != 1 && image.channels != 3) ||
      image.data.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                               static_cast<std::size_t>(image.channels)) {
    throw InvalidArgumentError(
        fmt::format("silhouette: image {} × {} × {} with {} samples: expected 1 or 3 channels "
                    "and width · height · channels samples",
                    image.width, image.height, image.channels, image.data.size()));
  }
  const cv::Mat view(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
  if (image.channels == 1) return ComputeSilhouetteFromGrey(view, options);
  cv::Mat grey;
  cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
  return ComputeSilhouetteFromGrey(grey, options);
}

}  // namespace grasp
