// The MuJoCo workcell (docs/sim.md): MJCF generation, drop and settle,
// grasp execution, contact bookkeeping. One file (~910 lines) on purpose:
// it is the only translation unit that includes <mujoco/mujoco.h>
// (docs/architecture.md), so MuJoCo's C API and its error handlers stay in
// one place; the pure helpers it could shed (mass properties, views, the
// render scene) already live in their own files.
#include "grasp/sim/physics.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

namespace grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Contact distance at or below which two geoms touch (MuJoCo reports pairs
// within the margin, 0 here, so every reported contact is a touch). [m]
constexpr double kTouchDistance = 1e-4;
// An opening more than this past max_opening_m is the object forcing the jaws apart. [m]
constexpr double kJawRangeTolerance = 5e-4;
// Buffer sizes of the MuJoCo model; CheckBuffers aborts if a run overflowed them.
constexpr int kMaxConstraintRows = 1200;
constexpr int kMaxContacts = 300;
// Where the gripper waits while an object drops: far above the playfield. [m]
const Eigen::Vector3d kParkPosition_W(0.0, 0.0, 1.5);
// Half the side of the table plane of the model (size="2 2 ..."). [m]
constexpr double kTableHalfSize = 2.0;
// Poses, grasps and drop regions must lie within this of the world origin:
// the table is 4 × 4 m, the park position 1.5 m up. [m]
constexpr double kWorkspaceRadius = 5.0;
// The longest phase of an execution and the longest settling time. [s]
constexpr double kMaxPhaseTime = 600.0;
// An object this far below the table top has gone through it. [m]
constexpr double kBelowTable = 0.1;

// ---- MuJoCo's warning and error handlers ----

// Text of MuJoCo's latest warning on this thread (cleared at each reset); the
// warnings that matter are also counted in mjData::warning and checked after
// every step, so the text is only for the message.
thread_local std::string t_last_mujoco_warning;

std::string OneLine(std::string_view text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '\n' || ch == '\r' || ch == '\t') {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += ch;
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  constexpr std::size_t kMaxLength = 300;
  if (out.size() > kMaxLength) out = out.substr(0, kMaxLength) + "…";
  return out;
}

void OnMujocoWarning(const char* message) { t_last_mujoco_warning = OneLine(message != nullptr ? message : ""); }

// MuJoCo calls this instead of printing, logging and exit(1); it must not
// return. Its own compiler throws C++ exceptions through the engine the same way.
void OnMujocoError(const char* message) {
  throw SimulationError(fmt::format("MuJoCo error: {}", OneLine(message != nullptr ? message : "")));
}

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = OnMujocoWarning;
    mju_user_error = OnMujocoError;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
// Frees the file buffers MuJoCo allocated in a VFS (the VFS itself is owned by a unique_ptr).
struct VfsCleanup {
  explicit VfsCleanup(mjVFS* v) : vfs(v) {}
  mjVFS* vfs;
  VfsCleanup(const VfsCleanup&) = delete;
  VfsCleanup& operator=(const VfsCleanup&) = delete;
  ~VfsCleanup() { mj_deleteVFS(vfs); }
};

std::string Vec(const Eigen::Vector3d& v) { return fmt::format("{} {} {}", v.x(), v.y(), v.z()); }

void RequirePositive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InvalidArgumentError(fmt::format("{} = {}; must be positive and finite", field, value));
  }
}

// value in [lo, hi] (lo_open: (lo, hi]); NaN and ±Inf fail.
void RequireRange(double value, double lo, double hi, const char* field, const char* unit, bool lo_open = false) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    throw InvalidArgumentError(
        fmt::format("{} = {}; must be in {}{}, {}] {}", field, value, lo_open ? "(" : "[", lo, hi, unit));
  }
}

void ValidateScene(const SceneOptions& o) {
  const ContactOptions& c = o.contact;
  RequireRange(c.timestep_s, 1e-5, 0.01, "contact.timestep_s", "s");
  RequireRange(c.solref_timeconst_s, 0.0, 1.0, "contact.solref_timeconst_s", "s", true);
  RequireRange(c.solref_dampratio, 0.0, 100.0, "contact.solref_dampratio", "", true);
  RequireRange(c.impratio, 0.0, 1000.0, "contact.impratio", "", true);
  if (!(c.noslip_iterations >= 0 && c.noslip_iterations <= 1000)) {
    throw InvalidArgumentError(
        fmt::format("contact.noslip_iterations = {}; must be in [0, 1000]", c.noslip_iterations));
  }
  RequireRange(c.table_friction, 0.0, 10.0, "contact.table_friction", "", true);
  RequireRange(c.object_friction, 0.0, 10.0, "contact.object_friction", "", true);
  RequireRange(c.jaw_friction, 0.0, 10.0, "contact.jaw_friction", "", true);
  RequireRange(c.jaw_torsional_friction_m, 0.0, 0.1, "contact.jaw_torsional_friction_m", "m", true);
  const GripperModel& g = o.cell.gripper;
  const JawDynamicsOptions& d = o.jaws;
  RequireRange(g.max_opening_m, 0.005, 0.3, "gripper.max_opening_m", "m");
  RequireRange(g.jaw_depth_m, 0.005, 0.3, "gripper.jaw_depth_m", "m");
  RequireRange(g.jaw_width_m, 0.005, 0.3, "gripper.jaw_width_m", "m");
  RequireRange(g.jaw_thickness_m, 0.001, 0.05, "gripper.jaw_thickness_m", "m");
  RequireRange(g.grip_force_n, 0.0, 500.0, "gripper.grip_force_n", "N", true);
  RequireRange(g.housing_height_m, 0.005, 0.3, "gripper.housing_height_m", "m");
  RequireRange(d.jaw_gain_n_per_m, 0.0, 1e6, "jaws.jaw_gain_n_per_m", "N/m", true);
  RequireRange(d.jaw_damping_n_s_per_m, 0.0, 1e5, "jaws.jaw_damping_n_s_per_m", "N s/m", true);
  RequireRange(d.jaw_limit_timeconst_s, 0.0, 1.0, "jaws.jaw_limit_timeconst_s", "s");
  RequireRange(d.jaw_mass_kg, 0.001, 10.0, "jaws.jaw_mass_kg", "kg");
  RequireRange(d.hand_mass_kg, 0.01, 100.0, "jaws.hand_mass_kg", "kg");
  if (o.cell.table.surface == TableSurface::kPlayfield) ValidatePlayfieldOptions(o.cell.table.playfield);
}

void ValidateSettle(const SettleOptions& o) {
  RequireRange(o.max_time_s, 0.0, kMaxPhaseTime, "settle.max_time_s", "s", true);
  RequireRange(o.quiet_time_s, 0.0, kMaxPhaseTime, "settle.quiet_time_s", "s");
  RequirePositive(o.linear_speed_tol_mps, "settle.linear_speed_tol_mps");
  RequirePositive(o.angular_speed_tol_radps, "settle.angular_speed_tol_radps");
}

void ValidateDrop(const DropOptions& o) {
  const auto interval = [](double lo, double hi, double bound_lo, double bound_hi, const char* name,
                           const char* unit) {
    if (!(std::isfinite(lo) && std::isfinite(hi) && bound_lo <= lo && lo <= hi && hi <= bound_hi)) {
      throw InvalidArgumentError(fmt::format("{}_min = {}, {}_max = {}; need {} <= min <= max <= {} {}", name, lo,
                                             name, hi, bound_lo, bound_hi, unit));
    }
  };
  interval(o.x_min_m, o.x_max_m, -kWorkspaceRadius, kWorkspaceRadius, "drop.x", "m");
  interval(o.y_min_m, o.y_max_m, -kWorkspaceRadius, kWorkspaceRadius, "drop.y", "m");
  interval(o.z_min_m, o.z_max_m, 0.0, kWorkspaceRadius, "drop.z", "m");
  interval(o.theta_z_min_rad, o.theta_z_max_rad, -2.0 * kPi, 2.0 * kPi, "drop.theta_z", "rad");
  RequireRange(o.initial_tilt_max_rad, 0.0, kPi, "drop.initial_tilt_max_rad", "rad");
}

void CheckPose(const Eigen::Isometry3d& X, const char* what) {
  if (!X.matrix().allFinite()) throw InvalidArgumentError(fmt::format("{} has non-finite entries", what));
  if (!(X.translation().norm() <= kWorkspaceRadius)) {
    throw InvalidArgumentError(fmt::format("{}: position {:.4g} m from the world origin; must be within {} m", what,
                                           X.translation().norm(), kWorkspaceRadius));
  }
  CheckRotation(X.linear(), what);
}

std::string BuildMjcf(const SimObject& object, const SceneOptions& o) {
  const ContactOptions& c = o.contact;
  const GripperModel& g = o.cell.gripper;
  const JawDynamicsOptions& d = o.jaws;
  std::string xml;
  xml += "<mujoco model=\"grasp_workcell\">\n";
  xml += "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  xml += fmt::format(
      "  <option timestep=\"{}\" cone=\"elliptic\" impratio=\"{}\" noslip_iterations=\"{}\" gravity=\"0 0 -9.81\">\n"
      "    <flag multiccd=\"enable\"/>\n  </option>\n",
      c.timestep_s, c.impratio, c.noslip_iterations);
  // Constraint rows and contacts: MuJoCo 2.2.2 allocates njmax² doubles, so
  // keep these to what the nut (24 pieces) on the table and in the jaws needs.
  xml += fmt::format("  <size njmax=\"{}\" nconmax=\"{}\"/>\n", kMaxConstraintRows, kMaxContacts);
  xml += fmt::format("  <default><geom solref=\"{} {}\" condim=\"3\"/></default>\n", c.solref_timeconst_s,
                     c.solref_dampratio);
  xml += "  <asset>\n    <material name=\"black_cloth\" rgba=\"0.02 0.02 0.02 1\"/>\n";
  xml += "    <material name=\"playfield\" rgba=\"0.1 0.1 0.1 1\"/>\n";
  xml += "    <material name=\"object\" rgba=\"0.8 0.6 0.3 1\"/>\n    <material name=\"jaw\" rgba=\"0.6 0.6 0.6 1\"/>\n";
  for (std::size_t k = 0; k < object.collision_pieces_O.size(); ++k) {
    const Eigen::Matrix3Xd points = internal::MujocoCollisionVertices(object.collision_pieces_O[k].vertices);
    std::string vertices;
    for (Eigen::Index v = 0; v < points.cols(); ++v) {
      vertices += fmt::format("{} {} {} ", points(0, v), points(1, v), points(2, v));
    }
    xml += fmt::format("    <mesh name=\"object_piece_{}\" vertex=\"{}\"/>\n", k, vertices);
  }
  xml += "  </asset>\n  <worldbody>\n";
  xml += fmt::format(
      "    <geom name=\"table\" type=\"plane\" size=\"2 2 0.01\" material=\"black_cloth\" friction=\"{} 0.005 0.0001\"/>\n",
      c.table_friction);
  if (o.cell.table.surface == TableSurface::kPlayfield) {
    const std::vector<PlayfieldBump> bumps = MakePlayfieldBumps(o.cell.table.playfield);
    for (std::size_t i = 0; i < bumps.size(); ++i) {
      xml += fmt::format(
          "    <geom name=\"bump_{}\" type=\"sphere\" size=\"{}\" pos=\"{}\" material=\"playfield\" friction=\"{} "
          "0.005 0.0001\"/>\n",
          i, bumps[i].radius_m, Vec(bumps[i].centre_W), c.table_friction);
    }
  }
  const MassProperties& m = object.mass;
  xml += "    <body name=\"object\" pos=\"0 0 0.5\">\n      <freejoint name=\"object_free\"/>\n";
  xml += fmt::format("      <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>\n", Vec(m.p_OCm),
                     m.mass_kg, m.I_Cm_O(0, 0), m.I_Cm_O(1, 1), m.I_Cm_O(2, 2), m.I_Cm_O(0, 1), m.I_Cm_O(0, 2),
                     m.I_Cm_O(1, 2));
  for (std::size_t k = 0; k < object.collision_pieces_O.size(); ++k) {
    xml += fmt::format(
        "      <geom name=\"object_piece_{0}\" type=\"mesh\" mesh=\"object_piece_{0}\" material=\"object\" "
        "friction=\"{1} 0.005 0.0001\"/>\n",
        k, c.object_friction);
  }
  xml += "    </body>\n";
  xml += fmt::format("    <body name=\"hand_target\" mocap=\"true\" pos=\"{}\"/>\n", Vec(kParkPosition_W));
  // Hand frame = gripper frame G: origin at the jaw tip centre, jaws along −z_G.
  const double housing_half_z = 0.5 * g.housing_height_m;
  const double housing_z = -g.jaw_depth_m - housing_half_z;
  xml += fmt::format("    <body name=\"hand\" pos=\"{}\">\n      <freejoint name=\"hand_free\"/>\n", Vec(kParkPosition_W));
  xml += fmt::format(
      "      <geom name=\"hand\" type=\"box\" size=\"{} {} {}\" pos=\"0 0 {}\" mass=\"{}\" material=\"jaw\"/>\n",
      0.5 * g.max_opening_m + g.jaw_thickness_m, 0.5 * g.jaw_width_m, housing_half_z, housing_z, d.hand_mass_kg);
  const std::string pad_friction = fmt::format("{} {} 0.0001", c.jaw_friction, c.jaw_torsional_friction_m);
  for (int side = 0; side < 2; ++side) {
    const char* name = side == 0 ? "jaw_left" : "jaw_right";
    const double sign = side == 0 ? -1.0 : 1.0;  // left jaw on −x_G
    xml += fmt::format("      <body name=\"{}\" pos=\"{} 0 0\">\n", name,
                       sign * (0.5 * g.max_opening_m + 0.5 * g.jaw_thickness_m));
    // The range is the jaws' travel: qpos 0 = open (max_opening_m), max_opening / 2 = closed. Its limit is
    // as stiff as the solver takes (by default a time constant of 2 steps, impedance 0.99–0.999 within
    // 0.5 mm): an object wider than the jaws must not push them open (the verdict also refuses an opening
    // past the range: kJawsForcedOpen).
    xml += fmt::format(
        "        <joint name=\"{}_slide\" type=\"slide\" axis=\"{} 0 0\" range=\"0 {}\" damping=\"{}\" "
        "armature=\"0.01\" solreflimit=\"{} 1\" solimplimit=\"0.99 0.999 0.0005\"/>\n",
        name, -sign, 0.5 * g.max_opening_m, d.jaw_damping_n_s_per_m,
        d.jaw_limit_timeconst_s > 0.0 ? d.jaw_limit_timeconst_s : 2.0 * c.timestep_s);
    xml += fmt::format(
        "        <geom name=\"{}\" type=\"box\" size=\"{} {} {}\" pos=\"0 0 {}\" mass=\"{}\" condim=\"4\" "
        "friction=\"{}\" material=\"jaw\"/>\n",
        name, 0.5 * g.jaw_thickness_m, 0.5 * g.jaw_width_m, 0.5 * g.jaw_depth_m, -0.5 * g.jaw_depth_m, d.jaw_mass_kg,
        pad_friction);
    xml += "      </body>\n";
  }
  xml += "    </body>\n  </worldbody>\n";
  xml += "  <contact><exclude body1=\"jaw_left\" body2=\"jaw_right\"/></contact>\n";
  xml += fmt::format(
      "  <equality>\n    <weld name=\"arm\" body1=\"hand_target\" body2=\"hand\" solref=\"{} 1\"/>\n"
      "    <joint name=\"jaw_sync\" joint1=\"jaw_left_slide\" joint2=\"jaw_right_slide\" polycoef=\"0 1 0 0 0\"/>\n"
      "  </equality>\n",
      c.solref_timeconst_s);
  xml += "  <actuator>\n";
  for (const char* name : {"jaw_left", "jaw_right"}) {
    xml += fmt::format("    <position name=\"{0}\" joint=\"{0}_slide\" kp=\"{1}\" forcerange=\"{2} {3}\"/>\n", name,
                       d.jaw_gain_n_per_m, -g.grip_force_n, g.grip_force_n);
  }
  xml += "  </actuator>\n</mujoco>\n";
  return xml;
}

Eigen::Quaterniond QuatOf(const Eigen::Matrix3d& R) { return Eigen::Quaterniond(R).normalized(); }

double SmoothStep(double t) { return t * t * (3.0 - 2.0 * t); }

// Steps of a phase of `seconds`; refuses more than kMaxPhaseTime.
int WaitSteps(double seconds, double dt, const std::string& phase) {
  if (!(seconds <= kMaxPhaseTime)) {
    throw InvalidArgumentError(
        fmt::format("the {} phase would last {:.4g} s of simulated time; at most {} s", phase, seconds, kMaxPhaseTime));
  }
  return static_cast<int>(std::ceil(seconds / dt));
}

// Steps of a smooth-step move (peak speed = 1.5 × mean speed).
int MoveSteps(const Eigen::Vector3d& displacement, double angle, double speed_mps, double angular_radps, double dt,
              const std::string& phase) {
  const double duration = std::max({1.5 * displacement.norm() / speed_mps, 1.5 * angle / angular_radps, dt});
  if (!(duration <= kMaxPhaseTime)) {
    throw InvalidArgumentError(fmt::format(
        "the {} move ({:.4g} m at <= {} m/s, {:.4g} rad at <= {} rad/s) would last {:.4g} s of simulated time; at "
        "most {} s",
        phase, displacement.norm(), speed_mps, angle, angular_radps, duration, kMaxPhaseTime));
  }
  return static_cast<int>(std::ceil(duration / dt));
}

}  // namespace

const char* DropStatusName(DropStatus status) {
  switch (status) {
    case DropStatus::kSettled:
      return "settled";
    case DropStatus::kNotSettled:
      return "not_settled";
    case DropStatus::kOffPlayfield:
      return "off_playfield";
    case DropStatus::kOffTable:
      return "off_table";
  }
  return "unknown";
}

const char* ExecutionOutcomeName(ExecutionOutcome outcome) {
  switch (outcome) {
    case ExecutionOutcome::kHeld:
      return "held";
    case ExecutionOutcome::kNothingBetweenJaws:
      return "nothing_between_jaws";
    case ExecutionOutcome::kJawHitTable:
      return "jaw_hit_table";
    case ExecutionOutcome::kSlipped:
      return "slipped";
    case ExecutionOutcome::kDroppedInTransit:
      return "dropped_in_transit";
    case ExecutionOutcome::kJawsForcedOpen:
      return "jaws_forced_open";
    case ExecutionOutcome::kHousingHitObject:
      return "housing_hit_object";
  }
  return "unknown";
}

struct PhysicsWorld::Impl {
  SimObject object;
  SceneOptions options;
  std::string mjcf;
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  int object_qpos = 0, object_qvel = 0, object_body = 0;
  int hand_qpos = 0, hand_qvel = 0, hand_body = 0, mocap = 0;
  std::array<int, 2> jaw_qpos{}, jaw_qvel{}, jaw_geom{}, jaw_actuator{};
  int hand_geom = 0;
  std::vector<char> is_surface;  // per geom: table or bump
  // Contacts of gripper geoms with the surface, keyed by (phase, gripper geom, surface geom).
  std::map<std::tuple<std::string, int, int>, GripperSurfaceContact> contact_log;
  std::string phase;
  double max_surface_force_n = 0.0;  // in the current phase
  double max_housing_force_n = 0.0;  // of the housing on the object, since the last Reset

  int Id(int type, const char* name) const {
    const int id = mj_name2id(model.get(), type, name);
    GRASP_CHECK(id >= 0, fmt::format("MuJoCo model lacks {}", name));
    return id;
  }

  void Build() {
    auto vfs = std::make_unique<mjVFS>();  // a large POD (about 2 MB): keep it off the stack
    mj_defaultVFS(vfs.get());
    const VfsCleanup cleanup{vfs.get()};
    const char* kFile = "grasp_workcell.xml";
    GRASP_CHECK(mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(mjcf.size())) == 0, "VFS is full");
    const int index = mj_findFileVFS(vfs.get(), kFile);
    GRASP_CHECK(index >= 0, "VFS lost the model file");
    std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
    std::array<char, 1000> error{};
    model.reset(mj_loadXML(kFile, vfs.get(), error.data(), static_cast<int>(error.size())));
    if (!model) {
      throw InvalidArgumentError(
          fmt::format("object '{}': MuJoCo rejected the workcell model: {}", object.name, OneLine(error.data())));
    }
    data.reset(mj_makeData(model.get()));
    GRASP_CHECK(data != nullptr, "mj_makeData failed");
    const mjModel* m = model.get();
    const int object_joint = Id(mjOBJ_JOINT, "object_free");
    object_qpos = m->jnt_qposadr[object_joint];
    object_qvel = m->jnt_dofadr[object_joint];
    object_body = Id(mjOBJ_BODY, "object");
    const int hand_joint = Id(mjOBJ_JOINT, "hand_free");
    hand_qpos = m->jnt_qposadr[hand_joint];
    hand_qvel = m->jnt_dofadr[hand_joint];
    hand_body = Id(mjOBJ_BODY, "hand");
    mocap = m->body_mocapid[Id(mjOBJ_BODY, "hand_target")];
    hand_geom = Id(mjOBJ_GEOM, "hand");
    const std::array<const char*, 2> jaws = {"jaw_left", "jaw_right"};
    const std::array<const char*, 2> slides = {"jaw_left_slide", "jaw_right_slide"};
    for (int s = 0; s < 2; ++s) {
      const int j = Id(mjOBJ_JOINT, slides[s]);
      jaw_qpos[s] = m->jnt_qposadr[j];
      jaw_qvel[s] = m->jnt_dofadr[j];
      jaw_geom[s] = Id(mjOBJ_GEOM, jaws[s]);
      jaw_actuator[s] = Id(mjOBJ_ACTUATOR, jaws[s]);
    }
    is_surface.assign(static_cast<std::size_t>(m->ngeom), 0);
    for (int gi = 0; gi < m->ngeom; ++gi) {
      const char* name = mj_id2name(m, mjOBJ_GEOM, gi);
      if (name != nullptr && (std::strcmp(name, "table") == 0 || std::strncmp(name, "bump_", 5) == 0)) {
        is_surface[static_cast<std::size_t>(gi)] = 1;
      }
    }
  }

  void SetFreePose(int qpos, int qvel, const Eigen::Isometry3d& X) {
    mjtNum* q = data->qpos + qpos;
    const Eigen::Quaterniond quat = QuatOf(X.linear());
    q[0] = X.translation().x();
    q[1] = X.translation().y();
    q[2] = X.translation().z();
    q[3] = quat.w();
    q[4] = quat.x();
    q[5] = quat.y();
    q[6] = quat.z();
    for (int i = 0; i < 6; ++i) data->qvel[qvel + i] = 0.0;
  }

  Eigen::Isometry3d BodyPose(int body) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const mjtNum* p = data->xpos + 3 * body;
    const mjtNum* R = data->xmat + 9 * body;
    X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    X.linear() << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
    return X;
  }

  Eigen::Isometry3d ObjectPoseFromQpos() const {
    const mjtNum* q = data->qpos + object_qpos;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
    X.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
    return X;
  }

  void SetMocap(const Eigen::Vector3d& p, const Eigen::Quaterniond& quat) {
    mjtNum* mp = data->mocap_pos + 3 * mocap;
    mjtNum* mq = data->mocap_quat + 4 * mocap;
    mp[0] = p.x();
    mp[1] = p.y();
    mp[2] = p.z();
    mq[0] = quat.w();
    mq[1] = quat.x();
    mq[2] = quat.y();
    mq[3] = quat.z();
  }

  // Reset to: object at X_WO at rest, hand (and its target) at X_WG with open jaws.
  void Reset(const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WG) {
    mj_resetData(model.get(), data.get());
    SetFreePose(object_qpos, object_qvel, X_WO);
    SetFreePose(hand_qpos, hand_qvel, X_WG);
    SetMocap(X_WG.translation(), QuatOf(X_WG.linear()));
    for (int s = 0; s < 2; ++s) {
      data->qpos[jaw_qpos[s]] = 0.0;
      data->ctrl[jaw_actuator[s]] = 0.0;
    }
    contact_log.clear();
    max_housing_force_n = 0.0;
    t_last_mujoco_warning.clear();
    mj_forward(model.get(), data.get());
  }

  // After a step that started at `time_before`: MuJoCo flags a NaN, Inf or
  // huge value (> 1e10) in qpos, qvel, qacc or ctrl, then resets the state,
  // clock included. Either is the end of the simulation.
  void CheckStable(double time_before) const {
    static constexpr std::array<std::pair<int, const char*>, 4> kBad = {{{mjWARN_BADQPOS, "position"},
                                                                       {mjWARN_BADQVEL, "velocity"},
                                                                       {mjWARN_BADQACC, "acceleration"},
                                                                       {mjWARN_BADCTRL, "control"}}};
    for (const auto& [warning, what] : kBad) {
      if (data->warning[warning].number > 0) {
        throw SimulationError(fmt::format(
            "object '{}': the simulation became unstable in the {} phase after {:.4g} s of simulated time (a bad {} "
            "of degree of freedom {}{}{}); the object, its pose or the options are outside what the simulator "
            "handles",
            object.name, phase, time_before, what, data->warning[warning].lastinfo,
            t_last_mujoco_warning.empty() ? "" : "; MuJoCo: ", t_last_mujoco_warning));
      }
    }
    if (data->time < time_before) {
      throw SimulationError(fmt::format(
          "object '{}': the simulation clock went back from {:.4g} s to {:.4g} s in the {} phase (MuJoCo reset an "
          "unstable state{}{})",
          object.name, time_before, data->time, phase, t_last_mujoco_warning.empty() ? "" : ": ",
          t_last_mujoco_warning));
    }
  }

  double ObjectSpeed() const { return Eigen::Vector3d(data->qvel + object_qvel).norm(); }
  double ObjectAngularSpeed() const { return Eigen::Vector3d(data->qvel + object_qvel + 3).norm(); }

  void LogContacts() {
    const mjModel* m = model.get();
    for (int i = 0; i < data->ncon; ++i) {
      const mjContact& con = data->contact[i];
      if (con.dist > kTouchDistance) continue;
      int gripper = -1, surface = -1;
      bool housing_on_object = false;
      for (const auto& [a, b] : {std::pair{con.geom1, con.geom2}, std::pair{con.geom2, con.geom1}}) {
        if ((a == jaw_geom[0] || a == jaw_geom[1] || a == hand_geom) && is_surface[static_cast<std::size_t>(b)]) {
          gripper = a;
          surface = b;
        }
        if (a == hand_geom && m->geom_bodyid[b] == object_body) housing_on_object = true;
      }
      if (housing_on_object) {
        std::array<mjtNum, 6> force{};
        mj_contactForce(m, data.get(), i, force.data());
        max_housing_force_n = std::max(max_housing_force_n, std::abs(force[0]));
      }
      if (gripper < 0) continue;
      std::array<mjtNum, 6> force{};
      mj_contactForce(m, data.get(), i, force.data());
      const double normal = std::abs(force[0]);
      max_surface_force_n = std::max(max_surface_force_n, normal);
      auto [it, inserted] = contact_log.try_emplace({phase, gripper, surface});
      if (inserted) {
        it->second.phase = phase;
        it->second.gripper_geom = mj_id2name(m, mjOBJ_GEOM, gripper);
        it->second.surface_geom = mj_id2name(m, mjOBJ_GEOM, surface);
        it->second.first_time_s = data->time;
      }
      it->second.max_normal_force_n = std::max(it->second.max_normal_force_n, normal);
    }
  }

  void Step() {
    const double time_before = data->time;
    mj_step(model.get(), data.get());
    CheckStable(time_before);
    LogContacts();
  }

  // MuJoCo drops contacts silently when its buffers are full: a broken invariant.
  void CheckBuffers() const {
    GRASP_CHECK(data->warning[mjWARN_CONTACTFULL].number == 0 && data->warning[mjWARN_CNSTRFULL].number == 0,
                fmt::format("MuJoCo buffers overflowed (contacts {}, constraint rows {}); raise kMaxContacts / "
                            "kMaxConstraintRows", data->warning[mjWARN_CONTACTFULL].lastinfo,
                            data->warning[mjWARN_CNSTRFULL].lastinfo));
  }

  struct Touches {
    bool left = false, right = false, surface = false;
  };
  Touches ObjectTouches() const {
    Touches t;
    for (int i = 0; i < data->ncon; ++i) {
      const mjContact& con = data->contact[i];
      if (con.dist > kTouchDistance) continue;
      for (const auto& [a, b] : {std::pair{con.geom1, con.geom2}, std::pair{con.geom2, con.geom1}}) {
        if (model->geom_bodyid[a] != object_body) continue;
        if (b == jaw_geom[0]) t.left = true;
        if (b == jaw_geom[1]) t.right = true;
        if (is_surface[static_cast<std::size_t>(b)]) t.surface = true;
      }
    }
    return t;
  }

  // Moves the arm target to (p, quat) along a smooth-step profile whose peak
  // speeds are the given bounds. Returns false if it stopped on a hit: a
  // table or playfield contact above hit_force_n, the housing on the object
  // above housing_hit_n.
  bool Move(const Eigen::Vector3d& p_end, const Eigen::Quaterniond& q_end, double speed_mps, double angular_radps,
            double hit_force_n, double housing_hit_n) {
    const Eigen::Vector3d p_start(data->mocap_pos + 3 * mocap);
    const mjtNum* mq = data->mocap_quat + 4 * mocap;
    const Eigen::Quaterniond q_start(mq[0], mq[1], mq[2], mq[3]);
    const double dt = model->opt.timestep;
    const int steps = MoveSteps(p_end - p_start, q_start.angularDistance(q_end), speed_mps, angular_radps, dt, phase);
    for (int k = 1; k <= steps; ++k) {
      const double s = SmoothStep(static_cast<double>(k) / steps);
      SetMocap(p_start + s * (p_end - p_start), q_start.slerp(s, q_end));
      Step();
      if (max_surface_force_n > hit_force_n || max_housing_force_n > housing_hit_n) return false;
    }
    return true;
  }

  bool Wait(double seconds, double hit_force_n, double housing_hit_n) {
    const int steps = WaitSteps(seconds, model->opt.timestep, phase);
    for (int k = 0; k < steps; ++k) {
      Step();
      if (max_surface_force_n > hit_force_n || max_housing_force_n > housing_hit_n) return false;
    }
    return true;
  }

  // Whether p_W is over the bump grid (its extent plus half a pitch around it).
  bool OverPlayfield(const Eigen::Vector3d& p_W) const {
    const PlayfieldOptions& pf = options.cell.table.playfield;
    const Eigen::Vector2d offset = (p_W.head<2>() - pf.centre_W).cwiseAbs();
    const Eigen::Vector2d half = 0.5 * pf.size_m + Eigen::Vector2d::Constant(0.5 * pf.bump_pitch_m);
    return offset.x() <= half.x() && offset.y() <= half.y();
  }

  double TiltOf(const Eigen::Isometry3d& X_WO) const {
    double best = kPi;
    for (const auto& n_O : object.support_normals_O) {
      const double c = std::clamp(-(X_WO.linear() * n_O).z(), -1.0, 1.0);
      best = std::min(best, std::acos(c));
    }
    return best;
  }
};

PhysicsWorld::PhysicsWorld(const SimObject& object, const SceneOptions& options) : impl_(std::make_unique<Impl>()) {
  InstallMujocoHandlers();
  ValidateScene(options);
  if (object.collision_pieces_O.empty()) {
    throw InvalidArgumentError(fmt::format("SimObject '{}' has no collision pieces", object.name));
  }
  impl_->object = object;
  impl_->options = options;
  impl_->mjcf = BuildMjcf(object, options);
  impl_->Build();
}

PhysicsWorld::~PhysicsWorld() = default;
PhysicsWorld::PhysicsWorld(PhysicsWorld&&) noexcept = default;
PhysicsWorld& PhysicsWorld::operator=(PhysicsWorld&&) noexcept = default;

const SceneOptions& PhysicsWorld::Scene() const { return impl_->options; }

const std::string& PhysicsWorld::Mjcf() const { return impl_->mjcf; }

double PhysicsWorld::Tilt(const Eigen::Isometry3d& X_WO) const { return impl_->TiltOf(X_WO); }

DropResult PhysicsWorld::Drop(Rng& rng, const DropOptions& o) {
  ValidateDrop(o);
  ValidateSettle(o.settle);
  const double x = rng.Uniform(o.x_min_m, o.x_max_m);
  const double y = rng.Uniform(o.y_min_m, o.y_max_m);
  const double z = rng.Uniform(o.z_min_m, o.z_max_m);
  const double theta_z = rng.Uniform(o.theta_z_min_rad, o.theta_z_max_rad);
  const double tip_direction = rng.Uniform(0.0, 2.0 * kPi);
  const double tip_angle = rng.Uniform(0.0, o.initial_tilt_max_rad);
  const Eigen::Vector3d tip_axis(std::cos(tip_direction), std::sin(tip_direction), 0.0);
  const Eigen::Matrix3d R_WO = (Eigen::AngleAxisd(theta_z, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(tip_angle, tip_axis)).toRotationMatrix();
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = R_WO;
  X_WO.translation() = Eigen::Vector3d(x, y, z) - R_WO * impl_->object.mass.p_OCm;
  return DropFrom(X_WO, o.settle);
}

DropResult PhysicsWorld::DropFrom(const Eigen::Isometry3d& X_WO_initial, const SettleOptions& o) {
  CheckPose(X_WO_initial, "X_WO_initial");
  ValidateSettle(o);
  Impl& w = *impl_;
  Eigen::Isometry3d X_park = Eigen::Isometry3d::Identity();
  X_park.translation() = kParkPosition_W;
  w.Reset(X_WO_initial, X_park);
  w.phase = "drop";
  DropResult out;
  out.X_WO_initial = X_WO_initial;
  double quiet = 0.0;
  const double dt = w.model->opt.timestep;
  // The clock bounds the loop; the step count bounds it too (with a margin
  // for the rounding of the summed time), so that no state of MuJoCo can
  // keep it going.
  const long long max_steps = static_cast<long long>(std::ceil(o.max_time_s / dt)) + 2;
  bool off_table = false;
  for (long long step = 0; step < max_steps && w.data->time < o.max_time_s; ++step) {
    const double time_before = w.data->time;
    mj_step(w.model.get(), w.data.get());
    w.CheckStable(time_before);
    const mjtNum* p = w.data->qpos + w.object_qpos;
    if (!(std::abs(p[0]) <= kTableHalfSize && std::abs(p[1]) <= kTableHalfSize && p[2] >= -kBelowTable)) {
      off_table = true;
      break;
    }
    const bool slow = w.ObjectSpeed() < o.linear_speed_tol_mps && w.ObjectAngularSpeed() < o.angular_speed_tol_radps;
    quiet = slow ? quiet + dt : 0.0;
    if (quiet >= o.quiet_time_s) {
      out.settled = true;
      break;
    }
  }
  w.CheckBuffers();
  out.sim_time_s = w.data->time;
  out.X_WO = w.ObjectPoseFromQpos();
  out.tilt_rad = w.TiltOf(out.X_WO);
  out.z_axis_tilt_rad = std::acos(std::clamp(out.X_WO.linear()(2, 2), -1.0, 1.0));
  if (off_table) {
    out.status = DropStatus::kOffTable;
  } else if (!out.settled) {
    out.status = DropStatus::kNotSettled;
  } else if (w.options.cell.table.surface == TableSurface::kPlayfield && !w.OverPlayfield(out.X_WO * w.object.mass.p_OCm)) {
    out.status = DropStatus::kOffPlayfield;
  } else {
    out.status = DropStatus::kSettled;
  }
  return out;
}

ExecutionResult PhysicsWorld::ExecuteGrasp(const Eigen::Isometry3d& X_WO, const GraspCommand& grasp,
                                           const ExecutionOptions& o) {
  CheckPose(X_WO, "X_WO");
  CheckPose(grasp.X_WG, "grasp.X_WG");
  if (!grasp.approach_point_W.allFinite()) throw InvalidArgumentError("grasp.approach_point_W is not finite");
  if (!(grasp.approach_point_W.norm() <= kWorkspaceRadius)) {
    throw InvalidArgumentError(fmt::format("grasp.approach_point_W: {:.4g} m from the world origin; must be within {} m",
                                           grasp.approach_point_W.norm(), kWorkspaceRadius));
  }
  RequireRange(o.approach_speed_mps, 0.0, 10.0, "approach_speed_mps", "m/s", true);
  RequireRange(o.lift_speed_mps, 0.0, 10.0, "lift_speed_mps", "m/s", true);
  RequireRange(o.transit_speed_mps, 0.0, 10.0, "transit_speed_mps", "m/s", true);
  RequireRange(o.angular_speed_radps, 0.0, 100.0, "angular_speed_radps", "rad/s", true);
  RequireRange(o.pre_settle_s, 0.0, kMaxPhaseTime, "pre_settle_s", "s");
  RequireRange(o.close_time_s, 0.0, kMaxPhaseTime, "close_time_s", "s", true);
  RequireRange(o.hold_time_s, 0.0, kMaxPhaseTime, "hold_time_s", "s");
  RequireRange(o.lift_m, 0.0, 2.0, "lift_m", "m");
  RequireRange(o.table_hit_force_n, 0.0, 1e4, "table_hit_force_n", "N", true);
  RequireRange(o.housing_hit_force_n, 0.0, 1e6, "housing_hit_force_n", "N", true);
  Impl& w = *impl_;
  // The tip centre goes to the cell's pose position (Table 5-1), the grasp's orientation kept.
  const Eigen::Vector3d& pose_position_W = w.options.cell.pose_station.pose_position_W;
  if (!(pose_position_W.allFinite() && pose_position_W.norm() <= kWorkspaceRadius)) {
    throw InvalidArgumentError(fmt::format(
        "pose_station.pose_position = ({}, {}, {}); must be within {} m of the world origin", pose_position_W.x(),
        pose_position_W.y(), pose_position_W.z(), kWorkspaceRadius));
  }
  {
    // Every phase's length is known now: refuse an endless one before the first step.
    const double dt = w.model->opt.timestep;
    const Eigen::Vector3d p_lift = grasp.X_WG.translation() + Eigen::Vector3d(0.0, 0.0, o.lift_m);
    WaitSteps(o.pre_settle_s, dt, "pre_settle");
    MoveSteps(grasp.X_WG.translation() - grasp.approach_point_W, 0.0, o.approach_speed_mps, o.angular_speed_radps,
              dt, "approach");
    WaitSteps(o.close_time_s, dt, "close");
    MoveSteps(p_lift - grasp.X_WG.translation(), 0.0, o.lift_speed_mps, o.angular_speed_radps, dt, "lift");
    MoveSteps(pose_position_W - p_lift, 0.0, o.transit_speed_mps, o.angular_speed_radps, dt, "transit");
    WaitSteps(o.hold_time_s, dt, "hold");
  }
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Isometry3d X_WA = grasp.X_WG;  // gripper at the approach point
  X_WA.translation() = grasp.approach_point_W;
  const Eigen::Quaterniond q_WG = QuatOf(grasp.X_WG.linear());
  w.Reset(X_WO, X_WA);
  const double z_start = (X_WO * w.object.mass.p_OCm).z();

  ExecutionResult out;
  const double max_open = w.options.cell.gripper.max_opening_m;
  auto opening = [&] { return max_open - w.data->qpos[w.jaw_qpos[0]] - w.data->qpos[w.jaw_qpos[1]]; };
  auto forced_open = [&] { return opening() > max_open + kJawRangeTolerance; };
  auto finish = [&](ExecutionOutcome reason) {
    if (reason == ExecutionOutcome::kHeld && forced_open()) reason = ExecutionOutcome::kJawsForcedOpen;
    out.reason = reason;
    out.held = reason == ExecutionOutcome::kHeld;
    const Eigen::Isometry3d X_WO_now = w.ObjectPoseFromQpos();
    out.X_GO = w.BodyPose(w.hand_body).inverse() * X_WO_now;
    out.lift_m = (X_WO_now * w.object.mass.p_OCm).z() - z_start;
    out.jaw_opening_m = opening();
    out.housing_force_n = w.max_housing_force_n;
    for (const auto& [key, record] : w.contact_log) out.contacts.push_back(record);
    std::sort(out.contacts.begin(), out.contacts.end(),
              [](const auto& a, const auto& b) { return a.first_time_s < b.first_time_s; });
    out.sim_time_s = w.data->time;
    w.CheckBuffers();
    return out;
  };

  // 0. Object at rest, jaws open, gripper at the approach point.
  w.phase = "pre_settle";
  w.max_surface_force_n = 0.0;
  // A stop on a hit: the housing on the object, or a jaw or the housing on the table.
  auto hit = [&] {
    return finish(w.max_housing_force_n > o.housing_hit_force_n ? ExecutionOutcome::kHousingHitObject
                                                                 : ExecutionOutcome::kJawHitTable);
  };
  if (!w.Wait(o.pre_settle_s, o.table_hit_force_n, o.housing_hit_force_n)) return hit();
  // 1. Advance along the approach a = z_G to the tip centre.
  w.phase = "approach";
  if (!w.Move(grasp.X_WG.translation(), q_WG, o.approach_speed_mps, o.angular_speed_radps, o.table_hit_force_n,
              o.housing_hit_force_n)) {
    return hit();
  }
  // 2. Close: aim past full closure, the force range limits the squeeze.
  w.phase = "close";
  const double target = 0.5 * w.options.cell.gripper.max_opening_m + 0.02;
  for (int s = 0; s < 2; ++s) w.data->ctrl[w.jaw_actuator[s]] = target;
  if (!w.Wait(o.close_time_s, o.table_hit_force_n, o.housing_hit_force_n)) return hit();
  {
    const Impl::Touches t = w.ObjectTouches();
    if (!(t.left && t.right)) return finish(ExecutionOutcome::kNothingBetweenJaws);
    if (forced_open()) return finish(ExecutionOutcome::kJawsForcedOpen);
  }
  const Eigen::Isometry3d X_GO_closed = w.BodyPose(w.hand_body).inverse() * w.ObjectPoseFromQpos();
  auto held_now = [&] {
    const Impl::Touches t = w.ObjectTouches();
    return t.left && t.right && !t.surface;
  };
  // 3. Lift along +z_w. Contacts are still logged, no longer a stop.
  w.phase = "lift";
  w.Move(grasp.X_WG.translation() + Eigen::Vector3d(0.0, 0.0, o.lift_m), q_WG, o.lift_speed_mps,
         o.angular_speed_radps, inf, inf);
  if (!held_now()) return finish(ExecutionOutcome::kSlipped);
  // 4. To the pose position, keeping the grasp's orientation.
  w.phase = "transit";
  w.Move(pose_position_W, q_WG, o.transit_speed_mps, o.angular_speed_radps, inf, inf);
  if (!held_now()) return finish(ExecutionOutcome::kDroppedInTransit);
  // 5. Hold.
  w.phase = "hold";
  w.Wait(o.hold_time_s, inf, inf);
  const bool held = held_now();
  const Eigen::Isometry3d X_GO_end = w.BodyPose(w.hand_body).inverse() * w.ObjectPoseFromQpos();
  out.slip_m = (X_GO_end.translation() - X_GO_closed.translation()).norm();
  out.slip_angle_rad = Eigen::AngleAxisd(X_GO_closed.linear().transpose() * X_GO_end.linear()).angle();
  return finish(held ? ExecutionOutcome::kHeld : ExecutionOutcome::kSlipped);
}

std::vector<DropResult> RunDrops(const SimObject& object, const SceneOptions& scene, std::uint64_t seed, int count,
                                 const DropOptions& options) {
  if (count < 0) throw InvalidArgumentError(fmt::format("RunDrops: count = {}; must be >= 0", count));
  PhysicsWorld world(object, scene);
  Rng rng(seed);
  std::vector<DropResult> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) out.push_back(world.Drop(rng, options));
  return out;
}

std::vector<double> RestingTilts(const SimObject& object, const SceneOptions& scene, std::uint64_t seed, int count,
                                 const DropOptions& options) {
  std::vector<double> tilts;
  for (const DropResult& r : RunDrops(object, scene, seed, count, options)) tilts.push_back(r.tilt_rad);
  return tilts;
}

void ValidateRepeatabilityOptions(const RepeatabilityOptions& o) {
  if (!(std::isfinite(o.position_stddev_m) && o.position_stddev_m >= 0.0)) {
    throw InvalidArgumentError(
        fmt::format("repeatability.position_stddev_m = {}: must be finite and >= 0", o.position_stddev_m));
  }
  if (!(std::isfinite(o.rotation_stddev_rad) && o.rotation_stddev_rad >= 0.0)) {
    throw InvalidArgumentError(
        fmt::format("repeatability.rotation_stddev_rad = {}: must be finite and >= 0", o.rotation_stddev_rad));
  }
}

GraspCommand PerturbGraspCommand(const GraspCommand& command, const RepeatabilityOptions& o, Rng& rng) {
  ValidateRepeatabilityOptions(o);
  if (o.position_stddev_m == 0.0 && o.rotation_stddev_rad == 0.0) return command;
  Eigen::Vector3d dp, dtheta;
  for (int k = 0; k < 3; ++k) dp[k] = rng.Normal(0.0, o.position_stddev_m);
  for (int k = 0; k < 3; ++k) dtheta[k] = rng.Normal(0.0, o.rotation_stddev_rad);
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  const double angle = dtheta.norm();
  if (angle > 0.0) delta.linear() = Eigen::AngleAxisd(angle, dtheta / angle).toRotationMatrix();
  delta.translation() = dp;
  GraspCommand out;
  out.X_WG = command.X_WG * delta;
  out.approach_point_W = out.X_WG * (command.X_WG.inverse() * command.approach_point_W);
  return out;
}

namespace {

double Percentile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

}  // namespace

TiltDistribution SummarizeTilts(const std::vector<DropResult>& drops, double tilted_threshold_rad, double bin_width_rad,
                                int bins) {
  if (!(tilted_threshold_rad >= 0.0 && std::isfinite(tilted_threshold_rad))) {
    throw InvalidArgumentError(fmt::format("tilted_threshold_rad = {}: must be finite and >= 0", tilted_threshold_rad));
  }
  if (!(bin_width_rad > 0.0 && std::isfinite(bin_width_rad))) {
    throw InvalidArgumentError(fmt::format("bin_width_rad = {}: must be positive and finite", bin_width_rad));
  }
  if (bins < 1) throw InvalidArgumentError(fmt::format("bins = {}: must be >= 1", bins));
  TiltDistribution d;
  d.tilted_threshold_rad = tilted_threshold_rad;
  d.bin_width_rad = bin_width_rad;
  d.counts.assign(static_cast<std::size_t>(bins), 0);
  d.drops = static_cast<int>(drops.size());
  if (drops.empty()) return d;
  std::vector<double> tilts;
  double sum = 0.0;
  for (const DropResult& r : drops) {
    d.settled += r.settled ? 1 : 0;
    d.tilted += r.tilt_rad > tilted_threshold_rad ? 1 : 0;
    tilts.push_back(r.tilt_rad);
    sum += r.tilt_rad;
    const int bin = std::min(bins - 1, static_cast<int>(std::floor(std::max(0.0, r.tilt_rad) / bin_width_rad)));
    ++d.counts[static_cast<std::size_t>(bin)];
  }
  std::sort(tilts.begin(), tilts.end());
  d.min_rad = tilts.front();
  d.p10_rad = Percentile(tilts, 0.10);
  d.p25_rad = Percentile(tilts, 0.25);
  d.median_rad = Percentile(tilts, 0.50);
  d.p75_rad = Percentile(tilts, 0.75);
  d.p90_rad = Percentile(tilts, 0.90);
  d.max_rad = tilts.back();
  d.mean_rad = sum / static_cast<double>(tilts.size());
  return d;
}

namespace internal {

Eigen::Matrix3Xd MujocoCollisionVertices(const Eigen::Matrix3Xd& vertices, Eigen::Index max_vertices) {
  if (vertices.cols() <= max_vertices) return vertices;  // every mesh of normal size: exactly as given
  const Eigen::Vector3d lo = vertices.rowwise().minCoeff();
  const Eigen::Vector3d hi = vertices.rowwise().maxCoeff();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double extent = (hi - lo).maxCoeff();
  // Vertex clustering: in each cubic cell keep the vertex farthest from the
  // centre (the one that matters for the convex hull); grow the cell until at
  // most max_vertices remain. The kept points are input vertices, so their
  // hull lies inside the true hull, by less than a cell's diagonal.
  double cell = extent / std::sqrt(static_cast<double>(max_vertices));  // a surface: cells ~ (extent / cell)^2
  while (true) {
    std::map<std::array<std::int64_t, 3>, Eigen::Index> best;
    for (Eigen::Index v = 0; v < vertices.cols(); ++v) {
      const Eigen::Vector3d q = (vertices.col(v) - lo) / cell;
      const std::array<std::int64_t, 3> key = {static_cast<std::int64_t>(q.x()), static_cast<std::int64_t>(q.y()),
                                               static_cast<std::int64_t>(q.z())};
      const auto [it, inserted] = best.try_emplace(key, v);
      if (!inserted && (vertices.col(v) - centre).squaredNorm() > (vertices.col(it->second) - centre).squaredNorm()) {
        it->second = v;
      }
    }
    if (static_cast<Eigen::Index>(best.size()) <= max_vertices) {
      std::vector<Eigen::Index> kept;
      kept.reserve(best.size());
      for (const auto& entry : best) kept.push_back(entry.second);
      std::sort(kept.begin(), kept.end());  // input order: deterministic, independent of the map
      Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(kept.size()));
      for (std::size_t i = 0; i < kept.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = vertices.col(kept[i]);
      return out;
    }
    cell *= 1.25;
  }
}

}  // namespace internal
}  // namespace grasp
