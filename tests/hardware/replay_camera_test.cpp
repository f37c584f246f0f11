// ReplayCamera: order, colour order, pacing, exhaustion, loop, bad files.
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/hardware/replay_camera.hpp"
#include "test_util.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

// Stamps are sums of 1/30 s: a few ulps of a second.
constexpr double kStampTolerance = 1e-12;

ReplayCameraOptions InFolder(const std::filesystem::path& folder) {
  ReplayCameraOptions options;
  options.folder = folder;
  return options;
}

TEST(ReplayCamera, ServesFilesInNameOrderAsRgb) {
  const auto dir = test::ScratchDir();
  test::WriteSolidPng(dir / "img_002.png", 8, 6, 0, 0, 255);  // blue
  test::WriteSolidPng(dir / "img_000.png", 8, 6, 255, 0, 0);  // red
  test::WriteSolidPng(dir / "img_001.png", 8, 6, 0, 255, 0);  // green
  test::WriteText(dir / "notes.txt", "not an image");
  ManualClock clock;
  ReplayCamera camera(InFolder(dir), clock);
  ASSERT_EQ(camera.Files().size(), 3u);
  const int expected_rgb[3][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  for (int i = 0; i < 3; ++i) {
    const CaptureResult shot = camera.Capture();
    ASSERT_TRUE(shot.status.IsOk()) << shot.status.ToString();
    ASSERT_EQ(shot.image.channels, 3);
    EXPECT_EQ(shot.image.width, 8);
    EXPECT_EQ(shot.image.height, 6);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(shot.image.At(7, 5, c), expected_rgb[i][c]) << "frame " << i << " channel " << c;
  }
}

TEST(ReplayCamera, GreyOption) {
  const auto dir = test::ScratchDir();
  test::WriteSolidPng(dir / "a.png", 4, 4, 200, 200, 200);
  ManualClock clock;
  ReplayCameraOptions options = InFolder(dir);
  options.grey = true;
  ReplayCamera camera(options, clock);
  const CaptureResult shot = camera.Capture();
  ASSERT_TRUE(shot.status.IsOk());
  EXPECT_EQ(shot.image.channels, 1);
  EXPECT_EQ(shot.image.At(0, 0), 200);
}

TEST(ReplayCamera, FramesArePacedAtTheFrameRate) {
  const auto dir = test::ScratchDir();
  for (const char* name : {"a.png", "b.png", "c.png"}) test::WriteSolidPng(dir / name, 4, 4, 1, 2, 3);
  ManualClock clock(2.0);
  ReplayCamera camera(InFolder(dir), clock);  // 30 fps, Table 5-1
  const double first = camera.Capture().image.stamp_s;
  const double second = camera.Capture().image.stamp_s;
  EXPECT_NEAR(first, 2.0, kStampTolerance);
  EXPECT_NEAR(second - first, 1.0 / 30.0, kStampTolerance);
  clock.Advance(1.0);  // a late caller gets the frame at once, stamped now
  EXPECT_NEAR(camera.Capture().image.stamp_s, clock.NowS(), kStampTolerance);
}

TEST(ReplayCamera, ShortTimeoutIsAStatus) {
  const auto dir = test::ScratchDir();
  for (const char* name : {"a.png", "b.png"}) test::WriteSolidPng(dir / name, 4, 4, 1, 2, 3);
  ManualClock clock;
  ReplayCamera camera(InFolder(dir), clock);
  ASSERT_TRUE(camera.Capture().status.IsOk());
  const CaptureResult shot = camera.Capture(0.01);  // next frame due in 1/30 s
  EXPECT_EQ(shot.status.code, StatusCode::kTimeout);
  EXPECT_TRUE(shot.image.IsEmpty());
  EXPECT_NEAR(clock.NowS(), 0.01, kStampTolerance);
  EXPECT_TRUE(camera.Capture().status.IsOk()) << "the frame is still there after a timeout";
}

TEST(ReplayCamera, RunsOutOrLoops) {
  const auto dir = test::ScratchDir();
  test::WriteSolidPng(dir / "a.png", 4, 4, 10, 0, 0);
  test::WriteSolidPng(dir / "b.png", 4, 4, 20, 0, 0);
  ManualClock clock;
  ReplayCamera once(InFolder(dir), clock);
  ASSERT_TRUE(once.Capture().status.IsOk());
  ASSERT_TRUE(once.Capture().status.IsOk());
  const CaptureResult none = once.Capture();
  EXPECT_EQ(none.status.code, StatusCode::kNoFrame);
  EXPECT_NE(none.status.reason.find("all 2 images"), std::string::npos) << none.status.reason;

  ReplayCameraOptions options = InFolder(dir);
  options.loop = true;
  ReplayCamera looping(options, clock);
  std::vector<int> reds;
  for (int i = 0; i < 5; ++i) reds.push_back(looping.Capture().image.At(0, 0, 0));
  EXPECT_EQ(reds, (std::vector<int>{10, 20, 10, 20, 10}));
}

TEST(ReplayCamera, UndecodableFileIsNoFrameAndSkipped) {
  const auto dir = test::ScratchDir();
  test::WriteText(dir / "a.png", "this is not a PNG");
  test::WriteSolidPng(dir / "b.png", 4, 4, 30, 0, 0);
  ManualClock clock;
  ReplayCamera camera(InFolder(dir), clock);
  const CaptureResult bad = camera.Capture();
  EXPECT_EQ(bad.status.code, StatusCode::kNoFrame);
  EXPECT_NE(bad.status.reason.find("a.png"), std::string::npos) << bad.status.reason;
  const CaptureResult good = camera.Capture();
  ASSERT_TRUE(good.status.IsOk());
  EXPECT_EQ(good.image.At(0, 0, 0), 30);
}

TEST(ReplayCamera, MissingOrEmptyFolderIsAFileError) {
  ManualClock clock;
  const auto dir = test::ScratchDir();
  EXPECT_TRUE(ThrowsWithMessage<FileError>([&] { ReplayCamera camera(InFolder(dir / "nowhere"), clock); }, "nowhere"));
  test::WriteText(dir / "readme.txt", "no images here");
  EXPECT_THROW(ReplayCamera(InFolder(dir), clock), FileError);
  ReplayCameraOptions bad_rate = InFolder(dir);
  bad_rate.frame_rate_hz = 0.0;
  EXPECT_THROW(ReplayCamera(bad_rate, clock), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp
