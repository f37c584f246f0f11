#pragma once
// The vision model in the simulated workcell (thesis ch. 5, §3.2 step 1,
// §9.4): what a trial with `--model vision` plans on instead of the oracle
// cloud. The simulated rig (grasp/sim/sim_rig.hpp) is calibrated once per
// cell by the §4.4 procedure from rendered dot-grid images
// (CalibrateSimCell), then for every trial the capture procedure
// (grasp/carving/capture_procedure.hpp) drives it over the object where the
// drop left it, and BuildModel (grasp/carving/model.hpp) makes the model from
// nothing but that capture.
//
// Seeds: the calibration's rig (its noise and repeatability draws) is seeded
// by VisionOptions::calibration_seed, the same for every trial of a cell; a
// trial's capture by its own seed (mixed, so the capture's draws never shift
// the trial's Rng: a vision trial drops the object exactly where the oracle
// trial of the same seed does).
//
//   const grasp::ViewpointCalibration cal = grasp::CalibrateSimCell(scene, vision);
//   grasp::VisionObservation seen = grasp::ObserveWithVision(object, drop.X_WO, scene, vision, cal, seed);
#include <cstdint>
#include <functional>
#include <memory>

#include <Eigen/Geometry>

#include "grasp/camera/dot_grid.hpp"
#include "grasp/carving/capture_procedure.hpp"
#include "grasp/carving/model.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/sim/sim_rig.hpp"

namespace grasp {

struct VisionOptions {
  /// The rig: arm workspace, camera noise and supersampling, laser jitter, robot repeatability.
  SimRigOptions rig;
  CaptureOptions capture;
  ModelOptions model;
  /// The card laid on the table for §4.4 steps 1–2, and the one stood in the laser plane for step 3.
  DotGridOptions table_card = TableCalibrationCard();
  DotGridOptions plane_card = PlaneCalibrationCard();
  /// The yaw the table card really lies at (§4.4 step 1 finds it; the layer meant 0). [rad]
  double table_card_yaw_rad = 0.02;
  /// The nominal lens the calibrations start from (the simulated camera's sensor, f = 6.3 mm, no distortion).
  double nominal_f_m = 6.3e-3;
  /// Seed of the calibration session's rig.
  std::uint64_t calibration_seed = 1;
  /// Also build the silhouette-only model of every capture (to measure what the laser adds; not planned on).
  bool silhouette_model_too = true;
};

/// §4.4 in the simulated cell: the table card and the plane card rendered
/// through the rig, calibrated by CalibrateViewpoints and CalibrateScanLaser.
/// The card lies on the bare flat table around the middle of the drop region.
/// Throws CaptureError when a calibration fails.
ViewpointCalibration CalibrateSimCell(const SceneOptions& scene, const VisionOptions& options);

struct SimCaptureResult {
  Capture capture;
  CaptureReport report;
  double capture_s = 0.0;  ///< wall clock of the capture (rendering included) [s]
};

/// Called with every image the rig's camera served, in order (what a replay camera serves back).
using ServedImageHook = std::function<void(const Image& image)>;

/// The object at rest at X_WO in `scene`, captured by the rig (RunCapture), calibrated as
/// `calibration` says; `seed` seeds the rig's noise and repeatability for this capture.
/// `on_image`, if set, sees every image the camera served (an exception it throws ends the capture).
SimCaptureResult CaptureInSim(const SimObject& object, const Eigen::Isometry3d& X_WO, const SceneOptions& scene,
                              const VisionOptions& options, const ViewpointCalibration& calibration, std::uint64_t seed,
                              const ServedImageHook& on_image = {});

struct VisionObservation {
  Capture capture;
  CaptureReport report;
  ModelResult model;
  /// The same capture's model without the laser (options.silhouette_model_too).
  std::optional<ModelResult> silhouette_model;
  double capture_s = 0.0;  ///< wall clock of the capture (rendering included) [s]
};

/// CaptureInSim, then BuildModel on the capture alone.
VisionObservation ObserveWithVision(const SimObject& object, const Eigen::Isometry3d& X_WO, const SceneOptions& scene,
                                    const VisionOptions& options, const ViewpointCalibration& calibration,
                                    std::uint64_t seed);

/// The seed of a trial's capture, from the trial's seed (a fixed mix: never the trial's own stream).
std::uint64_t CaptureSeed(std::uint64_t trial_seed);

}  // namespace grasp
