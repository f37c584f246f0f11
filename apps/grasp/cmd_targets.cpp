// grasp targets (--object NAME | --model MODEL.txt) --out SHEET.svg [--model-out MODEL.txt]
// The printable ring-barcode targets of an object (thesis Appendix B, §7.6.2.3)
// at true scale, and the matching target-model file (Figure 7-16: x y z id per
// target in the object frame), so a user can put the targets on a real object
// and `grasp pose` can find its pose (docs/evaluation.md).
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/evaluation/target_model.hpp"

namespace grasp::cli {
namespace {

struct TargetsArgs {
  std::string object;
  std::string model;
  std::string out;
  std::string model_out;
};

void WriteText(const std::filesystem::path& path, const std::string& text, const std::string& option) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
  file.close();
  if (!file) throw FileError(fmt::format("{}: cannot write {}", path.string(), option));
}

int RunTargets(const TargetsArgs& args) {
  if (args.object.empty() == args.model.empty()) {
    throw InvalidArgumentError("give exactly one of --object NAME and --model MODEL.txt");
  }
  OutputFiles outputs;
  outputs.AddInput(args.model);
  const std::filesystem::path sheet_path = outputs.Add(args.out, "--out");
  const std::filesystem::path model_path = outputs.Add(args.model_out, "--model-out");
  const TargetModel model = args.object.empty() ? LoadTargetModel(args.model) : TargetModelForObject(args.object);
  WriteText(sheet_path, TargetSheetSvg(model), "--out");
  if (!model_path.empty()) WriteText(model_path, TargetModelText(model), "--model-out");
  outputs.Commit();
  nlohmann::json ids = nlohmann::json::array();
  for (const RingTargetSpec& t : model.targets) ids.push_back(t.id);
  std::cout << nlohmann::json{{"object", model.object},
                              {"targets", model.targets.size()},
                              {"ids", ids},
                              {"sheet", args.out},
                              {"model", args.model_out.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.model_out)}}
                   .dump()
            << '\n';
  CheckStdout();
  return kExitOk;
}

}  // namespace

Command TargetsCommand() {
  return {"targets", "the printable ring-barcode targets of an object (Appendix B) and its target-model file",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<TargetsArgs>();
            sub.add_option("--object", args->object, "an object that carries targets: block (§7.3)");
            sub.add_option("--model", args->model, "a target-model file (docs/formats.md) instead of --object");
            sub.add_option("--out", args->out, "the sheet, SVG at true scale (1 unit = 1 mm)")->required();
            sub.add_option("--model-out", args->model_out, "write the target-model file here");
            return [args] { return RunTargets(*args); };
          }};
}

}  // namespace grasp::cli
