// Fuzz target: correspondence ("points") files (grasp::CorrespondencesFromText),
// `grasp calibrate --points`, with the world unit of the bundled files (mm).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/camera/calibration_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = grasp::fuzz::AsText(data, size);
  return grasp::fuzz::Guarded([&] {
    const auto points = grasp::CorrespondencesFromText(text, "points.txt", 1e-3);
    for (const auto& c : points) {
      grasp::fuzz::Require(c.p_W.allFinite() && c.pixel.allFinite(), "every correspondence read is finite");
    }
  });
}
