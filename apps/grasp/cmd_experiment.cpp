// grasp experiment — the thesis's experiments (§8.5, Table 9-6) as one
// durable, resumable, shardable run (docs/experiments.md):
//
//   grasp experiment EXPERIMENT.yaml --output RUN_DIR [--trials N] [--shard K/N]
//   grasp experiment --print-example
//   grasp experiment merge RUN_DIR... --output MERGED_DIR
//
// A run folder holds experiment.yaml (the experiment, as ExperimentYaml writes
// it: the run's identity), run.json (its shard) and trials.jsonl (one record
// per trial, each written whole and fsync'd before the next trial starts:
// grasp/core/record_log.hpp). The same command started again on the folder
// resumes after the last whole record; another experiment or shard is refused.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
// Then the rest.
#include "cli_common.hpp"
#include "experiment_run.hpp"
#include "sim_args.hpp"
#include "trial_records.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/record_log.hpp"
#include "grasp/workcell/experiment.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp::cli {
namespace {

namespace fs = std::filesystem;

struct ExperimentArgs {
  std::string experiment;
  std::string output;
  int trials = 0;  // 0: the file's
  std::string shard = "1/1";
  bool print_example = false;
  bool quiet = false;
};

struct MergeArgs {
  std::vector<std::string> runs;
  std::string output;
};

nlohmann::json RunJson(const ExperimentShard& shard, std::size_t trials_in_shard) {
  return {{"format", kRunFormat}, {"shard", fmt::format("{}/{}", shard.k, shard.n)}, {"trials_in_shard", trials_in_shard}};
}

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  const auto total = static_cast<long long>(std::llround(s));
  if (total >= 3600) return fmt::format("{} h {:02d} min", total / 3600, static_cast<int>((total % 3600) / 60));
  if (total >= 60) return fmt::format("{} min {:02d} s", total / 60, static_cast<int>(total % 60));
  return fmt::format("{} s", total);
}

/// Held / trials per run and planner: the table at the end.
struct Tally {
  int trials = 0;
  int held = 0;
  int no_grasp = 0;
  double seconds = 0.0;
};

using TallyKey = std::pair<std::size_t, std::string>;  // run, planner

void Count(std::map<TallyKey, Tally>& tallies, std::size_t run, const nlohmann::json& record) {
  Tally& t = tallies[{run, record.value("planner", "")}];
  ++t.trials;
  t.held += record.value("held", false) ? 1 : 0;
  t.no_grasp += record.value("status", "") == "no_grasp" ? 1 : 0;
  if (record.contains("timing_s") && record["timing_s"].contains("total")) t.seconds += record["timing_s"]["total"].get<double>();
}

void PrintSummary(const ExperimentSpec& spec, const std::map<TallyKey, Tally>& tallies, const fs::path& dir,
                  std::size_t done, std::size_t total) {
  if (isatty(STDOUT_FILENO) != 0) {
    std::cout << fmt::format("{}: {} of {} trials in {}\n", spec.name, done, total, dir.string());
    std::cout << fmt::format("{:<28} {:<10} {:<10} {:>7} {:>7} {:>8} {:>9} {:>8}\n", "object", "surface", "planner",
                             "trials", "held", "held %", "no grasp", "s/trial");
    for (const auto& [key, t] : tallies) {
      const ExperimentRun& run = spec.runs[key.first];
      std::cout << fmt::format("{:<28} {:<10} {:<10} {:>7} {:>7} {:>7.1f}% {:>9} {:>8.2f}\n", run.object,
                               TableSurfaceName(run.surface), key.second, t.trials, t.held, 100.0 * t.held / t.trials,
                               t.no_grasp, t.seconds / t.trials);
    }
    return;
  }
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [key, t] : tallies) {
    const ExperimentRun& run = spec.runs[key.first];
    rows.push_back({{"object", run.object},
                    {"surface", TableSurfaceName(run.surface)},
                    {"planner", key.second},
                    {"trials", t.trials},
                    {"held", t.held},
                    {"no_grasp", t.no_grasp},
                    {"mean_total_s", t.seconds / t.trials}});
  }
  std::cout << nlohmann::json{{"experiment", spec.name}, {"run", dir.string()}, {"trials_done", done},
                              {"trials_in_shard", total}, {"runs", rows}}
                   .dump()
            << '\n';
}

/// Makes `dir` a run folder of `canonical` and `shard`, or checks that it is one.
void OpenRunFolder(const fs::path& dir, const std::string& canonical, const ExperimentShard& shard,
                   std::size_t trials_in_shard) {
  std::error_code ec;
  const bool exists = fs::exists(dir, ec);
  if (exists && !fs::is_directory(dir, ec)) throw FileError(fmt::format("--output {}: exists and is not a folder", dir.string()));
  const bool empty = exists && fs::is_empty(dir, ec);
  if (exists && !empty) {
    if (!fs::exists(dir / kSpecFile, ec) || !fs::exists(dir / kRunFile, ec)) {
      throw FileError(fmt::format("--output {}: a folder that is not an experiment run (no {} and {}); give a new folder",
                                  dir.string(), kSpecFile, kRunFile));
    }
    FileReadLimits limits;
    limits.max_bytes = kMaxTextFileBytes;
    limits.text = true;
    if (ReadFileBytes(dir / kSpecFile, "experiment", limits) != canonical) {
      throw InvalidArgumentError(fmt::format(
          "--output {}: holds a run of another experiment ({} differs from this file and options); give a new folder",
          dir.string(), kSpecFile));
    }
    const nlohmann::json run = ReadRunJsonFile(dir / kRunFile);
    const std::string want = fmt::format("{}/{}", shard.k, shard.n);
    if (!run.is_object() || run.value("format", "") != kRunFormat || run.value("shard", "") != want) {
      throw InvalidArgumentError(fmt::format("--output {}: holds shard {} of this experiment, not --shard {}", dir.string(),
                                             run.is_object() ? run.value("shard", "?") : "?", want));
    }
    return;
  }
  if (!exists) {
    const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    if (!fs::is_directory(parent, ec)) {
      throw FileError(fmt::format("--output {}: its folder {} does not exist", dir.string(), parent.string()));
    }
    if (!fs::create_directory(dir, ec) || ec) {
      throw FileError(fmt::format("--output {}: cannot create the folder: {}", dir.string(), ec.message()));
    }
  }
  WriteFileAtomically(dir / kSpecFile, canonical, "experiment");
  WriteFileAtomically(dir / kRunFile, RunJson(shard, trials_in_shard).dump(2) + "\n", "run");
}

int RunExperimentCommand(const ExperimentArgs& args) {
  if (args.print_example) {
    std::cout << ExperimentYaml(ThesisGraspabilityExperiment(), /*comments=*/true);
    return kExitOk;
  }
  if (args.experiment.empty()) throw InvalidArgumentError("grasp experiment: give an EXPERIMENT.yaml (or --print-example)");
  if (args.output.empty()) throw InvalidArgumentError("grasp experiment: --output RUN_DIR is required");
  ExperimentSpec spec = LoadExperiment(args.experiment);
  if (args.trials > 0) {
    for (ExperimentRun& run : spec.runs) run.trials = args.trials;
  }
  const ExperimentShard shard = ParseExperimentShard(args.shard);
  const std::vector<ExperimentTrial> trials = ExperimentTrials(spec);
  std::vector<ExperimentTrial> mine;
  for (const ExperimentTrial& t : trials) {
    if (shard.Holds(t.index)) mine.push_back(t);
  }
  const fs::path dir(args.output);
  if (SameFile(dir, args.experiment)) {
    throw InvalidArgumentError(fmt::format("--output {} names the experiment file", args.output));
  }
  // Every object found before the run folder is made: a typo leaves nothing behind.
  for (std::size_t r = 0; r < spec.runs.size(); ++r) {
    const ObjectArgs object = ExperimentRunObject(spec, spec.runs[r]);
    WithErrorContext(fmt::format("runs[{}] ({})", r, spec.runs[r].object), [&] {
      (void)ResolveObject(object);
      (void)MakeScene(object);
    });
  }
  OpenRunFolder(dir, ExperimentYaml(spec, /*comments=*/true), shard, mine.size());

  RecordLog log(dir / kTrialsFile);
  std::set<std::uint64_t> done;
  std::map<TallyKey, Tally> tallies;
  for (std::size_t i = 0; i < log.records().size(); ++i) {
    const std::string where = fmt::format("{}:{}", (dir / kTrialsFile).string(), i + 1);
    const std::uint64_t index = RecordIndex(log.records()[i], trials, where);
    if (!shard.Holds(index)) throw FileError(fmt::format("{}: trial {} is not in shard {}/{}", where, index, shard.k, shard.n));
    if (!done.insert(index).second) throw FileError(fmt::format("{}: trial {} is there twice", where, index));
    Count(tallies, trials[index].run, nlohmann::json::parse(log.records()[i]));
  }
  const bool progress = !args.quiet && isatty(STDERR_FILENO) != 0;
  if (!args.quiet && (log.torn_bytes() > 0 || !done.empty())) {
    std::cerr << fmt::format("grasp experiment: resuming {} after {} of {} trials{}\n", dir.string(), done.size(), mine.size(),
                             log.torn_bytes() > 0 ? fmt::format(" (a torn last record of {} bytes cut off)", log.torn_bytes())
                                                  : "");
  }

  std::unique_ptr<PreparedRun> prepared;
  std::size_t prepared_run = spec.runs.size();
  int held = 0;
  for (const auto& [key, t] : tallies) held += t.held;
  std::size_t finished = done.size();
  const auto start = std::chrono::steady_clock::now();
  std::size_t ran = 0;
  for (const ExperimentTrial& trial : mine) {
    if (done.contains(trial.index)) continue;
    if (prepared_run != trial.run) {
      prepared.reset();  // one world at a time: the trials of a run are consecutive
      prepared = PrepareExperimentRun(spec, trial.run);
      prepared_run = trial.run;
    }
    TrialRecord record = RunTrial(*prepared->world, prepared->object, trial.seed, prepared->options.at(trial.planner));
    record.surface = prepared->scene.cell.table.surface;
    const nlohmann::json json = ExperimentRecordJson(spec, trial, record);
    log.Append(json.dump());
    Count(tallies, trial.run, json);
    held += record.held ? 1 : 0;
    ++finished;
    ++ran;
    if (progress) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double per_trial = elapsed / static_cast<double>(ran);
      std::cerr << fmt::format("\r\033[K{}/{} trials · held {} ({:.1f} %) · {:.1f} s/trial · {} left", finished, mine.size(),
                               held, 100.0 * held / static_cast<double>(finished), per_trial,
                               Duration(per_trial * static_cast<double>(mine.size() - finished)))
                << std::flush;
    }
  }
  if (progress) std::cerr << '\n';
  PrintSummary(spec, tallies, dir, finished, mine.size());
  return kExitOk;
}

int RunMerge(const MergeArgs& args) {
  if (args.runs.empty()) throw InvalidArgumentError("grasp experiment merge: give the run folders to merge");
  const fs::path out(args.output);
  std::error_code ec;
  if (fs::exists(out, ec)) throw FileError(fmt::format("--output {}: exists; merge writes a new folder", out.string()));
  std::string canonical;
  ExperimentSpec spec;
  std::vector<ExperimentTrial> trials;
  std::map<std::uint64_t, std::pair<std::string, std::string>> records;  // index → line, its folder
  for (const std::string& run : args.runs) {
    const fs::path dir(run);
    if (SameFile(dir, out)) throw InvalidArgumentError(fmt::format("--output {} is one of the runs merged", out.string()));
    RunFolder folder = ReadRunFolder(dir);
    if (canonical.empty()) {
      canonical = folder.canonical;
      spec = folder.spec;
      trials = folder.trials;
    } else if (folder.canonical != canonical) {
      throw InvalidArgumentError(fmt::format("{}: a run of another experiment than {} ({} differs)", run, args.runs.front(), kSpecFile));
    }
    for (auto& [index, line] : folder.records) {
      const auto [it, fresh] = records.emplace(index, std::make_pair(std::move(line), run));
      if (!fresh) throw FileError(fmt::format("{}: trial {} is also in {}", (dir / kTrialsFile).string(), index, it->second.second));
    }
    if (folder.torn_bytes > 0) {
      std::cerr << fmt::format("grasp experiment merge: {}: a torn last record ({} bytes) left out\n",
                               (dir / kTrialsFile).string(), folder.torn_bytes);
    }
  }
  // A new folder, written under a temporary name and renamed when whole.
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (!fs::is_directory(parent, ec)) throw FileError(fmt::format("--output {}: its folder {} does not exist", out.string(), parent.string()));
  const fs::path temporary = parent / fmt::format(".{}.{}.tmp", out.filename().string(), ::getpid());
  fs::remove_all(temporary, ec);
  if (!fs::create_directory(temporary, ec)) throw FileError(fmt::format("--output {}: cannot create the folder: {}", out.string(), ec.message()));
  try {
    WriteFileAtomically(temporary / kSpecFile, canonical, "experiment");
    nlohmann::json info = RunJson({1, 1}, trials.size());
    info["merged_from"] = args.runs;
    WriteFileAtomically(temporary / kRunFile, info.dump(2) + "\n", "run");
    std::string lines;
    for (const auto& [index, record] : records) lines += record.first + "\n";
    if (!lines.empty()) WriteFileAtomically(temporary / kTrialsFile, lines, "trial log");
    fs::rename(temporary, out);
  } catch (...) {
    fs::remove_all(temporary, ec);
    throw;
  }
  const nlohmann::json summary = {{"experiment", spec.name},
                                  {"output", out.string()},
                                  {"runs_merged", args.runs.size()},
                                  {"trials_done", records.size()},
                                  {"trials", trials.size()},
                                  {"complete", records.size() == trials.size()}};
  std::cout << summary.dump() << '\n';
  return kExitOk;
}

}  // namespace

Command ExperimentCommand() {
  return {"experiment",
          "the thesis's experiments (§8.5, Table 9-6) as one durable run: resumable, shardable, mergeable "
          "(docs/experiments.md)",
          [](CLI::App& sub) -> std::function<int()> {
            auto chosen = std::make_shared<std::function<int()>>();
            auto args = std::make_shared<ExperimentArgs>();
            sub.add_option("experiment", args->experiment, "the experiment file (YAML; --print-example shows one)");
            sub.add_option("--output", args->output,
                           "the run folder: created, or resumed when it holds a run of the same experiment and shard");
            sub.add_option("--trials", args->trials, "trials per run instead of the file's (a different experiment)")
                ->check(CLI::Range(1, 1'000'000));
            sub.add_option("--shard", args->shard, "run the K-th of N disjoint slices of the trials (by trial index)")
                ->capture_default_str();
            sub.add_flag("--print-example", args->print_example, "print Table 9-6's experiment file and exit");
            sub.add_flag("--quiet", args->quiet, "no progress line");
            *chosen = [args] { return RunExperimentCommand(*args); };

            auto merge_args = std::make_shared<MergeArgs>();
            CLI::App* merge = sub.add_subcommand("merge", "combine the run folders of one experiment's shards into one");
            merge->add_option("runs", merge_args->runs, "run folders of the same experiment")->required();
            merge->add_option("--output", merge_args->output, "the merged run folder (must not exist)")->required();
            merge->callback([chosen, merge_args] { *chosen = [merge_args] { return RunMerge(*merge_args); }; });
            return [chosen] { return (*chosen)(); };
          }};
}

}  // namespace grasp::cli
