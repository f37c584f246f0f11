// Fuzz target: grasp JSON, the `grasp plan` output that `grasp sim grasp
// --grasp FILE` reads back (grasp::cli::GraspCommandFromJson,
// apps/grasp/grasp_json.cpp, compiled into this target).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = grasp::fuzz::AsText(data, size);
  return grasp::fuzz::Guarded([&] {
    const grasp::GraspCommand command = grasp::cli::GraspCommandFromJson(text, "plan.json");
    grasp::fuzz::Require(command.X_WG.matrix().allFinite() && command.approach_point_W.allFinite(),
                         "a grasp command read is finite");
  });
}
