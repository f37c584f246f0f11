#include "grasp/workcell/experiment.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp {
namespace {

constexpr int kMaxTrialsPerRun = 1'000'000;
constexpr std::uint64_t kMaxTrials = 10'000'000;
constexpr const char* kFormat = "grasp-experiment 1";

bool IsMeshFile(const std::string& object) {
  for (const char* ext : {".obj", ".stl", ".ply", ".OBJ", ".STL", ".PLY"}) {
    if (object.size() > 4 && object.ends_with(ext)) return true;
  }
  return false;
}

std::string Shown(const YAML::Node& node) {
  if (!node.IsScalar()) return node.IsSequence() ? "a list" : node.IsMap() ? "a mapping" : "nothing";
  std::string text = node.Scalar();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return "'" + text + "'";
}

/// The keys of a mapping, each once; `where` prefixes errors ("source: runs[1]").
std::map<std::string, YAML::Node> Keys(const YAML::Node& map, const std::string& where) {
  if (!map.IsMap()) throw InvalidArgumentError(fmt::format("{}: expected a mapping of keys to values, got {}", where, Shown(map)));
  std::map<std::string, YAML::Node> keys;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) throw InvalidArgumentError(fmt::format("{}: a key that is not text", where));
    const std::string key = entry.first.Scalar();
    if (!keys.emplace(key, entry.second).second) {
      throw InvalidArgumentError(fmt::format("{}.{}: the key appears twice; which value is meant?", where, key));
    }
  }
  return keys;
}

template <typename T>
T Scalar(const YAML::Node& node, const std::string& where, const char* expected) {
  if (!node.IsScalar()) throw InvalidArgumentError(fmt::format("{} = {}: expected {}", where, Shown(node), expected));
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected {}", where, Shown(node), expected));
  }
}

double Number(const YAML::Node& node, const std::string& where, double min, double max, const char* unit) {
  const std::string expected = fmt::format("a number in [{}, {}]{}{}", min, max, *unit ? " " : "", unit);
  const auto value = Scalar<double>(node, where, expected.c_str());
  if (!std::isfinite(value) || value < min || value > max) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected {}", where, Shown(node), expected));
  }
  return value;
}

int Integer(const YAML::Node& node, const std::string& where, int min, int max) {
  const std::string expected = fmt::format("a whole number in [{}, {}]", min, max);
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (!node.IsScalar() || text.empty() || ec != std::errc() || end != text.data() + text.size() || value < min ||
      value > max) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected {}", where, Shown(node), expected));
  }
  return value;
}

std::uint64_t Seed(const YAML::Node& node, const std::string& where) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (!node.IsScalar() || text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected a whole number in [0, 2^64 - 1]", where, Shown(node)));
  }
  return value;
}

template <typename Enum>
Enum Choice(const YAML::Node& node, const std::string& where, const std::function<Enum(const std::string&)>& from_name) {
  const auto text = Scalar<std::string>(node, where, "a name");
  try {
    return from_name(text);
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}: {}", where, e.what()));
  }
}

}  // namespace

ExperimentSpec ThesisGraspabilityExperiment() {
  ExperimentSpec spec;
  spec.name = "table_9_6";
  spec.runs = {{"block", TableSurface::kFlatTable, 127},   {"block", TableSurface::kPlayfield, 137},
               {"t_block", TableSurface::kPlayfield, 152}, {"l_block", TableSurface::kPlayfield, 110},
               {"cube", TableSurface::kPlayfield, 204},    {"hex_nut", TableSurface::kPlayfield, 173}};
  return spec;
}

void ValidateExperiment(const ExperimentSpec& spec) {
  if (spec.name.empty() || spec.name.find_first_of("\n\r") != std::string::npos) {
    throw InvalidArgumentError("name: expected one line of text");
  }
  if (spec.planners.empty()) throw InvalidArgumentError("planners: expected at least one planner (thesis, antipodal, flat_face, contact)");
  std::set<TrialPlanner> planners(spec.planners.begin(), spec.planners.end());
  if (planners.size() != spec.planners.size()) throw InvalidArgumentError("planners: a planner is listed twice");
  auto range = [](const char* field, double value, double min, double max, const char* unit) {
    if (!std::isfinite(value) || value < min || value > max) {
      throw InvalidArgumentError(fmt::format("{} = {}: expected a number in [{}, {}] {}", field, value, min, max, unit));
    }
  };
  range("max_tumbles", spec.max_tumbles, 0, 1000, "");
  range("gripper_max_opening_m", spec.gripper_max_opening_m, 0.0, 0.3, "m");
  range("position_stddev_m", spec.position_stddev_m, 0.0, 0.05, "m");
  range("rotation_stddev_rad", spec.rotation_stddev_rad, 0.0, 0.5, "rad");
  range("pixel_noise_stddev", spec.pixel_noise_stddev, 0.0, 50.0, "grey levels");
  if (spec.runs.empty()) throw InvalidArgumentError("runs: expected at least one run (object, surface, trials)");
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < spec.runs.size(); ++i) {
    const ExperimentRun& run = spec.runs[i];
    const std::string where = fmt::format("runs[{}]", i);
    if (run.object.empty()) throw InvalidArgumentError(where + ".object: expected an object name or mesh file");
    if (run.trials < 1 || run.trials > kMaxTrialsPerRun) {
      throw InvalidArgumentError(fmt::format("{}.trials = {}: expected a whole number in [1, {}]", where, run.trials, kMaxTrialsPerRun));
    }
    if (IsMeshFile(run.object) != (run.mass_kg > 0.0)) {
      throw InvalidArgumentError(fmt::format("{}.mass_kg = {}: {}", where, run.mass_kg,
                                             IsMeshFile(run.object) ? "a mesh file needs its mass (in (0, 100] kg)"
                                                                    : "only a mesh file takes a mass"));
    }
    range((where + ".mass_kg").c_str(), run.mass_kg, 0.0, 100.0, "kg");
    total += static_cast<std::uint64_t>(run.trials) * spec.planners.size();
  }
  if (total > kMaxTrials) {
    throw InvalidArgumentError(fmt::format("runs: {} trials in all; at most {} (split the experiment)", total, kMaxTrials));
  }
  if (spec.seed_base > std::numeric_limits<std::uint64_t>::max() - kMaxTrialsPerRun) {
    throw InvalidArgumentError(fmt::format("seed_base = {}: expected at most 2^64 - 1 - {}", spec.seed_base, kMaxTrialsPerRun));
  }
}

ExperimentSpec ExperimentFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(fmt::format("{}: not YAML: {}", source, e.msg));
  }
  ExperimentSpec spec;
  spec.planners.clear();
  bool planners_given = false;
  for (const auto& [key, node] : Keys(root, source)) {
    const std::string where = fmt::format("{}: {}", source, key);
    if (key == "format") {
      if (Scalar<std::string>(node, where, "text") != kFormat) {
        throw InvalidArgumentError(fmt::format("{} = {}: expected '{}'", where, Shown(node), kFormat));
      }
    } else if (key == "name") {
      spec.name = Scalar<std::string>(node, where, "one line of text");
    } else if (key == "model") {
      spec.model = Choice<TrialModel>(node, where, TrialModelFromName);
    } else if (key == "planners") {
      planners_given = true;
      if (!node.IsSequence()) throw InvalidArgumentError(fmt::format("{} = {}: expected a list, e.g. [thesis, antipodal]", where, Shown(node)));
      for (std::size_t i = 0; i < node.size(); ++i) {
        spec.planners.push_back(Choice<TrialPlanner>(node[i], fmt::format("{}[{}]", where, i), TrialPlannerFromName));
      }
    } else if (key == "max_tumbles") {
      spec.max_tumbles = Integer(node, where, 0, 1000);
    } else if (key == "seed_base") {
      spec.seed_base = Seed(node, where);
    } else if (key == "gripper_max_opening_m") {
      spec.gripper_max_opening_m = Number(node, where, 0.0, 0.3, "m");
    } else if (key == "repeatability") {
      spec.repeatability = Scalar<bool>(node, where, "true or false");
    } else if (key == "position_stddev_m") {
      spec.position_stddev_m = Number(node, where, 0.0, 0.05, "m");
    } else if (key == "rotation_stddev_rad") {
      spec.rotation_stddev_rad = Number(node, where, 0.0, 0.5, "rad");
    } else if (key == "pixel_noise_stddev") {
      spec.pixel_noise_stddev = Number(node, where, 0.0, 50.0, "grey levels");
    } else if (key == "evaluate_pose") {
      spec.evaluate_pose = Scalar<bool>(node, where, "true or false");
    } else if (key == "ycb_dir") {
      spec.ycb_dir = Scalar<std::string>(node, where, "a folder");
    } else if (key == "runs") {
      if (!node.IsSequence()) throw InvalidArgumentError(fmt::format("{} = {}: expected a list of runs", where, Shown(node)));
      for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string at = fmt::format("{}: runs[{}]", source, i);
        ExperimentRun run;
        bool has_object = false, has_trials = false;
        for (const auto& [field, value] : Keys(node[i], at)) {
          const std::string w = at + "." + field;
          if (field == "object") {
            run.object = Scalar<std::string>(value, w, "an object name or mesh file");
            has_object = true;
          } else if (field == "surface") {
            run.surface = Choice<TableSurface>(value, w, TableSurfaceFromName);
          } else if (field == "trials") {
            run.trials = Integer(value, w, 1, kMaxTrialsPerRun);
            has_trials = true;
          } else if (field == "mass_kg") {
            run.mass_kg = Number(value, w, 0.0, 100.0, "kg");
          } else {
            throw InvalidArgumentError(fmt::format("{}: unknown key (expected object, surface, trials, mass_kg)", w));
          }
        }
        if (!has_object || !has_trials) {
          throw InvalidArgumentError(fmt::format("{}: expected the keys object and trials", at));
        }
        spec.runs.push_back(std::move(run));
      }
    } else {
      throw InvalidArgumentError(fmt::format(
          "{}: unknown key (expected format, name, model, planners, max_tumbles, seed_base, gripper_max_opening_m, "
          "repeatability, position_stddev_m, rotation_stddev_rad, pixel_noise_stddev, evaluate_pose, ycb_dir, runs)",
          where));
    }
  }
  if (!planners_given) spec.planners = ExperimentSpec{}.planners;
  try {
    ValidateExperiment(spec);
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}: {}", source, e.what()));
  }
  return spec;
}

ExperimentSpec LoadExperiment(const std::filesystem::path& path) {
  FileReadLimits limits;
  limits.max_bytes = kMaxTextFileBytes;
  limits.text = true;
  return ExperimentFromYaml(ReadFileBytes(path, "experiment", limits), path.string());
}

std::string ExperimentYaml(const ExperimentSpec& spec, bool comments) {
  ValidateExperiment(spec);
  std::string out;
  auto line = [&](const std::string& comment, const std::string& text) {
    if (comments && !comment.empty()) out += "# " + comment + "\n";
    out += text + "\n";
  };
  auto quoted = [](const std::string& text) {
    YAML::Emitter e;
    e << YAML::DoubleQuoted << text;
    return std::string(e.c_str());
  };
  auto number = [](double v) { return fmt::format("{}", v); };  // shortest text that reads back exactly
  if (comments) out += "# A libgrasp experiment (docs/experiments.md): `grasp experiment FILE --output RUN_DIR`.\n";
  line("", fmt::format("format: {}", kFormat));
  line("names the run in records and reports", "name: " + quoted(spec.name));
  line("vision (capture + ch. 5 model) | oracle (the true surface)", fmt::format("model: {}", TrialModelName(spec.model)));
  std::string planners;
  for (const TrialPlanner p : spec.planners) planners += std::string(planners.empty() ? "" : ", ") + TrialPlannerName(p);
  line("thesis (§6.4), antipodal, flat_face (baselines), contact (thesis, then cloud contacts): each runs every trial, same seeds", "planners: [" + planners + "]");
  line("§6.4.6 tumbling: re-drops after a pose without a grasp", fmt::format("max_tumbles: {}", spec.max_tumbles));
  line("trial k (0-based) of every run and planner has seed seed_base + k", fmt::format("seed_base: {}", spec.seed_base));
  line("widest jaw opening [m]; 0: the cell's (0.070, §10.2)", "gripper_max_opening_m: " + number(spec.gripper_max_opening_m));
  line("the robot's per-move error on the grasp and the camera (Tables 9-2, 9-3)",
       fmt::format("repeatability: {}", spec.repeatability ? "true" : "false"));
  line("its position error per axis, 1 sigma [m]", "position_stddev_m: " + number(spec.position_stddev_m));
  line("its rotation error per axis at the grasp, 1 sigma [rad]", "rotation_stddev_rad: " + number(spec.rotation_stddev_rad));
  line("the simulated cameras' pixel noise, 1 sigma [grey levels]", "pixel_noise_stddev: " + number(spec.pixel_noise_stddev));
  line("§7.2 pose of a held block (ring targets)", fmt::format("evaluate_pose: {}", spec.evaluate_pose ? "true" : "false"));
  line("folder of the ycb:NAME objects", "ycb_dir: " + quoted(spec.ycb_dir));
  line("object (thesis name, ycb:NAME or a mesh file with mass_kg), surface (flat | playfield), trials", "runs:");
  for (const ExperimentRun& run : spec.runs) {
    out += fmt::format("  - {{object: {}, surface: {}, trials: {}{}}}\n", quoted(run.object), TableSurfaceName(run.surface),
                       run.trials, run.mass_kg > 0.0 ? ", mass_kg: " + number(run.mass_kg) : "");
  }
  return out;
}

std::vector<ExperimentTrial> ExperimentTrials(const ExperimentSpec& spec) {
  ValidateExperiment(spec);
  std::vector<ExperimentTrial> trials;
  std::uint64_t index = 0;
  for (std::size_t r = 0; r < spec.runs.size(); ++r) {
    for (const TrialPlanner planner : spec.planners) {
      for (int k = 0; k < spec.runs[r].trials; ++k) {
        trials.push_back({index++, r, planner, spec.seed_base + static_cast<std::uint64_t>(k)});
      }
    }
  }
  return trials;
}

ExperimentShard ParseExperimentShard(const std::string& text) {
  const auto slash = text.find('/');
  ExperimentShard shard;
  auto part = [&](std::string_view s, int& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
  };
  if (slash == std::string::npos || !part(std::string_view(text).substr(0, slash), shard.k) ||
      !part(std::string_view(text).substr(slash + 1), shard.n) || shard.n < 1 || shard.n > 10000 || shard.k < 1 ||
      shard.k > shard.n) {
    throw InvalidArgumentError(fmt::format("--shard '{}': expected K/N with 1 <= K <= N <= 10000, e.g. 2/4",
                                           text.size() > 40 ? text.substr(0, 37) + "..." : text));
  }
  return shard;
}

}  // namespace grasp
