#pragma once
// Reading `grasp plan` output back: the best grasp of a plan JSON file as the
// command the simulated (or a real) arm executes. Kept apart from the
// sub-commands (no CLI11 here) so that the fuzz target can link it alone.
#include <string>
#include <string_view>

#include "grasp/sim/physics.hpp"

namespace grasp::cli {

/// The first element of the "grasps" array of `grasp plan` JSON text: its
/// X_WG (4 x 4, rigid) and approach_point. `source` names the text in errors.
/// Throws FileError (not JSON, wrong shape) or InvalidArgumentError (no grasp,
/// non-finite or non-rigid pose), each one line naming `source` and the field.
GraspCommand GraspCommandFromJson(std::string_view text, const std::string& source);

/// Reads the file (a regular file of at most 64 MiB) and calls GraspCommandFromJson.
GraspCommand ReadGraspCommand(const std::string& path);

}  // namespace grasp::cli
