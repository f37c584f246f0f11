#include "experiment_run.hpp"

#include <fmt/format.h>

#include <optional>

#include "cli_common.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp::cli {
namespace {

namespace fs = std::filesystem;

std::string ShellWord(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._/:+-=") ==
                           std::string::npos) {
    return word;
  }
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

ObjectArgs ExperimentRunObject(const ExperimentSpec& spec, const ExperimentRun& run) {
  ObjectArgs object;
  object.object = run.object;
  object.ycb_dir = spec.ycb_dir;
  object.mass_kg = run.mass_kg;
  object.surface = TableSurfaceName(run.surface);
  object.gripper_max_opening_m = spec.gripper_max_opening_m;
  return object;
}

TrialSettings ExperimentTrialSettings(const ExperimentSpec& spec, TrialPlanner planner) {
  TrialSettings s;
  s.planner = planner;
  s.model = spec.model;
  s.max_tumbles = spec.max_tumbles;
  s.repeatability = spec.repeatability;
  s.grasp_error = {spec.position_stddev_m, spec.rotation_stddev_rad};
  s.evaluate_pose = spec.evaluate_pose;
  s.pixel_noise_stddev = spec.pixel_noise_stddev;
  return s;
}

/// The `grasp sim trial` command that gives this trial's record again (timings aside).
std::string ExperimentRerunCommand(const ExperimentSpec& spec, const ExperimentTrial& trial) {
  const ExperimentRun& run = spec.runs[trial.run];
  std::string command = fmt::format("grasp sim trial --object {} --surface {} --seeds {} --model {} --planner {} --max-tumbles {}",
                                    ShellWord(run.object), TableSurfaceName(run.surface), trial.seed,
                                    TrialModelName(spec.model), TrialPlannerName(trial.planner), spec.max_tumbles);
  if (run.object.rfind("ycb:", 0) == 0) command += " --ycb-dir " + ShellWord(spec.ycb_dir);
  if (run.mass_kg > 0.0) command += fmt::format(" --mass-kg {}", run.mass_kg);
  if (spec.gripper_max_opening_m > 0.0) command += fmt::format(" --gripper-max-opening-m {}", spec.gripper_max_opening_m);
  if (spec.repeatability) {
    command += fmt::format(" --position-stddev-m {} --rotation-stddev-rad {}", spec.position_stddev_m, spec.rotation_stddev_rad);
  } else {
    command += " --repeatability off";
  }
  command += fmt::format(" --pixel-noise-stddev {} --evaluate-pose {}", spec.pixel_noise_stddev, spec.evaluate_pose ? "on" : "off");
  return command;
}

std::unique_ptr<PreparedRun> PrepareExperimentRun(const ExperimentSpec& spec, std::size_t index) {
  const ExperimentRun& run = spec.runs[index];
  const ObjectArgs args = ExperimentRunObject(spec, run);
  auto prepared = std::make_unique<PreparedRun>(PreparedRun{
      WithErrorContext(fmt::format("runs[{}] ({})", index, run.object), [&] { return ResolveObject(args); }),
      MakeScene(args),
      nullptr,
      {}});
  prepared->world = std::make_unique<PhysicsWorld>(prepared->object, prepared->scene);
  // The calibrations do not depend on the planner: made once, shared.
  std::optional<TrialOptions> calibrated;
  for (const TrialPlanner planner : spec.planners) {
    TrialOptions options = MakeTrialOptions(ExperimentTrialSettings(spec, planner), PlanningConfig{});
    if (!calibrated) {
      CalibrateCellForTrials(prepared->scene, prepared->object, options);
      calibrated = options;
    }
    options.calibration = calibrated->calibration;
    options.pose_camera = calibrated->pose_camera;
    prepared->options.emplace(planner, std::move(options));
  }
  return prepared;
}

nlohmann::json ExperimentRecordJson(const ExperimentSpec& spec, const ExperimentTrial& trial, const TrialRecord& record) {
  nlohmann::json json = TrialJson(record);
  json["trial"] = trial.index;
  json["experiment"] = spec.name;
  json["rerun"] = ExperimentRerunCommand(spec, trial);
  return json;
}

nlohmann::json ReadRunJsonFile(const fs::path& path) {
  FileReadLimits limits;
  limits.max_bytes = kMaxTextFileBytes;
  limits.text = true;
  const std::string text = ReadFileBytes(path, "run", limits);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw FileError(fmt::format("{}: not JSON", path.string()));
  }
}

/// The run folder's trial index of one record line, checked against the experiment: `where` names the line.
std::uint64_t RecordIndex(const std::string& line, const std::vector<ExperimentTrial>& trials, const std::string& where) {
  nlohmann::json record;
  try {
    record = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception&) {
    throw FileError(fmt::format("{}: not a JSON record (a damaged line in the middle of the file?)", where));
  }
  if (!record.is_object() || !record.contains("trial") || !record["trial"].is_number_unsigned() ||
      !record.contains("seed") || !record["seed"].is_number_unsigned() || !record.contains("planner") ||
      !record["planner"].is_string()) {
    throw FileError(fmt::format("{}: not a trial record (expected the keys trial, seed, planner)", where));
  }
  const auto index = record["trial"].get<std::uint64_t>();
  if (index >= trials.size() || trials[index].seed != record["seed"].get<std::uint64_t>() ||
      TrialPlannerName(trials[index].planner) != record["planner"].get<std::string>()) {
    throw FileError(fmt::format("{}: trial {} is not a trial of this experiment (seed or planner differ)", where, index));
  }
  return index;
}

RunFolder ReadRunFolder(const fs::path& dir) {
  RunFolder folder;
  folder.dir = dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw FileError(fmt::format("{}: not a folder (expected a run folder of `grasp experiment`)", dir.string()));
  if (!fs::exists(dir / kSpecFile, ec) || !fs::exists(dir / kRunFile, ec)) {
    throw FileError(fmt::format("{}: not a run folder of `grasp experiment` (no {} and {})", dir.string(), kSpecFile, kRunFile));
  }
  FileReadLimits text_limits;
  text_limits.max_bytes = kMaxTextFileBytes;
  text_limits.text = true;
  folder.canonical = ReadFileBytes(dir / kSpecFile, "experiment", text_limits);
  folder.spec = ExperimentFromYaml(folder.canonical, (dir / kSpecFile).string());
  folder.trials = ExperimentTrials(folder.spec);
  const nlohmann::json info = ReadRunJsonFile(dir / kRunFile);
  if (!info.is_object() || info.value("format", "") != kRunFormat || !info.contains("shard") || !info["shard"].is_string()) {
    throw FileError(fmt::format("{}: not a run of `grasp experiment` (format '{}' with a shard)", (dir / kRunFile).string(), kRunFormat));
  }
  folder.shard = info["shard"].get<std::string>();
  FileReadLimits limits;
  limits.max_bytes = std::uint64_t{1} << 32;
  const fs::path log = dir / kTrialsFile;
  const std::string bytes = fs::exists(log, ec) && fs::file_size(log, ec) > 0 ? ReadFileBytes(log, "trial log", limits) : "";
  std::size_t start = 0, line_number = 0;
  for (std::size_t end; (end = bytes.find('\n', start)) != std::string::npos; start = end + 1) {
    std::string line = bytes.substr(start, end - start);
    const std::string where = fmt::format("{}:{}", log.string(), ++line_number);
    const std::uint64_t index = RecordIndex(line, folder.trials, where);
    if (!folder.records.emplace(index, std::move(line)).second) {
      throw FileError(fmt::format("{}: trial {} is there twice", where, index));
    }
  }
  folder.torn_bytes = bytes.size() - start;
  return folder;
}

}  // namespace grasp::cli
