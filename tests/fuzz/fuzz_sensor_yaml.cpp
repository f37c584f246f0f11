// Fuzz target: sensor files (grasp::SensorFromYaml), `grasp calibrate --sensor`.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/camera/calibration_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = grasp::fuzz::AsText(data, size);
  return grasp::fuzz::Guarded([&] {
    const grasp::TsaiCamera camera = grasp::SensorFromYaml(text, "sensor.yaml");
    (void)grasp::SensorToYaml(camera);
  });
}
