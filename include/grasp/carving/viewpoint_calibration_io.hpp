#pragma once
// The viewpoint-calibration file (docs/formats.md "Viewpoint calibration"):
// what the §4.4 calibration (thesis §4.4 steps 1–3, Figure 4-11; see
// capture_procedure.hpp) leaves behind for the capture procedure, so that a
// cell is calibrated once and captured from many times — by `grasp capture`
// on the simulated rig (--calibration-out) and on any workcell (--workcell
// --calibration).
//
// One YAML file. The cameras are an embedded grasp-tsai-calibration document
// (grasp/camera/calibration_io.hpp, the format of `grasp calibrate` and of a
// capture folder's calibration.yaml): one viewpoint per calibrated view, and
// "laser_plane" (the laser camera relative to the plane frame P) when the
// laser plane was calibrated. Everything else is in the manifest around it:
//
//   format: grasp-viewpoint-calibration
//   version: 1
//   centre_W_m: [x, y]                       # c0
//   X_WT: [[…4 numbers…] × 4]                # the card's frame in w (step 1)
//   X_WL_calibration: [[…] × 4]              # the laser frame at step 3
//   view_options: {h_m: 0.309, z_drop_m: 0.015, …}   # every field of the "views" group
//   views:                                   # in calibration order
//     - {name: slanted_5, dots: 63}
//   skipped: ["slanted_4: out of reach: …"]  # optional
//   laser: {X_WP: [[…] × 4]}                 # optional: the laser plane in w
//   cameras:                                 # a grasp-tsai-calibration document
//     format: grasp-tsai-calibration
//     version: 1
//     viewpoints: {slanted_5: {…}, laser_plane: {…}}
//
// Reading refuses unknown keys, a missing key, another format or version, a
// number that is not finite, a pose that is not rigid, a view listed twice
// or without its camera, a camera without its view, "laser_plane" without
// `laser` or the other way round; each error is one line naming the file and
// the key. Reads are bounded (kMaxTextFileBytes); writes are atomic
// (grasp/core/file_io.hpp).
//
//   grasp::SaveViewpointCalibration("cell_calibration.yaml", grasp::CalibrateSimCell(scene, vision));
//   const grasp::ViewpointCalibration cal = grasp::LoadViewpointCalibration("cell_calibration.yaml");
#include <filesystem>
#include <string>

#include "grasp/carving/capture_procedure.hpp"

namespace grasp {

inline constexpr const char* kViewpointCalibrationFormat = "grasp-viewpoint-calibration";
inline constexpr int kViewpointCalibrationVersion = 1;

/// The file's text. Throws InvalidArgumentError for a calibration that would
/// not read back (no views, an empty, duplicate or reserved ("laser_plane")
/// view name, a non-finite number, an invalid camera).
std::string ViewpointCalibrationToYaml(const ViewpointCalibration& calibration);
/// Parses and checks the text; `source` names it in errors (usually the path).
/// Throws FileError for a YAML syntax error, InvalidArgumentError naming
/// "source: key" otherwise.
ViewpointCalibration ViewpointCalibrationFromYaml(const std::string& text, const std::string& source);

/// Writes the file atomically. Throws as ViewpointCalibrationToYaml, or FileError naming the path.
void SaveViewpointCalibration(const std::filesystem::path& path, const ViewpointCalibration& calibration);
/// Reads the file (at most kMaxTextFileBytes). Throws FileError naming the
/// path when it cannot be read (missing, a folder, too big, binary), else as
/// ViewpointCalibrationFromYaml.
ViewpointCalibration LoadViewpointCalibration(const std::filesystem::path& path);

}  // namespace grasp
