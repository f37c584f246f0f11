#pragma once
// Sensor constants of a camera and presets for the thesis cameras (§3.1, §4.3.2).
//
// Tsai's model (§4.3.2, equations 4-15 … 4-17) separates what the manufacturer
// states about the sensor — the element pitch d_x, d_y, the number of sensor
// elements per line N_cx and the number of pixels per line the frame grabber
// delivers N_fx — from what calibration estimates (f, κ1, s_x, C_x, C_y, R, T).
// These constants are never estimated: they fix the metric scale of the
// sensor plane, so that f comes out in metres.
//
// The thesis's two cameras are Point Grey Dragonfly2 units with a Sony
// ICX424AL 1/3" CCD, 648 × 488 pixels of 7.4 µm (§3.1): the eye-in-hand camera
// with a 3.5–8 mm variable lens, and the pose-evaluation camera with a 25 mm
// lens. The Dragonfly2 digitises each sensor element directly (IEEE-1394
// digital output, no analogue resampling), so N_cx = N_fx and s_x = 1 are the
// right nominal values; Willson's analogue camera + frame grabber presets had
// N_cx ≠ N_fx, which is what d'_x (4-17) accounts for.
//
// Pixel convention throughout grasp::camera: (X_f, Y_f) = (column, row) with
// the centre of the top-left pixel at (0, 0) (OpenCV's convention), so the
// nominal image centre of a W × H image is ((W − 1)/2, (H − 1)/2).

namespace grasp {

struct SensorConstants {
  /// N_cx: number of sensor elements in the X (row) direction (4-17). [count]
  double ncx = 648.0;
  /// N_fx: number of pixels in a line as sampled by the computer (4-17). [count]
  double nfx = 648.0;
  /// d_x: centre-to-centre distance of adjacent sensor elements along X (4-15). [m]
  double dx_m = 7.4e-6;
  /// d_y: centre-to-centre distance of adjacent sensor elements along Y (4-16). [m]
  double dy_m = 7.4e-6;
  /// Image width in pixels (informational; 0 = unknown). [px]
  int width_px = 648;
  /// Image height in pixels (informational; 0 = unknown). [px]
  int height_px = 488;

  /// d'_x = d_x N_cx / N_fx, the effective pixel pitch along X (4-17). [m]
  [[nodiscard]] double EffectiveDxM() const { return dx_m * ncx / nfx; }
};

/// Throws InvalidArgumentError naming the field if a constant is not finite and
/// positive (the image size may be 0 = unknown, but not negative).
void ValidateSensorConstants(const SensorConstants& sensor);

/// Point Grey Dragonfly2 with a Sony ICX424AL CCD: 648 × 488, 7.4 µm square
/// pixels, N_cx = N_fx (§3.1).
SensorConstants Dragonfly2Icx424Sensor();

/// Eye-in-hand lens: a manually set variable focal length of 3.5–8 mm (§3.1). [m]
inline constexpr double kEyeInHandLensMinFocalLengthM = 3.5e-3;
inline constexpr double kEyeInHandLensMaxFocalLengthM = 8.0e-3;
/// Pose-evaluation camera lens: 25 mm (§3.1). [m]
inline constexpr double kPoseCameraLensFocalLengthM = 25.0e-3;

}  // namespace grasp
