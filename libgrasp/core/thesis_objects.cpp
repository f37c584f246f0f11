#include "grasp/core/thesis_objects.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

constexpr double kMm = 1e-3;  // the thesis gives sizes in mm; everything here is in m

using Outline = std::vector<Eigen::Vector2d>;  // a simple polygon, counter-clockwise seen from +z

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// True if p lies inside or on the boundary of the counter-clockwise triangle (a, b, c).
bool InClosedTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  return Cross(b - a, p - a) >= 0.0 && Cross(c - b, p - b) >= 0.0 && Cross(a - c, p - c) >= 0.0;
}

// Ear-clipping triangulation of a simple counter-clockwise polygon; triangles
// are counter-clockwise. Enough for the few-vertex outlines of the thesis objects.
std::vector<std::array<int, 3>> TriangulateOutline(const Outline& outline) {
  std::vector<int> remaining(outline.size());
  for (std::size_t i = 0; i < outline.size(); ++i) remaining[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> triangles;
  while (remaining.size() > 3) {
    bool clipped = false;
    for (std::size_t k = 0; k < remaining.size() && !clipped; ++k) {
      const int prev = remaining[(k + remaining.size() - 1) % remaining.size()];
      const int cur = remaining[k];
      const int next = remaining[(k + 1) % remaining.size()];
      const auto& a = outline[static_cast<std::size_t>(prev)];
      const auto& b = outline[static_cast<std::size_t>(cur)];
      const auto& c = outline[static_cast<std::size_t>(next)];
      if (Cross(b - a, c - b) <= 0.0) continue;  // reflex or straight corner: not an ear
      bool blocked = false;
      for (const int other : remaining) {
        if (other == prev || other == cur || other == next) continue;
        if (InClosedTriangle(outline[static_cast<std::size_t>(other)], a, b, c)) blocked = true;
      }
      if (blocked) continue;
      triangles.push_back({prev, cur, next});
      remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    GRASP_CHECK(clipped, "ear clipping found no ear: the outline is not a simple counter-clockwise polygon");
  }
  triangles.push_back({remaining[0], remaining[1], remaining[2]});
  return triangles;
}

// The prism swept by the outline from z = 0 to z = height, closed and outward.
TriangleMesh ExtrudeOutline(const Outline& outline, double height) {
  const int n = static_cast<int>(outline.size());
  TriangleMesh mesh;
  mesh.vertices.resize(3, 2 * n);
  for (int i = 0; i < n; ++i) {
    const auto& p = outline[static_cast<std::size_t>(i)];
    mesh.vertices.col(i) << p.x(), p.y(), 0.0;         // bottom ring
    mesh.vertices.col(n + i) << p.x(), p.y(), height;  // top ring
  }
  for (const auto& t : TriangulateOutline(outline)) {
    mesh.triangles.push_back({t[0], t[2], t[1]});              // bottom cap faces -z
    mesh.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // top cap faces +z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    // Edge i -> j runs counter-clockwise, so (p_j - p_i) x z points outward.
    mesh.triangles.push_back({i, j, n + j});
    mesh.triangles.push_back({i, n + j, n + i});
  }
  return mesh;
}

Outline Rectangle(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Outline Shifted(Outline outline, const Eigen::Vector2d& offset) {
  for (auto& p : outline) p += offset;
  return outline;
}

// Box centred on the z axis, bottom face at z = 0.
TriangleMesh CenteredBox(double length_x, double width_y, double height_z) {
  return ExtrudeOutline(Rectangle(-length_x / 2, -width_y / 2, length_x / 2, width_y / 2), height_z);
}

ObjectModel MakeBlock() {
  ObjectModel model{"block",
                    "rectangular block 85 x 57 x 40 mm, 0.057 kg (thesis section 8.2, grasp repeatability object)",
                    0.057,
                    CenteredBox(85 * kMm, 57 * kMm, 40 * kMm),
                    {}};
  model.convex_pieces = {model.mesh};
  return model;
}

ObjectModel MakeCube() {
  ObjectModel model{"cube",
                    "cube 50.5 mm, 0.1376 kg (thesis section 8.3.1)",
                    0.1376,
                    CenteredBox(50.5 * kMm, 50.5 * kMm, 50.5 * kMm),
                    {}};
  model.convex_pieces = {model.mesh};
  return model;
}

ObjectModel MakeLBlock() {
  // Drawn with the outer corner at the origin: a 60 x 20 mm foot along x and a
  // 20 x 25 mm upright on its left end, 45 mm tall overall; then centred.
  constexpr double kLength = 60 * kMm, kWidth = 45 * kMm, kLeg = 20 * kMm, kDepth = 25 * kMm;
  const Eigen::Vector2d centre(-kLength / 2, -kWidth / 2);
  const Outline outline =
      Shifted({{0, 0}, {kLength, 0}, {kLength, kLeg}, {kLeg, kLeg}, {kLeg, kWidth}, {0, kWidth}}, centre);
  ObjectModel model{"l_block",
                    "L-shaped block 60 x 45 mm, legs 20 mm thick, 25 mm deep, 0.0164 kg (thesis section 8.3.2)",
                    0.0164,
                    ExtrudeOutline(outline, kDepth),
                    {}};
  model.convex_pieces = {ExtrudeOutline(Shifted(Rectangle(0, 0, kLength, kLeg), centre), kDepth),
                         ExtrudeOutline(Shifted(Rectangle(0, kLeg, kLeg, kWidth), centre), kDepth)};
  return model;
}

ObjectModel MakeTBlock() {
  // Drawn with the stem's foot on y = 0: a 20 mm wide, 30 mm long stem under a
  // 60 x 20 mm bar, 50 mm tall overall; then centred.
  constexpr double kBar = 60 * kMm, kBarThickness = 20 * kMm, kStem = 20 * kMm, kHeight = 50 * kMm, kDepth = 25 * kMm;
  constexpr double kStemLength = kHeight - kBarThickness;
  constexpr double kStemX0 = (kBar - kStem) / 2, kStemX1 = (kBar + kStem) / 2;
  const Eigen::Vector2d centre(-kBar / 2, -kHeight / 2);
  const Outline outline = Shifted({{kStemX0, 0},
                                   {kStemX1, 0},
                                   {kStemX1, kStemLength},
                                   {kBar, kStemLength},
                                   {kBar, kHeight},
                                   {0, kHeight},
                                   {0, kStemLength},
                                   {kStemX0, kStemLength}},
                                  centre);
  ObjectModel model{"t_block",
                    "T-shaped block: bar 60 x 20 mm, stem 20 mm wide, 50 mm overall, 25 mm deep, 0.0204 kg (thesis "
                    "section 8.3.3)",
                    0.0204,
                    ExtrudeOutline(outline, kDepth),
                    {}};
  model.convex_pieces = {ExtrudeOutline(Shifted(Rectangle(0, kStemLength, kBar, kHeight), centre), kDepth),
                         ExtrudeOutline(Shifted(Rectangle(kStemX0, 0, kStemX1, kStemLength), centre), kDepth)};
  return model;
}

ObjectModel MakeHexNut() {
  constexpr double kAcrossFlats = 55 * kMm, kThickness = 28 * kMm, kBoreRadius = 15 * kMm;
  constexpr int kN = kHexNutBoreSegments;
  static_assert(kN % 6 == 0, "every hexagon corner must lie on a bore ray");
  const double apothem = kAcrossFlats / 2;
  // Outer and inner rings on the same rays, angle 2 pi i / N. Hexagon corners at
  // 0°, 60°, ... (so two flats are perpendicular to y); a ray in sector k hits
  // the flat whose normal is at 60° k + 30°.
  std::vector<Eigen::Vector2d> outer(kN), inner(kN);
  for (int i = 0; i < kN; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / kN;
    const int sector = i / (kN / 6);
    const double flat_normal = std::numbers::pi / 3 * sector + std::numbers::pi / 6;
    const double radius = apothem / std::cos(angle - flat_normal);
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    outer[static_cast<std::size_t>(i)] = radius * direction;
    inner[static_cast<std::size_t>(i)] = kBoreRadius * direction;
  }
  // Vertex layout: outer bottom, inner bottom, outer top, inner top.
  TriangleMesh mesh;
  mesh.vertices.resize(3, 4 * kN);
  for (int i = 0; i < kN; ++i) {
    const auto& o = outer[static_cast<std::size_t>(i)];
    const auto& q = inner[static_cast<std::size_t>(i)];
    mesh.vertices.col(i) << o.x(), o.y(), 0.0;
    mesh.vertices.col(kN + i) << q.x(), q.y(), 0.0;
    mesh.vertices.col(2 * kN + i) << o.x(), o.y(), kThickness;
    mesh.vertices.col(3 * kN + i) << q.x(), q.y(), kThickness;
  }
  for (int i = 0; i < kN; ++i) {
    const int j = (i + 1) % kN;
    const int ob_i = i, ob_j = j, ib_i = kN + i, ib_j = kN + j;
    const int ot_i = 2 * kN + i, ot_j = 2 * kN + j, it_i = 3 * kN + i, it_j = 3 * kN + j;
    // Top annulus quad (inner i, outer i, outer j, inner j) is counter-clockwise from +z.
    mesh.triangles.push_back({it_i, ot_i, ot_j});
    mesh.triangles.push_back({it_i, ot_j, it_j});
    mesh.triangles.push_back({ib_i, ob_j, ob_i});  // bottom: reversed, faces -z
    mesh.triangles.push_back({ib_i, ib_j, ob_j});
    mesh.triangles.push_back({ob_i, ob_j, ot_j});  // outer wall faces away from the axis
    mesh.triangles.push_back({ob_i, ot_j, ot_i});
    mesh.triangles.push_back({ib_j, ib_i, it_i});  // bore wall, run clockwise, faces the axis
    mesh.triangles.push_back({ib_j, it_i, it_j});
  }
  ObjectModel model{"hex_nut",
                    fmt::format("hexagonal nut 55 mm across flats, 28 mm thick, 30 mm bore ({}-sided), 0.42 kg "
                                "(thesis section 8.3.4)",
                                kN),
                    0.42,
                    std::move(mesh),
                    {}};
  // One convex hexahedron per bore segment: the region between two rays, the
  // bore chord and the hexagon flat is an intersection of half-planes.
  for (int i = 0; i < kN; ++i) {
    const std::size_t a = static_cast<std::size_t>(i), b = static_cast<std::size_t>((i + 1) % kN);
    model.convex_pieces.push_back(ExtrudeOutline({inner[a], outer[a], outer[b], inner[b]}, kThickness));
  }
  return model;
}

}  // namespace

ObjectModel MakeThesisObject(ThesisObject object) {
  switch (object) {
    case ThesisObject::kRectangularBlock:
      return MakeBlock();
    case ThesisObject::kCube:
      return MakeCube();
    case ThesisObject::kLBlock:
      return MakeLBlock();
    case ThesisObject::kTBlock:
      return MakeTBlock();
    case ThesisObject::kHexNut:
      return MakeHexNut();
  }
  throw InvalidArgumentError(fmt::format("MakeThesisObject: unknown object {}", static_cast<int>(object)));
}

const char* ThesisObjectName(ThesisObject object) {
  switch (object) {
    case ThesisObject::kRectangularBlock:
      return "block";
    case ThesisObject::kCube:
      return "cube";
    case ThesisObject::kLBlock:
      return "l_block";
    case ThesisObject::kTBlock:
      return "t_block";
    case ThesisObject::kHexNut:
      return "hex_nut";
  }
  return "unknown";
}

ThesisObject ThesisObjectFromName(std::string_view name) {
  std::string valid;
  for (const ThesisObject object : kAllThesisObjects) {
    if (name == ThesisObjectName(object)) return object;
    valid += (valid.empty() ? "" : ", ") + std::string(ThesisObjectName(object));
  }
  throw InvalidArgumentError(fmt::format("thesis object '{}' is unknown; expected one of: {}", name, valid));
}

double ThesisCloudDensityPerM2() {
  static const double density = kThesisModelPoints / SurfaceArea(MakeThesisObject(ThesisObject::kHexNut).mesh);
  return density;
}

}  // namespace grasp
