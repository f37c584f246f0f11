#pragma once
// What `grasp experiment` (running, merging) and `grasp report` share: the run
// folder's files and their checks, and one run of an experiment made ready
// (its object, scene, physics world and §4.4 calibrations) for its trials.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
// Then the rest.
#include "sim_args.hpp"
#include "trial_records.hpp"
#include "grasp/workcell/experiment.hpp"

namespace grasp::cli {

inline constexpr const char* kRunFormat = "grasp-experiment-run 1";
inline constexpr const char* kSpecFile = "experiment.yaml";
inline constexpr const char* kRunFile = "run.json";
inline constexpr const char* kTrialsFile = "trials.jsonl";

/// The object arguments of one run of the experiment (as `grasp sim trial` takes them).
ObjectArgs ExperimentRunObject(const ExperimentSpec& spec, const ExperimentRun& run);
/// The trial settings of the experiment for one planner.
TrialSettings ExperimentTrialSettings(const ExperimentSpec& spec, TrialPlanner planner);
/// The `grasp sim trial` command that gives this trial's record again (timings aside).
std::string ExperimentRerunCommand(const ExperimentSpec& spec, const ExperimentTrial& trial);

/// One object on one surface, made ready once for all its trials (the calibrations of §4.4 included).
struct PreparedRun {
  SimObject object;
  SceneOptions scene;
  std::unique_ptr<PhysicsWorld> world;
  std::map<TrialPlanner, TrialOptions> options;
};
std::unique_ptr<PreparedRun> PrepareExperimentRun(const ExperimentSpec& spec, std::size_t index);

/// A trial's record as the run folder stores it: TrialJson with the trial index, the experiment's name and the
/// re-run command.
nlohmann::json ExperimentRecordJson(const ExperimentSpec& spec, const ExperimentTrial& trial, const TrialRecord& record);

/// A JSON file of a run folder (≤ 64 MiB); FileError naming it when it is not JSON.
nlohmann::json ReadRunJsonFile(const std::filesystem::path& path);
/// The trial index of one record line, checked against the experiment's trials (seed and planner): `where` names the
/// line in the error.
std::uint64_t RecordIndex(const std::string& line, const std::vector<ExperimentTrial>& trials, const std::string& where);

/// A run folder read whole, never repaired: a torn last record (a run still going, or killed) is left out and
/// counted in torn_bytes.
struct RunFolder {
  std::filesystem::path dir;
  std::string canonical;  ///< experiment.yaml as stored
  ExperimentSpec spec;
  std::vector<ExperimentTrial> trials;  ///< all of the experiment's
  std::map<std::uint64_t, std::string> records;  ///< trial index → its line
  std::string shard;  ///< run.json's "1/1", "2/4", …
  std::size_t torn_bytes = 0;
};
/// Throws FileError naming the file and line of anything that is not a run folder's.
RunFolder ReadRunFolder(const std::filesystem::path& dir);

}  // namespace grasp::cli
