// The experiment file of grasp/workcell/experiment.hpp: Table 9-6 as the
// default, the file read back exactly, bad keys refused by name, and the
// numbering of trials and shards that resuming and merging rely on.
#include "grasp/workcell/experiment.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"

namespace grasp {
namespace {

using testing::ThrowsWithOneLineMessage;

TEST(ExperimentSpec, TheDefaultIsTable9_6) {
  const ExperimentSpec spec = ThesisGraspabilityExperiment();
  ASSERT_EQ(spec.runs.size(), 6u);
  int trials = 0;
  for (const ExperimentRun& run : spec.runs) trials += run.trials;
  EXPECT_EQ(trials, 127 + 137 + 152 + 110 + 204 + 173);  // Table 9-6's grasp attempts
  EXPECT_EQ(spec.runs[0].object, "block");
  EXPECT_EQ(spec.runs[0].surface, TableSurface::kFlatTable);
  EXPECT_EQ(spec.runs[5].object, "hex_nut");
  EXPECT_EQ(spec.runs[5].trials, 173);
  EXPECT_EQ(spec.model, TrialModel::kVision);
  EXPECT_EQ(spec.max_tumbles, 3);
}

TEST(ExperimentSpec, ItsFileReadsBackToTheSameText) {
  ExperimentSpec spec = ThesisGraspabilityExperiment();
  spec.planners = {TrialPlanner::kThesis, TrialPlanner::kAntipodal};
  spec.seed_base = 18446744073000000000ull;  // beyond a double's 53 bits
  spec.position_stddev_m = 1.25e-4;
  spec.runs.push_back({"meshes/my mug.stl", TableSurface::kFlatTable, 3, 0.31});
  for (const bool comments : {false, true}) {
    const std::string text = ExperimentYaml(spec, comments);
    const ExperimentSpec back = ExperimentFromYaml(text, "x.yaml");
    EXPECT_EQ(ExperimentYaml(back), ExperimentYaml(spec)) << text;
    EXPECT_EQ(back.seed_base, spec.seed_base);
    EXPECT_EQ(back.runs.back().object, "meshes/my mug.stl");
    EXPECT_EQ(back.runs.back().mass_kg, 0.31);
  }
}

TEST(ExperimentSpec, KeysLeftOutKeepTheirDefaults) {
  const ExperimentSpec spec = ExperimentFromYaml("runs:\n  - {object: cube, trials: 4}\n", "x.yaml");
  ASSERT_EQ(spec.runs.size(), 1u);
  EXPECT_EQ(spec.runs[0].surface, TableSurface::kPlayfield);
  ExperimentSpec expected;
  expected.runs.push_back({"cube", TableSurface::kPlayfield, 4});
  EXPECT_EQ(ExperimentYaml(spec), ExperimentYaml(expected));
}

TEST(ExperimentSpec, BadFilesNameTheKeyAndWhatWasExpected) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"runs: []\n", "runs: expected at least one run"},
      {"runs:\n  - {object: cube, trials: 0}\n", "runs[0].trials = '0': expected a whole number in [1, 1000000]"},
      {"runs:\n  - {object: cube, trials: 2.5}\n", "runs[0].trials = '2.5'"},
      {"runs:\n  - {object: cube}\n", "runs[0]: expected the keys object and trials"},
      {"runs:\n  - {object: cube, trials: 2, colour: red}\n", "runs[0].colour: unknown key"},
      {"runs:\n  - {object: cube, trials: 2, surface: sand}\n", "runs[0].surface: surface 'sand' is unknown"},
      {"runs:\n  - {object: mug.stl, trials: 2}\n", "runs[0].mass_kg = 0: a mesh file needs its mass"},
      {"model: camera\nruns:\n  - {object: cube, trials: 2}\n", "x.yaml: model: "},
      {"planners: [thesis, thesis]\nruns:\n  - {object: cube, trials: 2}\n", "planners: a planner is listed twice"},
      {"planners: []\nruns:\n  - {object: cube, trials: 2}\n", "planners: expected at least one planner"},
      {"max_tumbles: -1\nruns:\n  - {object: cube, trials: 2}\n", "max_tumbles = '-1': expected a whole number in [0, 1000]"},
      {"pixel_noise_stddev: .nan\nruns:\n  - {object: cube, trials: 2}\n", "pixel_noise_stddev = '.nan'"},
      {"seed_base: -3\nruns:\n  - {object: cube, trials: 2}\n", "seed_base = '-3'"},
      {"format: grasp-experiment 2\nruns:\n  - {object: cube, trials: 2}\n", "expected 'grasp-experiment 1'"},
      {"trials: 5\nruns:\n  - {object: cube, trials: 2}\n", "x.yaml: trials: unknown key"},
      {"max_tumbles: 1\nmax_tumbles: 2\nruns:\n  - {object: cube, trials: 2}\n", "max_tumbles: the key appears twice"},
      {"- 1\n- 2\n", "x.yaml: expected a mapping"},
  };
  for (const auto& c : cases) {
    EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { (void)ExperimentFromYaml(c.text, "x.yaml"); },
                                                               "x.yaml", c.message))
        << c.text;
  }
  EXPECT_TRUE(testing::ThrowsWithMessage<FileError>([] { (void)ExperimentFromYaml("runs: [", "x.yaml"); }, "x.yaml: not YAML"));
}

TEST(ExperimentSpec, TrialsAreNumberedRunByRunPlannerByPlannerAndShareSeedsAcrossPlanners) {
  ExperimentSpec spec;
  spec.seed_base = 10;
  spec.planners = {TrialPlanner::kThesis, TrialPlanner::kAntipodal};
  spec.runs = {{"cube", TableSurface::kPlayfield, 3}, {"block", TableSurface::kFlatTable, 2}};
  const std::vector<ExperimentTrial> trials = ExperimentTrials(spec);
  ASSERT_EQ(trials.size(), 10u);
  for (std::size_t i = 0; i < trials.size(); ++i) EXPECT_EQ(trials[i].index, i);
  EXPECT_EQ(trials[0].seed, 10u);
  EXPECT_EQ(trials[2].seed, 12u);
  EXPECT_EQ(trials[3].planner, TrialPlanner::kAntipodal);
  EXPECT_EQ(trials[3].seed, 10u);  // the antipodal planner on the thesis planner's drops
  EXPECT_EQ(trials[6].run, 1u);
  EXPECT_EQ(trials[6].seed, 10u);
  EXPECT_EQ(trials[9].seed, 11u);
}

TEST(ExperimentSpec, ShardsAreDisjointAndCoverTheExperiment) {
  ExperimentSpec spec;
  spec.runs = {{"cube", TableSurface::kPlayfield, 7}, {"block", TableSurface::kFlatTable, 4}};
  const std::vector<ExperimentTrial> trials = ExperimentTrials(spec);
  for (const int n : {1, 2, 3, 11, 12}) {
    std::multiset<std::uint64_t> seen;
    for (int k = 1; k <= n; ++k) {
      const ExperimentShard shard = ParseExperimentShard(fmt::format("{}/{}", k, n));
      for (const ExperimentTrial& t : trials) {
        if (shard.Holds(t.index)) seen.insert(t.index);
      }
    }
    EXPECT_EQ(seen.size(), trials.size()) << n;
    EXPECT_EQ(std::set<std::uint64_t>(seen.begin(), seen.end()).size(), trials.size()) << n;
  }
  for (const char* bad : {"0/2", "3/2", "2", "1/0", "a/b", "1/2/3", "1/10001", ""}) {
    EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { (void)ParseExperimentShard(bad); }, "--shard", "K/N"))
        << bad;
  }
}

}  // namespace
}  // namespace grasp
