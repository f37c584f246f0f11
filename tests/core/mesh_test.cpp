#include "grasp/core/mesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <regex>
#include <string>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "test_util.hpp"

using grasp::testing::IsApprox;
using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using test::Put;
using test::ScratchDir;
using test::WriteBytes;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// Sums over a few hundred triangles of products of values ~0.05 m: a few
// hundred ulps of the result at most.
constexpr double kRelativeTolerance = 1e-12;

// A unit cube [0,1]^3 with outward triangles, written out by hand.
TriangleMesh UnitCube() {
  TriangleMesh mesh;
  mesh.vertices.resize(3, 8);
  for (int i = 0; i < 8; ++i) mesh.vertices.col(i) << (i & 1), (i >> 1 & 1), (i >> 2 & 1);
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z = 0, z = 1
                    {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y = 0, y = 1
                    {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x = 0, x = 1
  return mesh;
}

// Vertex positions of each triangle in order: compares meshes whose vertex
// numbering may differ (STL welding renumbers).
std::vector<Eigen::Matrix3d> Corners(const TriangleMesh& mesh) {
  std::vector<Eigen::Matrix3d> corners;
  for (const auto& t : mesh.triangles) {
    Eigen::Matrix3d m;
    for (int k = 0; k < 3; ++k) m.col(k) = mesh.vertices.col(t[static_cast<std::size_t>(k)]);
    corners.push_back(m);
  }
  return corners;
}

void ExpectMeshReadError(const std::string& file_name, const std::string& content, const std::string& expected) {
  const auto path = ScratchDir() / file_name;
  WriteBytes(path, content);
  EXPECT_THAT(ThrownMessage<FileError>([&] { ReadMesh(path); }), AllOf(StartsWith(path.string()), HasSubstr(expected)))
      << file_name;
}

// ------------------------------------------------------------ geometry

TEST(MeshGeometry, UnitCube) {
  const TriangleMesh cube = UnitCube();
  EXPECT_NEAR(SurfaceArea(cube), 6.0, 6.0 * kRelativeTolerance);
  EXPECT_NEAR(SignedVolume(cube), 1.0, kRelativeTolerance);
  EXPECT_TRUE(IsApprox(SolidCentroid(cube), Eigen::Vector3d(0.5, 0.5, 0.5), kRelativeTolerance));
  EXPECT_TRUE(IsApprox(SurfaceCentroid(cube), Eigen::Vector3d(0.5, 0.5, 0.5), kRelativeTolerance));
  const Eigen::AlignedBox3d box = BoundingBox(cube);
  EXPECT_EQ(box.min(), Eigen::Vector3d::Zero());
  EXPECT_EQ(box.max(), Eigen::Vector3d::Ones());
  EXPECT_EQ(TriangleNormal(cube, 0), Eigen::Vector3d(0, 0, -1));
  EXPECT_DOUBLE_EQ(TriangleArea(cube, 0), 0.5);
  EXPECT_TRUE(AnalyzeEdges(cube).closed_and_oriented());
  EXPECT_EQ(AnalyzeEdges(cube).edges, 18u);  // 12 cube edges + 6 face diagonals
}

TEST(MeshGeometry, InsideOutMeshHasNegativeVolume) {
  TriangleMesh cube = UnitCube();
  for (auto& t : cube.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(SignedVolume(cube), -1.0, kRelativeTolerance);
  // The centroid does not depend on the orientation.
  EXPECT_TRUE(IsApprox(SolidCentroid(cube), Eigen::Vector3d(0.5, 0.5, 0.5), kRelativeTolerance));
  EXPECT_TRUE(AnalyzeEdges(cube).closed_and_oriented());  // consistently (inward) oriented
}

TEST(MeshGeometry, EdgeReportFindsHolesFlipsAndExtraSheets) {
  TriangleMesh holed = UnitCube();
  holed.triangles.pop_back();
  const MeshEdgeReport hole = AnalyzeEdges(holed);
  EXPECT_EQ(hole.boundary_edges, 3u);
  EXPECT_FALSE(hole.closed_and_oriented());

  TriangleMesh flipped = UnitCube();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  const MeshEdgeReport flip = AnalyzeEdges(flipped);
  EXPECT_EQ(flip.misoriented_edges, 3u);
  EXPECT_EQ(flip.boundary_edges, 0u);
  EXPECT_FALSE(flip.closed_and_oriented());

  TriangleMesh extra = UnitCube();
  extra.vertices.conservativeResize(3, 9);
  extra.vertices.col(8) << 0.5, 0.5, 2.0;
  extra.triangles.push_back({4, 5, 8});  // a fin on the top edge 4-5
  EXPECT_EQ(AnalyzeEdges(extra).non_manifold_edges, 1u);

  TriangleMesh degenerate = UnitCube();
  degenerate.triangles.push_back({0, 0, 1});
  EXPECT_EQ(AnalyzeEdges(degenerate).degenerate_triangles, 1u);
  EXPECT_FALSE(AnalyzeEdges(degenerate).closed_and_oriented());
}

TEST(MeshGeometry, BoxMeshIsAClosedOutwardBox) {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.01, 0.02, 0.0), Eigen::Vector3d(0.03, 0.05, 0.04));
  const TriangleMesh mesh = MakeBoxMesh(box);
  EXPECT_TRUE(AnalyzeEdges(mesh).closed_and_oriented());
  EXPECT_EQ(mesh.triangles.size(), 12u);
  // 0.04 × 0.03 × 0.04 m; positive: the triangles face outwards.
  EXPECT_NEAR(SignedVolume(mesh), 0.04 * 0.03 * 0.04, 1e-18);
  EXPECT_NEAR(SurfaceArea(mesh), 2 * (0.04 * 0.03 + 0.04 * 0.04 + 0.03 * 0.04), 1e-15);
  EXPECT_EQ(BoundingBox(mesh).min(), box.min());
  EXPECT_EQ(BoundingBox(mesh).max(), box.max());
  EXPECT_THROW(MakeBoxMesh(Eigen::AlignedBox3d(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1))), InvalidArgumentError);
  EXPECT_THROW(MakeBoxMesh(Eigen::AlignedBox3d()), InvalidArgumentError);  // empty: min > max
}

// ------------------------------------------------------------ closed solids (docs/formats.md)

TEST(ClosedSolid, AcceptsAnOutwardCubeAsIs) {
  const ClosedSolid solid = RequireClosedSolid(UnitCube(), "cube.obj");
  EXPECT_FALSE(solid.flipped);
  EXPECT_EQ(solid.removed_degenerate_triangles, 0u);
  EXPECT_EQ(solid.mesh.triangles, UnitCube().triangles);
  EXPECT_EQ(solid.mesh.vertices, UnitCube().vertices);
}

TEST(ClosedSolid, TurnsAnInsideOutCubeOutward) {
  const ClosedSolid solid = RequireClosedSolid(FlipTriangles(UnitCube()), "inverted.obj");
  EXPECT_TRUE(solid.flipped);
  EXPECT_NEAR(SignedVolume(solid.mesh), 1.0, kRelativeTolerance);
  EXPECT_EQ(solid.mesh.triangles, UnitCube().triangles);  // flipping twice is the identity
}

TEST(ClosedSolid, DropsTrianglesWithARepeatedVertex) {
  TriangleMesh cube = UnitCube();
  cube.triangles.push_back({0, 0, 1});
  const ClosedSolid solid = RequireClosedSolid(cube, "sliver.stl");
  EXPECT_EQ(solid.removed_degenerate_triangles, 1u);
  EXPECT_EQ(solid.mesh.triangles, UnitCube().triangles);
}

TEST(ClosedSolid, RefusesOpenMixedFinnedAndFlatMeshesNamingTheFileAndTheEdges) {
  TriangleMesh open_box = UnitCube();
  open_box.triangles.resize(10);  // the x = 1 side missing
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { RequireClosedSolid(open_box, "open_box.obj"); }),
              AllOf(StartsWith("open_box.obj: not a closed"), HasSubstr("4 of 17 edges are bad (4 on the boundary")));

  TriangleMesh two = UnitCube();
  two.triangles.resize(2);
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { RequireClosedSolid(two, "two.obj"); }),
              StartsWith("two.obj: 2 triangles; a closed surface needs at least 4"));

  TriangleMesh mixed = UnitCube();
  std::swap(mixed.triangles[0][1], mixed.triangles[0][2]);
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { RequireClosedSolid(mixed, "mixed.ply"); }),
              AllOf(StartsWith("mixed.ply: triangles are not consistently oriented"), HasSubstr("3 of 18 edges")));

  TriangleMesh fin = UnitCube();
  fin.vertices.conservativeResize(3, 9);
  fin.vertices.col(8) << 0.5, 0.5, 2.0;
  fin.triangles.push_back({4, 5, 8});
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { RequireClosedSolid(fin, "fin.obj"); }),
              HasSubstr("1 used by three or more"));

  // A tetrahedron with its four corners in one plane: closed and oriented, no volume.
  TriangleMesh flat;
  flat.vertices.resize(3, 4);
  flat.vertices << 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0;
  flat.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ASSERT_TRUE(AnalyzeEdges(flat).closed_and_oriented());
  EXPECT_THAT(ThrownMessage<DegenerateInputError>([&] { RequireClosedSolid(flat, "flat.stl"); }),
              StartsWith("flat.stl: encloses no volume"));
}

TEST(MeshGeometry, TransformKeepsVolumeAndMovesCentroid) {
  const TriangleMesh cube = UnitCube();
  Eigen::Isometry3d X_AB = Eigen::Isometry3d::Identity();
  X_AB.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_AB.translation() << 0.1, -2.0, 3.5;
  const TriangleMesh moved = TransformMesh(X_AB, cube);
  EXPECT_NEAR(SignedVolume(moved), 1.0, kRelativeTolerance);
  EXPECT_NEAR(SurfaceArea(moved), 6.0, 6.0 * kRelativeTolerance);
  EXPECT_TRUE(IsApprox(SolidCentroid(moved), X_AB * Eigen::Vector3d(0.5, 0.5, 0.5), kRelativeTolerance));
  EXPECT_EQ(moved.triangles, cube.triangles);
}

TEST(MeshGeometry, DegenerateMeshesThrow) {
  TriangleMesh flat;
  flat.vertices.resize(3, 3);
  flat.vertices << 0, 1, 0, 0, 0, 1, 0, 0, 0;
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(SolidCentroid(flat), DegenerateInputError);
  EXPECT_THROW(SurfaceCentroid(TriangleMesh{}), DegenerateInputError);
  TriangleMesh bad_index = flat;
  bad_index.triangles.push_back({0, 1, 3});
  EXPECT_THROW(CheckMesh(bad_index, "test mesh"), InvalidArgumentError);
  TriangleMesh nan_vertex = flat;
  nan_vertex.vertices(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CheckMesh(nan_vertex, "test mesh"), DegenerateInputError);
  EXPECT_TRUE(BoundingBox(TriangleMesh{}).isEmpty());
}

TEST(ClosestPointOnTriangle, EveryVoronoiRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  const auto closest = [&](double x, double y, double z) { return ClosestPointOnTriangle({x, y, z}, a, b, c); };
  EXPECT_TRUE(IsApprox(closest(0.5, 0.5, 3), Eigen::Vector3d(0.5, 0.5, 0)));  // interior: projection
  EXPECT_EQ(closest(-1, -1, 1), a);
  EXPECT_EQ(closest(3, -1, 0), b);
  EXPECT_EQ(closest(-1, 3, -2), c);
  EXPECT_TRUE(IsApprox(closest(1, -5, 0), Eigen::Vector3d(1, 0, 0)));  // edge ab
  EXPECT_TRUE(IsApprox(closest(-5, 1, 0), Eigen::Vector3d(0, 1, 0)));  // edge ac
  EXPECT_TRUE(IsApprox(closest(2, 2, 0), Eigen::Vector3d(1, 1, 0)));   // edge bc
  // Degenerate (collinear) triangle: the nearest point of the segment.
  EXPECT_TRUE(IsApprox(ClosestPointOnTriangle({1, 1, 0}, a, b, Eigen::Vector3d(1, 0, 0)), Eigen::Vector3d(1, 0, 0)));
}

TEST(ClosestPointOnTriangle, AgreesWithDenseSearch) {
  Rng rng(5);
  // The dense barycentric grid has spacing 1/400 of an edge (edges <= 2 m):
  // its best point is within 2 * 2/400 / sqrt(2) of the true closest point.
  constexpr int kGrid = 400;
  constexpr double kGridTolerance = 2.0 * 2.0 / kGrid;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d a = rng.UnitVector(), b = rng.UnitVector(), c = rng.UnitVector();
    const Eigen::Vector3d p = 2.0 * rng.UnitVector();
    const double distance = (ClosestPointOnTriangle(p, a, b, c) - p).norm();
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= kGrid; ++i) {
      for (int j = 0; i + j <= kGrid; ++j) {
        const double u = static_cast<double>(i) / kGrid, v = static_cast<double>(j) / kGrid;
        best = std::min(best, ((1 - u - v) * a + u * b + v * c - p).norm());
      }
    }
    EXPECT_LE(distance, best + 1e-12) << "trial " << trial;  // never worse than any grid point
    EXPECT_NEAR(distance, best, kGridTolerance) << "trial " << trial;
  }
}

TEST(DistanceToMesh, UnitCube) {
  const TriangleMesh cube = UnitCube();
  // 1e-15: a few ulps of the unit cube's distances.
  EXPECT_NEAR(DistanceToMesh(cube, {0.5, 0.5, 0.9}), 0.1, 1e-15);
  EXPECT_NEAR(DistanceToMesh(cube, {2, 0.5, 0.5}), 1.0, 1e-15);
  EXPECT_NEAR(DistanceToMesh(cube, {2, 2, 2}), std::sqrt(3.0), 1e-15);
  EXPECT_EQ(DistanceToMesh(cube, {1, 0.25, 0.75}), 0.0);
}

// ------------------------------------------------------------ mesh files: round trips

struct MeshMode {
  const char* name;
  const char* file;
  bool binary;
  bool float32;          // stores float32, so compare against float-rounded vertices
  bool keeps_numbering;  // STL renumbers vertices by first use
};

// Names the case in failure messages instead of dumping its bytes.
void PrintTo(const MeshMode& value, std::ostream* os) { *os << value.name; }

class MeshRoundTrip : public ::testing::TestWithParam<MeshMode> {};

TEST_P(MeshRoundTrip, ThesisObjectsSurviveExactly) {
  const MeshMode& mode = GetParam();
  const auto dir = ScratchDir();
  for (const ThesisObject object : kAllThesisObjects) {
    TriangleMesh mesh = MakeThesisObject(object).mesh;
    if (mode.float32) mesh.vertices = mesh.vertices.cast<float>().cast<double>();
    const auto path = dir / (std::string(ThesisObjectName(object)) + mode.file);
    WriteMesh(path, mesh, {.binary = mode.binary});
    const TriangleMesh read = ReadMesh(path);
    EXPECT_EQ(read.num_vertices(), mesh.num_vertices()) << path;
    ASSERT_EQ(read.num_triangles(), mesh.num_triangles()) << path;
    if (mode.keeps_numbering) {
      EXPECT_TRUE(read.vertices == mesh.vertices) << path;
      EXPECT_EQ(read.triangles, mesh.triangles) << path;
    } else {
      EXPECT_EQ(Corners(read), Corners(mesh)) << path;
    }
    EXPECT_TRUE(AnalyzeEdges(read).closed_and_oriented()) << path;
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, MeshRoundTrip,
                         ::testing::Values(MeshMode{"obj", ".obj", false, false, true},
                                           MeshMode{"ply_ascii", ".ply", false, false, true},
                                           MeshMode{"ply_binary", ".ply", true, false, true},
                                           MeshMode{"stl_ascii", ".stl", false, false, false},
                                           MeshMode{"stl_binary", ".stl", true, true, false}),
                         [](const ::testing::TestParamInfo<MeshMode>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(WriteMesh, RejectsBadMeshes) {
  const auto dir = ScratchDir();
  EXPECT_THROW(WriteMesh(dir / "empty.obj", TriangleMesh{}), InvalidArgumentError);
  TriangleMesh bad = UnitCube();
  bad.triangles.push_back({0, 1, 8});
  EXPECT_THROW(WriteMesh(dir / "bad.ply", bad), InvalidArgumentError);
  EXPECT_THAT(ThrownMessage<FileError>([&] { WriteMesh(dir / "cube.3ds", UnitCube()); }),
              AllOf(StartsWith((dir / "cube.3ds").string()), HasSubstr(".obj, .stl or .ply")));
}

// ------------------------------------------------------------ mesh files written by hand

TEST(ReadObj, PolygonsNegativeIndicesAndSlashForms) {
  const auto path = ScratchDir() / "square.obj";
  WriteBytes(path,
             "# a unit square pyramid\n"
             "mtllib none.mtl\n"
             "o pyramid\n"
             "v 0 0 0\n"
             "v 1 0 0\n"
             "v 1 1 0 1.0\n"          // optional w
             "v 0 1 0 0.5 0.5 0.5\n"  // vertex colours
             "vt 0 0\nvt 1 0\nvt 1 1\n"
             "vn 0 0 -1\n"
             "g base\nusemtl red\ns off\n"
             "f 1/1/1 4/3/1 3/2/1 2//1\n"  // a quad, fan-triangulated
             "v 0.5 0.5 1\r\n"
             "f -5 -4 -1\n"  // negative: relative to the 5 vertices so far
             "f 2/2 3/3 5   # comment\n"
             "f 3 4 5\n"
             "f 4 1 5\n"
             "l 1 2\n");
  const TriangleMesh mesh = ReadMesh(path);
  ASSERT_EQ(mesh.num_vertices(), 5u);
  EXPECT_EQ(mesh.vertices.col(4), Eigen::Vector3d(0.5, 0.5, 1));
  const std::vector<std::array<int, 3>> expected = {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  EXPECT_EQ(mesh.triangles, expected);
  EXPECT_TRUE(AnalyzeEdges(mesh).closed_and_oriented());
  EXPECT_NEAR(SignedVolume(mesh), 1.0 / 3.0, kRelativeTolerance);  // base 1 x height 1 / 3
}

TEST(ReadStl, AsciiWithTwoSolidsAndBinaryWithSolidHeader) {
  const auto dir = ScratchDir();
  WriteBytes(dir / "two.stl",
             "solid first\n"
             "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 1 0\n"
             "    endloop\n  endfacet\n"
             "endsolid first\n"
             "solid second\r\n"
             "facet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n"
             "endsolid\n");
  const TriangleMesh ascii = ReadMesh(dir / "two.stl");
  EXPECT_EQ(ascii.num_triangles(), 2u);
  EXPECT_EQ(ascii.num_vertices(), 4u);  // the shared corners are merged
  EXPECT_NEAR(SurfaceArea(ascii), 1.0, kRelativeTolerance);

  // A binary file whose 80-byte header starts with "solid", as some exporters write.
  std::string binary = "solid but binary";
  binary.resize(80, ' ');
  Put<std::uint32_t>(binary, 2, false);
  const float triangles[2][9] = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) Put(binary, 0.0f, false);  // normal (ignored)
    for (const float v : t) Put(binary, v, false);
    Put<std::uint16_t>(binary, 0, false);
  }
  WriteBytes(dir / "binary.stl", binary);
  const TriangleMesh mesh = ReadMesh(dir / "binary.stl");
  EXPECT_EQ(Corners(mesh), Corners(ascii));
}

TEST(ReadPlyMesh, QuadsExtraPropertiesAndVertexIndexName) {
  const auto path = ScratchDir() / "quad.ply";
  WriteBytes(path,
             "ply\nformat ascii 1.0\n"
             "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
             "element face 1\nproperty uchar flags\nproperty list uchar uint vertex_index\n"
             "end_header\n"
             "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n"
             "7 4 0 1 2 3\n");
  const TriangleMesh mesh = ReadMesh(path);
  ASSERT_EQ(mesh.num_vertices(), 4u);
  const std::vector<std::array<int, 3>> expected = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(mesh.triangles, expected);
}

// ------------------------------------------------------------ bad mesh files

TEST(ReadMeshErrors, Obj) {
  ExpectMeshReadError("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4: face vertex '0'");
  ExpectMeshReadError("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "index 4 is out of range");
  ExpectMeshReadError("negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "index -4 is out of range");
  ExpectMeshReadError("text.obj", "v 0 zero 0\n", "line 1: vertex coordinate 'zero' is not a number");
  ExpectMeshReadError("short.obj", "v 0 0\n", "expected 'v x y z'");
  ExpectMeshReadError("nan.obj", "v 0 nan 0\n", "expected a finite number");
  ExpectMeshReadError("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "expected at least 3");
  ExpectMeshReadError("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces");
  ExpectMeshReadError("empty.obj", "", "empty");
  const auto missing = ScratchDir() / "missing.obj";
  EXPECT_THAT(ThrownMessage<FileError>([&] { ReadMesh(missing); }), StartsWith(missing.string()));
  ExpectMeshReadError("mesh.off", "OFF\n", "unknown mesh file extension");
}

TEST(ReadMeshErrors, Stl) {
  std::string truncated(80, ' ');
  Put<std::uint32_t>(truncated, 12, false);
  truncated += std::string(11 * 50, '\0');  // 11 of 12 facets
  ExpectMeshReadError("truncated.stl", truncated, "declares 12 triangles");
  std::string huge(80, ' ');
  Put<std::uint32_t>(huge, 4000000000u, false);
  ExpectMeshReadError("huge.stl", huge, "declares 4000000000 triangles");
  ExpectMeshReadError("tiny.stl", "abc", "too short");
  ExpectMeshReadError("no_end.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "without 'endsolid'");
  ExpectMeshReadError("four.stl",
                      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                      "vertex 1 1 0\nendloop\nendfacet\nendsolid\n",
                      "more than 3 vertices");
  ExpectMeshReadError("word.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n", "line 4");
  ExpectMeshReadError("empty_solid.stl", "solid x\nendsolid x\n", "no triangles");
  std::string nan_facet(80, ' ');
  Put<std::uint32_t>(nan_facet, 1, false);
  for (const float v :
       {0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 0.0f, 1.0f, 0.0f}) {
    Put(nan_facet, v, false);
  }
  Put<std::uint16_t>(nan_facet, 0, false);
  ExpectMeshReadError("nan.stl", nan_facet, "triangle 0 vertex 1");
}

TEST(ReadMeshErrors, Ply) {
  const std::string vertices =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  ExpectMeshReadError("no_face.ply", vertices + "end_header\n0 0 0\n1 0 0\n0 1 0\n", "no 'face' element");
  ExpectMeshReadError("index.ply",
                      vertices +
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                      "face 0 uses vertex index 3; expected 0 to 2");
  ExpectMeshReadError("two.ply",
                      vertices +
                          "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
                      "face 0 has 2 vertex indices");
  ExpectMeshReadError("float_index.ply",
                      vertices + "element face 1\nproperty list uchar float vertex_indices\nend_header\n",
                      "must be a list of an integer type");
  ExpectMeshReadError("no_list.ply", vertices + "element face 1\nproperty int flags\nend_header\n",
                      "no list property 'vertex_indices'");
  ExpectMeshReadError("zero_faces.ply",
                      vertices +
                          "element face 0\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1 0 0\n0 1 0\n",
                      "no faces");
}

// ------------------------------------------------------------ the shared YCB objects

std::filesystem::path YcbDir() { return std::filesystem::path(GRASP_SHARED_DIR) / "objects" / "ycb"; }

// "# Vertices: 8194" style counts from the OBJ's own header comment.
std::size_t HeaderCount(const std::string& text, const std::string& key) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("# " + key + ": ([0-9]+)"))) return 0;
  return std::stoul(match[1].str());
}

TEST(ReadYcb, VisualMeshesAndConvexPieces) {
  ASSERT_TRUE(std::filesystem::exists(YcbDir())) << "shared YCB objects not found at " << YcbDir() << " (../shared beside the checkout)";
  int objects = 0;
  for (const char* name : {"foam_brick", "gelatin_box", "potted_meat_can", "tennis_ball"}) {
    ++objects;
    const auto obj_path = YcbDir() / name / "textured.obj";
    const std::string text = test::ReadBytes(obj_path);
    const TriangleMesh visual = ReadMesh(obj_path);
    EXPECT_EQ(visual.num_vertices(), HeaderCount(text, "Vertices")) << name;
    EXPECT_EQ(visual.num_triangles(), HeaderCount(text, "Faces")) << name;
    const Eigen::AlignedBox3d visual_box = BoundingBox(visual);
    // YCB objects are hand-sized: between 1 cm and 30 cm across.
    EXPECT_GT(visual_box.sizes().maxCoeff(), 0.01) << name;
    EXPECT_LT(visual_box.sizes().maxCoeff(), 0.30) << name;

    const auto stl_path = YcbDir() / name / "textured_coacd_0.stl";
    const TriangleMesh piece = ReadMesh(stl_path);
    // A binary STL holds (size - 84) / 50 triangles.
    EXPECT_EQ(piece.num_triangles(), (std::filesystem::file_size(stl_path) - 84) / 50) << name;
    // Welding must have made a closed convex polyhedron: Euler V - E + F = 2.
    const MeshEdgeReport edges = AnalyzeEdges(piece);
    EXPECT_TRUE(edges.closed_and_oriented()) << name;
    EXPECT_EQ(static_cast<long>(piece.num_vertices()) - static_cast<long>(edges.edges) +
                  static_cast<long>(piece.num_triangles()),
              2)
        << name;
    EXPECT_GT(SignedVolume(piece), 0.0) << name;
    // The collision piece and the visual mesh share a frame (the MJCF offsets both by the same pos):
    // the piece lies within the visual mesh's box, allowing the decomposition 5 mm of slack.
    constexpr double kSlack = 0.005;
    Eigen::AlignedBox3d grown = visual_box;
    grown.extend(visual_box.min() - Eigen::Vector3d::Constant(kSlack));
    grown.extend(visual_box.max() + Eigen::Vector3d::Constant(kSlack));
    EXPECT_TRUE(grown.contains(BoundingBox(piece))) << name;
  }
  EXPECT_EQ(objects, 4);
}

}  // namespace
}  // namespace grasp
