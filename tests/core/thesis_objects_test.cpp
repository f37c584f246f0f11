#include "grasp/core/thesis_objects.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"
#include "grasp/core/resting_pose.hpp"

using grasp::testing::IsApprox;
using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kMm = 1e-3;
constexpr double kMm2 = 1e-6;
constexpr double kMm3 = 1e-9;
// Volumes and areas are sums of a few hundred products of values ~0.05 m;
// double rounding leaves them within a few hundred ulps.
constexpr double kRelativeTolerance = 1e-12;
// Coordinates of size ~0.05 m after a handful of operations.
constexpr double kPositionTolerance = 1e-15;
// A winding number is an integer; its floating-point sum of solid angles is
// off by rounding only.
constexpr double kWindingTolerance = 1e-6;

// Generalised winding number of a closed mesh around p: the sum of the solid
// angles of its triangles seen from p (Van Oosterom and Strackee) over 4 pi;
// 1 inside an outward-oriented solid, 0 outside. Independent of the library.
double WindingNumber(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double total = 0.0;
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices.col(tri[0]) - p;
    const Eigen::Vector3d b = mesh.vertices.col(tri[1]) - p;
    const Eigen::Vector3d c = mesh.vertices.col(tri[2]) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * std::numbers::pi);
}

// The analytic values each mesh must reproduce, from the dimensions of
// docs/objects.md, worked out independently of the mesh construction.
struct Expected {
  ThesisObject object;
  const char* name;
  double mass_kg;
  double volume_m3;
  double area_m2;
  Eigen::Vector3d centroid;  // of the solid, in frame o
  Eigen::Vector3d box_min;
  Eigen::Vector3d box_max;
  std::size_t pieces;
};

std::vector<Expected> AllExpected() {
  std::vector<Expected> all;
  all.push_back({ThesisObject::kRectangularBlock,
                 "block",
                 0.057,
                 85 * 57 * 40 * kMm3,
                 2 * (85 * 57 + 85 * 40 + 57 * 40) * kMm2,
                 {0, 0, 20 * kMm},
                 {-42.5 * kMm, -28.5 * kMm, 0},
                 {42.5 * kMm, 28.5 * kMm, 40 * kMm},
                 1});
  const double a = 50.5 * kMm;
  all.push_back({ThesisObject::kCube,
                 "cube",
                 0.1376,
                 a * a * a,
                 6 * a * a,
                 {0, 0, a / 2},
                 {-a / 2, -a / 2, 0},
                 {a / 2, a / 2, a},
                 1});
  {
    // L: a 60 x 20 foot (centre (30, 10)) and a 20 x 25 upright (centre (10, 32.5)),
    // drawn from the outer corner, then shifted by -(30, 22.5) to centre the 60 x 45 box.
    const double foot = 60 * 20, upright = 20 * 25, profile = foot + upright;
    const double cx = (foot * 30 + upright * 10) / profile - 30;
    const double cy = (foot * 10 + upright * 32.5) / profile - 22.5;
    const double perimeter = 2 * (60 + 45);  // an L's perimeter equals its bounding rectangle's
    all.push_back({ThesisObject::kLBlock,
                   "l_block",
                   0.0164,
                   profile * 25 * kMm3,
                   (2 * profile + perimeter * 25) * kMm2,
                   {cx * kMm, cy * kMm, 12.5 * kMm},
                   {-30 * kMm, -22.5 * kMm, 0},
                   {30 * kMm, 22.5 * kMm, 25 * kMm},
                   2});
  }
  {
    // T: a 60 x 20 bar (centre y = 40) on a 20 x 30 stem (centre y = 15), shifted by -(30, 25).
    const double bar = 60 * 20, stem = 20 * 30, profile = bar + stem;
    const double cy = (bar * 40 + stem * 15) / profile - 25;
    const double perimeter = 60 + 2 * 20 + 2 * 20 + 2 * 30 + 20;  // top, bar ends, bar undersides, stem sides, foot
    all.push_back({ThesisObject::kTBlock,
                   "t_block",
                   0.0204,
                   profile * 25 * kMm3,
                   (2 * profile + perimeter * 25) * kMm2,
                   {0, cy * kMm, 12.5 * kMm},
                   {-30 * kMm, -25 * kMm, 0},
                   {30 * kMm, 25 * kMm, 25 * kMm},
                   2});
  }
  {
    // Nut: regular hexagon 55 across flats minus a regular 24-gon inscribed in the 15 mm bore circle.
    const double flats = 55, side = flats / std::sqrt(3.0), thickness = 28, r = 15;
    const int n = kHexNutBoreSegments;
    const double hexagon = std::sqrt(3.0) / 2 * flats * flats;
    const double bore = 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n);
    const double bore_perimeter = n * 2 * r * std::sin(std::numbers::pi / n);
    all.push_back({ThesisObject::kHexNut,
                   "hex_nut",
                   0.42,
                   (hexagon - bore) * thickness * kMm3,
                   (2 * (hexagon - bore) + (6 * side + bore_perimeter) * thickness) * kMm2,
                   {0, 0, thickness / 2 * kMm},
                   {-side * kMm, -flats / 2 * kMm, 0},
                   {side * kMm, flats / 2 * kMm, thickness * kMm},
                   static_cast<std::size_t>(n)});
  }
  return all;
}

// Names the case in failure messages instead of dumping its bytes.
void PrintTo(const Expected& value, std::ostream* os) { *os << value.name; }

class ThesisObjectTest : public ::testing::TestWithParam<Expected> {};

TEST_P(ThesisObjectTest, MatchesTheAnalyticGeometry) {
  const Expected& e = GetParam();
  const ObjectModel model = MakeThesisObject(e.object);
  EXPECT_EQ(model.name, e.name);
  EXPECT_EQ(model.mass_kg, e.mass_kg);
  EXPECT_FALSE(model.description.empty());
  EXPECT_NEAR(SignedVolume(model.mesh), e.volume_m3, e.volume_m3 * kRelativeTolerance);
  EXPECT_NEAR(SurfaceArea(model.mesh), e.area_m2, e.area_m2 * kRelativeTolerance);
  EXPECT_TRUE(IsApprox(SolidCentroid(model.mesh), e.centroid, kRelativeTolerance))
      << SolidCentroid(model.mesh).transpose() << " vs " << e.centroid.transpose();
  const Eigen::AlignedBox3d box = BoundingBox(model.mesh);
  EXPECT_LE((box.min() - e.box_min).cwiseAbs().maxCoeff(), kPositionTolerance) << box.min().transpose();
  EXPECT_LE((box.max() - e.box_max).cwiseAbs().maxCoeff(), kPositionTolerance) << box.max().transpose();
}

TEST_P(ThesisObjectTest, MeshIsClosedAndOutward) {
  const ObjectModel model = MakeThesisObject(GetParam().object);
  CheckMesh(model.mesh, model.name);
  const MeshEdgeReport edges = AnalyzeEdges(model.mesh);
  EXPECT_TRUE(edges.closed_and_oriented()) << "boundary " << edges.boundary_edges << ", misoriented "
                                           << edges.misoriented_edges << ", non-manifold " << edges.non_manifold_edges;
  EXPECT_GT(SignedVolume(model.mesh), 0.0);
  // Outward, triangle by triangle: just off each triangle's centre along its
  // normal is outside (winding number 0), just behind it is inside (1). This
  // also sees the bore of the nut and the notches of the L and T.
  constexpr double kStep = 1e-5;  // 0.01 mm: far smaller than any feature
  for (std::size_t t = 0; t < model.mesh.num_triangles(); ++t) {
    ASSERT_GT(TriangleArea(model.mesh, t), 0.0) << "triangle " << t;
    const auto& tri = model.mesh.triangles[t];
    const Eigen::Vector3d centre =
        (model.mesh.vertices.col(tri[0]) + model.mesh.vertices.col(tri[1]) + model.mesh.vertices.col(tri[2])) / 3.0;
    const Eigen::Vector3d n = TriangleNormal(model.mesh, t);
    EXPECT_NEAR(WindingNumber(model.mesh, centre + kStep * n), 0.0, kWindingTolerance) << "triangle " << t;
    EXPECT_NEAR(WindingNumber(model.mesh, centre - kStep * n), 1.0, kWindingTolerance) << "triangle " << t;
  }
}

TEST_P(ThesisObjectTest, ConvexPiecesTileTheObject) {
  const ObjectModel model = MakeThesisObject(GetParam().object);
  ASSERT_EQ(model.convex_pieces.size(), GetParam().pieces);
  const Eigen::AlignedBox3d box = BoundingBox(model.mesh);
  double volume = 0.0;
  for (std::size_t p = 0; p < model.convex_pieces.size(); ++p) {
    const TriangleMesh& piece = model.convex_pieces[p];
    EXPECT_TRUE(AnalyzeEdges(piece).closed_and_oriented()) << "piece " << p;
    const double v = SignedVolume(piece);
    EXPECT_GT(v, 0.0) << "piece " << p;
    volume += v;
    // Convex: every vertex lies on or behind the plane of every triangle.
    for (std::size_t t = 0; t < piece.num_triangles(); ++t) {
      const Eigen::Vector3d n = TriangleNormal(piece, t);
      const Eigen::Vector3d a = piece.vertices.col(piece.triangles[t][0]);
      for (Eigen::Index i = 0; i < piece.vertices.cols(); ++i) {
        EXPECT_LE(n.dot(piece.vertices.col(i) - a), kPositionTolerance) << "piece " << p << " triangle " << t;
      }
    }
    EXPECT_TRUE(box.contains(BoundingBox(piece))) << "piece " << p;
    // The decompositions put every piece corner on the object's surface, and
    // the piece's centre lies inside the object: with convexity and the volume
    // sum below, the pieces fill the object without overlapping.
    for (Eigen::Index i = 0; i < piece.vertices.cols(); ++i) {
      EXPECT_LE(DistanceToMesh(model.mesh, piece.vertices.col(i)), kPositionTolerance) << "piece " << p;
    }
    EXPECT_NEAR(WindingNumber(model.mesh, SolidCentroid(piece)), 1.0, kWindingTolerance) << "piece " << p;
  }
  EXPECT_NEAR(volume, SignedVolume(model.mesh), SignedVolume(model.mesh) * kRelativeTolerance);
}

TEST_P(ThesisObjectTest, FitsTheThesisGripperInSomeOrientation) {
  // §10.2: objects "approximately 42mm to 70mm" fit the gripper; §6.4.3 caps
  // the separation at 70 mm. The flat object offers its x and y extents.
  const Eigen::Vector3d size = BoundingBox(MakeThesisObject(GetParam().object).mesh).sizes();
  const auto fits = [](double width) { return width >= 42 * kMm && width <= 70 * kMm; };
  EXPECT_TRUE(fits(size.x()) || fits(size.y())) << size.transpose();
}

TEST_P(ThesisObjectTest, NameRoundTrip) {
  EXPECT_EQ(ThesisObjectFromName(ThesisObjectName(GetParam().object)), GetParam().object);
  EXPECT_EQ(std::string(ThesisObjectName(GetParam().object)), GetParam().name);
}

INSTANTIATE_TEST_SUITE_P(All, ThesisObjectTest, ::testing::ValuesIn(AllExpected()),
                         [](const ::testing::TestParamInfo<Expected>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(ThesisObjects, ListHasAllFiveInThesisOrder) {
  ASSERT_EQ(kAllThesisObjects.size(), 5u);
  const char* names[] = {"block", "cube", "l_block", "t_block", "hex_nut"};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_STREQ(ThesisObjectName(kAllThesisObjects[i]), names[i]);
}

TEST(ThesisObjects, UnknownNameListsTheValidOnes) {
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([] { ThesisObjectFromName("sphere"); }),
              AllOf(HasSubstr("'sphere'"), HasSubstr("block, cube, l_block, t_block, hex_nut")));
}

TEST(ThesisObjects, HexNutMassMatchesSteel) {
  // docs/objects.md: 55 mm across flats, 28 mm thick, 30 mm bore, steel 7850 kg/m³ -> 0.420 kg.
  constexpr double kSteelDensity = 7850.0;  // kg/m³
  const ObjectModel nut = MakeThesisObject(ThesisObject::kHexNut);
  // The 24-gon bore holds 1.1 % less than the circle; allow 1 % of the thesis mass.
  EXPECT_NEAR(SignedVolume(nut.mesh) * kSteelDensity, 0.42, 0.01 * 0.42);
}

TEST(ThesisObjects, CloudDensityComesFromTheNut) {
  const double density = ThesisCloudDensityPerM2();
  const double nut_area = SurfaceArea(MakeThesisObject(ThesisObject::kHexNut).mesh);
  // 1e-9 points: a quotient and a product of doubles, ulps of 2704.
  EXPECT_NEAR(density * nut_area, kThesisModelPoints, 1e-9);
  // About 2.29e5 per m², a mean spacing near 2.1 mm.
  EXPECT_NEAR(1.0 / std::sqrt(density), 2.09e-3, 0.01e-3);
}

// ------------------------------------------------------------ resting poses

TEST(RestingPose, FlatIsIdentity) { EXPECT_TRUE(IsApprox(RestingPoseFlat(), Eigen::Isometry3d::Identity(), 0.0)); }

TEST(RestingPose, TiltedPoseTouchesTheTable) {
  constexpr double kDeg = std::numbers::pi / 180;
  for (const ThesisObject object : kAllThesisObjects) {
    const TriangleMesh mesh_O = MakeThesisObject(object).mesh;
    const Eigen::Isometry3d X_WO = TiltedPose(mesh_O, 25 * kDeg, 10 * kDeg, 30 * kDeg, Eigen::Vector2d(0.1, -0.2));
    const TriangleMesh mesh_W = TransformMesh(X_WO, mesh_O);
    EXPECT_NEAR(mesh_W.vertices.row(2).minCoeff(), 0.0, kPositionTolerance) << ThesisObjectName(object);
    EXPECT_EQ(X_WO.translation().x(), 0.1);
    EXPECT_EQ(X_WO.translation().y(), -0.2);
    EXPECT_GT(X_WO.translation().z(), 0.0);  // tilted, so a bottom corner dips below the origin's height
    EXPECT_TRUE(IsApprox(X_WO.linear(), RotationFromRpy(Eigen::Vector3d(25 * kDeg, 10 * kDeg, 30 * kDeg)), 1e-15));
  }
  // No tilt: the object stays where it lies flat.
  const TriangleMesh block = MakeThesisObject(ThesisObject::kRectangularBlock).mesh;
  EXPECT_TRUE(IsApprox(TiltedPose(block, 0, 0, 0), RestingPoseFlat(), 1e-15));
}

TEST(RestingPose, TiltedPoseRejectsBadInput) {
  const TriangleMesh block = MakeThesisObject(ThesisObject::kRectangularBlock).mesh;
  EXPECT_THROW(TiltedPose(block, std::numeric_limits<double>::quiet_NaN(), 0, 0), InvalidArgumentError);
  EXPECT_THROW(TiltedPose(block, 0, 0, 0, Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0)),
               InvalidArgumentError);
  EXPECT_THROW(TiltedPose(TriangleMesh{}, 0, 0, 0), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp
