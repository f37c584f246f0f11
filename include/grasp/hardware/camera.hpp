#pragma once
// Camera: the hardware interface of an image source (thesis §3.1).
//
// The thesis used two Dragonfly2 cameras: the eye-in-hand camera (648 × 488,
// 3.5–8 mm lens, ring light) for the overhead, slanted and laser-scan images
// (§5.2, §5.3), and the pose camera (25 mm lens) for grasp evaluation (§7).
// Behind this interface sit the simulator's renderer, the replay camera
// (replay_camera.hpp: recorded image files from a folder) and any camera a
// plug-in brings (registry.hpp).
//
// Usage:
//   CaptureResult shot = camera.Capture();          // waits up to 1 s for a frame
//   if (!shot.status.IsOk()) log(shot.status.ToString());
//   else use(shot.image);                           // shot.image.stamp_s on the device clock
//   CameraCalibration cal = camera.Calibration();   // grasp::LoadCamera(cal.file, cal.name)
//
// The public methods are non-virtual: they check their arguments (throwing
// InvalidArgumentError, see status.hpp) and the backend's answer, then a
// backend implements the protected Do… virtuals (Drake's render-engine shape).
#include <filesystem>
#include <string>

#include "grasp/hardware/image.hpp"
#include "grasp/hardware/status.hpp"

namespace grasp {

/// Where the camera's calibration lives.
///
/// Why a file reference and not the intrinsics themselves: the Tsai model
/// (11 parameters with radial distortion, §4.3.2) belongs to grasp::camera,
/// which depends on core and OpenCV and comes after hardware; hardware may not
/// depend on it, and a second copy of Tsai's parameters here would be a second
/// source of truth. A calibration is produced offline by the §4.4 procedure
/// (`grasp calibrate`, also for the simulated cameras, ARCHITECTURE §6) and
/// stored in grasp::camera's calibration file, one entry per viewpoint — so
/// what a device knows is which file and which entry. Load it with
/// grasp::LoadCamera(file, name) (grasp/camera/calibration_io.hpp).
struct CameraCalibration {
  std::filesystem::path file;  ///< a grasp-tsai-calibration YAML file; empty = not calibrated
  std::string name;            ///< viewpoint entry in that file ("" = its single `camera`)

  bool IsCalibrated() const { return !file.empty(); }
};

/// An image, or the reason there is none.
struct CaptureResult {
  Status status;
  Image image;  ///< empty unless status.IsOk()
};

class Camera {
 public:
  /// Default time a Capture may wait for a frame [s]; far above the
  /// Dragonfly2's 1/60 s frame period (§3.1).
  static constexpr double kDefaultCaptureTimeoutS = 1.0;

  virtual ~Camera();
  Camera() = default;
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;

  /// The next frame. timeout_s [s] must be > 0 (InvalidArgumentError otherwise;
  /// +infinity waits forever). Failures (kTimeout, kNoFrame, kFault) are statuses.
  /// A backend answering ok with an image whose size does not match
  /// width × height × channels (channels 1 or 3) is reported as kFault.
  CaptureResult Capture(double timeout_s = kDefaultCaptureTimeoutS);

  /// Where this camera's calibration is stored (see CameraCalibration).
  CameraCalibration Calibration() const { return DoCalibration(); }

 protected:
  virtual CaptureResult DoCapture(double timeout_s) = 0;
  virtual CameraCalibration DoCalibration() const = 0;
};

}  // namespace grasp
