// Fuzz target: calibration files (grasp::CalibrationsFromYaml), the output
// of `grasp calibrate` read back by every consumer of a calibration.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/camera/calibration_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = grasp::fuzz::AsText(data, size);
  return grasp::fuzz::Guarded([&] {
    const auto calibrations = grasp::CalibrationsFromYaml(text, "cal.yaml");
    // What was accepted must write back.
    (void)grasp::CalibrationsToYaml(calibrations);
  });
}
