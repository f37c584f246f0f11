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

/// Widest jaw opening a command accepts [m]: the thesis's gripper opens 42–70 mm
/// (§6.4.3); 0.3 m covers any parallel-jaw gripper for table-top objects
/// while keeping MuJoCo's jaws stable.
inline constexpr double kMaxGripperOpeningM = 0.3;

/// Options every simulated-workcell command shares: which object, on which surface.
struct ObjectArgs {
  std::string object;
  std::string ycb_dir = "../shared/objects/ycb";
  double mass_kg = 0.0;
  std::string surface = "playfield";
  double gripper_max_opening_m = 0.0;  // 0: the cell's (70 mm, §10.2)
};

/// --object (required unless `object_required` is false), --ycb-dir, --mass-kg, --surface, --gripper-max-opening-m.
void AddObjectOptions(CLI::App& app, ObjectArgs& args, bool object_required = true);
/// The object named by --object: a thesis object, ycb:NAME or a mesh file.
/// Throws InvalidArgumentError / FileError naming the option.
SimObject ResolveObject(const ObjectArgs& args);
/// The simulated cell: `gripper` (a --config file's gripper group, or the
/// thesis's), then --surface and --gripper-max-opening-m. The simulator's jaws
/// and the planner of a trial are both made from this one cell.
SceneOptions MakeScene(const ObjectArgs& args, const GripperModel& gripper = {});
/// The object file, when --object is one (for the never-overwrite-the-input check).
std::string ObjectFile(const ObjectArgs& args);
/// A non-negative integer; `what` names the option in the error.
std::uint64_t ParseSeed(const std::string& text, const std::string& what);
/// The most seeds one `--seeds A..B` may name: a trial takes 0.2–0.7 s on the
/// 2-core reference machine (docs/performance.md), so 10^5 trials are 6–20
/// hours — longer runs are split into several commands (or shards). The
/// bound keeps a typo such as 0..18446744073709551615 from running for ever.
inline constexpr std::uint64_t kMaxSeedsPerRun = 100000;

/// "A..B" (inclusive, A <= B, at most kMaxSeedsPerRun seeds) or a single "N".
std::pair<std::uint64_t, std::uint64_t> ParseSeedRange(const std::string& text);

}  // namespace grasp::cli
