// The capture folder (grasp/carving/capture_io.hpp, docs/formats.md): it reads
// back what was written, and every bad folder is a one-line error naming the file.
#include "grasp/carving/capture_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "common/expect_error.hpp"
#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/sensor.hpp"
#include "grasp/carving/viewpoints.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("grasp_capture_io_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Image Pattern(int width, int height, int seed) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = 3;
  image.data.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < image.data.size(); ++i) image.data[i] = static_cast<std::uint8_t>((i * 7 + seed * 31) % 251);
  return image;
}

TsaiCamera SmallCamera(const Eigen::Isometry3d& X_WC) {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 6e-3);
  camera.sensor.width_px = 64;
  camera.sensor.height_px = 48;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

Capture MakeCapture(bool laser) {
  Capture capture;
  capture.centre_W = {-0.53, 0.02};
  capture.views.push_back({"overhead", Pattern(64, 48, 0), SmallCamera(OverheadCameraPose(capture.centre_W))});
  for (int k : {1, 2, 4}) {
    capture.views.push_back({SlantedViewName(k), Pattern(64, 48, k), SmallCamera(SlantedCameraPose(k, capture.centre_W))});
  }
  capture.skipped = {"slanted_3: out of reach: the workspace ends at x = 0.58 m"};
  if (laser) {
    LaserScan scan;
    scan.calibration.camera_P = SmallCamera(Eigen::Isometry3d::Identity());
    scan.calibration.X_WP = VerticalPlaneFrame(-0.53, -0.06, 0.006);
    for (int k = 0; k < 3; ++k) scan.frames.push_back({Pattern(64, 48, 10 + k), Eigen::Vector3d(-0.001 * k, 0.02, 0.0)});
    capture.laser = scan;
  }
  return capture;
}

TEST(CaptureIo, ReadsBackWhatItWrote) {
  const fs::path folder = Scratch("roundtrip") / "capture";
  const Capture written = MakeCapture(true);
  SaveCapture(folder, written);
  const Capture read = LoadCapture(folder);
  EXPECT_TRUE(read.centre_W.isApprox(written.centre_W, 0.0));
  ASSERT_EQ(read.views.size(), written.views.size());
  for (std::size_t i = 0; i < read.views.size(); ++i) {
    EXPECT_EQ(read.views[i].name, written.views[i].name);
    EXPECT_EQ(read.views[i].image.data, written.views[i].image.data) << read.views[i].name;  // PNG is lossless
    EXPECT_TRUE(read.views[i].camera.R_CW.isApprox(written.views[i].camera.R_CW, 1e-15));
    EXPECT_TRUE(read.views[i].camera.T_CW.isApprox(written.views[i].camera.T_CW, 1e-15));
  }
  EXPECT_EQ(read.skipped, written.skipped);
  ASSERT_TRUE(read.laser.has_value());
  ASSERT_EQ(read.laser->frames.size(), 3u);
  EXPECT_TRUE(read.laser->frames[2].displacement_W.isApprox(Eigen::Vector3d(-0.002, 0.02, 0.0), 1e-15));
  EXPECT_EQ(read.laser->frames[1].image.data, written.laser->frames[1].image.data);
  EXPECT_TRUE(read.laser->calibration.X_WP.isApprox(written.laser->calibration.X_WP, 1e-15));
  EXPECT_DOUBLE_EQ(read.laser->speed_mps, 0.03);
}

TEST(CaptureIo, ViewsAreOrderedOverheadFirstWhateverTheManifestSays) {
  const fs::path folder = Scratch("order") / "capture";
  Capture capture = MakeCapture(false);
  std::swap(capture.views[0], capture.views[2]);
  SaveCapture(folder, capture);
  EXPECT_EQ(LoadCapture(folder).views.front().name, "overhead");
}

TEST(CaptureIo, AnExistingFolderIsReplacedOnlyWhenAsked) {
  const fs::path folder = Scratch("exists") / "capture";
  SaveCapture(folder, MakeCapture(false));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<FileError>([&] { SaveCapture(folder, MakeCapture(true)); },
                                                           "already exists"));
  EXPECT_FALSE(LoadCapture(folder).laser.has_value());  // untouched
  SaveCapture(folder, MakeCapture(true), {.overwrite = true});
  EXPECT_TRUE(LoadCapture(folder).laser.has_value());
  // Nothing left behind but the folder itself.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder.parent_path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(CaptureIo, RefusesCapturesThatWouldNotReadBack) {
  const fs::path folder = Scratch("refuse") / "capture";
  Capture no_overhead = MakeCapture(false);
  no_overhead.views.erase(no_overhead.views.begin());
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { SaveCapture(folder, no_overhead); },
                                                                      "overhead view is missing"));
  Capture bad_name = MakeCapture(false);
  bad_name.views[1].name = "slanted_9";
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([&] { SaveCapture(folder, bad_name); }, "slanted_9"));
  EXPECT_FALSE(fs::exists(folder));
}

/// Writes a good capture, lets `spoil` damage it, and returns LoadCapture's message.
std::string MessageAfter(const std::string& name, const std::function<void(const fs::path&)>& spoil) {
  const fs::path folder = Scratch(name) / "capture";
  SaveCapture(folder, MakeCapture(true));
  spoil(folder);
  return testing::ThrownMessage<Error>([&] { (void)LoadCapture(folder); });
}

void Replace(const fs::path& file, const std::string& from, const std::string& to) {
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(file) << text;
}

TEST(CaptureIo, BadFoldersAreOneLineErrorsNamingTheFileAndField) {
  using ::testing::HasSubstr;
  EXPECT_THAT(MessageAfter("missing_image", [](const fs::path& f) { fs::remove(f / "slanted_2.png"); }),
              HasSubstr("slanted_2.png: no such image file"));
  EXPECT_THAT(MessageAfter("corrupt_png",
                           [](const fs::path& f) { std::ofstream(f / "slanted_1.png") << "\x89PNG\r\n\x1a\ngarbage"; }),
              HasSubstr("slanted_1.png"));
  EXPECT_THAT(MessageAfter("extra_view", [](const fs::path& f) {
                Replace(f / "capture.yaml", "- {name: slanted_4, image: slanted_4.png}",
                        "- {name: slanted_4, image: slanted_4.png}\n  - {name: side, image: slanted_4.png}");
              }),
              HasSubstr("views[4].name = 'side'"));
  EXPECT_THAT(MessageAfter("twice", [](const fs::path& f) {
                Replace(f / "capture.yaml", "name: slanted_4", "name: slanted_2");
              }),
              HasSubstr("given twice"));
  EXPECT_THAT(MessageAfter("key_twice", [](const fs::path& f) { Replace(f / "capture.yaml", "version: 1", "version: 1\nversion: 1"); }),
              HasSubstr("version: given twice"));
  EXPECT_THAT(MessageAfter("unknown_key", [](const fs::path& f) { Replace(f / "capture.yaml", "version: 1", "version: 1\nexposure: 3"); }),
              HasSubstr("unknown key 'exposure'"));
  EXPECT_THAT(MessageAfter("version", [](const fs::path& f) { Replace(f / "capture.yaml", "version: 1", "version: 7"); }),
              HasSubstr("version = 7"));
  EXPECT_THAT(MessageAfter("escape", [](const fs::path& f) {
                Replace(f / "capture.yaml", "image: slanted_1.png", "image: ../../etc/passwd");
              }),
              HasSubstr("expected a relative path inside the capture folder"));
  EXPECT_THAT(MessageAfter("no_calibration", [](const fs::path& f) {
                Replace(f / "calibration.yaml", "slanted_4:", "slanted_5:");
              }),
              HasSubstr("no calibration named 'slanted_4'"));
  EXPECT_THAT(MessageAfter("wrong_size", [](const fs::path& f) {
                Image small = Pattern(32, 48, 1);
                SaveImageFile((f / "slanted_1.png").string(), ImageToMat(small));
              }),
              HasSubstr("is 32 × 48 px; its calibration's sensor is 64 × 48 px"));
  EXPECT_THAT(MessageAfter("no_frames", [](const fs::path& f) { fs::remove(f / "laser" / "frame_0001.png"); }),
              HasSubstr("frame_0001.png: no such image file"));
  EXPECT_THAT(MessageAfter("no_manifest", [](const fs::path& f) { fs::remove(f / "capture.yaml"); }),
              HasSubstr("capture.yaml"));
  for (const std::string& message :
       {MessageAfter("one_line", [](const fs::path& f) { fs::remove(f / "overhead.png"); })}) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace grasp
