#include "grasp/core/ring_targets.hpp"

#include <cstddef>

namespace grasp {
namespace {

// The repeatability block (grasp/core/thesis_objects.hpp): 85 × 57 × 40 mm, frame o at the bottom face's centre.
constexpr double kBlockX = 0.085, kBlockY = 0.057, kBlockZ = 0.040;
constexpr double kTargetRadius = 0.006;
static_assert(kBlockY > 4 * kTargetRadius, "the end-face targets must fit side by side");

}  // namespace

bool IsValidRingTargetId(int id, int rings) {
  if (rings < 1 || rings > kMaxTargetRings) return false;
  return id >= (1 << (rings - 1)) && id < (1 << rings);
}

int RingTargetId(const std::vector<bool>& painted) {
  int id = 0;
  for (std::size_t i = 0; i < painted.size() && i < static_cast<std::size_t>(kMaxTargetRings); ++i) {
    if (painted[i]) id |= 1 << i;
  }
  return id;
}

std::vector<RingTargetSpec> ThesisBlockTargets() {
  std::vector<RingTargetSpec> targets;
  int id = 16;
  auto add = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& normal) {
    RingTargetSpec target;
    target.centre_O = centre;
    target.normal_O = normal;
    target.outer_radius_m = kTargetRadius;
    target.id = id++;
    targets.push_back(target);
  };
  // The two 85 × 57 faces (top z = 40 mm, then bottom z = 0): a quincunx.
  for (const double z : {kBlockZ, 0.0}) {
    const Eigen::Vector3d n(0.0, 0.0, z > 0.0 ? 1.0 : -1.0);
    add({0.0, 0.0, z}, n);
    for (const double x : {-0.026, 0.026}) {
      for (const double y : {-0.014, 0.014}) add({x, y, z}, n);
    }
  }
  // The two 57 × 40 end faces (x = ±42.5 mm): two each.
  for (const double x : {kBlockX / 2, -kBlockX / 2}) {
    for (const double y : {-0.014, 0.014}) add({x, y, kBlockZ / 2}, {x > 0.0 ? 1.0 : -1.0, 0.0, 0.0});
  }
  return targets;
}

Eigen::Vector3d ThesisBlockCentre() { return {0.0, 0.0, kBlockZ / 2}; }

}  // namespace grasp
