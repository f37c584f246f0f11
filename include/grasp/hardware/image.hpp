#pragma once
// Image: the picture a hardware Camera delivers.
//
// A deliberately small type of our own so that the hardware headers need no
// OpenCV (grasp::hardware depends only on grasp::core, ARCHITECTURE §2): 8-bit
// samples, row-major, channels interleaved; 3 channels are in R, G, B order
// (not OpenCV's B, G, R), 1 channel is grey. The thesis's eye-in-hand
// Dragonfly2 delivers 648 × 488 colour frames (§3.1); its laser-scan frames
// are time-stamped so each can be paired with the arm's pose (§5.3.2), hence
// stamp_s, read from the device's Clock at exposure.
//
// To hand an Image to OpenCV without a copy:
//   cv::Mat rgb(image.height, image.width, CV_8UC(image.channels), image.data.data());
// (then cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR) where OpenCV expects BGR).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace grasp {

struct Image {
  int width = 0;     ///< columns [px]
  int height = 0;    ///< rows [px]
  int channels = 0;  ///< 1 (grey) or 3 (R, G, B)
  std::vector<std::uint8_t> data;  ///< height × width × channels samples, row-major, interleaved
  double stamp_s = 0.0;            ///< exposure time on the device's Clock [s]

  bool IsEmpty() const { return data.empty(); }
  /// The sample of column x, row y, channel c (not bounds-checked).
  std::uint8_t At(int x, int y, int c = 0) const {
    return data[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                    static_cast<std::size_t>(channels) +
                static_cast<std::size_t>(c)];
  }
};

}  // namespace grasp
