#pragma once
// An experiment of the thesis's kind (§8.5, Table 9-6): which objects, on
// which surfaces, how many trials each, with which model and planners — the
// file `grasp experiment` reads (docs/experiments.md), and the fixed list of
// trials it stands for.
//
// The trials of an experiment are numbered 0, 1, … in one order: runs in file
// order, then planners, then trials; trial k (0-based) of a run has seed
// seed_base + k for every planner, so the planners of a run are compared on
// the same drops. A shard K/N of the experiment is the trials whose index is
// K − 1 modulo N: N shards are disjoint, cover the experiment, and each
// holds a share of every run. What a trial is (drop, model, plan, execute,
// tumbling) is RunTrial's (grasp/workcell/trial.hpp); a trial's record is a
// function of its run, planner and seed alone.
//
// File (YAML; every key optional but `runs`; unknown keys are refused):
//
//   format: grasp-experiment 1
//   name: table_9_6
//   model: vision              # vision | oracle
//   planners: [thesis]         # thesis, antipodal, flat_face
//   max_tumbles: 3             # §6.4.6 re-drops after a no-grasp pose
//   seed_base: 1
//   gripper_max_opening_m: 0   # 0: the cell's (70 mm, §10.2)
//   repeatability: true        # the robot's per-move error (Tables 9-2, 9-3)
//   position_stddev_m: 0.00027
//   rotation_stddev_rad: 0.0069
//   pixel_noise_stddev: 2      # the simulated cameras' noise [grey levels]
//   evaluate_pose: true        # §7.2 after a held grasp of the block
//   ycb_dir: ../shared/objects/ycb
//   runs:
//     - {object: block, surface: flat, trials: 127}
//     - {object: block, surface: playfield, trials: 137}
//     - {object: ycb:lemon, surface: playfield, trials: 25}
//     - {object: my_mug.stl, mass_kg: 0.3, surface: flat, trials: 10}
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/core/workcell_model.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp {

/// One object on one surface.
struct ExperimentRun {
  /// A thesis object (block, cube, l_block, t_block, hex_nut), ycb:NAME, or a mesh file (relative to the
  /// working folder; metres, object frame) with mass_kg.
  std::string object;
  TableSurface surface = TableSurface::kPlayfield;
  int trials = 0;
  /// Mesh files only. [kg]
  double mass_kg = 0.0;
};

struct ExperimentSpec {
  std::string name = "experiment";
  TrialModel model = TrialModel::kVision;
  /// Each planner runs every trial of every run, on the same seeds.
  std::vector<TrialPlanner> planners = {TrialPlanner::kThesis};
  int max_tumbles = 3;
  std::uint64_t seed_base = 1;
  /// Widest jaw opening of the cell's gripper; 0: the cell's default (70 mm). [m]
  double gripper_max_opening_m = 0.0;
  bool repeatability = true;
  double position_stddev_m = RepeatabilityOptions{}.position_stddev_m;
  double rotation_stddev_rad = RepeatabilityOptions{}.rotation_stddev_rad;
  /// The simulated cameras' pixel noise, 1 σ. [grey levels]
  double pixel_noise_stddev = 2.0;
  bool evaluate_pose = true;
  /// Where ycb:NAME objects are found (relative to the working folder).
  std::string ycb_dir = "../shared/objects/ycb";
  std::vector<ExperimentRun> runs;
};

/// Table 9-6's set-up: the block on the flat table (127 trials) and on the
/// playfield (137), the T block (152), L block (110), cube (204) and hex nut
/// (173) on the playfield; vision model, thesis planner, tumbling ≤ 3.
ExperimentSpec ThesisGraspabilityExperiment();

/// Throws InvalidArgumentError naming the field ("runs[2].trials = 0: …") for
/// a value out of range: no runs, trials ∉ [1, 10^6], more than 10^7 trials in
/// all, an empty or duplicated planner, a mesh file without mass_kg.
void ValidateExperiment(const ExperimentSpec& spec);

/// Parses the file format above; `source` names the text in errors. Throws
/// FileError for a YAML syntax error, InvalidArgumentError "source: key …"
/// for an unknown, duplicated, mistyped or out-of-range key.
ExperimentSpec ExperimentFromYaml(const std::string& text, const std::string& source);
/// Reads the file (≤ 64 MiB text) and parses it. Throws FileError naming it.
ExperimentSpec LoadExperiment(const std::filesystem::path& path);
/// The spec in the file format, every key written, with a comment per key when
/// `comments` is true. The same spec always gives the same text (a run folder
/// keeps it to recognise its own experiment); ExperimentFromYaml reads it back
/// exactly.
std::string ExperimentYaml(const ExperimentSpec& spec, bool comments = false);

/// One trial of an experiment.
struct ExperimentTrial {
  std::uint64_t index = 0;  ///< 0-based over the whole experiment
  std::size_t run = 0;      ///< into ExperimentSpec::runs
  TrialPlanner planner = TrialPlanner::kThesis;
  std::uint64_t seed = 0;
};
/// Every trial, by index.
std::vector<ExperimentTrial> ExperimentTrials(const ExperimentSpec& spec);

/// The K-th of N slices (1 ≤ K ≤ N).
struct ExperimentShard {
  int k = 1;
  int n = 1;
  [[nodiscard]] bool Holds(std::uint64_t index) const {
    return index % static_cast<std::uint64_t>(n) == static_cast<std::uint64_t>(k - 1);
  }
};
/// "K/N" with 1 ≤ K ≤ N ≤ 10000; throws InvalidArgumentError naming the text.
ExperimentShard ParseExperimentShard(const std::string& text);

}  // namespace grasp
