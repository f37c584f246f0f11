#pragma once
// The model of an unknown object from a capture (thesis ch. 5, Figure 3-3):
// silhouettes of the nine views (§5.2.3, silhouette.hpp), the beam-based
// visual hull (§5.2.4, visual_hull.hpp), then the laser's cookie cutter
// (§5.3, laser_refinement.hpp). The output is the cloud of beam end points
// in w (§5.2.4) — what the planner plans on — with diagnostics of every step.
//
// Which views carve: the overhead view must give one whole object (status
// ok): it makes the starting block. A slanted view whose silhouette is not
// ok (no object, touches the border, several blobs) is left out and
// reported: a silhouette cut by the image border would cut the object. The
// laser step needs a scan in the capture; ModelOptions::use_laser off gives
// the silhouette-only model (`grasp model --no-laser`).
//
//   grasp::Capture capture = grasp::LoadCapture("capture/");
//   grasp::ModelResult model = grasp::BuildModel(capture);
//   if (model.ok()) plan_on(model.cloud_W);
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "grasp/carving/beam_model.hpp"
#include "grasp/carving/capture.hpp"
#include "grasp/carving/laser_refinement.hpp"
#include "grasp/carving/silhouette.hpp"
#include "grasp/carving/visual_hull.hpp"
#include "grasp/core/options.hpp"
#include "grasp/core/point_cloud.hpp"

namespace grasp {

struct ModelOptions {
  SilhouetteOptions silhouette;
  CarveOptions carve;
  LaserRefinementOptions laser;
  /// Refine with the capture's laser scan (§5.3); off: the silhouette model alone.
  bool use_laser = true;
  /// Keep each view's silhouette images and the beam model after each view (for `--debug`).
  bool keep_diagnostics = false;
};
/// The YAML groups "silhouette", "carve", "laser" (and "model": use_laser).
std::vector<OptionGroup> DescribeModelOptions(ModelOptions& options);
/// Throws InvalidArgumentError naming the field.
void ValidateModelOptions(const ModelOptions& options);

/// What one view did.
struct ModelViewReport {
  std::string name;
  SilhouetteStatus status = SilhouetteStatus::kNoObject;
  std::string reason;
  double area_px = 0.0;
  /// Carved with (its silhouette was ok).
  bool used = false;
  CarveViewDiagnostics carve;
};

struct ModelTiming {
  double silhouettes_s = 0.0;
  double carve_s = 0.0;
  double laser_s = 0.0;
  double total_s = 0.0;
};

struct ModelResult {
  /// Empty when a model was made; else why not (one line).
  std::string failure;
  /// The beam end points in w (§5.2.4): the model. [m]
  PointCloud cloud_W;
  /// The final beams.
  BeamModel beams;
  /// The starting block (§5.2.4, from the overhead silhouette). [m]
  Eigen::AlignedBox3d block_W;
  std::vector<ModelViewReport> views;
  /// Whether the laser refined the model, and what it did.
  std::optional<LaserRefinementDiagnostics> laser;
  ModelTiming timing;
  /// With keep_diagnostics: each view's silhouette (same order as `views`), and the
  /// beam model after each carving view (Figure 5-8) and after the laser.
  std::vector<Silhouette> silhouettes;
  std::vector<BeamModel> stages;

  [[nodiscard]] bool ok() const { return failure.empty(); }
};

/// Builds the model (see the overview). Throws InvalidArgumentError for bad
/// options or a capture with no views; a capture that gives no model (no
/// object in the overhead image, everything carved away) is a result with
/// `failure` set.
ModelResult BuildModel(const Capture& capture, const ModelOptions& options = {});

}  // namespace grasp
