#include "grasp/sim/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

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
  if (!(p.centre_W.allFinite() && p.centre_W.cwiseAbs().maxCoeff() <= kMaxPlayfieldCentreM)) {
    throw InvalidArgumentError(fmt::format("playfield.centre_W = ({}, {}); each coordinate must be in [-{}, {}] m",
                                           p.centre_W.x(), p.centre_W.y(), kMaxPlayfieldCentreM, kMaxPlayfieldCentreM));
  }
  for (const auto& [value, field] : {std::pair{p.size_m.x(), "playfield.size_m.x"}, std::pair{p.size_m.y(), "playfield.size_m.y"}}) {
    if (!(std::isfinite(value) && value > 0.0 && value <= kMaxPlayfieldSizeM)) {
      throw InvalidArgumentError(fmt::format("{} = {}; must be in (0, {}] m (the table is {} m wide)", field, value,
                                             kMaxPlayfieldSizeM, kMaxPlayfieldSizeM));
    }
  }
  RequirePositive(p.bump_pitch_m, "playfield.bump_pitch_m");
  // The grid's size, counted in doubles (a tiny pitch must not overflow an int).
  const double nx = std::floor(p.size_m.x() / p.bump_pitch_m) + 1.0;
  const double ny = std::floor(p.size_m.y() / p.bump_pitch_m) + 1.0;
  if (!(nx * ny <= static_cast<double>(kMaxPlayfieldBumps))) {
    throw InvalidArgumentError(fmt::format(
        "playfield.bump_pitch_m = {}; gives {:.3g} x {:.3g} bumps over {} x {} m, at most {} allowed", p.bump_pitch_m,
        nx, ny, p.size_m.x(), p.size_m.y(), kMaxPlayfieldBumps));
  }
  if (!(std::isfinite(p.bump_radius_m) && p.bump_radius_m > 0.0 && p.bump_radius_m <= 0.5 * p.bump_pitch_m)) {
    throw InvalidArgumentError(fmt::format(
        "playfield.bump_radius_m = {}; must be in (0, bump_pitch_m / 2 = {}] m so that neighbouring bumps do not "
        "overlap",
        p.bump_radius_m, 0.5 * p.bump_pitch_m));
  }
  if (!(std::isfinite(p.bump_height_min_m) && std::isfinite(p.bump_height_max_m) && p.bump_height_min_m > 0.0 &&
        p.bump_height_min_m <= p.bump_height_max_m && p.bump_height_max_m <= 2.0 * p.bump_radius_m)) {
    throw InvalidArgumentError(fmt::format(
        "playfield.bump_height_min_m = {}, bump_height_max_m = {}; need 0 < min <= max <= 2 * bump_radius_m = {} m",
        p.bump_height_min_m, p.bump_height_max_m, 2.0 * p.bump_radius_m));
  }
  if (!(std::isfinite(p.bump_jitter_m) && p.bump_jitter_m >= 0.0 && p.bump_jitter_m <= 0.5 * p.bump_pitch_m)) {
    throw InvalidArgumentError(fmt::format("playfield.bump_jitter_m = {}; must be in [0, bump_pitch_m / 2 = {}] m",
                                           p.bump_jitter_m, 0.5 * p.bump_pitch_m));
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
