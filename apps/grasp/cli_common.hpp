#pragma once
// Shared plumbing of the `grasp` sub-commands: the command table entry, the
// exit-code contract, JSON helpers for Eigen types, and output to a file or stdout.
//
// Exit codes (docs/cli.md): 0 success (also for an outcome such as "no_grasp"),
// 2 bad arguments or bad input (one line on stderr naming the file and the
// problem), 1 internal error.
#include <chrono>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace grasp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

/// One sub-command: `setup` declares its options on `sub` and returns the
/// function that runs it after parsing (returning an exit code).
struct Command {
  const char* name;
  const char* summary;
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

nlohmann::json ToJson(const Eigen::Vector3d& v);
/// 4 x 4 homogeneous matrix, row-major nested arrays.
nlohmann::json ToJson(const Eigen::Isometry3d& X);
nlohmann::json ToJsonRowMajor(const Eigen::Matrix3d& R);

/// Writes text and a newline to `path` by the output rule (grasp/core/file_io.hpp:
/// temporary, fsync, rename), or to stdout when `path` is empty. Throws FileError.
void WriteOutput(const std::string& path, const std::string& text);

/// Flushes stdout; throws FileError when anything written to it was lost
/// (`grasp plan … > /dev/full`).
void CheckStdout();

// ---- the numeric rule (docs/cli.md): every number a user gives has a stated
// range; NaN and Inf are refused by name; integers never wrap around. ----

/// CLI11 check: the option's text is a finite number in [min, max] (or
/// (min, max] with `min_open`), e.g. `->check(FiniteNumber(0.0, 1.0, "m", true))`.
CLI::Validator FiniteNumber(double min, double max, const std::string& unit = "", bool min_open = false);

/// CLI11 check for a seed: an unsigned 64-bit integer written in decimal
/// digits only (no sign, no wrap-around: "-1" and 2^64 are refused).
CLI::Validator SeedNumber();

}  // namespace grasp::cli

#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "grasp/planner/planner_options.hpp"

namespace grasp::cli {

/// Options of the hull and planner stages, as one YAML file holds them
/// (groups "hull", "gripper", "weights", "planner", "antipodal", "flat_face", "contact"; docs/cli.md).
struct PlanningConfig {
  HullOptions hull;
  PlannerOptions planner;
  AntipodalOptions antipodal;
  FlatFaceOptions flat_face;
  ContactPlannerOptions contact;
};

/// The hull the planners plan on: the §6.4.5 filter (PointsAboveSupport with
/// planner.min_point_height_m) applied once, then ComputeConvexHull of the
/// points kept. Every hull index is an index into `kept`'s selection.
struct PlanningHull {
  ConvexHull hull;
  std::vector<int> kept;     ///< indices into the cloud of the points given to the hull
  std::size_t points_in = 0; ///< points in the cloud, before the filter
};
/// Throws DegenerateInputError naming the filter when fewer than 4 points
/// pass it (prefixed with `cloud_path`, like every hull error).
PlanningHull ComputePlanningHull(const std::string& cloud_path, const Eigen::Matrix3Xd& points,
                                 const PlanningConfig& config);
/// The same, from points the caller no longer needs: the filter keeps the
/// points in their own buffer, which becomes ConvexHull::points (no copy of
/// the cloud at all; at 1M points 24 MB less alive while the hull is built
/// than with the overload above, which holds the caller's cloud and the
/// filtered copy). `points` is left empty.
PlanningHull ComputePlanningHull(const std::string& cloud_path, Eigen::Matrix3Xd&& points,
                                 const PlanningConfig& config);

/// Defaults, overridden by the file when `path` is not empty. Throws FileError
/// or InvalidArgumentError naming the file and key.
PlanningConfig LoadPlanningConfig(const std::string& path);

/// The effective options as YAML (the format --config reads), with doc comments.
std::string PlanningConfigYaml(PlanningConfig config);

/// One grasp as `grasp plan` writes it (an element of its "grasps" array) for
/// the planner that made it: the thesis planner's grip_val terms (area, com,
/// centre), or null for the baselines. The contact planner's grasps add
/// "stage": "thesis" (its first stage: the thesis terms) or "contact" (its
/// own terms com, alignment, patch, depth, the patch areas and the contact
/// depth; and "weights" when `contact_weights` is given).
nlohmann::json GraspJson(const PlannedGrasp& g, PlannerKind planner, const ContactScoreWeights* contact_weights = nullptr);

/// The "hull" object of `grasp plan` / `grasp hull` output: points_in (the
/// cloud), points_used (given to the hull, after the §6.4.5 filter), …
nlohmann::json HullSummaryJson(const PlanningHull& planning);

/// Seconds since `start` on the steady clock.
double SecondsSince(std::chrono::steady_clock::time_point start);

}  // namespace grasp::cli
