// `grasp experiment` (docs/experiments.md), run as a user runs it: a run
// killed with SIGKILL and started again ends with the same records as a run
// never interrupted (nothing lost, nothing twice, a torn last line redone);
// shards merged equal the single-process run record for record; a record's
// `rerun` command gives the record again; bad input is exit 2 with one line.
// Records are compared without their wall-clock timings (timing_s).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../apps/cli_runner.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCli;
using testing::ScratchDir;

// Oracle trials (≈ 0.5 s each): two runs, both planners, tumbling — 10 trials.
constexpr const char* kExperiment = R"(name: cli_test
model: oracle
planners: [thesis, antipodal]
max_tumbles: 1
seed_base: 5
runs:
  - {object: cube, surface: playfield, trials: 3}
  - {object: block, surface: flat, trials: 2}
)";
constexpr std::size_t kTrials = 10;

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

fs::path WriteExperiment(const fs::path& dir) {
  const fs::path path = dir / "experiment.yaml";
  std::ofstream(path) << kExperiment;
  return path;
}

/// The uninterrupted single-process run, made once for the tests of this file.
const std::map<std::uint64_t, nlohmann::json>& Reference() {
  static const std::map<std::uint64_t, nlohmann::json> reference = [] {
    // One folder per process: ctest -j runs this file's tests side by side.
    const fs::path dir =
        fs::temp_directory_path() / "grasp_cli_tests" / ("ExperimentCli.reference." + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto r = RunCli({"experiment", WriteExperiment(dir).string(), "--output", (dir / "run").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    auto records = Records(dir / "run");
    fs::remove_all(dir);
    return records;
  }();
  return reference;
}

TEST(ExperimentCli, ARunRecordsEveryTrialOnceWithWhatRerunsIt) {
  const auto& reference = Reference();
  ASSERT_EQ(reference.size(), kTrials);
  // Runs in file order, then planners, then trials.
  const char* planners[kTrials] = {"thesis",    "thesis", "thesis", "antipodal", "antipodal",
                                   "antipodal", "thesis", "thesis", "antipodal", "antipodal"};
  for (const auto& [index, record] : reference) {
    EXPECT_EQ(record["experiment"], "cli_test");
    EXPECT_EQ(record["planner"], planners[index]) << index;
  }
  EXPECT_EQ(reference.at(0)["seed"], 5);
  EXPECT_EQ(reference.at(3)["seed"], 5);  // the antipodal planner on the same drop
  EXPECT_EQ(reference.at(3)["X_WO"], reference.at(0)["X_WO"]);
  EXPECT_EQ(reference.at(9)["object"], "block");
  EXPECT_EQ(reference.at(9)["surface"], "flat");

  // The record's rerun command, run by `grasp sim trial`, gives the same record.
  const nlohmann::json& chosen = reference.at(7);
  std::vector<std::string> words;
  std::istringstream in(chosen["rerun"].get<std::string>());
  for (std::string w; in >> w;) words.push_back(w);
  ASSERT_GE(words.size(), 3u);
  ASSERT_EQ(words[0], "grasp");
  const fs::path dir = ScratchDir();
  std::vector<std::string> args(words.begin() + 1, words.end());
  args.insert(args.end(), {"--output", (dir / "again.jsonl").string(), "--quiet"});
  const auto r = RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json again = nlohmann::json::parse(Lines(ReadFile(dir / "again.jsonl")).at(0));
  again.erase("timing_s");
  nlohmann::json expected = chosen;
  for (const char* key : {"trial", "experiment", "rerun"}) expected.erase(key);
  EXPECT_EQ(again, expected);
}

TEST(ExperimentCli, AKilledRunResumesWithNothingLostAndNothingTwice) {
  const fs::path dir = ScratchDir();
  const fs::path experiment = WriteExperiment(dir);
  const fs::path run = dir / "run";
  const std::string cli = GRASP_CLI_PATH;
  const std::vector<std::string> argv_strings = {cli, "experiment", experiment.string(), "--output", run.string(), "--quiet"};
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : argv_strings) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  // Killed as soon as three records are on disk (the fourth trial is running).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (Lines(ReadFile(run / "trials.jsonl")).size() < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  const std::size_t kept = Lines(ReadFile(run / "trials.jsonl")).size();
  ASSERT_GE(kept, 3u);
  ASSERT_LT(kept, kTrials);
  // What a kill in the middle of a write leaves behind: the beginning of the next record.
  const std::string torn = Lines(ReadFile(run / "trials.jsonl")).at(0).substr(0, 40);
  std::ofstream(run / "trials.jsonl", std::ios::app) << torn;

  const auto resumed = RunCli({"experiment", experiment.string(), "--output", run.string()});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(fmt::format("resuming {} after {} of {} trials (a torn last record of 40 bytes cut off)",
                                         run.string(), kept, kTrials)),
            std::string::npos)
      << resumed.err;
  EXPECT_EQ(Lines(ReadFile(run / "trials.jsonl")).size(), kTrials);
  EXPECT_EQ(Records(run), Reference());
  // Started once more, it has nothing left to do and changes nothing.
  const std::string before = ReadFile(run / "trials.jsonl");
  const auto idle = RunCli({"experiment", experiment.string(), "--output", run.string()});
  ASSERT_EQ(idle.exit_code, 0) << idle.err;
  EXPECT_EQ(ReadFile(run / "trials.jsonl"), before);
  EXPECT_EQ(nlohmann::json::parse(idle.out)["trials_done"], kTrials);
}

TEST(ExperimentCli, ShardsMergedEqualTheSingleProcessRun) {
  const fs::path dir = ScratchDir();
  const fs::path experiment = WriteExperiment(dir);
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const std::string name = std::string("shard") + shard[0];
    const auto r = RunCli({"experiment", experiment.string(), "--shard", shard, "--output", (dir / name).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(Records(dir / "shard2").size(), 3u);  // trials 1, 4, 7
  const auto merged = RunCli({"experiment", "merge", (dir / "shard1").string(), (dir / "shard2").string(),
                              (dir / "shard3").string(), "--output", (dir / "merged").string()});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_TRUE(nlohmann::json::parse(merged.out)["complete"].get<bool>()) << merged.out;
  EXPECT_EQ(Records(dir / "merged"), Reference());
  // Merged in another order, the same file.
  const auto other = RunCli({"experiment", "merge", (dir / "shard3").string(), (dir / "shard1").string(),
                             (dir / "shard2").string(), "--output", (dir / "merged_again").string()});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_EQ(ReadFile(dir / "merged_again" / "trials.jsonl"), ReadFile(dir / "merged" / "trials.jsonl"));

  // Two shards missing one: merged incomplete, and the experiment run on the merged folder does the rest.
  const auto partial = RunCli({"experiment", "merge", (dir / "shard1").string(), (dir / "shard2").string(), "--output",
                               (dir / "partial").string()});
  ASSERT_EQ(partial.exit_code, 0) << partial.err;
  EXPECT_FALSE(nlohmann::json::parse(partial.out)["complete"].get<bool>());
  const auto rest = RunCli({"experiment", experiment.string(), "--output", (dir / "partial").string()});
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_EQ(Records(dir / "partial"), Reference());
}

TEST(ExperimentCli, WhatIsNotARunOfThisExperimentIsRefusedAndLeftAlone) {
  const fs::path dir = ScratchDir();
  const fs::path experiment = WriteExperiment(dir);
  auto expect_refused = [](const std::vector<std::string>& args, const std::string& text) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  };
  // A folder of the user's that is not a run.
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "keep me";
  expect_refused({"experiment", experiment.string(), "--output", (dir / "mine").string()}, "not an experiment run");
  EXPECT_EQ(ReadFile(dir / "mine" / "notes.txt"), "keep me");
  // A run of the same file with other trial counts or another shard.
  const auto one = RunCli({"experiment", experiment.string(), "--output", (dir / "run").string(), "--trials", "1"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string records = ReadFile(dir / "run" / "trials.jsonl");
  expect_refused({"experiment", experiment.string(), "--output", (dir / "run").string()}, "another experiment");
  expect_refused({"experiment", experiment.string(), "--output", (dir / "run").string(), "--trials", "1", "--shard", "1/2"},
                 "not --shard 1/2");
  EXPECT_EQ(ReadFile(dir / "run" / "trials.jsonl"), records);
  // A damaged line in the middle of the log is not silently dropped.
  std::ofstream(dir / "run" / "trials.jsonl", std::ios::trunc) << "{\"trial\": 0, \"seed\"\n" << records;
  expect_refused({"experiment", experiment.string(), "--output", (dir / "run").string(), "--trials", "1"},
                 "trials.jsonl:1: not a JSON record");
  // Bad files and options.
  std::ofstream(dir / "bad.yaml") << "runs:\n  - {object: cube, trials: 0}\n";
  expect_refused({"experiment", (dir / "bad.yaml").string(), "--output", (dir / "x").string()}, "runs[0].trials = '0'");
  expect_refused({"experiment", experiment.string(), "--output", (dir / "x").string(), "--shard", "3/2"}, "--shard '3/2'");
  expect_refused({"experiment", experiment.string()}, "--output RUN_DIR is required");
  expect_refused({"experiment", "merge", (dir / "run").string(), "--output", (dir / "run").string()}, "exists");
  EXPECT_FALSE(fs::exists(dir / "x"));
}

TEST(ExperimentCli, TheExamplePrintedIsTable9_6AndReadsBack) {
  const auto r = RunCli({"experiment", "--print-example"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* run : {"{object: \"block\", surface: flat, trials: 127}", "{object: \"hex_nut\", surface: playfield, trials: 173}"}) {
    EXPECT_NE(r.out.find(run), std::string::npos) << r.out;
  }
  const fs::path dir = ScratchDir();
  std::ofstream(dir / "example.yaml") << r.out;
  // Read back: a run folder made from it holds the same text.
  const auto one = RunCli({"experiment", (dir / "example.yaml").string(), "--output", (dir / "run").string(), "--shard",
                           "10000/10000", "--quiet"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(ReadFile(dir / "run" / "experiment.yaml"), r.out);
  EXPECT_EQ(nlohmann::json::parse(one.out)["trials_in_shard"], 0);
  // The copy in the repository is this text, and the main job's short experiment loads.
  EXPECT_EQ(ReadFile(fs::path(GRASP_SOURCE_DIR) / "data/experiments/table_9_6.yaml"), r.out);
  const auto quick = RunCli({"experiment", (fs::path(GRASP_SOURCE_DIR) / "data/experiments/quick.yaml").string(), "--output",
                             (dir / "quick").string(), "--shard", "10000/10000", "--quiet"});
  ASSERT_EQ(quick.exit_code, 0) << quick.err;
  EXPECT_EQ(nlohmann::json::parse(quick.out)["experiment"], "quick");
}

}  // namespace
}  // namespace grasp
