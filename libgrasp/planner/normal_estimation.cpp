// Patch search and PCA normals of normal_estimation.hpp.
#include "normal_estimation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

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

}  // namespace grasp::internal
