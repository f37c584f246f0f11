// scripts/slurm/ on a real Slurm (docs/experiments.md "On a Slurm cluster"):
// the test starts a private one-node cluster (scripts/slurm/local_cluster.sh:
// its own munged, slurmctld and slurmd under a temp folder), submits a small
// oracle experiment as a 2-shard job array and its merge job through
// scripts/slurm/submit.sh, waits for them, and compares the merged records
// with a single-process run of the same file, record for record without their
// wall-clock timings (timing_s); then a shard cut short is resumed by the same
// submission. The cluster is stopped whatever happens.
// Slurm and munge missing is a failure (scripts/setup.sh installs them), not a skip.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "../apps/cli_runner.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCli;
using testing::ShellQuote;

// Oracle trials (≈ 0.5 s each): two runs of three — 6 trials, a few seconds.
constexpr const char* kExperiment = R"(name: slurm_test
model: oracle
planners: [thesis]
max_tumbles: 1
seed_base: 3
runs:
  - {object: cube, surface: playfield, trials: 3}
  - {object: block, surface: flat, trials: 3}
)";
constexpr std::size_t kTrials = 6;
const fs::path kScripts = fs::path(GRASP_SOURCE_DIR) / "scripts" / "slurm";

struct ShellResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// `command` run by sh with stdin from /dev/null, its stdout and stderr captured.
ShellResult RunShell(const std::string& command, const fs::path& scratch) {
  static int calls = 0;
  const fs::path out = scratch / fmt::format("shell_{}.out", ++calls);
  const int status = std::system((command + " >" + ShellQuote(out.string()) + " 2>&1 </dev/null").c_str());
  ShellResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.output = ReadFile(out);
  fs::remove(out);
  return r;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The records of a run folder by trial index, without their timings.
std::map<std::uint64_t, nlohmann::json> Records(const fs::path& run) {
  std::map<std::uint64_t, nlohmann::json> records;
  for (const std::string& line : Lines(ReadFile(run / "trials.jsonl"))) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("timing_s");
    const auto index = j["trial"].get<std::uint64_t>();
    EXPECT_TRUE(records.emplace(index, j).second) << "trial " << index << " twice in " << run;
  }
  return records;
}

/// The JobState of every line of `scontrol show job -o`, space-separated.
std::string JobStates(const std::string& scontrol) {
  std::string states;
  const std::regex state("JobState=([A-Z_]+)");
  for (std::sregex_iterator m(scontrol.begin(), scontrol.end(), state), end; m != end; ++m) {
    if (!states.empty()) states += ' ';
    states += (*m)[1].str();
  }
  return states;
}

std::string Shard(const fs::path& run) { return nlohmann::json::parse(ReadFile(run / "run.json"))["shard"]; }

/// The private cluster in `dir`: started by Start, stopped by the destructor
/// (also when an assertion has ended the test), which first prints the
/// daemons' logs when the test failed.
class LocalCluster {
 public:
  explicit LocalCluster(fs::path dir) : dir_(std::move(dir)) {}
  LocalCluster(const LocalCluster&) = delete;
  LocalCluster& operator=(const LocalCluster&) = delete;
  ~LocalCluster() {
    if (!started_) return;
    if (::testing::Test::HasFailure()) {
      // Every daemon's log and its stdout and stderr (DIR/log/NAME.out).
      std::cerr << RunShell("tail -n 25 " + ShellQuote((dir_ / "log").string()) + "/*", dir_.parent_path()).output;
    }
    const auto stop =
        RunShell(ShellQuote((kScripts / "local_cluster.sh").string()) + " stop " + ShellQuote(dir_.string()),
                 dir_.parent_path());
    EXPECT_EQ(stop.exit_code, 0) << stop.output;
  }
  ShellResult Start() {
    started_ = true;  // a half-started cluster is stopped too
    return RunShell(ShellQuote((kScripts / "local_cluster.sh").string()) + " start " + ShellQuote(dir_.string()),
                    dir_.parent_path());
  }

 private:
  fs::path dir_;
  bool started_ = false;
};

/// A folder per process, removed at the end (after the cluster is stopped).
class ScratchFolder {
 public:
  ScratchFolder() : path_(fs::temp_directory_path() / ("grasp_slurm_test." + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
    // munged wants every folder above its socket open to all.
    fs::permissions(path_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                               fs::perms::others_read | fs::perms::others_exec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ignored;  // a failure's daemon logs are printed by ~LocalCluster
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(SlurmArray, TwoShardsAndTheMergeJobEqualTheSingleProcessRun) {
  // What the cluster needs, with the way to get it (CI runs scripts/setup.sh).
  for (const char* program : {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol"}) {
    const int found =
        std::system(fmt::format("PATH=\"$PATH:/usr/sbin:/sbin\"; command -v {} >/dev/null", program).c_str());
    ASSERT_EQ(found, 0)
        << program << " not found: run scripts/setup.sh (it installs Debian's slurmctld slurmd slurm-client munge)";
  }
  const ScratchFolder scratch;
  const fs::path& dir = scratch.path();
  const fs::path experiment = dir / "experiment.yaml";
  std::ofstream(experiment) << kExperiment;

  const auto single = RunCli({"experiment", experiment.string(), "--output", (dir / "single").string(), "--quiet"});
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const auto reference = Records(dir / "single");
  ASSERT_EQ(reference.size(), kTrials);

  LocalCluster cluster(dir / "cluster");
  const auto started = cluster.Start();
  ASSERT_EQ(started.exit_code, 0) << started.output;
  ASSERT_EQ(::setenv("SLURM_CONF", (dir / "cluster" / "slurm.conf").c_str(), 1), 0);
  ASSERT_EQ(::setenv("GRASP", GRASP_CLI_PATH, 1), 0);
  const auto nodes = RunShell("sinfo -h -o '%T %D'", dir);
  EXPECT_EQ(nodes.output, "idle 1\n");

  // The array and the merge job; --wait returns when the merge job has ended.
  const fs::path root = dir / "run";
  const std::string submit = ShellQuote((kScripts / "submit.sh").string());
  const auto submitted = RunShell(fmt::format("timeout {} {} --wait {} {} 2", GRASP_SLURM_WAIT_S, submit,
                                              ShellQuote(experiment.string()), ShellQuote(root.string())),
                                  dir);
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  std::smatch ids;
  ASSERT_TRUE(std::regex_search(submitted.output, ids, std::regex("array job ([0-9]+) .* merge job ([0-9]+)")))
      << submitted.output;

  // Slurm ran them: both array tasks and the merge job completed, with their output in RUN_ROOT/logs.
  const auto array_state = RunShell("scontrol show job -o " + ids[1].str(), dir);
  EXPECT_EQ(JobStates(array_state.output), "COMPLETED COMPLETED") << array_state.output;
  const auto merge_state = RunShell("scontrol show job -o " + ids[2].str(), dir);
  EXPECT_EQ(JobStates(merge_state.output), "COMPLETED") << merge_state.output;
  for (const std::string& log : {"shard-1." + ids[1].str() + ".out", "shard-2." + ids[1].str() + ".out"}) {
    EXPECT_NE(ReadFile(root / "logs" / log).find("grasp-experiment: shard "), std::string::npos) << log;
  }
  const std::string merge_log = ReadFile(root / "logs" / ("merge." + ids[2].str() + ".out"));
  ASSERT_FALSE(merge_log.empty());
  EXPECT_TRUE(nlohmann::json::parse(Lines(merge_log).back())["complete"].get<bool>()) << merge_log;

  // Shard K of 2 holds the trials K − 1 modulo 2; merged, they are the single-process run.
  EXPECT_EQ(Shard(root / "shard-1"), "1/2");
  EXPECT_EQ(Shard(root / "shard-2"), "2/2");
  const auto first = Records(root / "shard-1");
  ASSERT_EQ(first.size(), kTrials / 2);
  for (const auto& [index, record] : first) EXPECT_EQ(index % 2, 0u) << index;
  EXPECT_EQ(Records(root / "shard-2").size(), kTrials / 2);
  EXPECT_EQ(Shard(root / "merged"), "1/1");
  EXPECT_EQ(Records(root / "merged"), reference);

  // Submitted again, the merged run is refused, not overwritten.
  const std::string merged_before = ReadFile(root / "merged" / "trials.jsonl");
  const auto again =
      RunShell(fmt::format("{} {} {} 2", submit, ShellQuote(experiment.string()), ShellQuote(root.string())), dir);
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("merged exists"), std::string::npos) << again.output;
  EXPECT_EQ(ReadFile(root / "merged" / "trials.jsonl"), merged_before);
  const auto queue = RunShell("squeue -h -o %i", dir);
  EXPECT_EQ(queue.output, "") << "nothing was submitted again";

  // A shard cut short (its last record gone, as if its task had been killed)
  // and the merged run moved away: submitted again, shard 2 runs the trial it
  // lacks, shard 1 has nothing to do, and the new merge is the same run.
  fs::rename(root / "merged", root / "merged.first");
  const std::string shard1_before = ReadFile(root / "shard-1" / "trials.jsonl");
  std::vector<std::string> kept = Lines(ReadFile(root / "shard-2" / "trials.jsonl"));
  kept.pop_back();
  {
    std::ofstream out(root / "shard-2" / "trials.jsonl", std::ios::trunc);
    for (const std::string& line : kept) out << line << '\n';
  }
  ASSERT_EQ(Records(root / "shard-2").size(), kTrials / 2 - 1);
  const auto resumed = RunShell(fmt::format("timeout {} {} --wait {} {} 2", GRASP_SLURM_WAIT_S, submit,
                                            ShellQuote(experiment.string()), ShellQuote(root.string())),
                                dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  std::smatch resumed_ids;
  ASSERT_TRUE(std::regex_search(resumed.output, resumed_ids, std::regex("array job ([0-9]+) "))) << resumed.output;
  const std::string shard2_log = ReadFile(root / "logs" / ("shard-2." + resumed_ids[1].str() + ".out"));
  EXPECT_NE(shard2_log.find(fmt::format("resuming {} after {} of {} trials", (root / "shard-2").string(),
                                        kTrials / 2 - 1, kTrials / 2)),
            std::string::npos)
      << shard2_log;
  EXPECT_EQ(ReadFile(root / "shard-1" / "trials.jsonl"), shard1_before);
  EXPECT_EQ(Records(root / "shard-2").size(), kTrials / 2);
  EXPECT_EQ(Records(root / "merged"), reference);
}

}  // namespace
}  // namespace grasp
