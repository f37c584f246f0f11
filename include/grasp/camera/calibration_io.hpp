#pragma once
// Calibration files: the calibrated cameras (YAML), the sensor file and the
// point-correspondence file of `grasp calibrate` (thesis §4.3.3, §4.4).
//
// Calibration file (YAML, versioned; units SI; every key checked, unknown keys
// rejected by name):
//
//   format: grasp-tsai-calibration
//   version: 1
//   camera:                     # one camera …
//     sensor: {Ncx: 648, Nfx: 648, dx_m: 7.4e-06, dy_m: 7.4e-06, width_px: 648, height_px: 488}
//     f_m: 0.00801
//     kappa1_per_m2: 1510.2
//     sx: 1
//     Cx_px: 330.1
//     Cy_px: 239.8
//     R: [[r1, r2, r3], [r4, r5, r6], [r7, r8, r9]]   # world → camera (4-6)
//     T_m: [Tx, Ty, Tz]                                  # (4-7)
//     R_rpy_rad: [Rx, Ry, Rz]   # informational (Willson's RPY of R); must agree with R if present
//     errors: {distorted_px: {mean, stddev, max}, undistorted_px: {…}, object_space_m: {…}, points: 25}
//   viewpoints:                 # … or a named set, one calibration per viewpoint (§4.4)
//     overhead: { … same keys as camera … }
//     slant_0: { … }
//
// A file holds `camera` or `viewpoints`, not both. `errors` is optional.
//
// Sensor file (`--sensor`): a flat mapping with exactly the keys Ncx, Nfx
// (counts), dx_m, dy_m (metres per sensor element), Cx_px, Cy_px (initial
// image centre), sx, and optionally width_px, height_px.
//
// Correspondence file (`--points`): one point per line, `xw yw zw Xf Yf`
// (world coordinates, then pixel column and row), as in Willson's classic
// data files; blank lines and lines starting with '#' are skipped. The world
// columns are in the unit given by the caller (mm or m); pixels are pixels.
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/tsai_camera.hpp"

namespace grasp {

inline constexpr int kCalibrationFileVersion = 1;
inline constexpr const char* kCalibrationFileFormat = "grasp-tsai-calibration";

/// One calibrated camera of a file: a viewpoint name ("" for a single-camera
/// file), the camera and, if recorded, its calibration errors.
struct NamedCalibration {
  std::string name;
  TsaiCamera camera;
  bool has_errors = false;
  CalibrationErrors errors;
};

/// The YAML text of the calibrations: a single-camera file when there is one
/// calibration with an empty name, otherwise `viewpoints`. Throws
/// InvalidArgumentError for an invalid camera or duplicate/empty names in a set.
std::string CalibrationsToYaml(const std::vector<NamedCalibration>& calibrations);
/// Parses and validates; `source` names the text in errors. Throws FileError for
/// YAML syntax errors, InvalidArgumentError naming "source: key" otherwise.
std::vector<NamedCalibration> CalibrationsFromYaml(const std::string& text, const std::string& source);
void SaveCalibrationFile(const std::filesystem::path& path, const std::vector<NamedCalibration>& calibrations);
std::vector<NamedCalibration> LoadCalibrationFile(const std::filesystem::path& path);
/// The camera of a single-camera file (name empty) or the named viewpoint of a
/// set; throws InvalidArgumentError listing the names if it is not there.
TsaiCamera LoadCamera(const std::filesystem::path& path, const std::string& name = "");

/// A sensor file → a nominal camera holding the sensor constants and the
/// starting s_x, C_x, C_y (its f, κ1 and pose are the defaults).
TsaiCamera SensorFromYaml(const std::string& text, const std::string& source);
TsaiCamera LoadSensorFile(const std::filesystem::path& path);
/// The text of a sensor file for `camera` (its sensor, s_x, C_x, C_y).
std::string SensorToYaml(const TsaiCamera& camera);

/// Parses `xw yw zw Xf Yf` rows; world columns are multiplied by
/// `world_unit_m` (1e-3 for mm). Throws InvalidArgumentError naming the line.
std::vector<Correspondence> CorrespondencesFromText(const std::string& text, const std::string& source,
                                                    double world_unit_m);
std::vector<Correspondence> LoadCorrespondenceFile(const std::filesystem::path& path, double world_unit_m);
/// Writes `xw yw zw Xf Yf` rows, world columns divided by `world_unit_m`.
std::string CorrespondencesToText(const std::vector<Correspondence>& points, double world_unit_m);

}  // namespace grasp
