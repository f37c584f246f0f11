#include "grasp/carving/beam_model.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {

Eigen::Vector2d BeamStack::CellCentre(std::size_t index) const {
  const auto i_u = static_cast<int>(index % static_cast<std::size_t>(count_u));
  const auto i_z = static_cast<int>(index / static_cast<std::size_t>(count_u));
  return origin + pitch_m * Eigen::Vector2d(i_u, i_z);
}

Eigen::Vector3d BeamStack::PointAt(std::size_t index, double t) const {
  const Eigen::Vector2d uz = CellCentre(index);
  return axis == 0 ? Eigen::Vector3d(t, uz.x(), uz.y()) : Eigen::Vector3d(uz.x(), t, uz.y());
}

std::size_t BeamStack::ExistingCount() const {
  std::size_t n = 0;
  for (const Beam& beam : beams) n += beam.exists ? 1 : 0;
  return n;
}

double BeamStack::Volume() const {
  double length = 0.0;
  for (const Beam& beam : beams) length += beam.Length();
  return length * pitch_m * pitch_m;
}

PointCloud BeamModel::EndPoints() const {
  PointCloud cloud;
  cloud.points.resize(3, static_cast<Eigen::Index>(2 * ExistingBeams()));
  Eigen::Index column = 0;
  for (const BeamStack* stack : {&along_x, &along_y}) {
    for (std::size_t i = 0; i < stack->beams.size(); ++i) {
      if (!stack->beams[i].exists) continue;
      cloud.points.col(column++) = stack->Start(i);
      cloud.points.col(column++) = stack->End(i);
    }
  }
  return cloud;
}

PointCloud BeamModel::SurfacePoints() const {
  const BeamStack& s = along_x;
  const double h = 0.5 * s.pitch_m;
  std::vector<Eigen::Vector3d> points;
  auto covers = [&s](int i_u, int i_z, double t) {
    if (i_u < 0 || i_z < 0 || i_u >= s.count_u || i_z >= s.count_z) return false;
    const Beam& b = s.beams[s.Index(i_u, i_z)];
    return b.exists && t >= b.lo && t <= b.hi;
  };
  for (int i_z = 0; i_z < s.count_z; ++i_z) {
    for (int i_u = 0; i_u < s.count_u; ++i_u) {
      const std::size_t index = s.Index(i_u, i_z);
      const Beam& beam = s.beams[index];
      if (!beam.exists) continue;
      points.push_back(s.Start(index));
      points.push_back(s.End(index));
      const int steps = std::max(1, static_cast<int>(std::ceil(beam.Length() / s.pitch_m)));
      for (int k = 0; k <= steps; ++k) {
        const double t = beam.lo + (beam.hi - beam.lo) * k / steps;
        const Eigen::Vector3d c = s.PointAt(index, t);
        if (!covers(i_u, i_z + 1, t)) points.push_back(c + Eigen::Vector3d(0.0, 0.0, h));
        if (!covers(i_u, i_z - 1, t)) points.push_back(c - Eigen::Vector3d(0.0, 0.0, h));
        if (!covers(i_u + 1, i_z, t)) points.push_back(c + Eigen::Vector3d(0.0, h, 0.0));
        if (!covers(i_u - 1, i_z, t)) points.push_back(c - Eigen::Vector3d(0.0, h, 0.0));
      }
    }
  }
  PointCloud cloud;
  cloud.points.resize(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) cloud.points.col(static_cast<Eigen::Index>(i)) = points[i];
  return cloud;
}

namespace {

BeamStack MakeStack(int axis, const Eigen::AlignedBox3d& block, double pitch) {
  const int u_axis = axis == 0 ? 1 : 0;
  BeamStack stack;
  stack.axis = axis;
  stack.pitch_m = pitch;
  const double u_extent = block.max()[u_axis] - block.min()[u_axis];
  const double z_extent = block.max().z() - block.min().z();
  stack.count_u = std::max(1, static_cast<int>(std::floor(u_extent / pitch + 1e-9)));
  stack.count_z = std::max(1, static_cast<int>(std::floor(z_extent / pitch + 1e-9)));
  const std::size_t count = static_cast<std::size_t>(stack.count_u) * static_cast<std::size_t>(stack.count_z);
  if (count > kMaxBeamsPerStack) {
    throw InvalidArgumentError(fmt::format(
        "beam model: a {:.3f} × {:.3f} m cross-section at pitch {} m needs {} beams per stack; at most {} "
        "(raise the pitch or shrink the block)",
        u_extent, z_extent, pitch, count, kMaxBeamsPerStack));
  }
  // Centre the grid in the block: the cells' half-pitch margins are equal on both sides.
  stack.origin = Eigen::Vector2d(block.min()[u_axis] + 0.5 * (u_extent - (stack.count_u - 1) * pitch),
                                 block.min().z() + 0.5 * (z_extent - (stack.count_z - 1) * pitch));
  stack.beams.assign(count, Beam{block.min()[axis], block.max()[axis], true});
  return stack;
}

}  // namespace

BeamModel MakeBeamModel(const Eigen::AlignedBox3d& block_W, double pitch_m) {
  if (!(block_W.min().allFinite() && block_W.max().allFinite()) ||
      !(block_W.max().array() > block_W.min().array()).all()) {
    throw InvalidArgumentError(fmt::format("beam model: the starting block [{}, {}, {}] … [{}, {}, {}] m must be "
                                           "finite with max > min on every axis",
                                           block_W.min().x(), block_W.min().y(), block_W.min().z(),
                                           block_W.max().x(), block_W.max().y(), block_W.max().z()));
  }
  if (!(std::isfinite(pitch_m) && pitch_m > 0.0)) {
    throw InvalidArgumentError(fmt::format("beam model: pitch_m = {}; expected a finite value > 0", pitch_m));
  }
  BeamModel model;
  model.block_W = block_W;
  model.pitch_m = pitch_m;
  model.along_x = MakeStack(0, block_W, pitch_m);
  model.along_y = MakeStack(1, block_W, pitch_m);
  return model;
}

}  // namespace grasp
