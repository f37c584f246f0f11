#include "grasp/sim/mass_properties.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/sim/sim_object.hpp"
#include "test_meshes.hpp"

namespace grasp {
namespace {

// Sums of a few dozen products of O(0.1 m) coordinates: relative round-off ~1e-15.
constexpr double kRelTol = 1e-12;

using test::Box;

TEST(MassProperties, BoxMatchesAnalyticInertia) {
  const double a = 0.085, b = 0.057, c = 0.040, mass = 0.057;
  const Eigen::Vector3d lo(0.1, -0.2, 0.03);  // off the origin: the shift to Cm is exercised
  const MassProperties mp = ComputeMassProperties({Box(lo, lo + Eigen::Vector3d(a, b, c))}, mass);
  EXPECT_NEAR(mp.volume_m3, a * b * c, kRelTol * a * b * c);
  // 1e-15 m: a few ulps of the 0.2 m coordinates.
  EXPECT_NEAR((mp.p_OCm - (lo + 0.5 * Eigen::Vector3d(a, b, c))).norm(), 0.0, 1e-15);
  const Eigen::Vector3d expected(mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mp.I_Cm_O(i, i), expected(i), kRelTol * expected(i)) << i;
  EXPECT_NEAR((mp.I_Cm_O - Eigen::Matrix3d(expected.asDiagonal())).norm(), 0.0, kRelTol * expected.norm());
}

TEST(MassProperties, TwoPiecesEqualOneBox) {
  const Eigen::Vector3d lo(0, 0, 0), hi(0.06, 0.05, 0.02);
  const MassProperties whole = ComputeMassProperties({Box(lo, hi)}, 0.2);
  const MassProperties split =
      ComputeMassProperties({Box(lo, Eigen::Vector3d(0.03, 0.05, 0.02)), Box(Eigen::Vector3d(0.03, 0, 0), hi)}, 0.2);
  EXPECT_NEAR((whole.I_Cm_O - split.I_Cm_O).norm(), 0.0, kRelTol * whole.I_Cm_O.norm());
  // 1e-15 m: a few ulps of the 0.05 m coordinates.
  EXPECT_NEAR((whole.p_OCm - split.p_OCm).norm(), 0.0, 1e-15);
}

TEST(MassProperties, RejectsBadInput) {
  EXPECT_THROW(ComputeMassProperties({}, 1.0), InvalidArgumentError);
  EXPECT_THROW(ComputeMassProperties({Box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones())}, -1.0),
               InvalidArgumentError);
  TriangleMesh inside_out = Box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  EXPECT_THROW(ComputeMassProperties({inside_out}, 1.0), InvalidArgumentError);
}

TEST(SimObject, ThesisBlockHasSixSupportFacesAndThesisMass) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  EXPECT_EQ(block.support_normals_O.size(), 6u);
  EXPECT_DOUBLE_EQ(block.mass.mass_kg, 0.057);
  EXPECT_NEAR(block.mass.p_OCm.z(), 0.020, 1e-12);  // o at the bottom face centre
}

TEST(SimObject, ThesisNutInertiaFromPieces) {
  // Hexagonal prism minus a cylinder about the axis: Izz bounded by the solid
  // prism (smaller) and by a thin ring at the outer radius (larger).
  const SimObject nut = MakeSimThesisObject(ThesisObject::kHexNut);
  EXPECT_DOUBLE_EQ(nut.mass.mass_kg, 0.42);
  const double izz = nut.mass.I_Cm_O(2, 2);
  const double across_flats = 0.055, bore_radius = 0.015;
  EXPECT_GT(izz, 0.42 * bore_radius * bore_radius);  // more than all mass at the bore
  EXPECT_LT(izz, 0.42 * std::pow(across_flats / std::sqrt(3.0), 2));  // less than all mass at the corners
  EXPECT_NEAR(nut.mass.I_Cm_O(0, 1), 0.0, 1e-9);
}

TEST(SimObject, LoadsYcbFoamBrickIgnoringFileInertia) {
  const std::filesystem::path dir = std::filesystem::path(GRASP_SHARED_DIR) / "objects" / "ycb";
  ASSERT_TRUE(std::filesystem::exists(dir / "masses.json")) << "no YCB objects at " << dir << " (../shared beside the checkout)";
  const SimObject brick = LoadYcbObject(dir, "foam_brick");
  EXPECT_EQ(brick.collision_pieces_O.size(), 4u);
  EXPECT_DOUBLE_EQ(brick.mass.mass_kg, 0.028);
  // A 28 g brick of ~5-8 cm: inertia of order 1e-5 kg·m², not the file's 1e-3.
  EXPECT_LT(brick.mass.I_Cm_O.diagonal().maxCoeff(), 1e-4);
  EXPECT_GT(brick.mass.I_Cm_O.diagonal().minCoeff(), 1e-6);
  EXPECT_THROW(LoadYcbObject(dir, "no_such_object"), FileError);
}

}  // namespace
}  // namespace grasp
