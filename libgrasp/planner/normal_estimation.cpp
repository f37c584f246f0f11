// Patch search and PCA normals of normal_estimation.hpp.
#include "normal_estimation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp::internal {

double PatchSearch::Find(int i) {
  const Eigen::Vector3d p = points_.col(i);
  const Eigen::Vector3i centre = grid_.CellOf(p);
  const Eigen::Vector3i& dims = grid_.dims();
  const double floor_squared = min_radius_ * min_radius_;
  distances_.clear();
  indices_.clear();
  for (int ring = 0;; ++ring) {
    for (int dx = -ring; dx <= ring; ++dx) {
      const int x = centre.x() + dx;
      if (x < 0 || x >= dims.x()) continue;
      for (int dy = -ring; dy <= ring; ++dy) {
        const int y = centre.y() + dy;
        if (y < 0 || y >= dims.y()) continue;
        const bool on_shell_xy = std::abs(dx) == ring || std::abs(dy) == ring;
        // Inside the shell in x and y only the two z faces are new.
        const int dz_step = on_shell_xy ? 1 : std::max(1, 2 * ring);
        for (int dz = -ring; dz <= ring; dz += dz_step) {
          const int z = centre.z() + dz;
          if (z < 0 || z >= dims.z()) continue;
          const int cell = grid_.Find(Eigen::Vector3i(x, y, z));
          if (cell < 0) continue;
          for (const int* j = grid_.begin(cell); j != grid_.end(cell); ++j) {
            distances_.push_back((points_.col(*j) - p).squaredNorm());
            indices_.push_back(*j);
          }
        }
      }
    }
    const double beyond = grid_.DistanceBeyond(p, centre, ring);
    if (static_cast<int>(distances_.size()) < k_) {
      GRASP_CHECK(std::isfinite(beyond), "the grid lost points: fewer than k in the whole grid");
      continue;
    }
    // The k-th smallest squared distance.
    scratch_.assign(distances_.begin(), distances_.end());
    const double kth = KthSmallest(scratch_.data(), scratch_.size(), static_cast<std::size_t>(k_ - 1));
    if (std::max(kth, floor_squared) > beyond * beyond) continue;
    neighbours_.clear();
    if (kth >= floor_squared) {
      // The k nearest: all closer than the k-th, then ties at its distance by
      // index (a strict order, so one set whatever the reading order).
      ties_.clear();
      for (std::size_t c = 0; c < distances_.size(); ++c) {
        if (distances_[c] < kth) {
          neighbours_.push_back(indices_[c]);
        } else if (distances_[c] == kth) {
          ties_.push_back(indices_[c]);
        }
      }
      std::sort(ties_.begin(), ties_.end());
      ties_.resize(static_cast<std::size_t>(k_) - neighbours_.size());
      neighbours_.insert(neighbours_.end(), ties_.begin(), ties_.end());
    } else {
      for (std::size_t c = 0; c < distances_.size(); ++c) {
        if (distances_[c] <= floor_squared) neighbours_.push_back(indices_[c]);
      }
    }
    return kth;
  }
}


std::optional<Eigen::Vector3d> PcaNormal(const Eigen::Matrix3Xd& points, const std::vector<int>& neighbours) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j : neighbours) mean += points.col(j);
  mean /= static_cast<double>(neighbours.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int j : neighbours) {
    const Eigen::Vector3d v = points.col(j) - mean;
    covariance.noalias() += v * v.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);  // closed form; eigenvalues ascending
  const Eigen::Vector3d& lambda = solver.eigenvalues();
  if (!(lambda(1) > 1e-12 * lambda(2))) return std::nullopt;
  return Eigen::Vector3d(solver.eigenvectors().col(0).normalized());
}

// A hull facet decides the sign of a member point's PCA normal only when the
// two agree to within 60° (|cos| ≥ 1/2); at an edge the blended normal is 45°
// from both facets, so either decides it the same way.
constexpr double kFacetAgreement = 0.5;

NormalField::NormalField(const ConvexHull& hull, const Eigen::Matrix3Xd& given, const VoxelGrid& grid)
    : hull_(hull),
      points_(hull.points),
      given_(given),
      patch_(points_, grid, static_cast<int>(std::min<Eigen::Index>(kNormalNeighbours, points_.cols())),
             kMinPatchRadius) {
  slot_of_point_.assign(static_cast<std::size_t>(points_.cols()), -1);
  if (given_.cols() == 0) {
    // The facet each point belongs to (the first one, if several share it).
    member_facet_.assign(static_cast<std::size_t>(points_.cols()), -1);
    for (std::size_t f = 0; f < hull_.facets.size(); ++f) {
      for (int m : hull_.facets[f].member_points) {
        if (m < 0 || m >= points_.cols()) continue;
        int& slot = member_facet_[static_cast<std::size_t>(m)];
        if (slot < 0) slot = static_cast<int>(f);
      }
    }
  }
}

const PointNormal& NormalField::At(int i) {
  int& slot = slot_of_point_[static_cast<std::size_t>(i)];
  if (slot >= 0) return cache_[static_cast<std::size_t>(slot)];
  slot = static_cast<int>(cache_.size());
  PointNormal& result = cache_.emplace_back();
  const double kth_squared = patch_.Find(i);
  result.knn_radius = std::sqrt(kth_squared);
  if (given_.cols() > 0) {
    result.normal = given_.col(i).normalized();
  } else {
    result.normal = OrientOutward(i, UnsignedNormal(i));
  }
  return result;
}

// The PCA normal of point i's patch; collinear or coincident neighbours
// leave the plane undefined: fall back to the direction from the centre of mass.
Eigen::Vector3d NormalField::UnsignedNormal(int i) const {
  if (const std::optional<Eigen::Vector3d> n = PcaNormal(points_, patch_.neighbours())) return *n;
  const Eigen::Vector3d radial = points_.col(i) - hull_.solid_centroid;
  return radial.norm() > 0.0 ? Eigen::Vector3d(radial.normalized()) : Eigen::Vector3d::UnitZ();
}

// Outward orientation (see the header). The centroid rule is exact for convex
// objects (the distance from an interior point to every tangent plane is
// positive) and a guess inside concavities, where no global rule is right
// without propagating the sign over the surface.
Eigen::Vector3d NormalField::OrientOutward(int i, const Eigen::Vector3d& n) const {
  const int f = member_facet_[static_cast<std::size_t>(i)];
  if (f >= 0) {
    const double agreement = hull_.facets[static_cast<std::size_t>(f)].normal.dot(n);
    if (std::abs(agreement) >= kFacetAgreement) return agreement < 0.0 ? Eigen::Vector3d(-n) : n;
  }
  return n.dot(points_.col(i) - hull_.solid_centroid) < 0.0 ? Eigen::Vector3d(-n) : n;
}

double NormalGridVoxel(const ConvexHull& hull) {
  const Eigen::Matrix3Xd& points = hull.points;
  const Eigen::Vector3d extent = points.rowwise().maxCoeff() - points.rowwise().minCoeff();
  const double area = hull.area > 0.0 ? hull.area : extent.squaredNorm();
  const double spacing = std::sqrt(area / static_cast<double>(points.cols()));
  return std::max({spacing * std::sqrt(kNormalNeighbours / std::numbers::pi), kMinPatchRadius, 1e-9 * extent.norm()});
}

void CheckGivenNormals(const Eigen::Matrix3Xd& normals, Eigen::Index point_count, const char* who) {
  if (normals.cols() == 0) return;
  if (normals.cols() != point_count) {
    throw InvalidArgumentError(fmt::format(
        "{}: normals has {} columns; expected one per hull point ({}), or none to estimate them",
        who, normals.cols(), point_count));
  }
  for (Eigen::Index i = 0; i < normals.cols(); ++i) {
    const double length = normals.col(i).norm();
    if (!std::isfinite(length) || !(length > 0.0)) {
      throw InvalidArgumentError(fmt::format(
          "{}: normal {} = ({}, {}, {}) is not a finite non-zero vector", who, i, normals(0, i),
          normals(1, i), normals(2, i)));
    }
  }
}


}  // namespace grasp::internal
