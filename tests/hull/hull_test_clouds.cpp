#include "hull_test_clouds.hpp"

#include <cmath>
#include <numbers>

namespace grasp::test {
namespace {

bool InsidePolygon2d(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& q) {
  bool inside = false;  // crossing number
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

/// Points a + t (b − a) for t = gap/len, gap/len + spacing/len, … up to len − gap.
void AddSegmentPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double spacing, double gap,
                      std::vector<Eigen::Vector3d>& out) {
  const double length = (b - a).norm();
  const double usable = length - 2.0 * gap;
  if (usable < 0.0) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(usable / spacing)));
  for (int i = 0; i <= steps; ++i) {
    const double s = gap + usable * static_cast<double>(i) / steps;
    out.push_back(a + (s / length) * (b - a));
  }
}

}  // namespace

Prism BoxPrism(double x_size, double y_size, double z_size) {
  const double x = 0.5 * x_size;
  const double y = 0.5 * y_size;
  return Prism{{{-x, -y}, {x, -y}, {x, y}, {-x, y}}, z_size};
}

Prism RegularPrism(int sides, double radius, double height) {
  Prism prism;
  prism.height = height;
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / sides;
    prism.polygon.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
  }
  return prism;
}

Prism LPrism(double x_size, double y_size, double thickness, double height) {
  return Prism{{{0.0, 0.0}, {x_size, 0.0}, {x_size, thickness}, {thickness, thickness}, {thickness, y_size},
                {0.0, y_size}},
               height};
}

double PolygonArea2d(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

Eigen::Vector2d PolygonCentroid2d(const std::vector<Eigen::Vector2d>& polygon) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % polygon.size()];
    sum += (a + b) * (a.x() * b.y() - b.x() * a.y());
  }
  return sum / (6.0 * PolygonArea2d(polygon));
}

Eigen::Matrix3Xd SamplePrismSurface(const Prism& prism, const SurfaceSampling& sampling, Rng& rng) {
  const auto& polygon = prism.polygon;
  const std::size_t n = polygon.size();
  const double h = prism.height;
  // Faces by area: 0 = bottom cap, 1 = top cap, 2 + i = wall of edge i.
  std::vector<double> cumulative;
  const double cap = PolygonArea2d(polygon);
  cumulative.push_back(cap);
  cumulative.push_back(2.0 * cap);
  for (std::size_t i = 0; i < n; ++i) {
    cumulative.push_back(cumulative.back() + (polygon[(i + 1) % n] - polygon[i]).norm() * h);
  }
  Eigen::Vector2d lo = polygon.front();
  Eigen::Vector2d hi = polygon.front();
  for (const auto& p : polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }

  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(sampling.face_points));
  for (int s = 0; s < sampling.face_points; ++s) {
    const double pick = rng.Uniform(0.0, cumulative.back());
    std::size_t face = 0;
    while (face + 1 < cumulative.size() && pick >= cumulative[face]) ++face;
    if (face < 2) {
      Eigen::Vector2d q;
      do {
        q = Eigen::Vector2d(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()));
      } while (!InsidePolygon2d(polygon, q));
      out.emplace_back(q.x(), q.y(), face == 0 ? 0.0 : h);
    } else {
      const std::size_t i = face - 2;
      const Eigen::Vector2d q = polygon[i] + rng.Uniform01() * (polygon[(i + 1) % n] - polygon[i]);
      out.emplace_back(q.x(), q.y(), rng.Uniform(0.0, h));
    }
  }
  if (sampling.edge_spacing > 0.0) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[(i + 1) % n];
      AddSegmentPoints({a.x(), a.y(), 0.0}, {b.x(), b.y(), 0.0}, sampling.edge_spacing, sampling.corner_gap, out);
      AddSegmentPoints({a.x(), a.y(), h}, {b.x(), b.y(), h}, sampling.edge_spacing, sampling.corner_gap, out);
      AddSegmentPoints({a.x(), a.y(), 0.0}, {a.x(), a.y(), h}, sampling.edge_spacing, sampling.corner_gap, out);
    }
  }
  Eigen::Matrix3Xd points(3, static_cast<Eigen::Index>(out.size()));
  for (std::size_t i = 0; i < out.size(); ++i) {
    Eigen::Vector3d p = out[i];
    if (sampling.noise > 0.0) {
      for (int k = 0; k < 3; ++k) p[k] += rng.Uniform(-sampling.noise, sampling.noise);
    }
    points.col(static_cast<Eigen::Index>(i)) = p;
  }
  return points;
}

Eigen::Matrix3Xd GridBoxSurface(int nx, int ny, int nz, double spacing) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      for (int k = 0; k <= nz; ++k) {
        if (i == 0 || i == nx || j == 0 || j == ny || k == 0 || k == nz) {
          points.emplace_back(i * spacing, j * spacing, k * spacing);
        }
      }
    }
  }
  Eigen::Matrix3Xd matrix(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t p = 0; p < points.size(); ++p) matrix.col(static_cast<Eigen::Index>(p)) = points[p];
  return matrix;
}

Eigen::Matrix3Xd Transformed(const Eigen::Matrix3Xd& points, const Eigen::Isometry3d& X) {
  Eigen::Matrix3Xd out(3, points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) out.col(i) = X * Eigen::Vector3d(points.col(i));
  return out;
}

}  // namespace grasp::test
