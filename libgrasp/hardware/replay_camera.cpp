#include "grasp/hardware/replay_camera.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <system_error>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

bool IsImageFile(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"}) {
    if (extension == known) return true;
  }
  return false;
}

}  // namespace

std::vector<std::filesystem::path> ListReplayImages(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw FileError(fmt::format("{}: replay image folder does not exist", folder.string()));
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) files.push_back(entry.path());
  }
  if (ec) throw FileError(fmt::format("{}: cannot list the folder: {}", folder.string(), ec.message()));
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) { return a.filename() < b.filename(); });
  return files;
}

void ReplayCameraOptions::Validate(const std::string& where) const {
  if (folder.empty()) throw InvalidArgumentError(fmt::format("{}.folder is empty: expected the image folder", where));
  if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz)) {
    throw InvalidArgumentError(fmt::format("{}.frame_rate_hz = {}: expected a finite value > 0 Hz", where, frame_rate_hz));
  }
}

ReplayCamera::ReplayCamera(const ReplayCameraOptions& options, Clock& clock) : options_(options), clock_(clock) {
  options_.Validate();
  files_ = ListReplayImages(options_.folder);
  if (files_.empty()) {
    throw FileError(fmt::format("{}: replay folder holds no image files (.png, .jpg, .jpeg, .bmp, .tif, .tiff, .pgm, .ppm)",
                                options_.folder.string()));
  }
}

namespace {
ReplayCameraOptions ReplayOptionsFrom(const BackendContext& context) {
  const BackendParams& params = context.params;
  ReplayCameraOptions options;
  if (!params.Has("folder")) {
    throw InvalidArgumentError(fmt::format("{}.folder is missing: the replay camera needs its image folder", params.Source()));
  }
  options.folder = params.Path("folder", {}, context.base_dir);
  options.loop = params.Flag("loop", options.loop);
  options.frame_rate_hz = params.Number("frame_rate_hz", options.frame_rate_hz);
  options.grey = params.Flag("grey", options.grey);
  options.calibration.file = params.Path("calibration_file", {}, context.base_dir);
  options.calibration.name = params.Text("calibration_name", "");
  options.Validate(params.Source());
  return options;
}
}  // namespace

ReplayCamera::ReplayCamera(const BackendContext& context) : ReplayCamera(ReplayOptionsFrom(context), context.clock) {}

CaptureResult ReplayCamera::DoCapture(double timeout_s) {
  if (next_ >= files_.size()) {
    if (!options_.loop) {
      return CaptureResult{Status::Failure(StatusCode::kNoFrame,
                                           fmt::format("all {} images of {} have been served", files_.size(),
                                                       options_.folder.string())),
                           {}};
    }
    next_ = 0;
  }
  const double now_s = clock_.NowS();
  const double due_s = has_previous_ ? std::max(now_s, previous_stamp_s_ + 1.0 / options_.frame_rate_hz) : now_s;
  if (due_s - now_s > timeout_s) {
    clock_.SleepFor(timeout_s);
    return CaptureResult{
        Status::Failure(StatusCode::kTimeout, fmt::format("next frame is due in {:.4f} s, timeout {} s", due_s - now_s,
                                                          timeout_s)),
        {}};
  }
  clock_.SleepUntil(due_s);
  const std::filesystem::path& file = files_[next_++];
  const cv::Mat decoded = cv::imread(file.string(), options_.grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (decoded.empty()) {
    return CaptureResult{Status::Failure(StatusCode::kNoFrame, fmt::format("{}: cannot decode the image", file.string())),
                         {}};
  }
  Image image;
  image.width = decoded.cols;
  image.height = decoded.rows;
  image.channels = decoded.channels();
  image.stamp_s = due_s;
  image.data.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                    static_cast<std::size_t>(image.channels));
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* source = decoded.ptr<std::uint8_t>(y);
    std::uint8_t* target = image.data.data() + static_cast<std::size_t>(y) * row_bytes;
    if (image.channels == 3) {
      for (int x = 0; x < image.width; ++x) {  // OpenCV's B, G, R → R, G, B
        target[3 * x + 0] = source[3 * x + 2];
        target[3 * x + 1] = source[3 * x + 1];
        target[3 * x + 2] = source[3 * x + 0];
      }
    } else {
      std::copy(source, source + row_bytes, target);
    }
  }
  has_previous_ = true;
  previous_stamp_s_ = due_s;
  return CaptureResult{Status::Ok(), std::move(image)};
}

}  // namespace grasp
