// Silhouettes and the visual hull on rendered workcell images (thesis §5.2.3,
// §5.2.4): every thesis object dropped on the playfield, seen at the nine
// §5.2.2 views, against the renderer's true labels and the object's true
// surface. Links the simulator; test_carving does not.
//
// Set GRASP_CARVING_PNG=/some/dir to write each view's image, mask and
// overlay there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "carving/synthetic_views.hpp"
#include "grasp/carving/silhouette.hpp"
#include "grasp/carving/visual_hull.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/sim/views.hpp"
#include "grasp/sim/workcell_view.hpp"

namespace grasp {
namespace {

enum class Lighting { kDefault, kDim, kExtraLamp };
const char* LightingName(Lighting l) {
  return l == Lighting::kDefault ? "default" : l == Lighting::kDim ? "dim" : "lamp";
}

struct RenderedView {
  std::string name;
  Image image;
  cv::Mat truth;  // 255 = the object (label 1), holes of the outer boundary filled
  TsaiCamera camera;
};

cv::Mat Filled(const cv::Mat& mask) {
  std::vector<Boundary> outer = TraceOuterBoundaries(mask);
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (const Boundary& b : outer) out |= FillBoundary(b, mask.size());
  return out;
}

RenderOptions NoisyRender() {
  RenderOptions render;
  render.pixel_noise_stddev = kSimPixelNoiseStddev;
  render.samples_per_axis = 2;
  return render;
}

// The nine views of one drop: the overhead one through RenderWorkcellView (its drop places the object), the eight
// slanted ones through the same scene rendered here (one drop per object instead of nine), under `lighting`.
std::vector<RenderedView> RenderNine(ThesisObject which, std::uint64_t seed, Lighting lighting,
                                     Eigen::Isometry3d* X_WO) {
  WorkcellViewOptions o;
  o.object = MakeSimThesisObject(which);
  o.seed = seed;
  o.labels = true;
  o.render = NoisyRender();
  const WorkcellView overhead = RenderWorkcellView(o);
  *X_WO = *overhead.X_WO;
  RenderScene scene = MakeWorkcellRenderScene(o.scene);
  scene.meshes.push_back(ObjectRenderMesh(*o.object, *X_WO));
  const Renderer renderer(std::move(scene));
  const Eigen::Vector2d centre = X_WO->translation().head<2>();
  RenderOptions render = NoisyRender();
  if (lighting == Lighting::kDim) render.exposure = 0.4;
  Rng noise(seed + 100);
  std::vector<RenderedView> views;
  for (int k = 0; k <= kSlantedViewCount; ++k) {
    TsaiCamera camera = SimEyeInHandCamera();
    camera.SetPoseInWorld(k == 0 ? OverheadCameraPose(centre) : SlantedCameraPose(k, centre));
    std::vector<PointLight> lights = RingLight(camera);
    if (lighting == Lighting::kExtraLamp) {
      // A desk lamp up and to the side of the cell: shadows and a second shading on the object.
      lights.push_back(PointLight{Eigen::Vector3d(centre.x() + 0.25, centre.y() - 0.35, 0.45), Rgb::Constant(0.05)});
    }
    RenderedView v;
    v.name = k == 0 ? "overhead" : "slanted_" + std::to_string(k);
    v.camera = camera;
    if (k == 0 && lighting == Lighting::kDefault) {
      v.image = overhead.image;
      EXPECT_TRUE(overhead.cameras[0].X_WC().isApprox(camera.X_WC(), 1e-12));
    } else {
      v.image = renderer.Render(camera, lights, nullptr, render, &noise);
    }
    const std::vector<std::int32_t> labels = renderer.Labels(camera);
    cv::Mat truth(camera.sensor.height_px, camera.sensor.width_px, CV_8UC1);
    for (std::size_t i = 0; i < labels.size(); ++i) truth.data[i] = labels[i] == 1 ? 255 : 0;
    v.truth = Filled(truth);
    views.push_back(std::move(v));
  }
  return views;
}

struct MaskError {
  double iou = 0.0;
  double mean_px = 0.0;  // mean distance of our rim pixels to the true rim
  double p95_px = 0.0;
};

cv::Mat Rim(const cv::Mat& mask) {
  cv::Mat eroded;
  cv::erode(mask, eroded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  return mask & ~eroded;
}

MaskError Compare(const cv::Mat& ours, const cv::Mat& truth) {
  MaskError e;
  e.iou = static_cast<double>(cv::countNonZero(ours & truth)) / std::max(1, cv::countNonZero(ours | truth));
  cv::Mat distance;
  cv::distanceTransform(Rim(truth) == 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<float> d;
  const cv::Mat rim = Rim(ours);
  for (int y = 0; y < rim.rows; ++y) {
    for (int x = 0; x < rim.cols; ++x) {
      if (rim.at<std::uint8_t>(y, x) != 0) d.push_back(distance.at<float>(y, x));
    }
  }
  if (d.empty()) return e;
  double sum = 0.0;
  for (float v : d) sum += v;
  e.mean_px = sum / static_cast<double>(d.size());
  std::sort(d.begin(), d.end());
  e.p95_px = d[static_cast<std::size_t>(0.95 * static_cast<double>(d.size() - 1))];
  return e;
}

void MaybeWritePng(const RenderedView& v, const Silhouette& s, const std::string& tag) {
  const char* dir = std::getenv("GRASP_CARVING_PNG");
  if (dir == nullptr) return;
  std::filesystem::create_directories(dir);
  cv::Mat rgb(v.image.height, v.image.width, CV_8UC3, const_cast<std::uint8_t*>(v.image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat overlay = bgr.clone();
  overlay.setTo(cv::Scalar(0, 255, 0), Rim(v.truth));
  if (!s.mask.empty()) overlay.setTo(cv::Scalar(0, 0, 255), Rim(s.mask));
  const std::string base = std::string(dir) + "/" + tag + "_" + v.name;
  cv::imwrite(base + "_overlay.png", overlay);
  cv::imwrite(base + "_thresholded.png", s.thresholded);
}

// Bounds per lighting, a little outside what the defaults measure (docs/carving-silhouette.md): under the ring light,
// with or without a lamp, IoU ≥ 0.97 and mean rim error ≤ 0.7 px on every object and view. With the exposure at 0.4
// a side face seen at a grazing angle is within a few grey levels of the cloth and its edge is lost (the L block's
// slanted_1, the block's slanted_8): IoU 0.94, 95th percentile of the rim error 8 px — a silhouette smaller than the
// object, which carving would cut into; the bounds say so rather than hide it.
struct Bounds {
  double min_iou;
  double max_mean_px;
  double max_p95_px;
};
Bounds BoundsFor(Lighting l) { return l == Lighting::kDim ? Bounds{0.93, 2.0, 10.0} : Bounds{0.96, 1.0, 2.5}; }

class CarvingSim : public ::testing::TestWithParam<Lighting> {};

TEST_P(CarvingSim, SilhouettesMatchTheTrueLabels) {
  const Lighting lighting = GetParam();
  for (ThesisObject which : kAllThesisObjects) {
    Eigen::Isometry3d X_WO;
    const std::vector<RenderedView> views = RenderNine(which, 3, lighting, &X_WO);
    double worst_iou = 1.0, worst_mean = 0.0, worst_p95 = 0.0;
    for (const RenderedView& v : views) {
      const Silhouette s = ComputeSilhouette(v.image);
      MaybeWritePng(v, s, std::string(ThesisObjectName(which)) + "_" + LightingName(lighting));
      EXPECT_EQ(s.status, SilhouetteStatus::kOk) << ThesisObjectName(which) << " " << v.name << ": " << s.reason;
      if (s.mask.empty()) continue;
      const MaskError e = Compare(s.mask, v.truth);
      const Bounds bounds = BoundsFor(lighting);
      EXPECT_GE(e.iou, bounds.min_iou) << ThesisObjectName(which) << " " << v.name;
      EXPECT_LE(e.mean_px, bounds.max_mean_px) << ThesisObjectName(which) << " " << v.name;
      EXPECT_LE(e.p95_px, bounds.max_p95_px) << ThesisObjectName(which) << " " << v.name;
      worst_iou = std::min(worst_iou, e.iou);
      worst_mean = std::max(worst_mean, e.mean_px);
      worst_p95 = std::max(worst_p95, e.p95_px);
    }
    std::printf("%s %s: worst IoU %.4f, worst mean rim error %.3f px, worst 95th percentile %.2f px\n",
                LightingName(lighting), ThesisObjectName(which), worst_iou, worst_mean, worst_p95);
  }
}

INSTANTIATE_TEST_SUITE_P(Lighting, CarvingSim,
                         ::testing::Values(Lighting::kDefault, Lighting::kDim, Lighting::kExtraLamp),
                         [](const ::testing::TestParamInfo<Lighting>& param) { return LightingName(param.param); });

// End to end with the true cameras: the carved model holds the object's true surface and is not much larger.
TEST(CarvingSimEndToEnd, ModelContainsEveryThesisObject) {
  for (ThesisObject which : kAllThesisObjects) {
    Eigen::Isometry3d X_WO;
    const std::vector<RenderedView> rendered = RenderNine(which, 5, Lighting::kDefault, &X_WO);
    std::vector<SilhouetteView> views;
    for (const RenderedView& v : rendered) views.push_back({v.name, ComputeSilhouette(v.image).mask, v.camera});
    CarveOptions options;
    options.mode = CarveMode::kExact;
    const CarveResult hull = CarveVisualHull(views, options);
    const SimObject object = MakeSimThesisObject(which);
    // Tolerance: b_short + pitch (visual_hull_test.cpp) + the silhouette's rim error, ≤ 2.5 px ≈ 1 mm at 0.3 m.
    const double tolerance = options.b_short_m + options.pitch_m + 0.001;
    double worst = 0.0;
    const TriangleMesh& mesh = object.visual_mesh_O;
    for (const auto& t : mesh.triangles) {
      for (double a = 0.0; a <= 1.0; a += 0.25) {
        for (double b = 0.0; a + b <= 1.0; b += 0.25) {
          const Eigen::Vector3d p_O =
              (1 - a - b) * mesh.vertices.col(t[0]) + a * mesh.vertices.col(t[1]) + b * mesh.vertices.col(t[2]);
          const Eigen::Vector3d p_W = X_WO * p_O;
          worst = std::max({worst, testing::DistanceOutsideStack(hull.model.along_x, p_W, 2 * tolerance),
                            testing::DistanceOutsideStack(hull.model.along_y, p_W, 2 * tolerance)});
        }
      }
    }
    const double ratio = hull.model.Volume() / SignedVolume(mesh);
    std::printf("%s: worst surface point %.2f mm outside, volume ratio %.2f, %.1f ms\n", ThesisObjectName(which),
                1e3 * worst, ratio, [&] {
                  double t = 0.0;
                  for (const CarveViewDiagnostics& d : hull.views) t += d.time_s;
                  return 1e3 * t;
                }());
    EXPECT_LE(worst, tolerance) << ThesisObjectName(which);
    EXPECT_GT(ratio, 1.0) << ThesisObjectName(which);
    // The top's cones (§5.2.4) and, for the nut, its bore (filled in every silhouette): measured 1.4 … 1.7, the
    // nut 2.4.
    EXPECT_LT(ratio, which == ThesisObject::kHexNut ? 3.0 : 2.0) << ThesisObjectName(which);
  }
}

}  // namespace
}  // namespace grasp
