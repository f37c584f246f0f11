// grasp report — one self-contained HTML page of an experiment run
// (docs/experiments.md):
//
//   grasp report RUN_DIR --output REPORT_DIR [--view K,...|none] [--ycb-dir DIR] [--overwrite]
//
// The page holds the thesis's tables beside ours — Table 9-6 (graspability),
// the planners side by side, the failures per object, Tables 9-7/9-8 (times),
// Tables 9-4/9-5 (the held block's pose offsets) when the run estimated
// poses, the vision model's accuracy — figures like Figures 9-4/9-5, 9-7, 9-8
// drawn by gnuplot, and 3-D views (three.js) of the trials named by --view,
// each re-run by its seed and checked equal to its stored record first.
// REPORT_DIR/index.html is the page; REPORT_DIR/figures/ keeps each figure's
// SVG, gnuplot script and data.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>

#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
// Then the rest.
#include "cli_common.hpp"
#include "experiment_run.hpp"
#include "report_html.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/workcell/evaluation_experiments.hpp"
#include "grasp/workcell/trial_geometry.hpp"

namespace grasp::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ReportArgs {
  std::string run;
  std::string output;
  std::string views = "first";
  std::string ycb_dir;
  bool overwrite = false;
};

// ---- numbers ----

struct Summary {
  std::size_t n = 0;
  double mean = NAN, stddev = NAN, median = NAN, p95 = NAN;
};

Summary Summarize(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  const std::size_t mid = v.size() / 2;
  s.median = v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
  s.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1)];
  return s;
}

/// Wilson's 95 % interval of a proportion, in percent.
std::pair<double, double> Wilson95(int held, int trials) {
  if (trials <= 0) return {NAN, NAN};
  const double z = 1.959964, n = trials, p = held / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  return {100.0 * std::max(0.0, centre - half), 100.0 * std::min(1.0, centre + half)};
}

std::string Num(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : "–"; }
std::string Pct(int held, int trials) { return trials > 0 ? fmt::format("{:.1f} %", 100.0 * held / trials) : "–"; }

/// Histogram data for gnuplot's boxes: "centre count" lines, the bin width, and a note of the values left off the
/// axis. A few far outliers (a first trial's start-up, a machine under load) would squeeze the rest into one bin:
/// when the largest value is over 3× the 98th percentile's distance from the smallest, the axis ends there.
struct Histogram {
  std::string data;
  double width = 1.0;
  std::string clipped;  ///< "(2 beyond, up to 147 s)" or empty
};
Histogram HistogramData(std::vector<double> values, const char* unit, int bins = 24) {
  Histogram h;
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  if (values.empty()) {
    h.data = "0 0\n";
    return h;
  }
  std::sort(values.begin(), values.end());
  double lo = values.front(), hi = values.back();
  const double p98 = values[static_cast<std::size_t>(0.98 * static_cast<double>(values.size() - 1))];
  std::size_t beyond = 0;
  if (hi - lo > 3.0 * (p98 - lo) && p98 > lo) {
    const double top = lo + 1.2 * (p98 - lo);
    beyond = static_cast<std::size_t>(values.end() - std::upper_bound(values.begin(), values.end(), top));
    h.clipped = fmt::format(" ({} beyond, up to {:.3g} {})", beyond, hi, unit);
    hi = top;
  }
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    lo -= 0.5 * std::max(std::abs(lo) * 1e-3, 1e-9);
    hi += 0.5 * std::max(std::abs(hi) * 1e-3, 1e-9);
  }
  h.width = (hi - lo) / bins;
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (const double v : values) {
    if (v > hi) continue;
    counts[std::min<std::size_t>(static_cast<std::size_t>((v - lo) / h.width), bins - 1)]++;
  }
  for (int k = 0; k < bins; ++k) h.data += fmt::format("{:.9g} {}\n", lo + (k + 0.5) * h.width, counts[static_cast<std::size_t>(k)]);
  return h;
}

/// A label in a gnuplot data file (double quotes; a quote inside becomes an apostrophe).
std::string GnuplotDataLabel(std::string text) {
  std::replace(text.begin(), text.end(), '"', '\'');
  return "\"" + text + "\"";
}

/// A gnuplot string literal (single quotes; '' is a quote inside).
std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// ---- the thesis's numbers ----

/// Table 9-6: attempts, successes and the percentage as printed.
struct ThesisRow {
  const char* object;
  TableSurface surface;
  int attempts, successes;
  double printed_percent;
};
constexpr ThesisRow kTable9_6[] = {
    {"block", TableSurface::kFlatTable, 127, 125, 98.43}, {"block", TableSurface::kPlayfield, 137, 128, 80.30},
    {"t_block", TableSurface::kPlayfield, 152, 148, 97.37}, {"l_block", TableSurface::kPlayfield, 110, 106, 96.36},
    {"cube", TableSurface::kPlayfield, 204, 198, 97.06},    {"hex_nut", TableSurface::kPlayfield, 173, 169, 97.69},
};
const ThesisRow* ThesisRowOf(const std::string& object, TableSurface surface) {
  for (const ThesisRow& row : kTable9_6) {
    if (object == row.object && surface == row.surface) return &row;
  }
  return nullptr;
}

/// Table 9-8 (hex nut): the thesis's stages, mean and std [s], and which of our stages measures the same work.
struct ThesisStage {
  const char* variable;
  double mean, stddev;
  const char* ours;  ///< a key of timing_s, or "hull+plan"
};
constexpr ThesisStage kTable9_8[] = {
    {"imageTime + LaserScanTime (capture)", 37.67 + 117.94, 0.0, "capture"},
    {"modelTime + LaserModificationTime (model)", 1.37 + 0.18, 0.0, "cloud"},
    {"graspConvexTime (hull + plan)", 0.57, 0.349, "hull+plan"},
    {"graspPoseTime (pose image and pose)", 15.84, 0.510, "evaluate"},
};

// ---- the records ----

struct Group {
  std::size_t run = 0;
  std::string planner;
  int trials = 0, held = 0, no_grasp = 0, failed = 0;
  /// "no_grasp (grasp_angle)" → seeds.
  std::map<std::string, std::vector<std::uint64_t>> outcomes;
  std::map<std::string, std::vector<double>> times;  ///< timing_s key (and "hull+plan") → values [s]
  std::vector<double> volume_ratio, model_mean_mm, model_p95_mm, surface_mean_mm;
  int no_model = 0;
  std::vector<PoseOffset> offsets;
  std::vector<double> pose_translation_error_mm, pose_rotation_error_rad;
  int pose_failed = 0;
};

/// j[key], or null when j is not an object or has no such key (never the const operator[]'s undefined behaviour).
const json& Field(const json& j, const char* key) {
  static const json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

double Number(const json& j, const char* key) {
  const json& v = Field(j, key);
  return v.is_number() ? v.get<double>() : NAN;
}

Eigen::Isometry3d IsometryOf(const json& rows) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) X.matrix()(r, c) = rows.at(r).at(c).get<double>();
  }
  return X;
}

void AddRecord(Group& g, const json& record, const std::string& where) {
  ++g.trials;
  const bool held = record.value("held", false);
  const std::string status = record.value("status", "");
  const std::string reason = Field(record, "reason").is_string() ? Field(record, "reason").get<std::string>() : "";
  if (held) {
    ++g.held;
  } else {
    (status == "no_grasp" ? g.no_grasp : g.failed) += 1;
    g.outcomes[fmt::format("{} ({})", status == "no_grasp" ? "no_grasp" : "failed", reason)].push_back(
        record.value("seed", std::uint64_t{0}));
  }
  if (const json& timing = Field(record, "timing_s"); timing.is_object()) {
    for (const auto& [key, value] : timing.items()) {
      if (value.is_number()) g.times[key].push_back(value.get<double>());
    }
    const double hp = Number(timing, "hull") + Number(timing, "plan");
    if (std::isfinite(hp)) g.times["hull+plan"].push_back(hp);
  }
  if (const json& a = Field(record, "model_accuracy"); a.is_object()) {
    g.volume_ratio.push_back(Number(a, "volume_ratio"));
    g.model_mean_mm.push_back(1e3 * Number(Field(a, "model_to_surface_m"), "mean"));
    g.model_p95_mm.push_back(1e3 * Number(Field(a, "model_to_surface_m"), "p95"));
    g.surface_mean_mm.push_back(1e3 * Number(Field(a, "surface_to_model_m"), "mean"));
  }
  if (reason == "no_model") ++g.no_model;
  if (const json& p = Field(record, "pose_estimate"); p.is_object()) {
    if (p.value("status", "") == "ok" && Field(p, "X_GO").is_array()) {
      try {
        g.offsets.push_back(HeldBlockOffset(IsometryOf(Field(p, "X_GO")), GripperModel{}));
      } catch (const json::exception&) {
        throw FileError(fmt::format("{}: pose_estimate.X_GO is not a 4 x 4 matrix", where));
      }
      g.pose_translation_error_mm.push_back(1e3 * Number(p, "translation_error_m"));
      g.pose_rotation_error_rad.push_back(Number(p, "rotation_error_rad"));
    } else {
      ++g.pose_failed;
    }
  }
}

struct Report {
  RunFolder folder;
  /// By (run, planner), in the experiment's order.
  std::vector<Group> groups;
  std::size_t done = 0;
};

Report Aggregate(RunFolder folder) {
  Report report;
  report.folder = std::move(folder);
  const ExperimentSpec& spec = report.folder.spec;
  std::map<std::pair<std::size_t, std::string>, std::size_t> at;
  for (std::size_t r = 0; r < spec.runs.size(); ++r) {
    for (const TrialPlanner p : spec.planners) {
      at[{r, TrialPlannerName(p)}] = report.groups.size();
      Group group;
      group.run = r;
      group.planner = TrialPlannerName(p);
      report.groups.push_back(std::move(group));
    }
  }
  for (const auto& [index, text] : report.folder.records) {
    const std::string where = fmt::format("{} (trial {})", (report.folder.dir / kTrialsFile).string(), index);
    const json record = json::parse(text);  // RecordIndex parsed it already
    const ExperimentTrial& trial = report.folder.trials[index];
    try {
      AddRecord(report.groups[at.at({trial.run, TrialPlannerName(trial.planner)})], record, where);
    } catch (const json::exception& e) {
      throw FileError(fmt::format("{}: not a trial record of `grasp experiment` ({})", where, e.what()));
    }
  }
  report.done = report.folder.records.size();
  return report;
}

const ExperimentRun& RunOf(const Report& r, const Group& g) { return r.folder.spec.runs[g.run]; }

std::string RunLabel(const ExperimentRun& run) { return fmt::format("{} ({})", run.object, TableSurfaceName(run.surface)); }

std::vector<std::string> Planners(const Report& r) {
  std::vector<std::string> names;
  for (const TrialPlanner p : r.folder.spec.planners) names.emplace_back(TrialPlannerName(p));
  return names;
}

const Group* GroupOf(const Report& r, std::size_t run, const std::string& planner) {
  for (const Group& g : r.groups) {
    if (g.run == run && g.planner == planner) return &g;
  }
  return nullptr;
}

// ---- sections ----

struct Figures {
  std::string gnuplot;  ///< empty: not found
  fs::path folder;
  std::vector<std::string> missing;  ///< why figures are missing

  std::string Figure(const GnuplotFigure& figure, const std::string& caption) {
    if (gnuplot.empty()) return "";
    const std::string svg = RunGnuplot(gnuplot, folder, figure);
    return fmt::format("<figure id=\"{}\">\n{}\n<figcaption>{}</figcaption>\n</figure>\n", HtmlEscape(figure.name), svg,
                       caption);
  }
};

std::string GraspabilitySection(const Report& r, Figures& figures) {
  const std::vector<std::string> planners = Planners(r);
  std::vector<std::string> header = {"object (surface)", "the thesis: attempts", "successes", "%"};
  for (const std::string& p : planners) {
    header.push_back("ours, " + p + " planner: trials");
    header.push_back("held");
    header.push_back("%");
    header.push_back("95 % interval");
  }
  HtmlTable table("Table 9-6: graspability — the thesis's (§9.4.1) beside this run's", header);
  std::string data;
  int thesis_attempts = 0, thesis_successes = 0;
  std::map<std::string, std::pair<int, int>> totals;
  bool footnote = false;
  for (std::size_t run = 0; run < r.folder.spec.runs.size(); ++run) {
    const ExperimentRun& spec_run = r.folder.spec.runs[run];
    const ThesisRow* thesis = ThesisRowOf(spec_run.object, spec_run.surface);
    std::vector<std::string> cells = {RunLabel(spec_run)};
    std::string thesis_pct = "?";
    if (thesis != nullptr) {
      thesis_attempts += thesis->attempts;
      thesis_successes += thesis->successes;
      const double exact = 100.0 * thesis->successes / thesis->attempts;
      thesis_pct = fmt::format("{:.2f}", exact);
      std::string printed = fmt::format("{:.2f} %", thesis->printed_percent);
      if (std::abs(exact - thesis->printed_percent) > 0.01) {
        printed += " ¹";
        footnote = true;
      }
      cells.insert(cells.end(), {std::to_string(thesis->attempts), std::to_string(thesis->successes), printed});
    } else {
      cells.insert(cells.end(), {"–", "–", "–"});
    }
    std::string line = GnuplotDataLabel(RunLabel(spec_run)) + " " + thesis_pct;
    for (const std::string& p : planners) {
      const Group& g = *GroupOf(r, run, p);
      const auto [lo, hi] = Wilson95(g.held, g.trials);
      cells.insert(cells.end(), {std::to_string(g.trials), std::to_string(g.held), Pct(g.held, g.trials),
                                 g.trials > 0 ? fmt::format("{:.1f} – {:.1f} %", lo, hi) : "–"});
      totals[p].first += g.trials;
      totals[p].second += g.held;
      line += g.trials > 0 ? fmt::format(" {:.2f}", 100.0 * g.held / g.trials) : std::string(" ?");
    }
    table.Row(cells);
    data += line + "\n";
  }
  std::vector<std::string> total = {"all", thesis_attempts > 0 ? std::to_string(thesis_attempts) : "–",
                                    thesis_attempts > 0 ? std::to_string(thesis_successes) : "–",
                                    Pct(thesis_successes, thesis_attempts)};
  for (const std::string& p : planners) {
    const auto [trials, held] = totals[p];
    const auto [lo, hi] = Wilson95(held, trials);
    total.insert(total.end(), {std::to_string(trials), std::to_string(held), Pct(held, trials),
                               trials > 0 ? fmt::format("{:.1f} – {:.1f} %", lo, hi) : "–"});
  }
  table.Row(total, "total");
  std::string html = "<h2>Graspability (Table 9-6)</h2>\n";
  html += table.Html();
  html += "<p class=\"note\">Held: the object still between the jaws at the pose position (§8.5.3 step 8). The 95 % "
          "interval is Wilson's. The thesis's rows are its Table 9-6; a run of other objects has none.";
  if (footnote) {
    html += " ¹ As printed in the thesis; its own counts give another figure (e.g. 128 / 137 = 93.43 %, not "
            "80.30 %) — the counts are the thesis's data, the percentage a typing slip.";
  }
  html += "</p>\n";
  GnuplotFigure figure;
  figure.name = "graspability";
  figure.height_px = 380;
  figure.data = {{"graspability.dat", data}};
  figure.commands =
      "set datafile missing '?'\nset style data histograms\nset style histogram clustered gap 1\n"
      "set style fill solid 0.85 border -1\nset yrange [0:105]\nset ylabel 'held [%]'\nset grid ytics\n"
      "set xtics rotate by -20 noenhanced\nset key outside right top noenhanced\n"
      "plot 'graspability.dat' using 2:xtic(1) title 'thesis (Table 9-6)' lc rgb '#c8b27a'";
  const char* colours[] = {"#3060c0", "#d07020", "#30a050", "#a03090"};
  for (std::size_t k = 0; k < planners.size(); ++k) {
    figure.commands += fmt::format(", '' using {} title {} lc rgb '{}'", 3 + k, GnuplotString("ours, " + planners[k]),
                                   colours[k % 4]);
  }
  html += figures.Figure(figure, "Held per object and surface: the thesis's Table 9-6 (its counts' ratio) and this run, "
                                 "per planner.");
  return html;
}

std::string PlannersSection(const Report& r) {
  const std::vector<std::string> planners = Planners(r);
  std::vector<std::string> header = {"object (surface)"};
  for (const std::string& p : planners) {
    header.push_back(p + ": held");
    header.push_back("plan, median [ms]");
  }
  HtmlTable table("The planners side by side: the same trials, the same seeds", header);
  std::map<std::string, std::pair<int, int>> totals;
  std::map<std::string, std::vector<double>> all_plan;
  for (std::size_t run = 0; run < r.folder.spec.runs.size(); ++run) {
    std::vector<std::string> cells = {RunLabel(r.folder.spec.runs[run])};
    for (const std::string& p : planners) {
      const Group& g = *GroupOf(r, run, p);
      const auto it = g.times.find("plan");
      const std::vector<double> plan = it != g.times.end() ? it->second : std::vector<double>{};
      cells.push_back(fmt::format("{}/{} ({})", g.held, g.trials, Pct(g.held, g.trials)));
      cells.push_back(Num(1e3 * Summarize(plan).median, 2));
      totals[p].first += g.trials;
      totals[p].second += g.held;
      all_plan[p].insert(all_plan[p].end(), plan.begin(), plan.end());
    }
    table.Row(cells);
  }
  std::vector<std::string> total = {"all"};
  for (const std::string& p : planners) {
    total.push_back(fmt::format("{}/{} ({})", totals[p].second, totals[p].first, Pct(totals[p].second, totals[p].first)));
    total.push_back(Num(1e3 * Summarize(all_plan[p]).median, 2));
  }
  table.Row(total, "total");
  return "<h2>Planners side by side</h2>\n" + table.Html() +
         "<p class=\"note\">thesis: §6.4; antipodal: the contact-pair baseline; flat_face: Bone et al. 2008 as the "
         "thesis describes it (§2.2.1, docs/planner.md). Plan time: the planner alone (timing_s.plan, every attempt of "
         "a trial); the hull they all plan on is the same and is in the timing section's hull + plan.</p>\n";
}

std::string FailuresSection(const Report& r) {
  HtmlTable table("Why trials were not held", {"object (surface)", "planner", "trials", "held", "not held: outcome × count (seeds)"});
  int clean = 0;
  std::map<std::string, int> overall;
  for (const Group& g : r.groups) {
    if (g.trials == 0) continue;
    if (g.outcomes.empty()) {
      ++clean;
      continue;
    }
    std::string list;
    for (const auto& [outcome, seeds] : g.outcomes) {
      overall[outcome] += static_cast<int>(seeds.size());
      std::string seed_list;
      for (std::size_t k = 0; k < seeds.size() && k < 8; ++k) seed_list += (k ? ", " : "") + std::to_string(seeds[k]);
      if (seeds.size() > 8) seed_list += ", …";
      list += fmt::format("{}{} × {} (seed{} {})", list.empty() ? "" : "; ", outcome, seeds.size(),
                          seeds.size() > 1 ? "s" : "", seed_list);
    }
    table.Row({RunLabel(RunOf(r, g)), g.planner, std::to_string(g.trials), std::to_string(g.held), list});
  }
  std::string html = "<h2>Failures per object</h2>\n";
  html += table.empty() ? "<p>Every trial was held.</p>\n" : table.Html();
  if (!table.empty() && clean > 0) html += fmt::format("<p class=\"note\">The other {} object / planner rows held every trial.</p>\n", clean);
  if (!overall.empty()) {
    HtmlTable totals("All not-held trials by outcome", {"outcome", "trials"});
    for (const auto& [outcome, count] : overall) totals.Row({outcome, std::to_string(count)});
    html += totals.Html();
  }
  return html + "<p class=\"note\">no_grasp (X): the planner found no grasp, X the constraint that removed the most "
                "candidates (after any tumbles); failed (X): the grasp was executed and X is why it did not hold "
                "(docs/sim.md). Re-run one: its record's <code>rerun</code> command, or <code>grasp report --view "
                "K</code>.</p>\n";
}

/// The trials the timing tables and figures use: the hex nut's, as the thesis (§9.5), when the run has it; else all.
std::vector<const Group*> TimingGroups(const Report& r, std::string* label) {
  std::vector<const Group*> nut, all;
  for (const Group& g : r.groups) {
    if (g.trials == 0) continue;
    all.push_back(&g);
    if (RunOf(r, g).object == "hex_nut") nut.push_back(&g);
  }
  *label = nut.empty() ? "all trials" : "the hex nut's trials (as §9.5)";
  return nut.empty() ? all : nut;
}

/// The times of one stage over the groups' trials. Execute and evaluate count only the trials that did them (a
/// no_grasp trial executes nothing; only a held object with targets is evaluated): their 0 is "not done".
std::vector<double> Times(const std::vector<const Group*>& groups, const std::string& planner, const std::string& key) {
  const bool only_done = key == "execute" || key == "evaluate";
  std::vector<double> v;
  for (const Group* g : groups) {
    if (g->planner != planner) continue;
    const auto it = g->times.find(key);
    if (it == g->times.end()) continue;
    for (const double t : it->second) {
      if (!only_done || t > 0.0) v.push_back(t);
    }
  }
  return v;
}

std::string TimingSection(const Report& r, Figures& figures) {
  std::string label;
  const std::vector<const Group*> groups = TimingGroups(r, &label);
  const std::vector<std::string> planners = Planners(r);
  std::string html = "<h2>Times (Tables 9-7, 9-8)</h2>\n";
  HtmlTable t97(fmt::format("Table 9-7: grasp planning time (hull + plan), {}", label),
                {"planner", "trials", "mean [s]", "std [s]", "median [s]", "95th percentile [s]"});
  t97.Row({"thesis: graspFlatFaceTime ([16])", "173", "0.687", "0.092", "–", "–"}, "thesis");
  t97.Row({"thesis: graspConvexTime (§6.4)", "173", "0.574", "0.349", "–", "–"}, "thesis");
  GnuplotFigure f97;
  f97.name = "figure_9_7";
  f97.height_px = 200 * static_cast<int>(std::max<std::size_t>(planners.size(), 1)) + 40;
  f97.commands = fmt::format("set multiplot layout {},1\nset style fill solid 0.8 border -1\nset ylabel 'trials'\n"
                             "set yrange [0:*]\n",
                             planners.size());
  for (const std::string& p : planners) {
    const std::vector<double> v = Times(groups, p, "hull+plan");
    const Summary s = Summarize(v);
    t97.Row({"ours: " + p, std::to_string(s.n), Num(s.mean, 4), Num(s.stddev, 4), Num(s.median, 4), Num(s.p95, 4)});
    std::vector<double> ms;
    for (const double x : v) ms.push_back(1e3 * x);
    const Histogram h = HistogramData(ms, "ms");
    f97.data.emplace_back("plan_" + p + ".dat", h.data);
    f97.commands += fmt::format("set title {} noenhanced\nset xlabel 'hull + plan [ms]'\nset boxwidth {:.9g}\n"
                                "plot 'plan_{}.dat' using 1:2 with boxes lc rgb '#3060c0' notitle\n",
                                GnuplotString(p + " planner" + h.clipped), h.width, p);
  }
  f97.commands += "unset multiplot\n";
  html += t97.Html();

  const std::string main_planner = planners.front();
  HtmlTable t98(fmt::format("Table 9-8: the stages of a trial, {}, {} planner", label, main_planner),
                {"stage (thesis's variable)", "thesis mean [s]", "thesis std [s]", "ours: timing_s", "mean [s]", "std [s]",
                 "trials"});
  std::set<std::string> shown;
  for (const ThesisStage& stage : kTable9_8) {
    const Summary s = Summarize(Times(groups, main_planner, stage.ours));
    shown.insert(stage.ours);
    t98.Row({stage.variable, Num(stage.mean, 2), stage.stddev > 0 ? Num(stage.stddev, 3) : "–", stage.ours,
             Num(s.mean, 4), Num(s.stddev, 4), std::to_string(s.n)});
  }
  for (const char* key : {"drop", "execute", "total"}) {
    const Summary s = Summarize(Times(groups, main_planner, key));
    t98.Row({"(not in the thesis's table)", "–", "–", key, Num(s.mean, 4), Num(s.stddev, 4), std::to_string(s.n)});
  }
  html += t98.Html();
  html += "<p class=\"note\">The thesis timed a real robot: its capture (37.7 s of images, 117.9 s of laser scan) "
          "is the arm's motion; ours is rendering. Its capture and model rows add two of its variables (their "
          "standard deviations cannot be added). Every attempt of a trial counts (tumbles included). Execute and "
          "evaluate count the trials that did them: a no_grasp trial executes nothing, and only a held object with "
          "ring targets (the block) is evaluated — the hex nut has none, the thesis's graspPoseTime is the block's.</p>\n";
  html += figures.Figure(f97, fmt::format("Like Figure 9-7: the planning time of every trial, {}, per planner.", label));

  GnuplotFigure f98;
  f98.name = "figure_9_8";
  f98.height_px = 520;
  f98.commands = "set multiplot layout 2,3\nset style fill solid 0.8 border -1\nset xtics rotate by -35 font ',9'\n"
                 "set yrange [0:*]\n";
  for (const char* key : {"capture", "cloud", "hull+plan", "execute", "evaluate", "drop"}) {
    const Histogram h = HistogramData(Times(groups, main_planner, key), "s");
    const std::string file = fmt::format("stage_{}.dat", key == std::string("hull+plan") ? "hull_plan" : key);
    f98.data.emplace_back(file, h.data);
    f98.commands += fmt::format("set title {} noenhanced\nset xlabel '[s]'\nset boxwidth {:.9g}\n"
                                "plot '{}' using 1:2 with boxes lc rgb '#d07020' notitle\n",
                                GnuplotString(key + h.clipped), h.width, file);
  }
  f98.commands += "unset multiplot\n";
  html += figures.Figure(f98, fmt::format("Like Figure 9-8: the time of each stage, {}, {} planner.", label, main_planner));
  return html;
}

std::string RepeatabilitySection(const Report& r, Figures& figures) {
  std::string html = "<h2>Repeatability of the held block (Tables 9-4, 9-5)</h2>\n";
  bool any = false;
  for (const TableSurface surface : {TableSurface::kFlatTable, TableSurface::kPlayfield}) {
    for (const std::string& planner : Planners(r)) {
      std::vector<PoseOffset> offsets;
      std::vector<double> et, er;
      int failed = 0;
      for (const Group& g : r.groups) {
        if (g.planner != planner || RunOf(r, g).surface != surface) continue;
        offsets.insert(offsets.end(), g.offsets.begin(), g.offsets.end());
        et.insert(et.end(), g.pose_translation_error_mm.begin(), g.pose_translation_error_mm.end());
        er.insert(er.end(), g.pose_rotation_error_rad.begin(), g.pose_rotation_error_rad.end());
        failed += g.pose_failed;
      }
      if (offsets.empty()) continue;
      any = true;
      const std::string table_name = GraspOffsetTableName(surface);
      HtmlTable table(fmt::format("{}: the block held after a grasp from the {}, {} planner ({} poses)", table_name,
                                  TableSurfaceName(surface), planner, offsets.size()),
                      {"variable", "unit", "ours: mean", "std", "thesis: mean", "std"});
      for (const EvaluationRow& row : GraspOffsetRows(offsets, surface)) {
        table.Row({row.variable, row.unit, Num(row.mean, 3), Num(row.stddev, 3), Num(row.thesis_mean, 3),
                   Num(row.thesis_stddev, 3)});
      }
      html += table.Html();
      const Summary st = Summarize(et), sr = Summarize(er);
      html += fmt::format(
          "<p class=\"note\">The estimate (§7.2, POSIT on the ring targets) against the simulator's true pose: "
          "translation {} mm mean, {} mm p95; rotation {} rad mean, {} rad p95.{} The offset is p⁻¹·o, the estimated "
          "block centre frame in the perfect pose's (§7.3.1, the block put in the jaws by hand), §7.7's symmetry "
          "folded; frame-free, so its means differ from the thesis's camera-frame o·p⁻¹ and the standard deviations "
          "are what compares.</p>\n",
          Num(st.mean, 2), Num(st.p95, 2), Num(sr.mean, 4), Num(sr.p95, 4),
          failed > 0 ? fmt::format(" {} held trials gave no pose.", failed) : "");
      GnuplotFigure figure;
      figure.name = fmt::format("figure_{}_{}", surface == TableSurface::kFlatTable ? "9_4" : "9_5", planner);
      figure.height_px = 520;
      figure.commands = "set multiplot layout 2,3\nset style fill solid 0.8 border -1\nset xtics rotate by -35 font ',9'\n"
                        "set yrange [0:*]\n";
      const char* names[] = {"X translation [mm]", "Y translation [mm]", "Z translation [mm]",
                             "θx rotation [rad]", "θy rotation [rad]", "θz rotation [rad]"};
      for (int k = 0; k < 6; ++k) {
        std::vector<double> v;
        for (const PoseOffset& o : offsets) v.push_back(k < 3 ? 1e3 * o.translation_m[k] : o.angles_rad[k - 3]);
        const Histogram h = HistogramData(v, k < 3 ? "mm" : "rad", 20);
        const std::string file = fmt::format("{}_{}.dat", figure.name, k);
        figure.data.emplace_back(file, h.data);
        figure.commands += fmt::format("set title {} noenhanced\nset boxwidth {:.9g}\n"
                                       "plot '{}' using 1:2 with boxes lc rgb '#30a050' notitle\n",
                                       GnuplotString(names[k] + h.clipped), h.width, file);
      }
      figure.commands += "unset multiplot\n";
      html += figures.Figure(figure, fmt::format("Like Figure {}: the offsets of the held block, {}.",
                                                 surface == TableSurface::kFlatTable ? "9-4" : "9-5",
                                                 TableSurfaceName(surface)));
    }
  }
  if (!any) {
    html += "<p>No pose estimates in this run: repeatability needs held trials of the block with "
            "<code>evaluate_pose: true</code> (the ring targets are on the block only, §7.3.1).</p>\n";
  }
  return html;
}

std::string ModelSection(const Report& r) {
  if (r.folder.spec.model != TrialModel::kVision) return "";
  HtmlTable table("The vision model against the true surface (after the fact; never given to the planner)",
                  {"object (surface)", "planner", "models", "no model", "volume ratio", "model → surface mean [mm]",
                   "p95 [mm]", "surface → model mean [mm]"});
  for (const Group& g : r.groups) {
    if (g.trials == 0) continue;
    table.Row({RunLabel(RunOf(r, g)), g.planner, std::to_string(g.volume_ratio.size()), std::to_string(g.no_model),
               Num(Summarize(g.volume_ratio).mean, 3), Num(Summarize(g.model_mean_mm).mean, 2),
               Num(Summarize(g.model_p95_mm).mean, 2), Num(Summarize(g.surface_mean_mm).mean, 2)});
  }
  return "<h2>The model (ch. 5)</h2>\n" + table.Html() +
         "<p class=\"note\">Means over the trials' last models: the volume ratio of the model's hull to the true "
         "object's, and the distances between the model and the true surface (model_accuracy, docs/results.md).</p>\n";
}

// ---- 3-D views ----

std::string Floats(const Eigen::Matrix3Xd& points, const Eigen::Isometry3d& X, std::size_t stride) {
  std::string out;
  for (Eigen::Index i = 0; i < points.cols(); i += static_cast<Eigen::Index>(stride)) {
    const Eigen::Vector3d p = X * points.col(i).eval();
    out += fmt::format("{}{:.5f},{:.5f},{:.5f}", out.empty() ? "" : ",", p.x(), p.y(), p.z());
  }
  return "[" + out + "]";
}

std::string PolygonFloats(const std::vector<Eigen::Vector3d>& vertices) {
  std::string out;
  for (const Eigen::Vector3d& p : vertices) out += fmt::format("{}{:.5f},{:.5f},{:.5f}", out.empty() ? "" : ",", p.x(), p.y(), p.z());
  return "[" + out + "]";
}

/// The facet of `hull` in whose plane `p` lies (within 1 mm) with its normal most against `normal`; -1 if none.
int OppositeFacet(const ConvexHull& hull, const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
  int best = -1;
  double best_dot = 2.0;
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const HullFacet& facet = hull.facets[f];
    if (std::abs(facet.normal.dot(p) + facet.offset) > 1e-3) continue;
    const double d = facet.normal.dot(normal);
    if (d < best_dot) {
      best_dot = d;
      best = static_cast<int>(f);
    }
  }
  return best;
}

std::string ViewJson(std::uint64_t index, const TrialRecord& record, const TrialGeometry& geometry, const PreparedRun& run) {
  constexpr std::size_t kMaxPoints = 12000, kMaxTriangles = 40000;
  const Eigen::Matrix3Xd& points = geometry.cloud_W.points;
  const std::size_t stride = std::max<std::size_t>(1, (static_cast<std::size_t>(points.cols()) + kMaxPoints - 1) / kMaxPoints);
  Eigen::Vector3d centre = record.drop.X_WO.translation();
  double radius = 0.05;
  if (points.cols() > 0) {
    centre = points.rowwise().mean();
    radius = (points.colwise() - centre).colwise().norm().maxCoeff();
  }
  std::string facets;
  for (const HullFacet& f : geometry.hull.facets) facets += (facets.empty() ? "" : ",") + PolygonFloats(f.vertices);
  json view = json::object();
  std::string object_vertices = "[]", object_triangles = "[]";
  const TriangleMesh& mesh = run.object.visual_mesh_O;
  if (!mesh.empty() && mesh.num_triangles() <= kMaxTriangles) {
    object_vertices = Floats(mesh.vertices, record.drop.X_WO, 1);
    std::string t;
    for (const auto& tri : mesh.triangles) t += fmt::format("{}{},{},{}", t.empty() ? "" : ",", tri[0], tri[1], tri[2]);
    object_triangles = "[" + t + "]";
  }
  int grasp_facet = -1, opposite_facet = -1;
  std::string contacts = "[]", gripper = "null";
  if (record.grasp) {
    const GraspCandidate& c = record.grasp->candidate;
    grasp_facet = c.facet;
    if (grasp_facet >= 0 && static_cast<std::size_t>(grasp_facet) < geometry.hull.facets.size()) {
      opposite_facet = OppositeFacet(geometry.hull, c.p_opposite, geometry.hull.facets[static_cast<std::size_t>(grasp_facet)].normal);
    }
    contacts = fmt::format("[[{:.5f},{:.5f},{:.5f}],[{:.5f},{:.5f},{:.5f}]]", c.p_facet.x(), c.p_facet.y(), c.p_facet.z(),
                           c.p_opposite.x(), c.p_opposite.y(), c.p_opposite.z());
    Eigen::Isometry3d X_approach = record.grasp->pose.X_WG;
    X_approach.translation() = record.grasp->pose.approach_point;
    const GripperModel& g = run.scene.cell.gripper;
    gripper = json{{"X_WG", ToJson(record.grasp->pose.X_WG)},
                   {"X_W_approach", ToJson(X_approach)},
                   {"width", std::min(c.width_m, g.max_opening_m)},
                   {"max_opening", g.max_opening_m},
                   {"jaw_thickness", g.jaw_thickness_m},
                   {"jaw_width", g.jaw_width_m},
                   {"jaw_depth", g.jaw_depth_m},
                   {"housing_height", g.housing_height_m}}
                  .dump();
  }
  return fmt::format(
      "{{\"trial\":{},\"centre\":[{:.5f},{:.5f},{:.5f}],\"radius\":{:.5f},\"points\":{},\"facets\":[{}],"
      "\"grasp_facet\":{},\"opposite_facet\":{},\"contacts\":{},\"gripper\":{},\"object_vertices\":{},"
      "\"object_triangles\":{}}}",
      index, centre.x(), centre.y(), centre.z(), radius, Floats(points, Eigen::Isometry3d::Identity(), stride), facets,
      grasp_facet, opposite_facet, contacts, gripper, object_vertices, object_triangles);
}

/// The first path at which two records differ (JSON pointer), or empty.
std::string FirstDifference(json a, json b) {
  a.erase("timing_s");
  b.erase("timing_s");
  const json patch = json::diff(a, b);
  return patch.empty() ? "" : patch[0].value("path", "/");
}

std::vector<std::uint64_t> ParseViews(const std::string& text, const Report& r) {
  std::vector<std::uint64_t> views;
  if (text == "none") return views;
  if (text == "first") {
    if (!r.folder.records.empty()) views.push_back(r.folder.records.begin()->first);
    return views;
  }
  std::stringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 18) {
      throw InvalidArgumentError(fmt::format("--view '{}': expected trial indices K,K,… (0-based, as the records' "
                                             "\"trial\"), first or none",
                                             text));
    }
    const std::uint64_t k = std::stoull(item);
    if (!r.folder.records.contains(k)) {
      throw InvalidArgumentError(fmt::format("--view {}: the run has no record of trial {} ({} of {} trials done)", k, k,
                                             r.folder.records.size(), r.folder.trials.size()));
    }
    if (std::find(views.begin(), views.end(), k) == views.end()) views.push_back(k);
  }
  if (views.size() > 16) throw InvalidArgumentError(fmt::format("--view: {} trials; at most 16 views in one page", views.size()));
  return views;
}

std::string ViewsSection(const Report& r, const std::vector<std::uint64_t>& views, const std::string& ycb_dir,
                         std::string* views_json) {
  if (views.empty()) return "";
  ExperimentSpec spec = r.folder.spec;
  if (!ycb_dir.empty()) spec.ycb_dir = ycb_dir;
  std::string html = "<h2>Trials in 3-D</h2>\n<p class=\"note\">Each trial re-run by its seed (and checked equal to its "
                     "record): blue, the cloud the planner planned on; grey, its merged hull (§6.2); orange, the "
                     "grasp's facet; green, the facet opposite; red, the contacts; dark lines, the true object; pale "
                     "blue, the gripper at the approach point (open) and at the grasp (closed to the planned width). "
                     "Drag to turn, scroll to zoom.</p>\n";
  std::string all;
  for (const std::uint64_t index : views) {
    const ExperimentTrial& trial = r.folder.trials[index];
    const json stored = json::parse(r.folder.records.at(index));
    std::cerr << fmt::format("grasp report: re-running trial {} (seed {}, {}) for its 3-D view\n", index, trial.seed,
                             RunLabel(spec.runs[trial.run]));
    const std::unique_ptr<PreparedRun> run = PrepareExperimentRun(spec, trial.run);
    TrialGeometry geometry;
    TrialRecord record = RunTrial(*run->world, run->object, trial.seed, run->options.at(trial.planner), geometry);
    record.surface = run->scene.cell.table.surface;
    const std::string diff = FirstDifference(ExperimentRecordJson(r.folder.spec, trial, record), stored);
    if (!diff.empty()) {
      throw FileError(fmt::format("--view {}: re-running trial {} gave another record than {} holds (first difference at "
                                  "{}): a run of another libgrasp build, or its objects changed",
                                  index, index, (r.folder.dir / kTrialsFile).string(), diff));
    }
    all += (all.empty() ? "" : ",") + ViewJson(index, record, geometry, *run);
    std::string outcome = record.held ? "held" : record.status == TrialStatus::kNoGrasp ? "no grasp (" + record.reason + ")"
                                                                                      : "not held (" + record.reason + ")";
    std::string grasp;
    if (record.grasp) {
      grasp = fmt::format(", jaws {:.1f} mm apart, grip_val {:.3f}, approach tilted {:.1f}°",
                          1e3 * record.grasp->candidate.width_m, record.grasp->candidate.grip_val,
                          record.grasp->pose.theta_y * 180.0 / std::numbers::pi);
    }
    html += fmt::format(
        "<div class=\"view\" id=\"view-{0}\"><div class=\"canvas\" id=\"view-canvas-{0}\"></div>"
        "<div class=\"caption\">Trial {0}: {1}, seed {2}, {3} planner — {4}{5}; {6} cloud points, {7} hull facets. "
        "<code>{8}</code></div></div>\n",
        index, HtmlEscape(RunLabel(spec.runs[trial.run])), trial.seed, TrialPlannerName(trial.planner), HtmlEscape(outcome),
        grasp, geometry.cloud_W.size(), geometry.hull.facets.size(), HtmlEscape(stored.value("rerun", "")));
  }
  *views_json = "[" + all + "]";
  return html;
}

// ---- the command ----

/// Refuses an output that would lose something: the run folder itself, a folder of other files, a report without
/// --overwrite. Writes nothing.
void CheckOutput(const fs::path& out, const fs::path& run, bool overwrite) {
  std::error_code ec;
  if (SameFile(out, run)) throw InvalidArgumentError(fmt::format("--output {} is the run folder", out.string()));
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) throw FileError(fmt::format("--output {}: exists and is not a folder", out.string()));
    if (!fs::is_empty(out, ec)) {
      if (!fs::exists(out / "index.html", ec)) {
        throw FileError(fmt::format("--output {}: a folder that is not a report (no index.html); give a new folder",
                                    out.string()));
      }
      if (!overwrite) {
        throw FileError(fmt::format("--output {}: holds a report; give a new folder, or --overwrite to replace it",
                                    out.string()));
      }
    }
  } else {
    const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    if (!fs::is_directory(parent, ec)) {
      throw FileError(fmt::format("--output {}: its folder {} does not exist", out.string(), parent.string()));
    }
  }
}

int RunReport(const ReportArgs& args) {
  const fs::path run_dir(args.run), out(args.output);
  Report report = Aggregate(ReadRunFolder(run_dir));
  const std::vector<std::uint64_t> views = ParseViews(args.views, report);
  CheckOutput(out, run_dir, args.overwrite);
  std::optional<ThreeJs> three;
  if (!views.empty()) three = LoadThreeJs();
  // The re-runs before anything is written: a view that does not re-run to its record leaves nothing behind.
  ReportPage page;
  const std::string views_html = ViewsSection(report, views, args.ycb_dir, &page.views_json);
  std::error_code ec;
  if (args.overwrite) fs::remove_all(out / "figures", ec);  // the old report's figures, not stale files beside new ones
  fs::create_directories(out / "figures", ec);
  if (ec) throw FileError(fmt::format("--output {}: cannot create the folder: {}", out.string(), ec.message()));

  Figures figures;
  figures.gnuplot = FindGnuplot();
  figures.folder = fs::absolute(out / "figures");
  if (figures.gnuplot.empty()) std::cerr << "grasp report: gnuplot not found (Debian: gnuplot-nox); the page has no figures\n";

  const ExperimentSpec& spec = report.folder.spec;
  page.title = fmt::format("libgrasp experiment “{}”", spec.name);
  std::string planners;
  for (const std::string& p : Planners(report)) planners += (planners.empty() ? "" : ", ") + p;
  page.lead_html = fmt::format(
      "<p>{} of {} trials ({}), {} model, planners {}, tumbling ≤ {}, seeds from {}; run folder <code>{}</code>{}.</p>\n",
      report.done, report.folder.trials.size(), report.folder.shard == "1/1" ? "the whole experiment" : "shard " + report.folder.shard,
      TrialModelName(spec.model), HtmlEscape(planners), spec.max_tumbles, spec.seed_base, HtmlEscape(run_dir.string()),
      report.folder.torn_bytes > 0 ? fmt::format(" (a torn last record of {} bytes left out)", report.folder.torn_bytes) : "");
  if (report.done < report.folder.trials.size()) {
    page.lead_html += "<p class=\"note\">The run is not complete: the tables count the trials done.</p>\n";
  }
  if (spec.model == TrialModel::kOracle) {
    page.lead_html += "<p class=\"note\">Oracle model: the planner was given the object's true surface, not a model "
                      "made from the cameras and the laser (ch. 5) as in the thesis.</p>\n";
  }
  page.sections.emplace_back("graspability", GraspabilitySection(report, figures));
  if (spec.planners.size() > 1) page.sections.emplace_back("planners", PlannersSection(report));
  page.sections.emplace_back("failures", FailuresSection(report));
  page.sections.emplace_back("timing", TimingSection(report, figures));
  page.sections.emplace_back("repeatability", RepeatabilitySection(report, figures));
  if (std::string model = ModelSection(report); !model.empty()) page.sections.emplace_back("model", model);
  if (!views_html.empty()) page.sections.emplace_back("views", views_html);
  page.sections.emplace_back(
      "reproduce",
      fmt::format("<h2>Reproduce</h2>\n<p>This page: <code>grasp report {} --output {}</code>. The run: "
                  "<code>grasp experiment {}/{} --output NEW_DIR</code> (the same records, timings aside); one trial "
                  "alone: its record's <code>rerun</code> command.</p>\n",
                  HtmlEscape(run_dir.string()), HtmlEscape(out.string()), HtmlEscape(run_dir.string()), kSpecFile));
  WriteFileAtomically(out / "index.html", ReportPageHtml(page, three), "report");
  std::cout << json{{"report", (out / "index.html").string()},
                    {"trials", report.done},
                    {"views", views},
                    {"figures", !figures.gnuplot.empty()}}
                   .dump()
            << '\n';
  return kExitOk;
}

}  // namespace

Command ReportCommand() {
  return {"report",
          "one self-contained HTML page of an experiment run: the thesis's tables beside ours, figures, 3-D views "
          "(docs/experiments.md)",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<ReportArgs>();
            sub.add_option("run", args->run, "the run folder of `grasp experiment` (or of its merge)")->required();
            sub.add_option("--output", args->output, "the report folder: index.html and figures/ (must be new, or a "
                                                     "report with --overwrite)")
                ->required();
            sub.add_option("--view", args->views,
                           "trials to show in 3-D, re-run by seed: K,K,… (0-based trial indices), first or none")
                ->capture_default_str();
            sub.add_option("--ycb-dir", args->ycb_dir,
                           "where the ycb:NAME objects are, for re-running views (default: the experiment's ycb_dir)");
            sub.add_flag("--overwrite", args->overwrite, "replace the report already in --output");
            return [args] { return RunReport(*args); };
          }};
}

}  // namespace grasp::cli
