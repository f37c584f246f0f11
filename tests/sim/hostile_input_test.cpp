// Hostile input to the simulator (issue 8): absurd options refused up front by
// name, meshes that are not closed solids refused (an inside-out one turned
// outward), MuJoCo's warnings and errors turned into one-line errors without
// a log file, every loop bounded, and the fast support normals equal to the
// brute-force ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/core/workcell_model.hpp"
#include "grasp/sim/sim_object.hpp"
#include "test_meshes.hpp"

using grasp::testing::ThrownMessage;
using grasp::testing::ThrowsWithOneLineMessage;

namespace grasp {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "grasp_sim_tests" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

using test::Box;

TriangleMesh CentredBox(double a, double b, double c) {
  return Box(Eigen::Vector3d(-a / 2, -b / 2, -c / 2), Eigen::Vector3d(a / 2, b / 2, c / 2));
}

// A closed outward UV sphere of 2 · n · (n − 1) triangles.
TriangleMesh UvSphere(double radius, int n) {
  TriangleMesh m;
  m.vertices.resize(3, 2 + (n - 1) * n);
  m.vertices.col(0) << 0, 0, radius;
  for (int i = 1; i < n; ++i) {
    const double theta = std::numbers::pi * i / n;
    for (int j = 0; j < n; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / n;
      m.vertices.col(1 + (i - 1) * n + j) << radius * std::sin(theta) * std::cos(phi),
          radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta);
    }
  }
  const int south = 1 + (n - 1) * n;
  m.vertices.col(south) << 0, 0, -radius;
  const auto ring = [n](int i, int j) { return 1 + (i - 1) * n + (j % n); };
  for (int j = 0; j < n; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < n - 1; ++i) {
    for (int j = 0; j < n; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < n; ++j) m.triangles.push_back({south, ring(n - 1, j + 1), ring(n - 1, j)});
  return m;
}

std::filesystem::path WriteObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  std::ofstream out(path);
  out.precision(17);
  for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v) {
    out << "v " << mesh.vertices(0, v) << ' ' << mesh.vertices(1, v) << ' ' << mesh.vertices(2, v) << '\n';
  }
  for (const auto& t : mesh.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return path;
}

// The support normals as they were computed before (O(triangles × vertices)):
// every triangle tested against every vertex, duplicates by a linear scan.
std::vector<Eigen::Vector3d> BruteForceSupportNormals(const std::vector<TriangleMesh>& pieces) {
  std::size_t total = 0;
  for (const auto& p : pieces) total += p.num_vertices();
  Eigen::Matrix3Xd all(3, static_cast<Eigen::Index>(total));
  Eigen::Index col = 0;
  for (const auto& p : pieces) {
    all.middleCols(col, p.vertices.cols()) = p.vertices;
    col += p.vertices.cols();
  }
  std::vector<Eigen::Vector3d> normals;
  for (const auto& piece : pieces) {
    for (std::size_t t = 0; t < piece.num_triangles(); ++t) {
      if (TriangleArea(piece, t) < 1e-8) continue;
      const Eigen::Vector3d n = TriangleNormal(piece, t);
      const double offset = n.dot(piece.vertices.col(piece.triangles[t][0]));
      if ((n.transpose() * all).maxCoeff() - offset > 1e-4) continue;
      bool known = false;
      for (const auto& m : normals) known = known || 1.0 - m.dot(n) < 1e-9;
      if (!known) normals.push_back(n);
    }
  }
  return normals;
}

// ------------------------------------------------------------ options

TEST(HostileOptions, GripperOutOfRangeIsRefusedByNameBeforeAnyModel) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  for (const double opening : {1e6, 1e300, 0.0, -0.07, 0.31, kNaN, kInf}) {
    SceneOptions scene;
    scene.cell.gripper.max_opening_m = opening;
    EXPECT_TRUE(
        ThrowsWithOneLineMessage<InvalidArgumentError>([&] { PhysicsWorld(block, scene); }, "gripper.max_opening_m"));
  }
  SceneOptions wide;
  wide.cell.gripper.max_opening_m = 0.3;  // the top of the range still builds
  EXPECT_NO_THROW(PhysicsWorld(block, wide));
  const auto gripper = [&](auto set, const char* field) {
    SceneOptions scene;
    set(scene.cell.gripper);
    EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { PhysicsWorld(block, scene); }, field));
  };
  gripper([](GripperModel& g) { g.jaw_depth_m = 2.0; }, "gripper.jaw_depth_m");
  gripper([](GripperModel& g) { g.jaw_width_m = kNaN; }, "gripper.jaw_width_m");
  gripper([](GripperModel& g) { g.jaw_thickness_m = 1e300; }, "gripper.jaw_thickness_m");
  gripper([](GripperModel& g) { g.grip_force_n = 1e9; }, "gripper.grip_force_n");
  gripper([](GripperModel& g) { g.grip_force_n = -kInf; }, "gripper.grip_force_n");
  SceneOptions scene;
  scene.contact.timestep_s = kNaN;
  EXPECT_TRUE(
      ThrowsWithOneLineMessage<InvalidArgumentError>([&] { PhysicsWorld(block, scene); }, "contact.timestep_s"));
}

TEST(HostileOptions, PlayfieldOutOfRangeIsRefusedByNameWithoutAllocating) {
  const auto refused = [](auto set, const char* field) {
    PlayfieldOptions p;
    set(p);
    EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakePlayfieldBumps(p); }, field));
  };
  // 1e-9 m would be 3e8 × 4e8 bumps: refused before any is made.
  refused([](PlayfieldOptions& p) { p.bump_pitch_m = 1e-9; }, "playfield.bump_pitch_m");
  refused([](PlayfieldOptions& p) { p.bump_pitch_m = 5e-324; }, "playfield.bump_pitch_m");
  refused([](PlayfieldOptions& p) { p.bump_pitch_m = kNaN; }, "playfield.bump_pitch_m");
  refused([](PlayfieldOptions& p) { p.bump_radius_m = 1.0; }, "playfield.bump_radius_m");
  refused([](PlayfieldOptions& p) { p.bump_radius_m = 0.0201; }, "playfield.bump_radius_m");  // > pitch / 2
  refused([](PlayfieldOptions& p) { p.bump_height_max_m = kNaN; }, "playfield.bump_height_min_m");
  refused([](PlayfieldOptions& p) { p.bump_height_max_m = 0.031; }, "bump_height_max_m");  // > 2 × radius
  refused([](PlayfieldOptions& p) { p.bump_jitter_m = kInf; }, "playfield.bump_jitter_m");
  refused([](PlayfieldOptions& p) { p.bump_jitter_m = 0.021; }, "playfield.bump_jitter_m");
  refused([](PlayfieldOptions& p) { p.size_m.x() = 1e300; }, "playfield.size_m.x");
  refused([](PlayfieldOptions& p) { p.centre_W.y() = kNaN; }, "playfield.centre_W");
  // The layouts measured in docs/sim.md stay valid.
  for (const auto& [pitch, radius, lo, hi] : std::vector<std::array<double, 4>>{
           {0.040, 0.015, 0.006, 0.016}, {0.035, 0.015, 0.006, 0.018}, {0.030, 0.015, 0.004, 0.012},
           {0.025, 0.012, 0.004, 0.010}, {0.040, 0.015, 0.006, 0.022}}) {
    PlayfieldOptions p;
    p.bump_pitch_m = pitch;
    p.bump_radius_m = radius;
    p.bump_height_min_m = lo;
    p.bump_height_max_m = hi;
    EXPECT_NO_THROW(ValidatePlayfieldOptions(p)) << pitch << " " << radius;
  }
}

TEST(HostileOptions, DropAndExecutionOptionsAreBoundedSoNoLoopRunsAway) {
  PhysicsWorld world(MakeSimThesisObject(ThesisObject::kRectangularBlock), SceneOptions{});
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() << -0.545, 0.0, 0.1;
  SettleOptions forever;
  forever.max_time_s = 1e9;
  EXPECT_TRUE(
      ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.DropFrom(X_WO, forever); }, "settle.max_time_s"));
  SettleOptions nan_quiet;
  nan_quiet.quiet_time_s = kNaN;
  EXPECT_TRUE(
      ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.DropFrom(X_WO, nan_quiet); }, "settle.quiet_time_s"));
  DropOptions far;
  far.x_min_m = -1e300;
  Rng rng(1);
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.Drop(rng, far); }, "drop.x"));
  Eigen::Isometry3d X_far = X_WO;
  X_far.translation().x() = 1e12;
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.DropFrom(X_far); }, "X_WO_initial"));

  GraspCommand grasp;
  grasp.X_WG.translation() << -0.545, 0.0, 0.02;
  grasp.approach_point_W << -0.545, 0.0, 0.12;
  GraspCommand distant = grasp;
  distant.approach_point_W.z() = 1e6;
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.ExecuteGrasp(X_WO, distant); },
                                                             "grasp.approach_point_W"));
  ExecutionOptions slow;
  slow.approach_speed_mps = 1e-9;  // 0.1 m would take 1.5e8 s
  EXPECT_TRUE(
      ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.ExecuteGrasp(X_WO, grasp, slow); }, "approach move"));
  ExecutionOptions long_hold;
  long_hold.hold_time_s = 1e7;
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.ExecuteGrasp(X_WO, grasp, long_hold); },
                                                             "hold_time_s"));
  ExecutionOptions nan_lift;
  nan_lift.lift_m = kNaN;
  EXPECT_TRUE(
      ThrowsWithOneLineMessage<InvalidArgumentError>([&] { world.ExecuteGrasp(X_WO, grasp, nan_lift); }, "lift_m"));
}

// ------------------------------------------------------------ drop status

TEST(DropStatus, SettledNotSettledOffPlayfieldAndOffTable) {
  PhysicsWorld world(MakeSimThesisObject(ThesisObject::kRectangularBlock), SceneOptions{});
  Rng rng(3);
  const DropResult normal = world.Drop(rng);
  EXPECT_TRUE(normal.settled);
  EXPECT_EQ(normal.status, DropStatus::kSettled);

  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() << -0.545, 0.0, 0.2;
  SettleOptions short_time;
  short_time.max_time_s = 0.05;  // still falling
  const DropResult falling = world.DropFrom(X_WO, short_time);
  EXPECT_FALSE(falling.settled);
  EXPECT_EQ(falling.status, DropStatus::kNotSettled);
  EXPECT_STREQ(DropStatusName(falling.status), "not_settled");

  X_WO.translation() << 0.5, 0.5, 0.05;  // on the bare table, far from the bumps
  const DropResult beside = world.DropFrom(X_WO);
  EXPECT_TRUE(beside.settled);
  EXPECT_EQ(beside.status, DropStatus::kOffPlayfield);

  X_WO.translation() << 2.5, 0.0, 0.05;  // beyond the 4 × 4 m table: stops at once
  const DropResult off = world.DropFrom(X_WO);
  EXPECT_EQ(off.status, DropStatus::kOffTable);
  EXPECT_FALSE(off.settled);
  EXPECT_LT(off.sim_time_s, 0.01);
}

// ------------------------------------------------------------ objects and meshes

TEST(HostileObjects, MassSizeAndInertiaOutOfRangeAreRefusedByName) {
  const TriangleMesh box = CentredBox(0.085, 0.057, 0.040);
  for (const double mass : {0.0, -1.0, 1e300, kNaN, kInf, 1e-4, 21.0}) {
    EXPECT_TRUE(
        ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakeSimObject("box", box, {box}, mass); }, "mass_kg"));
  }
  EXPECT_NO_THROW(MakeSimObject("box", box, {box}, kMinSimObjectMassKg));
  EXPECT_NO_THROW(MakeSimObject("box", box, {box}, kMaxSimObjectMassKg));
  const TriangleMesh two_km = CentredBox(2000.0, 1000.0, 500.0);
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakeSimObject("huge", two_km, {two_km}, 1.0); },
                                                             "largest bounding-box extent 2000 m"));
  const TriangleMesh speck = CentredBox(1e-4, 1e-4, 1e-4);
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakeSimObject("speck", speck, {speck}, 0.01); },
                                                             "largest bounding-box extent 0.0001 m"));
  TriangleMesh far = box;
  far.vertices.colwise() += Eigen::Vector3d(50.0, 0.0, 0.0);
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakeSimObject("far", far, {far}, 0.1); },
                                                             "from the object frame's origin"));
  const TriangleMesh needle = CentredBox(0.45, 0.0002, 0.0002);
  EXPECT_TRUE(ThrowsWithOneLineMessage<InvalidArgumentError>([&] { MakeSimObject("needle", needle, {needle}, 0.01); },
                                                             "too thin for the simulator"));
  TriangleMesh nan_vertex = box;
  nan_vertex.vertices(0, 3) = kNaN;
  EXPECT_THROW(MakeSimObject("nan", nan_vertex, {nan_vertex}, 0.1), Error);
}

TEST(HostileMeshes, OpenMixedAndFlatMeshFilesAreRefusedNamingTheFile) {
  const std::filesystem::path dir = ScratchDir();
  TriangleMesh open_box = CentredBox(0.05, 0.05, 0.05);
  open_box.triangles.resize(10);
  const auto open_path = WriteObj(dir / "open_box.obj", open_box);
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { LoadSimObjectFromMesh(open_path, 0.1); }),
              AllOf(StartsWith(open_path.string()), HasSubstr("4 of 17 edges")));

  TriangleMesh two = CentredBox(0.05, 0.05, 0.05);
  two.triangles.resize(2);
  const auto two_path = WriteObj(dir / "two.obj", two);
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { LoadSimObjectFromMesh(two_path, 0.1); }),
              StartsWith(two_path.string()));

  TriangleMesh mixed = CentredBox(0.05, 0.05, 0.05);
  std::swap(mixed.triangles[4][1], mixed.triangles[4][2]);
  const auto mixed_path = WriteObj(dir / "mixed.obj", mixed);
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { LoadSimObjectFromMesh(mixed_path, 0.1); }),
              AllOf(StartsWith(mixed_path.string()), HasSubstr("not consistently oriented: 3 of 18 edges")));

  // A tiny closed cube used to reach MuJoCo ("inertia must have positive
  // eigenvalues", two lines); now our own one line names the file and the size.
  const auto tiny_path = WriteObj(dir / "tiny.obj", CentredBox(1e-4, 1e-4, 1e-4));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { LoadSimObjectFromMesh(tiny_path, 0.1); }),
              AllOf(StartsWith(tiny_path.string()), HasSubstr("largest bounding-box extent"), Not(HasSubstr("\n"))));

  const auto ok_path = WriteObj(dir / "cube.obj", CentredBox(0.05, 0.05, 0.05));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { LoadSimObjectFromMesh(ok_path, 1e300); }),
              AllOf(StartsWith(ok_path.string()), HasSubstr("mass_kg = 1e+300")));
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { LoadSimObjectFromMesh(ok_path, 0.1, {open_path}); }),
              StartsWith(open_path.string()));
}

TEST(HostileMeshes, AnInsideOutMeshIsTurnedOutwardAndNoted) {
  const std::filesystem::path dir = ScratchDir();
  const TriangleMesh cube = CentredBox(0.05, 0.04, 0.03);
  const auto outward_path = WriteObj(dir / "outward.obj", cube);
  const auto inward_path = WriteObj(dir / "inward.obj", FlipTriangles(cube));
  const SimObject outward = LoadSimObjectFromMesh(outward_path, 0.1);
  const SimObject inward = LoadSimObjectFromMesh(inward_path, 0.1);
  EXPECT_TRUE(outward.notes.empty());
  ASSERT_EQ(inward.notes.size(), 1u);
  EXPECT_THAT(inward.notes[0], AllOf(StartsWith(inward_path.string()), HasSubstr("reversed")));
  EXPECT_EQ(inward.collision_pieces_O[0].triangles, cube.triangles);
  EXPECT_EQ(inward.visual_mesh_O.triangles, cube.triangles);
  EXPECT_EQ(inward.mass.volume_m3, outward.mass.volume_m3);
  EXPECT_EQ(inward.mass.I_Cm_O, outward.mass.I_Cm_O);
  EXPECT_EQ(inward.support_normals_O, outward.support_normals_O);
  EXPECT_EQ(inward.support_normals_O.size(), 6u);
}

// ------------------------------------------------------------ support normals

TEST(SupportNormals, EqualTheBruteForceOnesForThesisObjectsAndASphere) {
  for (const ThesisObject object : kAllThesisObjects) {
    const SimObject sim = MakeSimThesisObject(object);
    EXPECT_EQ(sim.support_normals_O, BruteForceSupportNormals(sim.collision_pieces_O)) << ThesisObjectName(object);
  }
  // 3120 triangles; the two of each quad between rings are coplanar: 1600 faces.
  const TriangleMesh sphere = UvSphere(0.03, 40);
  const SimObject ball = MakeSimObject("ball", sphere, {sphere}, 0.1);
  EXPECT_EQ(ball.support_normals_O, BruteForceSupportNormals({sphere}));
  EXPECT_EQ(ball.support_normals_O.size(), 1600u);
}

TEST(SupportNormals, ALargeSphereIsNearLinear) {
  // 2 · 160 · 159 = 50880 triangles, 25442 vertices: 1.3e9 vertex tests the
  // old way; the tree needs a few dozen per triangle. Checked by result, not time.
  const TriangleMesh sphere = UvSphere(0.04, 160);
  const SimObject ball = MakeSimObject("ball", sphere, {sphere}, 0.1);
  EXPECT_EQ(ball.support_normals_O.size(), 160u * 158u + 2u * 160u);
  // normalised in double: ulps of 1.
  for (const auto& n : ball.support_normals_O) EXPECT_NEAR(n.norm(), 1.0, 1e-12);
}

// ------------------------------------------------------------ MuJoCo's handlers

TEST(MujocoHandlers, WarningsLeaveNoLogFileAndErrorsThrowOneLine) {
  const std::filesystem::path dir = ScratchDir();
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  PhysicsWorld world(MakeSimThesisObject(ThesisObject::kCube), SceneOptions{});  // installs the handlers
  mju_warning("a test warning\nsecond line");
  EXPECT_THAT(ThrownMessage<SimulationError>([] { mju_error("a test error\nsecond line"); }),
              AllOf(StartsWith("MuJoCo error: a test error second line"), Not(HasSubstr("\n"))));
  // MuJoCo still works after an error was thrown through it.
  Rng rng(5);
  EXPECT_TRUE(world.Drop(rng).settled);
  EXPECT_FALSE(std::filesystem::exists(dir / "MUJOCO_LOG.TXT"));
  std::filesystem::current_path(before);
}

}  // namespace
}  // namespace grasp
