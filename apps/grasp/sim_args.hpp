#pragma once
// Options shared by the commands that build a simulated workcell (`grasp sim …`,
// `grasp render`): which object, on which surface, with which jaw opening, and
// seed parsing.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <utility>

#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"

namespace grasp::cli {

/// Options every simulated-workcell command shares: which object, on which surface.
struct ObjectArgs {
  std::string object;
  std::string ycb_dir = "../shared/objects/ycb";
  double mass_kg = 0.0;
  std::string surface = "playfield";
  double gripper_max_opening_m = 0.0;  // 0: the defaults (planner 70 mm, sim 70 mm)
};

/// --object (required unless `object_required` is false), --ycb-dir, --mass-kg, --surface, --gripper-max-opening-m.
void AddObjectOptions(CLI::App& app, ObjectArgs& args, bool object_required = true);
/// The object named by --object: a thesis object, ycb:NAME or a mesh file.
/// Throws InvalidArgumentError / FileError naming the option.
SimObject ResolveObject(const ObjectArgs& args);
/// The scene of --surface and --gripper-max-opening-m.
SceneOptions MakeScene(const ObjectArgs& args);
/// The object file, when --object is one (for the never-overwrite-the-input check).
std::string ObjectFile(const ObjectArgs& args);
/// A non-negative integer; `what` names the option in the error.
std::uint64_t ParseSeed(const std::string& text, const std::string& what);
/// "A..B" (inclusive, A <= B) or a single "N".
std::pair<std::uint64_t, std::uint64_t> ParseSeedRange(const std::string& text);

}  // namespace grasp::cli
