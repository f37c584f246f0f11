// Fuzz target: images through our own checks (grasp::LoadImageFile) from a
// .png file. OpenCV picks the decoder from the content, not the extension,
// so this reaches every decoder the Debian OpenCV has.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/camera/dot_grid.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = grasp::fuzz::WriteInputFile(data, size, ".png");
  return grasp::fuzz::Guarded([&] {
    const cv::Mat image = grasp::LoadImageFile(path.string());
    grasp::fuzz::Require(!image.empty() && image.type() == CV_8UC3, "an image read is 8-bit BGR");
  });
}
