#include "grasp/workcell/evaluation_experiments.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "grasp/core/error.hpp"
#include "grasp/evaluation/pose_offset.hpp"

namespace grasp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The thesis's rows: X, Y, Z translation [mm], θx, θy, θz [rad]; {mean, std} each.
struct ThesisTable {
  const char* name;
  double values[6][2];
};
constexpr ThesisTable kTable9_2{"Table 9-2", {{-7.793, 0.001}, {-5.496, 0.001}, {-16.398, 0.167},
                                              {0.595, 0.004}, {-0.107, 0.0005}, {0.422, 0.003}}};
constexpr ThesisTable kTable9_3{"Table 9-3", {{-7.794, 0.004}, {-5.498, 0.003}, {-16.498, 0.318},
                                              {0.603, 0.008}, {-0.107, 0.001}, {0.428, 0.006}}};
constexpr ThesisTable kTable9_4{"Table 9-4", {{-8.324, 0.571}, {-5.739, 0.061}, {-20.937, 5.850},
                                              {0.048, 0.048}, {-0.345, 0.013}, {-0.027, 0.064}}};
constexpr ThesisTable kTable9_5{"Table 9-5", {{-8.642, 0.692}, {-5.720, 0.051}, {-14.669, 8.196},
                                              {0.062, 0.286}, {0.024, 0.148}, {0.066, 0.265}}};
/// Table 9-1's centroid standard deviations, smallest and largest of its ten. [px]
constexpr double kTable9_1StdMin = 0.015, kTable9_1StdMax = 0.043;

struct MeanStd {
  double mean = kNaN, stddev = kNaN;
  int n = 0;
};
MeanStd Stats(const std::vector<double>& v) {
  MeanStd s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (const double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stddev = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

double Percentile95(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

/// The rows of six series (x, y, z in m → mm; angles in rad) against a thesis table.
std::vector<EvaluationRow> PoseRows(const std::vector<Eigen::Vector3d>& t_m, const std::vector<Eigen::Vector3d>& a_rad,
                                    const ThesisTable& thesis, const std::string& prefix) {
  std::vector<EvaluationRow> rows;
  const char* axes[3] = {"X", "Y", "Z"};
  for (int k = 0; k < 6; ++k) {
    std::vector<double> series;
    for (std::size_t i = 0; i < t_m.size(); ++i) series.push_back(k < 3 ? 1e3 * t_m[i][k] : a_rad[i][k - 3]);
    const MeanStd s = Stats(series);
    EvaluationRow row;
    row.variable = k < 3 ? fmt::format("{}{} translation", prefix, axes[k]) : fmt::format("{}θ{} rotation", prefix,
                                                                                           "xyz"[k - 3]);
    row.unit = k < 3 ? "mm" : "rad";
    row.mean = s.mean;
    row.stddev = s.stddev;
    row.samples = s.n;
    row.thesis_mean = thesis.values[k][0];
    row.thesis_stddev = thesis.values[k][1];
    rows.push_back(row);
  }
  return rows;
}

/// The block's centre frame of an estimate, in the camera frame.
Eigen::Isometry3d CentreFrame(const Eigen::Isometry3d& X_CO, const Eigen::Vector3d& centre_O) {
  Eigen::Isometry3d X = X_CO;
  X.translation() = X_CO * centre_O;
  return X;
}

EvaluationSample SampleOf(const HeldPoseEvaluation& e, std::uint64_t seed, const Eigen::Vector3d& centre_O) {
  EvaluationSample s;
  s.seed = seed;
  s.ok = e.ok();
  s.reason = e.ok() ? "" : fmt::format("{}: {}", PoseStatusName(e.status), e.reason);
  for (const DetectedTarget& t : e.detection.targets) s.centroids_px[t.id] = t.centroid_px;
  s.methods = e.methods;
  if (!e.ok()) return s;
  s.X_C_centre = CentreFrame(e.X_CO, centre_O);
  s.angles_rad = OffsetAngles(s.X_C_centre.linear());
  s.translation_error_m = e.translation_error_m;
  s.rotation_error_rad = e.rotation_error_rad;
  return s;
}

}  // namespace

const char* EvaluationTestName(EvaluationTest test) {
  switch (test) {
    case EvaluationTest::kStationary: return "stationary";
    case EvaluationTest::kRobot: return "robot";
    case EvaluationTest::kGrasp: return "grasp";
  }
  return "?";
}

EvaluationTest EvaluationTestFromName(const std::string& name) {
  for (const EvaluationTest t : {EvaluationTest::kStationary, EvaluationTest::kRobot, EvaluationTest::kGrasp}) {
    if (name == EvaluationTestName(t)) return t;
  }
  throw InvalidArgumentError(fmt::format("test '{}': expected stationary, robot or grasp", name));
}

HeldObject PerfectBlockInJaws(const GripperModel& gripper) {
  HeldObject held;
  // The hand pointing down: z_G = −z_w, x_G = +x_w.
  held.X_WG.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Matrix3d R_GO;
  R_GO.col(0) = Eigen::Vector3d::UnitY();   // x_o (85 mm) along y_G
  R_GO.col(1) = Eigen::Vector3d::UnitX();   // y_o (57 mm) across the jaws
  R_GO.col(2) = -Eigen::Vector3d::UnitZ();  // z_o up, against the approach
  held.X_GO.linear() = R_GO;
  // The underside level with the jaws' tips (z_G = 0), the block 40 mm up between them.
  static_cast<void>(gripper);
  held.X_GO.translation() = Eigen::Vector3d::Zero();
  held.jaw_opening_m = 0.057;
  return held;
}

std::vector<EvaluationRow> GraspOffsetRows(const std::vector<PoseOffset>& offsets, TableSurface surface) {
  std::vector<Eigen::Vector3d> t, a;
  for (const PoseOffset& o : offsets) {
    t.push_back(o.translation_m);
    a.push_back(o.angles_rad);
  }
  return PoseRows(t, a, surface == TableSurface::kFlatTable ? kTable9_4 : kTable9_5, "offset p⁻¹·o ");
}

const char* GraspOffsetTableName(TableSurface surface) {
  return surface == TableSurface::kFlatTable ? kTable9_4.name : kTable9_5.name;
}

PoseOffset HeldBlockOffset(const Eigen::Isometry3d& X_GO, const GripperModel& gripper) {
  static const Eigen::Vector3d centre_O =
      SimObjectTargetModel(MakeSimThesisObject(ThesisObject::kRectangularBlock))->centre_O;
  const Eigen::Isometry3d p = CentreFrame(PerfectBlockInJaws(gripper).X_GO, centre_O);
  const Eigen::Isometry3d o = FoldBoxSymmetry(CentreFrame(X_GO, centre_O), p);
  return PoseOffsetInPerfectFrame(o, p);
}

EvaluationExperiment RunEvaluationExperiment(const SceneOptions& scene, const EvaluationExperimentOptions& options) {
  if (options.images < 1 || options.images > 100000) {
    throw InvalidArgumentError(fmt::format("experiment: images = {}; expected 1 … 100000", options.images));
  }
  ValidatePoseEvaluationOptions(options.evaluation);
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  const TargetModel model = *SimObjectTargetModel(block);
  EvaluationExperiment out;
  out.test = options.test;
  out.surface = scene.cell.table.surface;
  out.calibration = CalibrateSimPoseCamera(scene, options.evaluation);
  const HeldObject perfect = PerfectBlockInJaws(scene.cell.gripper);

  if (options.test != EvaluationTest::kGrasp) {
    PoseEvaluationOptions evaluation = options.evaluation;
    // Stationary: the arm does not move between images (its one error is a constant: none).
    if (options.test == EvaluationTest::kStationary) evaluation.arm = {0.0, 0.0};
    for (int k = 0; k < options.images; ++k) {
      const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(k);
      const HeldPoseEvaluation e = EvaluateHeldPose(block, scene, perfect, out.calibration, evaluation, seed);
      out.samples.push_back(SampleOf(e, seed, model.centre_O));
    }
  } else {
    // The perfect pose p, measured once through the camera (the arm still, as the operator's baseline).
    PoseEvaluationOptions still = options.evaluation;
    still.arm = {0.0, 0.0};
    const HeldPoseEvaluation p = EvaluateHeldPose(block, scene, perfect, out.calibration, still, options.seed);
    if (!p.ok()) {
      throw DegenerateInputError(fmt::format("experiment: the perfect pose gives no pose: {}", p.reason));
    }
    out.X_C_perfect = CentreFrame(p.X_CO, model.centre_O);
    TrialOptions trial = options.trial;
    trial.evaluate_pose = true;
    trial.pose_evaluation = options.evaluation;
    trial.pose_camera = std::make_shared<const PoseCameraCalibration>(out.calibration);
    PhysicsWorld world(block, scene);
    for (int k = 0; k < options.images; ++k) {
      const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(k);
      const TrialRecord record = RunTrial(world, block, seed, trial);
      EvaluationSample s;
      s.seed = seed;
      if (!record.pose_estimate) {
        s.reason = record.status == TrialStatus::kNoGrasp ? "no_grasp: " + record.reason : "not held: " + record.reason;
      } else {
        s = SampleOf(*record.pose_estimate, seed, model.centre_O);
        if (s.ok) {
          const Eigen::Isometry3d o = FoldBoxSymmetry(s.X_C_centre, *out.X_C_perfect);
          s.thesis_offset = ThesisPoseOffset(o, *out.X_C_perfect);
          s.offset = PoseOffsetInPerfectFrame(o, *out.X_C_perfect);
        }
      }
      out.samples.push_back(s);
    }
  }

  std::vector<Eigen::Vector3d> t, a, t_thesis, a_thesis;
  std::vector<double> e_t, e_r;
  for (const EvaluationSample& s : out.samples) {
    if (!s.ok) continue;
    ++out.poses;
    e_t.push_back(s.translation_error_m);
    e_r.push_back(s.rotation_error_rad);
    if (options.test == EvaluationTest::kGrasp) {
      t.push_back(s.offset->translation_m);
      a.push_back(s.offset->angles_rad);
      t_thesis.push_back(s.thesis_offset->translation_m);
      a_thesis.push_back(s.thesis_offset->angles_rad);
    } else {
      t.push_back(s.X_C_centre.translation());
      a.push_back(s.angles_rad);
    }
  }
  const MeanStd et = Stats(e_t), er = Stats(e_r);
  out.translation_error_mean_m = et.mean;
  out.translation_error_p95_m = Percentile95(e_t);
  out.rotation_error_mean_rad = er.mean;
  out.rotation_error_p95_rad = Percentile95(e_r);
  for (const PoseMethod m : kAllPoseMethods) {
    std::vector<double> mt, mr;
    for (const EvaluationSample& s : out.samples) {
      for (const PoseMethodResult& r : s.methods) {
        if (r.method != m || r.status != PoseStatus::kOk) continue;
        mt.push_back(r.translation_error_m);
        mr.push_back(r.rotation_error_rad);
      }
    }
    MethodErrorStats stats;
    stats.method = m;
    stats.poses = static_cast<int>(mt.size());
    stats.translation_mean_m = Stats(mt).mean;
    stats.translation_p95_m = Percentile95(mt);
    stats.rotation_mean_rad = Stats(mr).mean;
    stats.rotation_p95_rad = Percentile95(mr);
    out.methods.push_back(stats);
  }
  const ThesisTable& thesis = options.test == EvaluationTest::kStationary ? kTable9_2
                              : options.test == EvaluationTest::kRobot    ? kTable9_3
                              : out.surface == TableSurface::kFlatTable   ? kTable9_4
                                                                          : kTable9_5;
  out.table = thesis.name;
  out.rows = PoseRows(t, a, thesis, options.test == EvaluationTest::kGrasp ? "offset p⁻¹·o " : "");
  if (options.test == EvaluationTest::kGrasp) {
    for (EvaluationRow row : PoseRows(t_thesis, a_thesis, thesis, "offset o·p⁻¹ (7-5) ")) out.rows.push_back(row);
  }
  if (options.test == EvaluationTest::kStationary) {
    std::map<int, std::vector<double>> xs, ys;
    for (const EvaluationSample& s : out.samples) {
      for (const auto& [id, c] : s.centroids_px) {
        xs[id].push_back(c.x());
        ys[id].push_back(c.y());
      }
    }
    for (const auto& [id, x] : xs) {
      for (int axis = 0; axis < 2; ++axis) {
        const MeanStd s = Stats(axis == 0 ? x : ys[id]);
        out.centroid_rows.push_back({fmt::format("target {} ({})", id, axis == 0 ? "X" : "Y"), "px", s.mean, s.stddev,
                                     kNaN, axis == 0 ? kTable9_1StdMin : kTable9_1StdMax, s.n});
      }
    }
  }
  return out;
}

std::string EvaluationExperimentTable(const EvaluationExperiment& e) {
  auto number = [](double v) { return std::isnan(v) ? std::string("—") : fmt::format("{:.4g}", v); };
  std::string text = fmt::format(
      "{} test ({}, {} of {} with a pose; beside the thesis's {}):\n\n"
      "| variable | unit | mean | std | thesis mean | thesis std | n |\n|---|---|---|---|---|---|---|\n",
      EvaluationTestName(e.test), TableSurfaceName(e.surface), e.poses, e.samples.size(), e.table);
  for (const EvaluationRow& r : e.rows) {
    text += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.variable, r.unit, number(r.mean), number(r.stddev),
                        number(r.thesis_mean), number(r.thesis_stddev), r.samples);
  }
  if (!e.centroid_rows.empty()) {
    text += fmt::format(
        "\nTarget centroids (Table 9-1: standard deviations {} … {} px):\n\n"
        "| target | unit | mean | std | n |\n|---|---|---|---|---|\n",
        kTable9_1StdMin, kTable9_1StdMax);
    for (const EvaluationRow& r : e.centroid_rows) {
      text += fmt::format("| {} | {} | {} | {} | {} |\n", r.variable, r.unit, number(r.mean), number(r.stddev),
                          r.samples);
    }
  }
  text += "\nEach pose method on the same targets, against the simulator's truth (at the block's centre):\n\n"
          "| method | poses | translation mean (mm) | p95 (mm) | rotation mean (deg) | p95 (deg) |\n"
          "|---|---|---|---|---|---|\n";
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (const MethodErrorStats& m : e.methods) {
    text += fmt::format("| {} | {} | {} | {} | {} | {} |\n", PoseMethodName(m.method), m.poses,
                        number(1e3 * m.translation_mean_m), number(1e3 * m.translation_p95_m),
                        number(kDeg * m.rotation_mean_rad), number(kDeg * m.rotation_p95_rad));
  }
  text += fmt::format(
      "\nEstimate against the simulator's truth: translation {:.3f} mm mean, {:.3f} mm p95; rotation {:.4f} rad mean, "
      "{:.4f} rad p95. Pose camera calibration: {} dots, centre off by {:.2f} mm, turned {:.5f} rad.\n",
      1e3 * e.translation_error_mean_m, 1e3 * e.translation_error_p95_m, e.rotation_error_mean_rad,
      e.rotation_error_p95_rad, e.calibration.dots, 1e3 * e.calibration.centre_error_m,
      e.calibration.rotation_error_rad);
  return text;
}

}  // namespace grasp
