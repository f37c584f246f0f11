#include "grasp/sim/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"

namespace grasp {
namespace {

void RequirePositive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InvalidArgumentError(fmt::format("{} = {}; must be positive and finite", field, value));
  }
}

}  // namespace

void ValidatePlayfieldOptions(const PlayfieldOptions& p) {
  RequirePositive(p.bump_pitch_m, "playfield.bump_pitch_m");
  RequirePositive(p.bump_radius_m, "playfield.bump_radius_m");
  RequirePositive(p.size_m.x(), "playfield.size_m.x");
  RequirePositive(p.size_m.y(), "playfield.size_m.y");
  if (!p.centre_W.allFinite()) {
    throw InvalidArgumentError(
        fmt::format("playfield.centre_W = ({}, {}); must be finite", p.centre_W.x(), p.centre_W.y()));
  }
  if (!(p.bump_height_min_m > 0.0 && p.bump_height_min_m <= p.bump_height_max_m &&
        p.bump_height_max_m <= 2.0 * p.bump_radius_m)) {
    throw InvalidArgumentError(fmt::format(
        "playfield.bump_height_min_m = {}, bump_height_max_m = {}; need 0 < min <= max <= 2 * bump_radius_m = {}",
        p.bump_height_min_m, p.bump_height_max_m, 2.0 * p.bump_radius_m));
  }
  if (!(p.bump_jitter_m >= 0.0 && std::isfinite(p.bump_jitter_m))) {
    throw InvalidArgumentError(fmt::format("playfield.bump_jitter_m = {}; must be >= 0", p.bump_jitter_m));
  }
}

std::vector<PlayfieldBump> MakePlayfieldBumps(const PlayfieldOptions& p) {
  ValidatePlayfieldOptions(p);
  std::vector<PlayfieldBump> bumps;
  Rng rng(p.layout_seed);
  const int nx = std::max(1, static_cast<int>(std::floor(p.size_m.x() / p.bump_pitch_m)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor(p.size_m.y() / p.bump_pitch_m)) + 1);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double x =
          p.centre_W.x() + (i - 0.5 * (nx - 1)) * p.bump_pitch_m + rng.Uniform(-1.0, 1.0) * p.bump_jitter_m;
      const double y =
          p.centre_W.y() + (j - 0.5 * (ny - 1)) * p.bump_pitch_m + rng.Uniform(-1.0, 1.0) * p.bump_jitter_m;
      const double h = rng.Uniform(p.bump_height_min_m, p.bump_height_max_m);
      bumps.push_back({Eigen::Vector3d(x, y, h - p.bump_radius_m), p.bump_radius_m});
    }
  }
  return bumps;
}

}  // namespace grasp
