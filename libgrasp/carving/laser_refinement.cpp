// The cookie cutter of thesis §5.3.4, the scan spacing (5-7) and the laser
// options; the stripe and its points are in laser_stripe.cpp.
#include "grasp/carving/laser_refinement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "grasp/core/error.hpp"

namespace grasp {

OptionGroup DescribeLaserRefinementOptions(LaserRefinementOptions& o) {
  return OptionGroup{
      "laser",
      {IntegerField("stripe_min_peak_excess", o.stripe.min_peak_excess, 1, 255,
                    "grey levels: a column's strongest red excess R - max(G, B) must reach this (ours)"),
       NumberField("stripe_run_fraction", o.stripe.run_fraction, 0.0, 0.99, "",
                   "the peak's run: pixels with excess >= this fraction of the peak (ours)"),
       IntegerField("stripe_max_run_px", o.stripe.max_run_px, 1, 10000, "px: a taller run is not the stripe (ours)"),
       IntegerField("stripe_search_row_step", o.stripe.search_row_step, 1, 8,
                    "px: rows between samples of the search for each column's peak (ours)"),
       IntegerField("stripe_min_run_px", o.stripe.min_run_px, 1, 10000,
                    "px: a shorter run is an edge fragment, not used (ours)"),
       NumberField("selection_table_z_m", o.selection.table_z_m, -1.0, 1.0, "m", "height of the table top"),
       NumberField("selection_min_height_m", o.selection.min_height_m, 0.0, 0.1, "m",
                   "points at most this far above the table are the table's (5.3.2 step 3; ours)"),
       NumberField("selection_footprint_margin_m", o.selection.footprint_margin_m, 0.0, 0.05, "m",
                   "growth of the silhouette model for the object test (ours)"),
       NumberField("selection_max_gap_m", o.selection.max_gap_m, 0.0, 1.0, "m",
                   "widest break of the stripe filled by interpolation (5.3.3; ours)"),
       FlagField("selection_fill_object_edges", o.selection.fill_object_edges,
                 "also bridge the break between the object's edge and the table (its laser shadow; ours)"),
       ChoiceField("cutter_form", o.cutter.form, {"projections", "height_map"},
                   "cookie cutter: the thesis's two projections (5.3.4) or the height map (ours, default)"),
       NumberField("cutter_b_short_m", o.cutter.b_short_m, 1e-6, 0.01, "m",
                   "b_short: beam shortening step (Table 5-1: 0.25 mm)"),
       NumberField("cutter_tolerance_m", o.cutter.tolerance_m, 0.0, 0.01, "m",
                   "a beam end this far above the laser surface is not cut (thesis: 0)"),
       FlagField("cutter_cut_with_table_points", o.cutter.cut_with_table_points,
                 "also cut against the table's points (the thesis removes them)"),
       NumberField("speed_mps", o.speed_mps, 1e-6, 10.0, "m/s",
                   "v_laser: arm speed during the scan (Table 5-1: 30 mm/s)"),
       NumberField("frame_rate_hz", o.frame_rate_hz, 1e-3, 10000.0, "1/s",
                   "f_laser_cam: camera frame rate during the scan (Table 5-1: 30 fps)"),
       NumberField("region_margin_m", o.region_margin_m, 0.0, 1.0, "m",
                   "growth of the silhouette model's box for each frame's stripe search region (ours)")}};
}

void ValidateLaserRefinementOptions(const LaserRefinementOptions& options) {
  LaserRefinementOptions copy = options;
  const OptionGroup group = DescribeLaserRefinementOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
  if (options.stripe.min_run_px > options.stripe.max_run_px) {
    throw InvalidArgumentError(
        fmt::format("laser.stripe_min_run_px = {}: expected at most laser.stripe_max_run_px = {}",
                    options.stripe.min_run_px, options.stripe.max_run_px));
  }
}

double LaserFrameSpacing(double speed_mps, double frame_rate_hz) {
  if (!(std::isfinite(speed_mps) && speed_mps > 0.0 && std::isfinite(frame_rate_hz) && frame_rate_hz > 0.0)) {
    throw InvalidArgumentError(
        fmt::format("laser scan: v_laser = {} m/s and f_laser_cam = {} 1/s must be finite "
                    "and > 0 (5-7)",
                    speed_mps, frame_rate_hz));
  }
  return speed_mps / frame_rate_hz;
}

std::vector<Eigen::Vector3d> LaserScanDisplacements(int count, double speed_mps, double frame_rate_hz) {
  if (count < 0) throw InvalidArgumentError(fmt::format("laser scan: {} frames; expected ≥ 0", count));
  const double d = LaserFrameSpacing(speed_mps, frame_rate_hz);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) out.emplace_back(-k * d, 0.0, 0.0);
  return out;
}

namespace {

constexpr double kNoData = -std::numeric_limits<double>::infinity();

/// A regular grid of "highest laser point" values over one or two horizontal axes, cells aligned with the beam
/// model's block (cell i covers [origin + i · cell, origin + (i + 1) · cell)).
struct TopGrid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 0.001;
  int nx = 1;
  int ny = 1;
  bool use_x = true;        ///< false: one cell over all x (the Y_w–Z_w envelope)
  bool use_y = true;        ///< false: one cell over all y (the X_w–Z_w envelope)
  std::vector<double> top;  ///< nx × ny, index ix + nx · iy; kNoData where empty

  /// The cell of (x, y), or −1 outside the grid.
  [[nodiscard]] std::int64_t CellOf(double x, double y) const {
    const double fx = use_x ? std::floor((x - origin.x()) / cell) : 0.0;
    const double fy = use_y ? std::floor((y - origin.y()) / cell) : 0.0;
    if (!(fx >= 0.0 && fx < nx && fy >= 0.0 && fy < ny)) return -1;
    return static_cast<std::int64_t>(fx) + static_cast<std::int64_t>(nx) * static_cast<std::int64_t>(fy);
  }
  [[nodiscard]] double At(double x, double y) const {
    const std::int64_t index = CellOf(x, y);
    return index < 0 ? kNoData : top[static_cast<std::size_t>(index)];
  }
  void Add(double x, double y, double z) {
    const std::int64_t index = CellOf(x, y);
    if (index >= 0) top[static_cast<std::size_t>(index)] = std::max(top[static_cast<std::size_t>(index)], z);
  }
  /// Empty cells take the highest of their known 8 neighbours (one pass over the original values); returns the
  /// cells that held data before.
  std::size_t FillOnce() {
    std::size_t known = 0;
    const std::vector<double> original = top;
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        const std::size_t index =
            static_cast<std::size_t>(ix) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(iy);
        if (original[index] != kNoData) {
          ++known;
          continue;
        }
        double best = kNoData;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int jx = ix + dx;
            const int jy = iy + dy;
            if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
            best = std::max(
                best,
                original[static_cast<std::size_t>(jx) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(jy)]);
          }
        }
        top[index] = best;
      }
    }
    return known;
  }
};

TopGrid MakeGrid(const BeamModel& model, bool use_x, bool use_y) {
  TopGrid grid;
  grid.cell = model.pitch_m;
  grid.origin = model.block_W.min().head<2>();
  const Eigen::Vector3d size = model.block_W.sizes();
  grid.use_x = use_x;
  grid.use_y = use_y;
  grid.nx = use_x ? std::max(1, static_cast<int>(std::ceil(size.x() / grid.cell - 1e-9))) : 1;
  grid.ny = use_y ? std::max(1, static_cast<int>(std::ceil(size.y() / grid.cell - 1e-9))) : 1;
  grid.top.assign(static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny), kNoData);
  return grid;
}

struct CutCounts {
  std::size_t ends_without_data = 0;
};

/// Moves both ends of every existing beam of `stack` in by b_short while the end is above `top` at its own
/// (x, y); stops an end over a cell without data.
void CutEnds(BeamStack& stack, const TopGrid& top, const CookieCutterOptions& options, CutCounts& counts) {
  for (std::size_t i = 0; i < stack.beams.size(); ++i) {
    Beam& beam = stack.beams[i];
    if (!beam.exists) continue;
    const Eigen::Vector2d uz = stack.CellCentre(i);
    const auto surface_at = [&](double t) { return stack.axis == 0 ? top.At(t, uz.x()) : top.At(uz.x(), t); };
    const double z = uz.y() - options.tolerance_m;
    for (int end = 0; end < 2 && beam.exists; ++end) {
      while (true) {
        const double t = end == 0 ? beam.hi : beam.lo;
        const double surface = surface_at(t);
        if (surface == kNoData) {
          ++counts.ends_without_data;
          break;
        }
        if (z <= surface) break;
        if (end == 0) {
          beam.hi -= options.b_short_m;
        } else {
          beam.lo += options.b_short_m;
        }
        if (beam.hi < beam.lo) {
          beam.Remove();
          break;
        }
      }
    }
  }
}

/// A beam perpendicular to a projection's plane projects to one point: removed when that point is above the envelope.
void RemoveAbove(BeamStack& stack, const TopGrid& envelope, const CookieCutterOptions& options, CutCounts& counts) {
  for (std::size_t i = 0; i < stack.beams.size(); ++i) {
    Beam& beam = stack.beams[i];
    if (!beam.exists) continue;
    const Eigen::Vector2d uz = stack.CellCentre(i);
    // The stack's u coordinate is the envelope's coordinate (y for the X stack in Y–Z, x for the Y stack in X–Z).
    const double surface = stack.axis == 0 ? envelope.At(0.0, uz.x()) : envelope.At(uz.x(), 0.0);
    if (surface == kNoData) {
      ++counts.ends_without_data;
      continue;
    }
    if (uz.y() - options.tolerance_m > surface) beam.Remove();
  }
}

bool Cuts(const LaserPoint& point, const CookieCutterOptions& options) {
  return point.kind != LaserPointKind::kTable || options.cut_with_table_points;
}

}  // namespace

CookieCutterDiagnostics CutWithLaser(BeamModel& model, std::span<const LaserPoint> points,
                                     const CookieCutterOptions& options) {
  LaserRefinementOptions check;
  check.cutter = options;
  ValidateLaserRefinementOptions(check);

  CookieCutterDiagnostics out;
  out.volume_before_m3 = model.Volume();
  std::vector<Beam> before_x = model.along_x.beams;
  std::vector<Beam> before_y = model.along_y.beams;
  CutCounts counts;
  if (options.form == CookieCutterForm::kHeightMap) {
    TopGrid grid = MakeGrid(model, true, true);
    for (const LaserPoint& point : points) {
      if (Cuts(point, options)) grid.Add(point.p_W.x(), point.p_W.y(), point.p_W.z());
    }
    out.cells_with_data = grid.FillOnce();
    CutEnds(model.along_x, grid, options, counts);
    CutEnds(model.along_y, grid, options, counts);
  } else {
    // Steps 1–3: Y_w–Z_w. The envelope over y; the Y stack's ends are cut, the X stack's beams (points in this
    // projection) removed when above. Step 4: the same in X_w–Z_w.
    TopGrid over_y = MakeGrid(model, false, true);
    TopGrid over_x = MakeGrid(model, true, false);
    for (const LaserPoint& point : points) {
      if (!Cuts(point, options)) continue;
      over_y.Add(0.0, point.p_W.y(), point.p_W.z());
      over_x.Add(point.p_W.x(), 0.0, point.p_W.z());
    }
    out.cells_with_data = over_y.FillOnce() + over_x.FillOnce();
    CutEnds(model.along_y, over_y, options, counts);
    RemoveAbove(model.along_x, over_y, options, counts);
    CutEnds(model.along_x, over_x, options, counts);
    RemoveAbove(model.along_y, over_x, options, counts);
  }
  for (const auto& [stack, before] : {std::pair{&model.along_x, &before_x}, std::pair{&model.along_y, &before_y}}) {
    for (std::size_t i = 0; i < stack->beams.size(); ++i) {
      const Beam& now = stack->beams[i];
      const Beam& was = (*before)[i];
      if (!was.exists) continue;
      if (!now.exists) {
        ++out.beams_removed;
      } else if (now.Length() < was.Length()) {
        ++out.beams_shortened;
      }
    }
  }
  out.ends_without_data = counts.ends_without_data;
  out.volume_after_m3 = model.Volume();
  return out;
}

LaserRefinementDiagnostics RefineWithLaser(BeamModel& model, const LaserScan& scan,
                                           const LaserRefinementOptions& options, StripeSearch search) {
  ValidateLaserRefinementOptions(options);
  LaserRefinementDiagnostics out;
  const std::vector<StripeRegion> regions =
      search == StripeSearch::kModelRegion
          ? StripeRegionsOfModel(scan, model, options.region_margin_m, options.selection.table_z_m)
          : std::vector<StripeRegion>{};
  out.measurement = MeasureLaserScan(scan, &model, options, regions);
  out.cutter = CutWithLaser(model, out.measurement.points, options.cutter);
  return out;
}

}  // namespace grasp
