#include "grasp/sim/sim_devices.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "common/eigen_expect.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/hardware/thesis_poses.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/views.hpp"

using grasp::testing::MaxAbsDiffWithin;

namespace grasp {
namespace {

const Eigen::Vector2d kCentre(-0.545, 0.0);

std::shared_ptr<const Renderer> BlockOnFlatTable() {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  RenderScene render = MakeWorkcellRenderScene(scene);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() << kCentre.x(), kCentre.y(), 0.0;
  render.meshes.push_back(ObjectRenderMesh(MakeSimThesisObject(ThesisObject::kRectangularBlock), X_WO));
  return std::make_shared<const Renderer>(std::move(render));
}

SimCameraOptions EyeInHand() {
  SimCameraOptions options;
  options.camera = SimEyeInHandCamera();
  options.camera.SetPoseInWorld(OverheadCameraPose(kCentre));
  return options;
}

// Red stripe pixels: R well above the cloth and the other channels.
int RedPixels(const Image& image) {
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const int r = image.At(x, y, 0), g = image.At(x, y, 1), b = image.At(x, y, 2);
      count += (r > 100 && r - std::max(g, b) > 60) ? 1 : 0;
    }
  }
  return count;
}

TEST(SimCamera, FramesComeAtSixtyHertzOnTheClock) {
  ManualClock clock(0.005);
  SimCamera camera(BlockOnFlatTable(), EyeInHand(), clock);
  double previous = -1.0;
  for (int i = 0; i < 3; ++i) {
    const CaptureResult shot = camera.Capture();
    ASSERT_TRUE(shot.status.IsOk()) << shot.status.ToString();
    EXPECT_EQ(shot.image.width, 648);
    EXPECT_EQ(shot.image.height, 488);
    EXPECT_EQ(shot.image.channels, 3);
    // Frame boundaries k / 60 s: 1/60, 2/60, 3/60.
    EXPECT_NEAR(shot.image.stamp_s, (i + 1) / 60.0, 1e-12);
    EXPECT_GT(shot.image.stamp_s, previous);
    EXPECT_LE(shot.image.stamp_s, clock.NowS());
    previous = shot.image.stamp_s;
  }
  // The next frame is 1/60 s away: a 5 ms timeout cannot wait for it.
  const CaptureResult late = camera.Capture(0.005);
  EXPECT_EQ(late.status.code, StatusCode::kTimeout) << late.status.ToString();
  EXPECT_TRUE(late.image.IsEmpty());
}

TEST(SimCamera, SameNoiseSeedSameImagesAndTheBlockIsBrighterThanTheCloth) {
  ManualClock clock_a, clock_b;
  SimCamera a(BlockOnFlatTable(), EyeInHand(), clock_a);
  SimCamera b(BlockOnFlatTable(), EyeInHand(), clock_b);
  const Image first = a.Capture().image;
  EXPECT_EQ(first.data, b.Capture().image.data);
  EXPECT_NE(first.data, a.Capture().image.data) << "noise must differ from frame to frame";
  // The overhead view centres the block: its top (lit head-on by the ring light) is far brighter than the cloth.
  const TsaiCamera& model = a.Model();
  const int cx = static_cast<int>(model.cx_px), cy = static_cast<int>(model.cy_px);
  EXPECT_GT(first.At(cx, cy, 1), 80);
  EXPECT_LT(first.At(5, 5, 1), 20);
}

TEST(SimLaser, StripeShowsOnlyWhileTheLaserIsOn) {
  ManualClock clock;
  SimCameraOptions options = EyeInHand();
  const LaserScanPose scan = LaserScanView(kCentre.x(), kCentre.y());
  options.camera.SetPoseInWorld(scan.X_WC);
  options.lights.push_back({scan.X_WC.translation(), Rgb::Zero()});  // dark: only the laser lights the scene
  SimCamera camera(BlockOnFlatTable(), options, clock);
  SimLaserOptions laser_options;
  laser_options.X_FL = ThesisLaserPose();
  SimLaser laser(laser_options);
  laser.SetPlaneInWorld(scan.X_WL);
  EXPECT_TRUE(MaxAbsDiffWithin(laser.PlaneInWorld(), scan.X_WL, 1e-12));
  EXPECT_TRUE(MaxAbsDiffWithin(laser.PlanePose(), ThesisLaserPose(), 1e-12));
  camera.SetLaser(&laser);
  EXPECT_EQ(RedPixels(camera.Capture().image), 0);
  ASSERT_TRUE(laser.SetOn(true).IsOk());
  // The stripe crosses the 57 mm block top and the cloth on both sides: hundreds of red pixels.
  EXPECT_GT(RedPixels(camera.Capture().image), 300);
  ASSERT_TRUE(laser.SetOn(false).IsOk());
  EXPECT_FALSE(laser.NextFrameSheet().has_value());
}

TEST(SimLaser, JitterIsSeededWithTheRequestedSpread) {
  SimLaserOptions options;
  options.jitter_stddev_m = 0.0002;
  SimLaser a(options), b(options);
  ASSERT_TRUE(a.SetOn(true).IsOk());
  ASSERT_TRUE(b.SetOn(true).IsOk());
  double sum = 0.0, sum2 = 0.0;
  constexpr int kDraws = 4000;
  for (int i = 0; i < kDraws; ++i) {
    const double offset = a.NextFrameSheet()->offset_m;
    EXPECT_EQ(offset, b.NextFrameSheet()->offset_m);
    sum += offset;
    sum2 += offset * offset;
  }
  const double mean = sum / kDraws;
  const double stddev = std::sqrt(sum2 / kDraws - mean * mean);
  // 4000 draws: the sample standard deviation is within ±5 % (≈ 4.5 σ of its ≈ 1.1 % spread).
  EXPECT_NEAR(stddev, 0.0002, 0.05 * 0.0002);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.0002 / std::sqrt(kDraws));
}

TEST(SimDevices, BadArgumentsAreRejected) {
  ManualClock clock;
  EXPECT_THROW(SimCamera(nullptr, EyeInHand(), clock), InvalidArgumentError);
  SimCameraOptions bad = EyeInHand();
  bad.frame_period_s = 0.0;
  EXPECT_THROW(SimCamera(BlockOnFlatTable(), bad, clock), InvalidArgumentError);
  SimLaserOptions laser;
  laser.jitter_stddev_m = -1.0;
  EXPECT_THROW(SimLaser{laser}, InvalidArgumentError);
  SimLaser ok{SimLaserOptions{}};
  Eigen::Isometry3d squashed = Eigen::Isometry3d::Identity();
  squashed.linear() *= 2.0;
  EXPECT_THROW(ok.SetFlangePose(squashed), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp
