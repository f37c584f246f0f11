// The camera test data in tests/data/camera/ (used by the CLI tests, which do
// not link the library) is what this generator makes: each file is remade in
// memory and compared. GRASP_REGENERATE_CAMERA_DATA=1 writes them instead.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "synthetic.hpp"

namespace grasp {
namespace {

const std::filesystem::path kDataDir = std::filesystem::path(GRASP_SOURCE_DIR) / "tests" / "data" / "camera";

bool Regenerate() {
  const char* flag = std::getenv("GRASP_REGENERATE_CAMERA_DATA");
  return flag != nullptr && std::string(flag) == "1";
}

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void CheckText(const std::string& name, const std::string& text) {
  const auto path = kDataDir / name;
  if (Regenerate()) {
    std::ofstream(path, std::ios::binary) << text;
    return;
  }
  EXPECT_EQ(Read(path), text) << path << " differs from its generator (GRASP_REGENERATE_CAMERA_DATA=1 remakes it)";
}

void CheckImage(const std::string& name, const cv::Mat& image) {
  const auto path = kDataDir / name;
  if (Regenerate()) {
    SaveImageFile(path.string(), image);
    return;
  }
  const cv::Mat stored = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(stored.empty()) << path;
  ASSERT_EQ(stored.size(), image.size());
  ASSERT_EQ(stored.type(), image.type());
  // One grey level of slack: a different libm may round a boundary pixel the other way.
  EXPECT_LE(cv::norm(stored, image, cv::NORM_INF), 1.0) << path << " differs from its generator";
}

// The truth of tsai_points_mm.txt: the standard view of the synthetic tests.
TEST(GoldenCameraData, PointsFileAndSensor) {
  const TsaiCamera truth = testing::StandardView(testing::TruthCamera());
  Rng rng(3);
  const auto points = testing::Observe(truth, testing::StandardGrid(), 0.1, &rng);
  std::string text = fmt::format(
      "# Synthetic coplanar calibration data (tests/camera/golden_data_test.cpp): xw yw zw [mm] Xf Yf [px]\n"
      "# truth: f = {} m, kappa1 = {} /m^2, sx = 1, Cx = {} px, Cy = {} px, 0.1 px Gaussian noise (seed 3)\n"
      "# truth T = [{}, {}, {}] m\n",
      truth.f_m, truth.kappa1_per_m2, truth.cx_px, truth.cy_px, truth.T_CW.x(), truth.T_CW.y(), truth.T_CW.z());
  text += CorrespondencesToText(points, 1e-3);
  if (Regenerate()) {
    CheckText("tsai_points_mm.txt", text);
  } else {
    // Numerically, not textually: the last digit of a libm result may differ elsewhere.
    const auto stored = LoadCorrespondenceFile(kDataDir / "tsai_points_mm.txt", 1e-3);
    ASSERT_EQ(stored.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      // Grid positions are exact mm values (1e-15 m: ulps of 0.2 m after the mm → m scaling); pixels are libm
      // results whose last digits may differ elsewhere: 1e-9 px, far below the 0.1 px noise they carry.
      EXPECT_NEAR((stored[i].p_W - points[i].p_W).norm(), 0.0, 1e-15);
      EXPECT_NEAR((stored[i].pixel - points[i].pixel).norm(), 0.0, 1e-9);
    }
  }
  TsaiCamera sensor = NominalCamera(Dragonfly2Icx424Sensor(), 8e-3);  // nominal centre (323.5, 243.5)
  CheckText("dragonfly2_sensor.yaml", SensorToYaml(sensor));
}

// The truth of dot_grid_5x5.png and dot_grid_missing_1_3.png.
TsaiCamera DotGridCamera() {
  return testing::LookAtTarget(testing::TruthCamera(), Eigen::Vector3d(0.04, 0.04, 0.0), 0.3, 0.55, 0.7, 0.2);
}

TEST(GoldenCameraData, DotGridImages) {
  const DotGridOptions grid;
  CheckImage("dot_grid_5x5.png", DrawDotGridImage(DotGridCamera(), grid));
  DotGridRenderOptions render;
  render.omit = {{1, 3}};
  CheckImage("dot_grid_missing_1_3.png", DrawDotGridImage(DotGridCamera(), grid, render));
  // A target parallel to the image plane: the degenerate case of (4-38).
  const TsaiCamera overhead =
      testing::LookAtTarget(testing::TruthCamera(), Eigen::Vector3d(0.04, 0.04, 0.0), 0.3, 0.0, 0.0, 0.1);
  CheckImage("dot_grid_overhead.png", DrawDotGridImage(overhead, grid));
}

}  // namespace
}  // namespace grasp
