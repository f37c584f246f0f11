#pragma once
// ReplayCamera: a Camera that serves recorded image files from a folder, so a
// real image set — the thesis's overhead, eight slanted and laser-scan images
// (§5.2, §5.3), or pose-camera images (§7) — runs through the same code as a
// live or simulated camera.
//
// The folder's image files (.png, .jpg, .jpeg, .bmp, .tif, .tiff, .pgm, .ppm,
// any letter case) are served in lexicographic order of their file names, one
// per Capture, paced at frame_rate_hz on the device clock: a frame is stamped
// no earlier than one period after the previous one (the first at once). Name
// the files so that their order is the capture order (img_000.png, …). When
// all have been served, Capture answers kNoFrame — or starts again if loop is
// set. A file that cannot be decoded is kNoFrame naming it, and is skipped.
// If the next frame is due later than the capture timeout, Capture waits the
// timeout and answers kTimeout.
//
// Decoding uses OpenCV's imgcodecs privately; images come out as R, G, B (or
// grey with grey: true), 8-bit (16-bit files are scaled down by OpenCV).
//
// Registry name "replay"; YAML parameters: folder (required; relative to the
// workcell file), loop, frame_rate_hz, grey, calibration_file, calibration_name.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/hardware/camera.hpp"
#include "grasp/hardware/clock.hpp"
#include "grasp/hardware/registry.hpp"

namespace grasp {

struct ReplayCameraOptions {
  /// Folder holding the recorded images.
  std::filesystem::path folder;
  /// Start again from the first image after the last.
  bool loop = false;
  /// Frame rate the images are served at [Hz]: f_laser_cam = 30 fps (Table 5-1).
  double frame_rate_hz = 30.0;
  /// Deliver 1-channel grey images instead of R, G, B.
  bool grey = false;
  /// What Calibration() reports: the calibration of the camera that took the images.
  CameraCalibration calibration;

  void Validate(const std::string& where = "ReplayCameraOptions") const;
};

class ReplayCamera final : public Camera {
 public:
  /// Throws FileError if the folder does not exist or holds no image files.
  ReplayCamera(const ReplayCameraOptions& options, Clock& clock);
  explicit ReplayCamera(const BackendContext& context);

  /// The files served, in order.
  const std::vector<std::filesystem::path>& Files() const { return files_; }
  /// Index into Files() of the next image to serve.
  std::size_t NextIndex() const { return next_; }

 protected:
  CaptureResult DoCapture(double timeout_s) override;
  CameraCalibration DoCalibration() const override { return options_.calibration; }

 private:
  ReplayCameraOptions options_;
  Clock& clock_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
  bool has_previous_ = false;
  double previous_stamp_s_ = 0.0;
};

/// The image files of a folder in the order a ReplayCamera serves them.
/// Throws FileError if the folder does not exist.
std::vector<std::filesystem::path> ListReplayImages(const std::filesystem::path& folder);

}  // namespace grasp
