#include "sim_args.hpp"

#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <string_view>
#include <system_error>

#include "cli_common.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp::cli {

void AddObjectOptions(CLI::App& app, ObjectArgs& args, bool object_required) {
  app.add_option("--object", args.object,
                 "thesis object (block, cube, l_block, t_block, hex_nut), ycb:NAME (a folder of --ycb-dir) or a "
                 "mesh file (.obj, .stl, .ply; metres, object frame) with --mass-kg")
      ->required(object_required);
  app.add_option("--ycb-dir", args.ycb_dir, "folder of the YCB objects (masses.json, NAME.xml, NAME/)")
      ->capture_default_str();
  app.add_option("--mass-kg", args.mass_kg, "mass of a mesh-file object [kg]")->check(FiniteNumber(0.0, 100.0, "kg", true));
  app.add_option("--surface", args.surface, "what the object is dropped on")
      ->capture_default_str()
      ->check(CLI::IsMember({"playfield", "flat"}));
  app.add_option("--gripper-max-opening-m", args.gripper_max_opening_m,
                 "widest jaw opening [m] of the cell's gripper: the simulated jaws and the planner's alike "
                 "(default 0.070, §10.2); widen it for large YCB objects")
      ->check(FiniteNumber(0.0, kMaxGripperOpeningM, "m", /*min_open=*/true));
}

SimObject ResolveObject(const ObjectArgs& args) {
  constexpr std::string_view kYcbPrefix = "ycb:";
  if (args.object.rfind(kYcbPrefix, 0) == 0) {
    const std::string name = args.object.substr(kYcbPrefix.size());
    std::error_code ec;
    if (!std::filesystem::is_directory(args.ycb_dir, ec)) {
      throw FileError(fmt::format("--ycb-dir {}: no such folder (needed for --object {}; pass --ycb-dir DIR)",
                                  args.ycb_dir, args.object));
    }
    if (name.empty() || !std::filesystem::is_directory(std::filesystem::path(args.ycb_dir) / name, ec)) {
      throw InvalidArgumentError(fmt::format("--object {}: no YCB object '{}' in {}", args.object, name, args.ycb_dir));
    }
    return LoadYcbObject(args.ycb_dir, name);
  }
  for (const ThesisObject object : kAllThesisObjects) {
    if (args.object == ThesisObjectName(object)) return MakeSimThesisObject(object);
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(args.object, ec)) {
    if (!(args.mass_kg > 0.0)) {
      throw InvalidArgumentError(fmt::format("--object {}: a mesh file needs --mass-kg > 0", args.object));
    }
    return LoadSimObjectFromMesh(args.object, args.mass_kg);
  }
  std::string valid;
  for (const ThesisObject object : kAllThesisObjects) valid += std::string(ThesisObjectName(object)) + ", ";
  throw InvalidArgumentError(fmt::format("--object {}: not a thesis object ({}), ycb:NAME or an existing mesh file",
                                         args.object, valid + "…"));
}

SceneOptions MakeScene(const ObjectArgs& args, const GripperModel& gripper) {
  SceneOptions scene;
  scene.cell.gripper = gripper;
  scene.cell.table.surface = TableSurfaceFromName(args.surface);
  if (args.gripper_max_opening_m != 0.0) scene.cell.gripper.max_opening_m = args.gripper_max_opening_m;
  return scene;
}

std::string ObjectFile(const ObjectArgs& args) {
  std::error_code ec;
  return std::filesystem::is_regular_file(args.object, ec) ? args.object : std::string();
}

std::uint64_t ParseSeed(const std::string& text, const std::string& what) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw InvalidArgumentError(fmt::format("{} {}: expected an unsigned 64-bit integer (0 … 18446744073709551615)",
                                           what, QuoteForMessage(text)));
  }
  return value;
}

std::pair<std::uint64_t, std::uint64_t> ParseSeedRange(const std::string& text) {
  const auto dots = text.find("..");
  if (dots == std::string::npos) {
    const std::uint64_t seed = ParseSeed(text, "--seeds");
    return {seed, seed};
  }
  const std::uint64_t first = ParseSeed(text.substr(0, dots), "--seeds " + text + ": start");
  const std::uint64_t last = ParseSeed(text.substr(dots + 2), "--seeds " + text + ": end");
  if (last < first) throw InvalidArgumentError(fmt::format("--seeds {}: the end is before the start", text));
  if (last - first >= kMaxSeedsPerRun) {
    throw InvalidArgumentError(fmt::format("--seeds {}: names {} seeds; at most {} per run (split longer runs)",
                                           text, last - first == UINT64_MAX ? std::string("2^64")
                                                                            : std::to_string(last - first + 1),
                                           kMaxSeedsPerRun));
  }
  return {first, last};
}

}  // namespace grasp::cli
