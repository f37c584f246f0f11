// Fuzz target: ring-target model files (grasp::TargetModelFromText), `grasp pose --targets`
// and `grasp targets --model`; a model read must validate, write and read back the same.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "grasp/evaluation/target_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = grasp::fuzz::AsText(data, size);
  return grasp::fuzz::Guarded([&] {
    const grasp::TargetModel model = grasp::TargetModelFromText(text, "targets.txt");
    grasp::fuzz::Require(!model.targets.empty(), "a model read has targets");
    grasp::ValidateTargetModel(model);
    // Written and read back: the same ids (the file form needs one radius and ring count, which a read model has).
    const grasp::TargetModel back = grasp::TargetModelFromText(grasp::TargetModelText(model), "written.txt");
    grasp::fuzz::Require(back.targets.size() == model.targets.size(), "the written model reads back whole");
    for (std::size_t i = 0; i < model.targets.size(); ++i) {
      grasp::fuzz::Require(back.targets[i].id == model.targets[i].id, "ids survive the round trip");
    }
    // The sheet of any valid model can be drawn.
    grasp::fuzz::Require(!grasp::TargetSheetSvg(model).empty(), "every valid model has a sheet");
  });
}
