// grasp sim drop|tilts|cloud|grasp|trial|repeatability — the simulated workcell (docs/sim.md)
// from the command line: seeded drops onto the playfield or the flat table and
// the distribution of their resting tilts, the oracle cloud of the settled
// object, execution of a `grasp plan` grasp, and oracle-model trials of the
// §8.5.3 procedure as JSONL (docs/results.md).
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>

#include "grasp/planner/grasp_planner.hpp"
#include "grasp/planner/planner_options.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
// Then the rest.
#include "cli_common.hpp"
#include "grasp_json.hpp"
#include "trial_records.hpp"
#include "sim_args.hpp"
#include "grasp/core/cloud_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/workcell/oracle_cloud.hpp"
#include "grasp/workcell/evaluation_experiments.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp::cli {
namespace {

// ---- grasp sim drop ----

struct DropArgs {
  ObjectArgs object;
  std::uint64_t seed = 0;
};

int RunDrop(const DropArgs& args) {
  const SimObject object = ResolveObject(args.object);
  PhysicsWorld world(object, MakeScene(args.object));
  Rng rng(args.seed);
  nlohmann::json out = DropJson(world.Drop(rng));
  out["object"] = object.name;
  out["object_notes"] = object.notes;  // e.g. an inside-out mesh file that was turned outward
  out["seed"] = args.seed;
  out["surface"] = args.object.surface;
  WriteOutput("", out.dump(2) + "\n");
  return kExitOk;
}

// ---- playfield layout overrides (sim tilts, sim trial) ----

struct BumpArgs {  // 0: PlayfieldOptions's defaults
  double pitch_m = 0.0;
  double radius_m = 0.0;
  double height_min_m = 0.0;
  double height_max_m = 0.0;
};

void AddBumpOptions(CLI::App& app, BumpArgs& args) {
  const PlayfieldOptions playfield;
  app.add_option("--bump-pitch-m", args.pitch_m,
                 fmt::format("playfield grid pitch [m] (default {})", playfield.bump_pitch_m))
      ->check(FiniteNumber(0.0, 1.0, "m", /*min_open=*/true));
  app.add_option("--bump-radius-m", args.radius_m,
                 fmt::format("playfield bump radius [m] (default {})", playfield.bump_radius_m))
      ->check(FiniteNumber(0.0, 0.5, "m", /*min_open=*/true));
  app.add_option("--bump-height-min-m", args.height_min_m,
                 fmt::format("lowest bump protrusion [m] (default {})", playfield.bump_height_min_m))
      ->check(FiniteNumber(0.0, 0.5, "m", /*min_open=*/true));
  app.add_option("--bump-height-max-m", args.height_max_m,
                 fmt::format("highest bump protrusion [m] (default {})", playfield.bump_height_max_m))
      ->check(FiniteNumber(0.0, 0.5, "m", /*min_open=*/true));
}

void ApplyBumpArgs(const BumpArgs& args, SceneOptions& scene) {
  if (args.pitch_m != 0.0) scene.cell.table.playfield.bump_pitch_m = args.pitch_m;
  if (args.radius_m != 0.0) scene.cell.table.playfield.bump_radius_m = args.radius_m;
  if (args.height_min_m != 0.0) scene.cell.table.playfield.bump_height_min_m = args.height_min_m;
  if (args.height_max_m != 0.0) scene.cell.table.playfield.bump_height_max_m = args.height_max_m;
}

// ---- grasp sim tilts ----

struct TiltsArgs {
  ObjectArgs object;
  std::string seeds;
  double threshold_deg = 5.0;
  double bin_deg = 5.0;
  int bins = 10;
  BumpArgs bumps;
  bool quiet = false;
};

int RunTilts(const TiltsArgs& args) {
  const auto [first, last] = ParseSeedRange(args.seeds);
  constexpr double kDeg = std::numbers::pi / 180.0;
  const SimObject object = ResolveObject(args.object);
  SceneOptions scene = MakeScene(args.object);
  ApplyBumpArgs(args.bumps, scene);
  PhysicsWorld world(object, scene);  // validates the playfield, naming the field
  // One Rng(seed) per drop, as `sim drop --seed` and the first drop of `sim trial`.
  std::vector<DropResult> drops;
  const std::uint64_t count = last - first + 1;
  for (std::uint64_t seed = first;; ++seed) {
    Rng rng(seed);
    drops.push_back(world.Drop(rng));
    if (!args.quiet) {
      std::cerr << fmt::format("drop {}/{} (seed {}): tilt {:.1f} deg{}\n", seed - first + 1, count, seed,
                               drops.back().tilt_rad / kDeg, drops.back().settled ? "" : " (not settled)");
    }
    if (seed == last) break;
  }
  const TiltDistribution d = SummarizeTilts(drops, args.threshold_deg * kDeg, args.bin_deg * kDeg, args.bins);
  nlohmann::json tilts = nlohmann::json::array();
  for (const DropResult& r : drops) tilts.push_back(r.tilt_rad);
  const nlohmann::json out = {
      {"object", object.name},
      {"surface", args.object.surface},
      {"seeds", {first, last}},
      {"drops", d.drops},
      {"settled", d.settled},
      {"tilted", d.tilted},
      {"tilted_share", d.drops > 0 ? static_cast<double>(d.tilted) / d.drops : 0.0},
      {"tilted_threshold_rad", d.tilted_threshold_rad},
      {"tilt_rad",
       {{"min", d.min_rad},
        {"p10", d.p10_rad},
        {"p25", d.p25_rad},
        {"median", d.median_rad},
        {"p75", d.p75_rad},
        {"p90", d.p90_rad},
        {"max", d.max_rad},
        {"mean", d.mean_rad}}},
      {"histogram", {{"bin_width_rad", d.bin_width_rad}, {"counts", d.counts}}},
      {"tilts_rad", tilts},
  };
  WriteOutput("", out.dump(2) + "\n");
  return kExitOk;
}

// ---- grasp sim cloud ----

struct CloudArgs {
  ObjectArgs object;
  std::uint64_t seed = 0;
  std::size_t points = 0;
  std::string output;
  bool binary = false;
};

int RunCloud(const CloudArgs& args) {
  OutputFiles outputs;
  outputs.AddInput(ObjectFile(args.object));
  const std::filesystem::path output = outputs.Add(args.output, "--output");
  CloudFormatFromPath(args.output);  // a bad extension fails before the simulation runs
  const SimObject object = ResolveObject(args.object);
  PhysicsWorld world(object, MakeScene(args.object));
  TrialOptions options;
  options.cloud.num_points = args.points;
  options.planner_knows_support = false;  // the whole cloud above the table, not cut above the bumps
  const OracleObservation observation = DropAndObserve(world, object, args.seed, options);
  WritePointCloud(output, observation.cloud_W, {.binary = args.binary});
  outputs.Commit();
  nlohmann::json out = DropJson(observation.drop);
  out["object"] = object.name;
  out["seed"] = args.seed;
  out["points"] = observation.cloud_W.size();
  out["output"] = args.output;
  WriteOutput("", out.dump(2) + "\n");
  return kExitOk;
}

// ---- grasp sim grasp ----

struct GraspArgs {
  ObjectArgs object;
  std::uint64_t seed = 0;
  std::string plan;
};

int RunGrasp(const GraspArgs& args) {
  const GraspCommand command = ReadGraspCommand(args.plan);
  const SimObject object = ResolveObject(args.object);
  PhysicsWorld world(object, MakeScene(args.object));
  Rng rng(args.seed);
  const DropResult drop = world.Drop(rng);
  // A grasp the simulator refuses (a pose out of the workspace) names the file it came from.
  nlohmann::json out =
      ExecutionJson(WithErrorContext(args.plan, [&] { return world.ExecuteGrasp(drop.X_WO, command); }));
  out["X_WO"] = ToJson(drop.X_WO);
  out["object"] = object.name;
  out["seed"] = args.seed;
  WriteOutput("", out.dump(2) + "\n");
  return kExitOk;
}

// ---- grasp sim trial ----

struct TrialArgs {
  ObjectArgs object;
  std::string seeds;
  std::string model = "oracle";
  std::string planner = "thesis";
  std::string config;
  std::string output;
  int max_tumbles = 0;
  std::string planner_support = "on";
  std::string repeatability = "on";
  double position_stddev_m = RepeatabilityOptions{}.position_stddev_m;
  double rotation_stddev_rad = RepeatabilityOptions{}.rotation_stddev_rad;
  double camera_rotation_stddev_rad = kArmRepeatability.rotation_stddev_rad;
  std::string evaluate_pose = "on";
  std::string pose_method = PoseMethodName(PoseEvaluationOptions{}.method);
  double pixel_noise_stddev = kSimPixelNoiseStddev;
  BumpArgs bumps;
  bool quiet = false;
};

int RunTrials(const TrialArgs& args) {
  const auto [first, last] = ParseSeedRange(args.seeds);
  const std::vector<std::filesystem::path> inputs = {ObjectFile(args.object), args.config};
  // A run that fails midway leaves the old --output untouched (the JSONL goes to a temporary, renamed at the end).
  std::optional<AtomicOutputStream> file;
  if (!args.output.empty()) file.emplace(args.output, "--output", inputs);
  const SimObject object = ResolveObject(args.object);
  const PlanningConfig config = LoadPlanningConfig(args.config);
  // One cell: the config's gripper group and --gripper-max-opening-m set the simulated jaws, and the
  // trial's planner plans for those same jaws (PlannerOptionsFor).
  SceneOptions scene = MakeScene(args.object, config.planner.gripper);
  ApplyBumpArgs(args.bumps, scene);
  TrialSettings settings;
  settings.planner = TrialPlannerFromName(args.planner);
  settings.model = TrialModelFromName(args.model);
  settings.max_tumbles = args.max_tumbles;
  settings.planner_knows_support = args.planner_support == "on";
  settings.repeatability = args.repeatability == "on";
  settings.grasp_error = {args.position_stddev_m, args.rotation_stddev_rad};
  settings.camera_rotation_stddev_rad = args.camera_rotation_stddev_rad;
  settings.evaluate_pose = args.evaluate_pose == "on";
  settings.pose_method = PoseMethodFromName(args.pose_method);
  settings.pixel_noise_stddev = args.pixel_noise_stddev;
  TrialOptions options = MakeTrialOptions(settings, config);
  PhysicsWorld world(object, scene);
  CalibrateCellForTrials(scene, object, options);

  std::ostream& jsonl = file ? file->stream() : std::cout;
  const std::uint64_t count = last - first + 1;
  TrialSummary summary;
  for (std::uint64_t seed = first;; ++seed) {
    TrialRecord record = RunTrial(world, object, seed, options);
    record.surface = scene.cell.table.surface;
    summary.Add(record);
    jsonl << TrialJson(record).dump() << '\n' << std::flush;
    if (!jsonl) {
      throw FileError(fmt::format("{}: write failed after {} trials", args.output.empty() ? "standard output" : args.output,
                                  seed - first + 1));
    }
    if (!args.quiet) {
      std::cerr << fmt::format("trial {}/{} (seed {}): {}\n", seed - first + 1, count, seed, TrialOutcomeText(record));
    }
    if (seed == last) break;
  }
  if (file) file->Commit();
  std::cout << summary.Line(object.name + " " + args.object.surface) << '\n';
  return kExitOk;
}

// ---- grasp sim repeatability ----

struct RepeatabilityArgs {
  std::string test = "stationary";
  std::string surface = "flat";
  std::string model = "oracle";
  std::string seeds = "1..200";
  std::string pose_method = PoseMethodName(PoseEvaluationOptions{}.method);
  int max_tumbles = 3;
  std::string output;
  bool quiet = false;
};

nlohmann::json SampleJson(const EvaluationSample& s) {
  nlohmann::json centroids = nlohmann::json::object();
  for (const auto& [id, c] : s.centroids_px) centroids[std::to_string(id)] = {c.x(), c.y()};
  auto offset = [](const std::optional<PoseOffset>& o) -> nlohmann::json {
    if (!o) return nullptr;
    return {{"translation_m", ToJson(o->translation_m)}, {"angles_rad", ToJson(o->angles_rad)}};
  };
  return {{"seed", s.seed},
          {"ok", s.ok},
          {"reason", s.ok ? nlohmann::json(nullptr) : nlohmann::json(s.reason)},
          {"X_C_centre", s.ok ? ToJson(s.X_C_centre) : nlohmann::json(nullptr)},
          {"angles_rad", s.ok ? ToJson(s.angles_rad) : nlohmann::json(nullptr)},
          {"offset", offset(s.offset)},
          {"thesis_offset", offset(s.thesis_offset)},
          {"centroids_px", centroids},
          {"translation_error_m", s.ok ? nlohmann::json(s.translation_error_m) : nlohmann::json(nullptr)},
          {"rotation_error_rad", s.ok ? nlohmann::json(s.rotation_error_rad) : nlohmann::json(nullptr)}};
}

int RunRepeatability(const RepeatabilityArgs& args) {
  const auto [first, last] = ParseSeedRange(args.seeds);
  std::optional<AtomicOutputStream> file;
  if (!args.output.empty()) file.emplace(args.output, "--output", std::vector<std::filesystem::path>{});
  ObjectArgs object;
  object.object = "block";
  object.surface = args.surface;
  const SceneOptions scene = MakeScene(object);
  EvaluationExperimentOptions options;
  options.test = EvaluationTestFromName(args.test);
  options.images = static_cast<int>(last - first + 1);
  options.seed = first;
  options.evaluation.method = PoseMethodFromName(args.pose_method);
  options.trial.model = TrialModelFromName(args.model);
  options.trial.max_tumbles = args.max_tumbles;
  if (options.test == EvaluationTest::kGrasp && options.trial.model == TrialModel::kVision) {
    options.trial.calibration =
        std::make_shared<const ViewpointCalibration>(CalibrateSimCell(scene, options.trial.vision));
  }
  const EvaluationExperiment experiment = RunEvaluationExperiment(scene, options);
  if (file) {
    for (const EvaluationSample& sample : experiment.samples) file->stream() << SampleJson(sample).dump() << '\n';
    file->Commit();
  }
  std::cout << EvaluationExperimentTable(experiment);
  CheckStdout();
  return kExitOk;
}

}  // namespace

Command SimCommand() {
  return {"sim", "the simulated workcell: drop an object, its oracle cloud, execute a grasp, run trials",
          [](CLI::App& sub) -> std::function<int()> {
            auto chosen = std::make_shared<std::function<int()>>();
            sub.require_subcommand(1);

            auto drop_args = std::make_shared<DropArgs>();
            CLI::App* drop = sub.add_subcommand("drop", "drop the object (8-1 … 8-4) and print its resting pose as JSON");
            AddObjectOptions(*drop, drop_args->object);
            drop->add_option("--seed", drop_args->seed, "seed of the drop")->required()->check(SeedNumber());
            drop->callback([chosen, drop_args] { *chosen = [drop_args] { return RunDrop(*drop_args); }; });

            auto tilts_args = std::make_shared<TiltsArgs>();
            CLI::App* tilts = sub.add_subcommand(
                "tilts", "drop the object once per seed and print the distribution of resting tilts as JSON");
            AddObjectOptions(*tilts, tilts_args->object);
            tilts->add_option("--seeds", tilts_args->seeds, "seeds A..B (inclusive) or one seed N, one drop each")
                ->required();
            tilts
                ->add_option("--threshold-deg", tilts_args->threshold_deg,
                             "a rest counts as tilted above this angle from every face [deg]")
                ->capture_default_str()
                ->check(FiniteNumber(0.0, 90.0, "deg"));
            tilts->add_option("--bin-deg", tilts_args->bin_deg, "histogram bin width [deg]")
                ->capture_default_str()
                ->check(FiniteNumber(0.0, 90.0, "deg", /*min_open=*/true));
            tilts->add_option("--bins", tilts_args->bins, "histogram bins (the last takes everything above)")
                ->capture_default_str()
                ->check(CLI::Range(1, 1000));
            AddBumpOptions(*tilts, tilts_args->bumps);
            tilts->add_flag("--quiet", tilts_args->quiet, "no progress lines on stderr");
            tilts->callback([chosen, tilts_args] { *chosen = [tilts_args] { return RunTilts(*tilts_args); }; });

            auto cloud_args = std::make_shared<CloudArgs>();
            CLI::App* cloud =
                sub.add_subcommand("cloud", "write the oracle cloud of the settled object (above the table)");
            AddObjectOptions(*cloud, cloud_args->object);
            cloud->add_option("--seed", cloud_args->seed, "seed of the drop and the sampling")->required()->check(SeedNumber());
            cloud->add_option("--points", cloud_args->points,
                              "points drawn over the whole surface before the table cut (default: thesis density; "
                              "at most 10^7, about 0.5 GB)")
                ->check(CLI::Range(std::size_t{1}, std::size_t{10'000'000}));
            cloud->add_option("--output", cloud_args->output, "cloud file (.ply, .pcd, .xyz)")->required();
            cloud->add_flag("--binary", cloud_args->binary, "binary PLY/PCD");
            cloud->callback([chosen, cloud_args] { *chosen = [cloud_args] { return RunCloud(*cloud_args); }; });

            auto grasp_args = std::make_shared<GraspArgs>();
            CLI::App* grasp = sub.add_subcommand("grasp", "drop the object and execute the best grasp of a `grasp plan` output");
            AddObjectOptions(*grasp, grasp_args->object);
            grasp->add_option("--seed", grasp_args->seed, "seed of the drop (as for `sim cloud`)")->required()->check(SeedNumber());
            grasp->add_option("--grasp", grasp_args->plan, "JSON written by `grasp plan`")->required();
            grasp->callback([chosen, grasp_args] { *chosen = [grasp_args] { return RunGrasp(*grasp_args); }; });

            auto trial_args = std::make_shared<TrialArgs>();
            CLI::App* rep = sub.add_subcommand(
                "repeatability",
                "the block's pose-repeatability experiments (§8.4, §9.1–9.3): stationary, robot or grasp; a table "
                "beside the thesis's Tables 9-1 … 9-5");
            auto rep_args = std::make_shared<RepeatabilityArgs>();
            rep->add_option("--test", rep_args->test, "stationary (Tables 9-1, 9-2) | robot (9-3) | grasp (9-4, 9-5)")
                ->capture_default_str()
                ->check(CLI::IsMember({"stationary", "robot", "grasp"}));
            rep->add_option("--seeds", rep_args->seeds, "seeds A..B: one image (or trial, for grasp) each")
                ->capture_default_str();
            rep->add_option("--surface", rep_args->surface, "grasp test: flat (Table 9-4) or playfield (9-5)")
                ->capture_default_str()
                ->check(CLI::IsMember({"flat", "playfield"}));
            rep->add_option("--model", rep_args->model, "grasp test: oracle or vision")
                ->capture_default_str()
                ->check(CLI::IsMember({"oracle", "vision"}));
            rep->add_option("--max-tumbles", rep_args->max_tumbles, "grasp test: re-drops after a no-grasp pose")
                ->capture_default_str()
                ->check(CLI::Range(0, 100));
            rep->add_option("--pose-method", rep_args->pose_method, "posit | posit_refined | pnp_iterative | pnp_sqpnp")
                ->capture_default_str()
                ->check(CLI::IsMember({"posit", "posit_refined", "pnp_iterative", "pnp_sqpnp"}));
            rep->add_option("--output", rep_args->output, "one JSON line per image or trial (for histograms)");
            rep->callback([chosen, rep_args] { *chosen = [rep_args] { return RunRepeatability(*rep_args); }; });

            CLI::App* trial = sub.add_subcommand(
                "trial", "oracle-model trials (§8.5.3): drop, oracle cloud, plan, execute; JSONL + summary line");
            AddObjectOptions(*trial, trial_args->object);
            trial->add_option("--seeds", trial_args->seeds, "seeds A..B (inclusive) or one seed N")->required();
            trial->add_option("--model", trial_args->model,
                             "object model: oracle (the true surface) or vision (capture + ch. 5 model)")
                ->capture_default_str()
                ->check(CLI::IsMember({"oracle", "vision"}));
            trial->add_option("--planner", trial_args->planner,
                              "thesis (§6.4), antipodal or flat_face (baselines), contact (thesis, then cloud contacts)")
                ->capture_default_str()
                ->check(CLI::IsMember(PlannerKindNames()));
            trial->add_option("--config", trial_args->config, "YAML planning options (as for `grasp plan`)");
            trial->add_option("--max-tumbles", trial_args->max_tumbles,
                              "re-drops after a no-grasp pose (§6.4.6 tumbling; default 0)")
                ->check(CLI::Range(0, 1000));
            trial
                ->add_option("--planner-support", trial_args->planner_support,
                             "tell the planner the support (PlannerOptions::support: the table plane and the "
                             "playfield's bumps) and cut the cloud 5 mm above it; off: the thesis planner, which "
                             "knows only the table plane z = 0")
                ->capture_default_str()
                ->check(CLI::IsMember({"on", "off"}));
            trial
                ->add_option("--repeatability", trial_args->repeatability,
                             "robot repeatability noise on the executed grasp (thesis Tables 9-2, 9-3)")
                ->capture_default_str()
                ->check(CLI::IsMember({"on", "off"}));
            // Bounds far above any arm's repeatability (the thesis measured 0.27 mm, 0.0069 rad) that keep
            // the perturbed grasp a pose near the object.
            trial
                ->add_option("--position-stddev-m", trial_args->position_stddev_m,
                             "repeatability: tip position error per axis, 1 sigma [m]")
                ->capture_default_str()
                ->check(FiniteNumber(0.0, 0.05, "m"));
            trial
                ->add_option("--rotation-stddev-rad", trial_args->rotation_stddev_rad,
                             "repeatability: tip rotation error per axis, 1 sigma [rad]")
                ->capture_default_str()
                ->check(FiniteNumber(0.0, 0.5, "rad"));
            trial
                ->add_option("--camera-rotation-stddev-rad", trial_args->camera_rotation_stddev_rad,
                             "vision: the arm's rotation error per axis at every move of the camera and laser, "
                             "1 sigma (default: the arm's own, docs/sim.md) [rad]")
                ->capture_default_str()
                ->check(FiniteNumber(0.0, 0.5, "rad"));
            trial
                ->add_option("--evaluate-pose", trial_args->evaluate_pose,
                             "after a held grasp of an object with ring targets (the block): the pose image, its "
                             "targets and the pose (§7.2), recorded as pose_estimate")
                ->capture_default_str()
                ->check(CLI::IsMember({"on", "off"}));
            trial
                ->add_option("--pose-method", trial_args->pose_method,
                             "posit | posit_refined | pnp_iterative | pnp_sqpnp (§7.5)")
                ->capture_default_str()
                ->check(CLI::IsMember({"posit", "posit_refined", "pnp_iterative", "pnp_sqpnp"}));
            trial
                ->add_option("--pixel-noise-stddev", trial_args->pixel_noise_stddev,
                             "the simulated cameras' pixel noise, 1 sigma (the eye-in-hand and the pose camera, "
                             "their calibration images included) [grey levels]")
                ->capture_default_str()
                ->check(FiniteNumber(0.0, 50.0, "grey levels"));
            AddBumpOptions(*trial, trial_args->bumps);
            trial->add_option("--output", trial_args->output, "write the JSONL here (summary line on stdout)");
            trial->add_flag("--quiet", trial_args->quiet, "no progress lines on stderr");
            trial->callback([chosen, trial_args] { *chosen = [trial_args] { return RunTrials(*trial_args); }; });

            return [chosen] { return (*chosen)(); };
          }};
}

}  // namespace grasp::cli
