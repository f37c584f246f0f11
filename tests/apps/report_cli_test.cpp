// `grasp report` (docs/experiments.md), checked the way a user sees it: a real
// run of `grasp experiment`, its report, and the page opened from disk by
// headless Chromium (Debian's chromium, WebGL by SwiftShader). The tables in
// the page the browser built hold the run's own numbers; the 3-D view draws
// (a screenshot of it is not blank and shows the cloud's blue); nothing went
// to the page's error log (uncaught errors, console.error). Bad input: exit 2
// and one line naming what is wrong, nothing written.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "cli_runner.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::RunCli;
using testing::ShellQuote;

// Oracle trials with the pose evaluation (the block's ring targets): two runs, two planners — 8 trials, ≈ 10 s.
constexpr const char* kExperiment = R"(name: report_test
model: oracle
planners: [thesis, flat_face]
max_tumbles: 1
seed_base: 3
evaluate_pose: true
runs:
  - {object: block, surface: flat, trials: 2}
  - {object: hex_nut, surface: playfield, trials: 2}
)";

struct Browser {
  int exit_code = -1;
  std::string out, err;
};

/// Headless Chromium on a file: its DOM after the scripts ran (--dump-dom) or a screenshot.
Browser Chromium(const std::string& url, const std::vector<std::string>& mode, const fs::path& scratch) {
  // Appended piece by piece: `" " + ShellQuote(...)` trips a false -Wrestrict in GCC 12 (as in cli_runner.hpp).
  std::string command = "timeout 120 chromium --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader "
                        "--hide-scrollbars --enable-logging=stderr --v=0 --virtual-time-budget=15000 --user-data-dir=";
  command += ShellQuote((scratch / "profile").string());
  for (const std::string& m : mode) {
    command += ' ';
    command += ShellQuote(m);
  }
  command += ' ';
  command += ShellQuote(url);
  command += " >";
  command += ShellQuote((scratch / "browser.out").string());
  command += " 2>";
  command += ShellQuote((scratch / "browser.err").string());
  command += " </dev/null";
  const int status = std::system(command.c_str());
  Browser b;
  b.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  b.out = ReadFile(scratch / "browser.out");
  b.err = ReadFile(scratch / "browser.err");
  return b;
}

/// The page's console lines in Chromium's log ("CONSOLE ... source: file://...").
std::string ConsoleLines(const std::string& log) {
  std::string lines;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find("CONSOLE") != std::string::npos) lines += line + "\n";
  }
  return lines;
}

/// The cells of the table row whose first cell is `label`, in the DOM as Chromium serialised it.
std::vector<std::string> RowCells(const std::string& dom, const std::string& label) {
  const std::string start = "<tr><td>" + label + "</td>";
  const std::size_t at = dom.find(start);
  if (at == std::string::npos) return {};
  const std::size_t end = dom.find("</tr>", at);
  const std::string row = dom.substr(at, end - at);
  std::vector<std::string> cells;
  const std::regex cell("<td>([^<]*)</td>");
  for (auto it = std::sregex_iterator(row.begin(), row.end(), cell); it != std::sregex_iterator(); ++it) {
    cells.push_back((*it)[1]);
  }
  return cells;
}

class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / "grasp_cli_tests" / ("ReportCli." + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "experiment.yaml") << kExperiment;
    const auto run = RunCli({"experiment", (dir_ / "experiment.yaml").string(), "--output", (dir_ / "run").string()});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    std::istringstream lines(ReadFile(dir_ / "run" / "trials.jsonl"));
    for (std::string line; std::getline(lines, line);) {
      const nlohmann::json j = nlohmann::json::parse(line);
      records_.emplace(j["trial"].get<std::uint64_t>(), j);
    }
    ASSERT_EQ(records_.size(), 8u);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path dir_;
  static std::map<std::uint64_t, nlohmann::json> records_;
};
fs::path ReportCli::dir_;
std::map<std::uint64_t, nlohmann::json> ReportCli::records_;

// One test for the page (each ctest process makes the run again): written, then opened in the browser twice.
TEST_F(ReportCli, APageWithTheRunsNumbersFiguresAndA3DViewThatTheBrowserDrawsWithoutErrors) {
  // Views: the first trial (the block, flat) and the first of the hex nut (trial 4: runs × planners in order).
  const auto report = RunCli({"report", (dir_ / "run").string(), "--output", (dir_ / "report").string(), "--view", "0,4"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const nlohmann::json summary = nlohmann::json::parse(report.out);
  EXPECT_EQ(summary["trials"], 8);
  EXPECT_EQ(summary["figures"], true);
  const std::string html = ReadFile(dir_ / "report" / "index.html");
  // Self-contained: nothing fetched from anywhere (no src= or href= to a file or the network).
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org")) << "only SVG's namespace URIs";
  // gnuplot's figures, inline and kept beside the page.
  for (const char* figure : {"graspability", "figure_9_7", "figure_9_8", "figure_9_4_thesis"}) {
    EXPECT_TRUE(fs::exists(dir_ / "report" / "figures" / (std::string(figure) + ".svg"))) << figure;
    EXPECT_NE(html.find(fmt::format("<figure id=\"{}\">\n<svg", figure)), std::string::npos) << figure;
  }
  // three.js inlined.
  EXPECT_NE(html.find("WebGLRenderer"), std::string::npos);

  const fs::path scratch = dir_ / "dom";
  fs::create_directories(scratch);
  const Browser b = Chromium("file://" + (dir_ / "report" / "index.html").string(), {"--dump-dom"}, scratch);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string& dom = b.out;
  // The page ran clean: its error log is empty, and Chromium saw no uncaught error.
  EXPECT_NE(dom.find("data-errors=\"\""), std::string::npos) << ConsoleLines(b.err);
  EXPECT_EQ(b.err.find("Uncaught"), std::string::npos) << ConsoleLines(b.err);
  // Both 3-D views drew.
  EXPECT_NE(dom.find("id=\"view-canvas-0\" data-drawn=\"1\""), std::string::npos);
  EXPECT_NE(dom.find("id=\"view-canvas-4\" data-drawn=\"1\""), std::string::npos);

  // Table 9-6: per run, the thesis's counts, then per planner trials, held and % — counted here from the records.
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> counts;  // (label, planner) → trials, held
  for (const auto& [index, r] : records_) {
    const std::string label = fmt::format("{} ({})", r["object"].get<std::string>(), r["surface"].get<std::string>());
    auto& [trials, held] = counts[{label, r["planner"].get<std::string>()}];
    ++trials;
    held += r["held"].get<bool>() ? 1 : 0;
  }
  const std::map<std::string, std::vector<std::string>> thesis = {{"block (flat)", {"127", "125", "98.43 %"}},
                                                                  {"hex_nut (playfield)", {"173", "169", "97.69 %"}}};
  for (const auto& [label, thesis_cells] : thesis) {
    const std::vector<std::string> cells = RowCells(dom, label);
    ASSERT_EQ(cells.size(), 1u + 3u + 2u * 4u) << label;
    EXPECT_EQ(std::vector<std::string>(cells.begin() + 1, cells.begin() + 4), thesis_cells) << label;
    for (int p = 0; p < 2; ++p) {
      const auto [trials, held] = counts.at({label, p == 0 ? "thesis" : "flat_face"});
      EXPECT_EQ(cells[4 + 4 * p], std::to_string(trials)) << label << " planner " << p;
      EXPECT_EQ(cells[5 + 4 * p], std::to_string(held)) << label << " planner " << p;
      EXPECT_EQ(cells[6 + 4 * p], fmt::format("{:.1f} %", 100.0 * held / trials)) << label << " planner " << p;
    }
  }
  // Table 9-7: the thesis planner's plan time from the records' timing_s (hull + plan), on the hex nut as in §9.5.
  double sum = 0.0;
  int n = 0;
  for (const auto& [index, r] : records_) {
    if (r["object"] != "hex_nut" || r["planner"] != "thesis") continue;
    sum += r["timing_s"]["hull"].get<double>() + r["timing_s"]["plan"].get<double>();
    ++n;
  }
  const std::vector<std::string> t97 = RowCells(dom, "ours: thesis");
  ASSERT_GE(t97.size(), 3u);
  EXPECT_EQ(t97[1], std::to_string(n));
  EXPECT_EQ(t97[2], fmt::format("{:.4f}", sum / n));
  // Table 9-4: as many poses as held block trials with a pose estimate.
  int poses = 0;
  for (const auto& [index, r] : records_) {
    poses += r["planner"] == "thesis" && r["pose_estimate"].is_object() && r["pose_estimate"]["status"] == "ok" ? 1 : 0;
  }
  EXPECT_NE(dom.find(fmt::format("Table 9-4: the block held after a grasp from the flat, thesis planner ({} poses)", poses)),
            std::string::npos);

  // The 3-D view alone (?only=view-0), as a screenshot.
  const fs::path shot_dir = dir_ / "shot";
  fs::create_directories(shot_dir);
  const fs::path png = shot_dir / "view.png";
  const Browser shot = Chromium("file://" + (dir_ / "report" / "index.html").string() + "?only=view-0",
                             {"--window-size=1200,700", "--screenshot=" + png.string()}, shot_dir);
  ASSERT_EQ(shot.exit_code, 0) << shot.err;
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << png;
  // The canvas: 520 px tall, below the body's margin, across the page's 1100 px column.
  const cv::Mat canvas = image(cv::Rect(100, 60, 1000, 460));
  int drawn = 0, blue = 0;
  for (int y = 0; y < canvas.rows; ++y) {
    for (int x = 0; x < canvas.cols; ++x) {
      const cv::Vec3b p = canvas.at<cv::Vec3b>(y, x);  // B, G, R
      drawn += (p[0] < 235 || p[1] < 235 || p[2] < 235) ? 1 : 0;
      blue += (p[0] > p[2] + 60 && p[0] > p[1] + 20) ? 1 : 0;
    }
  }
  const double area = static_cast<double>(canvas.rows) * canvas.cols;
  EXPECT_GT(drawn / area, 0.02) << "a blank view: " << png;
  EXPECT_GT(blue, 200) << "no cloud points (blue) in " << png;
}

TEST_F(ReportCli, BadInputIsOneLineAndWritesNothing) {
  const fs::path scratch = dir_ / "bad";
  fs::create_directories(scratch / "not_a_run");
  auto expect_refused = [&](const std::vector<std::string>& args, const std::string& needle, const fs::path& output) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << needle << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(output / "index.html")) << needle;
  };
  const std::string run = (dir_ / "run").string();
  expect_refused({"report", (scratch / "missing").string(), "--output", (scratch / "r1").string()}, "not a folder",
                 scratch / "r1");
  expect_refused({"report", (scratch / "not_a_run").string(), "--output", (scratch / "r2").string()},
                 "not a run folder", scratch / "r2");
  expect_refused({"report", run, "--output", (scratch / "r3").string(), "--view", "99"}, "no record of trial 99",
                 scratch / "r3");
  expect_refused({"report", run, "--output", (scratch / "r4").string(), "--view", "1,x"}, "expected trial indices",
                 scratch / "r4");
  expect_refused({"report", run, "--output", run}, "is the run folder", dir_ / "run");
  // An existing report is kept unless --overwrite; a folder of something else is never written into.
  fs::create_directories(scratch / "other");
  std::ofstream(scratch / "other" / "notes.txt") << "mine";
  expect_refused({"report", run, "--output", (scratch / "other").string(), "--view", "none"}, "not a report",
                 scratch / "other");
  EXPECT_EQ(ReadFile(scratch / "other" / "notes.txt"), "mine");
  const auto made = RunCli({"report", run, "--output", (scratch / "kept").string(), "--view", "none"});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const std::string before = ReadFile(scratch / "kept" / "index.html");
  const auto again = RunCli({"report", run, "--output", (scratch / "kept").string(), "--view", "none"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(ReadFile(scratch / "kept" / "index.html"), before);
  const auto replaced = RunCli({"report", run, "--output", (scratch / "kept").string(), "--view", "none", "--overwrite"});
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  // A damaged record in the middle of the log is named by its line.
  fs::create_directories(scratch / "damaged");
  fs::copy(dir_ / "run" / "experiment.yaml", scratch / "damaged" / "experiment.yaml");
  fs::copy(dir_ / "run" / "run.json", scratch / "damaged" / "run.json");
  std::string log = ReadFile(dir_ / "run" / "trials.jsonl");
  log[log.find('\n') + 1] = '#';  // the second record's first byte
  std::ofstream(scratch / "damaged" / "trials.jsonl") << log;
  expect_refused({"report", (scratch / "damaged").string(), "--output", (scratch / "r5").string()}, "trials.jsonl:2",
                 scratch / "r5");
}

TEST_F(ReportCli, AViewThatDoesNotReRunToItsRecordIsRefused) {
  // A record edited after the run (or made by another build): its 3-D view would show another trial.
  const fs::path scratch = dir_ / "edited";
  fs::create_directories(scratch);
  fs::copy(dir_ / "run" / "experiment.yaml", scratch / "experiment.yaml");
  fs::copy(dir_ / "run" / "run.json", scratch / "run.json");
  std::string log;
  for (const auto& [index, r] : records_) {
    nlohmann::json j = r;
    if (index == 1) j["cloud_points"] = j["cloud_points"].get<int>() + 1;
    log += j.dump() + "\n";
  }
  std::ofstream(scratch / "trials.jsonl") << log;
  const auto r = RunCli({"report", scratch.string(), "--output", (scratch / "report").string(), "--view", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("re-running trial 1 gave another record"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/cloud_points"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace grasp
