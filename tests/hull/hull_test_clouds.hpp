#pragma once
// Test clouds for the hull suite: points sampled on the surface of right
// prisms (box, cube, hexagonal prism, L block), seeded through grasp::Rng.
// Self-contained on purpose (the general sampling library in core is being
// written concurrently).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grasp/core/random.hpp"

namespace grasp::test {

/// A right prism: a simple polygon in the x-y plane (counter-clockwise, may be
/// non-convex) extruded from z = 0 to z = height. [m]
struct Prism {
  std::vector<Eigen::Vector2d> polygon;
  double height = 0.0;
};

/// Rectangle x_size × y_size centred on the origin, extruded to z_size.
Prism BoxPrism(double x_size, double y_size, double z_size);
/// Regular n-gon of circumradius `radius` centred on the origin, vertex 0 on +x.
Prism RegularPrism(int sides, double radius, double height);
/// The L: outer x_size × y_size, both arms `thickness` wide, corner at the origin.
Prism LPrism(double x_size, double y_size, double thickness, double height);

struct SurfaceSampling {
  /// Points drawn uniformly over the whole surface (caps and walls, by area).
  int face_points = 2000;
  /// > 0: also points along every edge of the prism at this spacing. [m]
  double edge_spacing = 0.0;
  /// Edge points start at this distance from each corner: 0 includes the
  /// corners (the hull is then exactly the prism's convex hull), > 0 cuts a
  /// small tetrahedron off each corner. [m]
  double corner_gap = 0.0;
  /// Uniform noise in [-noise, noise] added to each coordinate. [m]
  double noise = 0.0;
};

/// 3 x N surface samples of the prism, in the prism's frame.
Eigen::Matrix3Xd SamplePrismSurface(const Prism& prism, const SurfaceSampling& sampling, Rng& rng);

/// The surface points of a box of grid points (nx + 1) × (ny + 1) × (nz + 1)
/// at `spacing`, from the origin: every face exactly planar (coordinates are
/// exact multiples of the spacing), so many exactly coplanar quadruples and
/// collinear triples. [m]
Eigen::Matrix3Xd GridBoxSurface(int nx, int ny, int nz, double spacing);

/// X * points, column by column.
Eigen::Matrix3Xd Transformed(const Eigen::Matrix3Xd& points, const Eigen::Isometry3d& X);

/// Area and centroid (in the x-y plane) of a simple polygon (shoelace).
double PolygonArea2d(const std::vector<Eigen::Vector2d>& polygon);
Eigen::Vector2d PolygonCentroid2d(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace grasp::test
