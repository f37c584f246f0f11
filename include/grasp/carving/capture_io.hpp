#pragma once
// The capture folder (docs/formats.md "Capture folder"): a versioned manifest,
// the viewpoints' calibrations and PNG images, so that a capture made on a real
// workcell can be modelled offline and a test can prove the modelling reads
// nothing but the folder.
//
//   CAPTURE_DIR/
//     capture.yaml        manifest (below)
//     calibration.yaml    grasp-tsai-calibration "viewpoints": one per view,
//                         and "laser_plane" (the laser camera relative to the plane frame P)
//     overhead.png, slanted_1.png … slanted_8.png
//     laser/frame_0000.png …
//
//   format: grasp-capture
//   version: 1
//   centre_W_m: [x, y]
//   calibration: calibration.yaml
//   views:
//     - {name: overhead, image: overhead.png}
//     - {name: slanted_1, image: slanted_1.png}
//   skipped: ["slanted_5: out of reach: …"]        # optional
//   laser:                                          # optional
//     speed_mps: 0.03
//     frame_rate_hz: 30
//     X_WP: [[…4 numbers…] × 4]                     # the plane frame P in w
//     frames:
//       - {image: laser/frame_0000.png, displacement_W_m: [dx, dy, dz]}
//
// Reading checks everything before anything is modelled: unknown keys, a view
// name outside overhead / slanted_1 … slanted_8 or given twice, no overhead
// view, a missing or corrupt image, an image whose size is not its
// calibration's, a calibration missing for a view. Each error is one line
// naming the file and the field. Writing makes the whole folder in a
// temporary sibling and renames it into place: an interrupted write leaves no
// half capture, and an existing folder is replaced only when asked.
#include <filesystem>
#include <string>

#include <opencv2/core/mat.hpp>

#include "grasp/carving/capture.hpp"
#include "grasp/hardware/image.hpp"

namespace grasp {

inline constexpr const char* kCaptureFormat = "grasp-capture";
inline constexpr int kCaptureVersion = 1;

/// The names a capture's views may have: "overhead", "slanted_1" … "slanted_8" (§5.2.2).
bool IsCaptureViewName(const std::string& name);
/// The name of slanted view k = 1 … 8.
std::string SlantedViewName(int k);

struct SaveCaptureOptions {
  /// Replace an existing folder (otherwise an existing path is an error).
  bool overwrite = false;
};

/// Writes `capture` to `folder` (see the overview). Throws InvalidArgumentError
/// for a capture that would not read back (bad view names, no overhead view,
/// an empty image), FileError naming the path otherwise.
void SaveCapture(const std::filesystem::path& folder, const Capture& capture, const SaveCaptureOptions& options = {});
/// Reads and checks a capture folder; throws FileError or InvalidArgumentError
/// whose one-line message names the file and the field.
Capture LoadCapture(const std::filesystem::path& folder);

/// An Image (R, G, B or grey) as an OpenCV matrix (B, G, R or grey), copied.
cv::Mat ImageToMat(const Image& image);
/// An 8-bit OpenCV image (B, G, R or grey) as an Image (R, G, B or grey).
Image ImageFromMat(const cv::Mat& mat);

}  // namespace grasp
