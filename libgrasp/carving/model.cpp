#include "grasp/carving/model.hpp"

#include <chrono>
#include <span>

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

std::vector<OptionGroup> DescribeModelOptions(ModelOptions& o) {
  return {OptionGroup{"model", {FlagField("use_laser", o.use_laser, "refine the silhouette model with the laser scan (§5.3)")}},
          DescribeSilhouetteOptions(o.silhouette), DescribeCarveOptions(o.carve),
          DescribeLaserRefinementOptions(o.laser)};
}

void ValidateModelOptions(const ModelOptions& options) {
  ValidateSilhouetteOptions(options.silhouette);
  ValidateCarveOptions(options.carve);
  ValidateLaserRefinementOptions(options.laser);
}

ModelResult BuildModel(const Capture& capture, const ModelOptions& options) {
  ValidateModelOptions(options);
  if (capture.views.empty()) throw InvalidArgumentError("model: the capture has no views");
  const auto start = Clock::now();
  ModelResult result;

  // §5.2.3: one silhouette per view.
  auto t = Clock::now();
  std::vector<SilhouetteView> carving;
  for (const CaptureView& view : capture.views) {
    Silhouette silhouette = ComputeSilhouette(view.image, options.silhouette);
    ModelViewReport report;
    report.name = view.name;
    report.status = silhouette.status;
    report.reason = silhouette.reason;
    report.area_px = silhouette.area_px;
    report.used = silhouette.status == SilhouetteStatus::kOk;
    if (report.used) carving.push_back({view.name, silhouette.mask, view.camera});
    result.views.push_back(std::move(report));
    if (options.keep_diagnostics) result.silhouettes.push_back(std::move(silhouette));
  }
  result.timing.silhouettes_s = SecondsSince(t);
  if (capture.views.front().name != "overhead" || !result.views.front().used) {
    result.failure = fmt::format("the overhead view gives no model: {} ({})", SilhouetteStatusName(result.views.front().status),
                                 result.views.front().reason);
    result.timing.total_s = SecondsSince(start);
    return result;
  }

  // §5.2.4: the starting block from the overhead view, then every usable view in turn.
  t = Clock::now();
  result.block_W = StartingBlock(carving.front(), options.carve);
  result.beams = MakeBeamModel(result.block_W, options.carve.pitch_m);
  std::size_t used = 0;
  for (ModelViewReport& report : result.views) {
    if (!report.used) continue;
    report.carve = CarveView(result.beams, carving[used++], options.carve);
    if (options.keep_diagnostics) result.stages.push_back(result.beams);
  }
  result.timing.carve_s = SecondsSince(t);

  // §5.3: the laser's cookie cutter.
  if (options.use_laser && capture.laser && !capture.laser->frames.empty()) {
    t = Clock::now();
    // Only each frame's region around the silhouette model is read (the same cut as the whole images).
    result.laser = RefineWithLaser(result.beams, *capture.laser, options.laser, StripeSearch::kModelRegion);
    result.timing.laser_s = SecondsSince(t);
    if (options.keep_diagnostics) result.stages.push_back(result.beams);
  }

  result.cloud_W = result.beams.EndPoints();
  if (result.cloud_W.empty()) result.failure = "every beam was carved away: the views' silhouettes do not agree";
  result.timing.total_s = SecondsSince(start);
  return result;
}

}  // namespace grasp
