// The laser half of the model (thesis §5.3) on rendered laser-scan frames of
// the thesis objects dropped on the playfield: the triangulated stripe against
// the object's true surface, the hex nut's broken stripe (Figure 5-10), and a
// full scan's cookie cut of a silhouette-like model with a hat (§5.3.4).
//
// The calibration is the TRUE camera expressed relative to the vertical plane
// frame of the first frame (VerticalPlaneFrame); calibration in the loop is
// tested elsewhere. Set GRASP_LASER_FIGURE_DIR to write the nut's stripe with
// its peaks as laser_nut_stripe.png (docs/carving-laser.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <utility>

#include "grasp/carving/laser_refinement.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/sim/views.hpp"
#include "grasp/sim/workcell_view.hpp"

namespace grasp {
namespace {

/// The calibration a perfect §4.4 step 3 would give: the true camera relative to the plane frame P at x_plane.
LaserPlaneCalibration TrueCalibration(const TsaiCamera& camera_W, double x_plane_m) {
  LaserPlaneCalibration calibration;
  calibration.X_WP = VerticalPlaneFrame(x_plane_m);
  calibration.camera_P = camera_W;
  calibration.camera_P.SetPoseInWorld(calibration.X_WP.inverse() * camera_W.X_WC());
  return calibration;
}

/// The extent along a horizontal line (axis `axis`, at other-axis coordinate `u`) of the mesh's footprint (its
/// triangles projected onto the table), or an empty interval.
std::pair<double, double> FootprintExtent(const TriangleMesh& mesh_W, int axis, double u) {
  const int other = axis == 0 ? 1 : 0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& t : mesh_W.triangles) {
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d a = mesh_W.vertices.col(t[e]);
      const Eigen::Vector3d b = mesh_W.vertices.col(t[(e + 1) % 3]);
      if ((a[other] - u) * (b[other] - u) > 0.0 || a[other] == b[other]) continue;
      const double s = (u - a[other]) / (b[other] - a[other]);
      const double v = a[axis] + s * (b[axis] - a[axis]);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return {lo, hi};
}

/// A silhouette-like starting model: the object's footprint grown by `grow_m`, extruded from the table up to its
/// highest point (what one orthographic overhead silhouette would give: everything between a tilted top and the
/// highest point is excess), with a cone ("hat") above that of base radius = the block's half diagonal and height
/// hat_m over the block's centre.
BeamModel HatModel(const TriangleMesh& mesh_W, double pitch_m, double grow_m, double hat_m) {
  const Eigen::AlignedBox3d box = BoundingBox(mesh_W);
  Eigen::AlignedBox3d block = box;
  block.min() -= Eigen::Vector3d(grow_m, grow_m, 0.001);
  block.max() += Eigen::Vector3d(grow_m, grow_m, hat_m);
  BeamModel model = MakeBeamModel(block, pitch_m);
  const Eigen::Vector2d centre = block.center().head<2>();
  const double radius = 0.5 * block.sizes().head<2>().norm();
  const double top = box.max().z();
  for (BeamStack* stack : {&model.along_x, &model.along_y}) {
    for (std::size_t i = 0; i < stack->beams.size(); ++i) {
      const Eigen::Vector2d uz = stack->CellCentre(i);
      Beam& beam = stack->beams[i];
      double lo = std::numeric_limits<double>::infinity();
      double hi = -lo;
      for (double du = -grow_m; du <= grow_m + 1e-12; du += 0.5 * grow_m) {
        const auto [l, h] = FootprintExtent(mesh_W, stack->axis, uz.x() + du);
        lo = std::min(lo, l - grow_m);
        hi = std::max(hi, h + grow_m);
      }
      beam.lo = std::max(beam.lo, lo);
      beam.hi = std::min(beam.hi, hi);
      if (uz.y() > top) {
        const double r = radius * (1.0 - (uz.y() - top) / hat_m);
        const double off = uz.x() - centre[stack->axis == 0 ? 1 : 0];
        const double half = r > std::abs(off) ? std::sqrt(r * r - off * off) : -1.0;
        const double c = centre[stack->axis];
        beam.lo = std::max(beam.lo, c - half);
        beam.hi = std::min(beam.hi, c + half);
      }
      if (!(beam.hi > beam.lo)) beam.Remove();
    }
  }
  return model;
}

/// The highest point of the mesh over (x, y): the top of its vertical line's intersections, or nullopt. [m]
std::optional<double> MeshTopAt(const TriangleMesh& mesh_W, double x, double y) {
  std::optional<double> top;
  for (const auto& t : mesh_W.triangles) {
    const Eigen::Vector3d a = mesh_W.vertices.col(t[0]);
    const Eigen::Vector3d b = mesh_W.vertices.col(t[1]);
    const Eigen::Vector3d c = mesh_W.vertices.col(t[2]);
    // Barycentric coordinates of (x, y) in the triangle's projection.
    const double det = (b.y() - c.y()) * (a.x() - c.x()) + (c.x() - b.x()) * (a.y() - c.y());
    if (std::abs(det) < 1e-14) continue;
    const double l1 = ((b.y() - c.y()) * (x - c.x()) + (c.x() - b.x()) * (y - c.y())) / det;
    const double l2 = ((c.y() - a.y()) * (x - c.x()) + (a.x() - c.x()) * (y - c.y())) / det;
    const double l3 = 1.0 - l1 - l2;
    if (l1 < 0.0 || l2 < 0.0 || l3 < 0.0) continue;
    const double z = l1 * a.z() + l2 * b.z() + l3 * c.z();
    top = top ? std::max(*top, z) : z;
  }
  return top;
}

struct Accuracy {
  double mean_mm = 0.0;
  double max_mm = 0.0;
  std::size_t count = 0;
};

Accuracy DistanceToSurface(const TriangleMesh& mesh_W, const std::vector<LaserPoint>& points, LaserPointKind kind) {
  Accuracy a;
  for (const LaserPoint& point : points) {
    if (point.kind != kind) continue;
    const double d = 1000.0 * DistanceToMesh(mesh_W, point.p_W);
    a.mean_mm += d;
    a.max_mm = std::max(a.max_mm, d);
    ++a.count;
  }
  if (a.count > 0) a.mean_mm /= static_cast<double>(a.count);
  return a;
}

/// One rendered laser frame of RenderWorkcellView ("laser:X"), its points through the true calibration, selected
/// against a model of the object's bounding box grown by 3 mm.
struct OneFrame;
/// Whether the renderer's true label at the point's pixel (its column, the peak's row) is the object.
bool LabelledObject(const OneFrame& f, const LaserPoint& point);

struct OneFrame {
  WorkcellView view;
  TriangleMesh mesh_W;
  std::vector<StripePeak> peaks;
  std::vector<LaserPoint> points;
};

OneFrame RenderOneFrame(ThesisObject object, double offset_m) {
  OneFrame f;
  WorkcellViewOptions options;
  options.object = MakeSimThesisObject(object);
  options.view = ViewSpec{ViewKind::kLaser, 0, offset_m};
  options.render.pixel_noise_stddev = 2.0;
  options.render.threads = 2;
  options.labels = true;
  f.view = RenderWorkcellView(options);
  f.mesh_W = TransformMesh(*f.view.X_WO, options.object->visual_mesh_O);
  const double x_plane = f.view.X_WL->translation().x();
  const LaserPlaneCalibration calibration = TrueCalibration(f.view.cameras[0], x_plane);
  f.peaks = ExtractStripe(f.view.image);
  f.points = TriangulateStripe(f.peaks, calibration, Eigen::Vector3d::Zero(), 0);
  const BeamModel silhouette = HatModel(f.mesh_W, 0.001, 0.002, 0.001);
  SelectObjectPoints(f.points, &silhouette);
  return f;
}

bool LabelledObject(const OneFrame& f, const LaserPoint& point) {
  const auto px = f.view.cameras[0].Project(point.p_W);
  if (!px) return false;
  const int x = static_cast<int>(std::lround(px->x()));
  const int y = static_cast<int>(std::lround(px->y()));
  if (x < 0 || y < 0 || x >= f.view.labels.width || y >= f.view.labels.height) return false;
  return f.view.labels.At(x, y) == 255;
}

/// Points flagged object that the renderer saw on something else, and object pixels flagged table. [count]
std::pair<std::size_t, std::size_t> Misclassified(const OneFrame& f) {
  std::size_t false_object = 0;
  std::size_t missed = 0;
  for (const LaserPoint& point : f.points) {
    const bool truth = LabelledObject(f, point);
    if (point.kind == LaserPointKind::kObject && !truth) ++false_object;
    if (point.kind == LaserPointKind::kTable && truth) ++missed;
  }
  return {false_object, missed};
}

TEST(LaserSim, TheBlocksStripeLiesOnItsTrueSurface) {
  const OneFrame f = RenderOneFrame(ThesisObject::kRectangularBlock, 0.005);
  EXPECT_GT(f.peaks.size(), 600U);  // the stripe crosses the whole image: table, block, table
  const Accuracy object = DistanceToSurface(f.mesh_W, f.points, LaserPointKind::kObject);
  std::printf(
      "block, laser:0.005: %zu peaks, %zu object points, distance to the true surface mean %.3f mm, max %.3f mm\n",
      f.peaks.size(), object.count, object.mean_mm, object.max_mm);
  EXPECT_GT(object.count, 100U);
  EXPECT_LT(object.mean_mm, 0.1);
  EXPECT_LT(object.max_mm, 1.0);  // the stripe across the block's edge
  const auto [false_object, missed] = Misclassified(f);
  std::printf("block: %zu points flagged object off the block, %zu block points flagged table\n", false_object, missed);
  EXPECT_EQ(false_object, 0U);
  EXPECT_LE(missed, 3U);  // the edge pixels whose label and stripe disagree by a pixel
  // The table's points are on the table or the playfield's bumps (≤ 16 mm), not on the block.
  for (const LaserPoint& point : f.points) {
    if (point.kind != LaserPointKind::kTable) continue;
    EXPECT_LT(point.p_W.z(), 0.0165);
    EXPECT_GT(DistanceToMesh(f.mesh_W, point.p_W), 0.0005) << point.p_W.transpose();
  }
}

void WriteFigure(const OneFrame& f, const std::string& path) {
  // Like Figure 5-10 (c, d): above, the rendered frame around the nut (brightened, enlarged ×2); below, the same
  // crop dimmed with the extracted points of every second column at their sub-pixel rows — green the nut's, blue the
  // table's, magenta the upper bounds bridging the bore and the shadows.
  const cv::Mat rgb(f.view.image.height, f.view.image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(f.view.image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  const cv::Rect crop(190, 150, 280, 125);
  cv::Mat top;
  cv::resize(bgr(crop), top, cv::Size(), 2.0, 2.0, cv::INTER_NEAREST);
  top *= 2.5;  // the unlit scene is near black: brighten it so the nut shows
  cv::Mat bottom = top * 0.35;
  const TsaiCamera& camera = f.view.cameras[0];
  for (const LaserPoint& point : f.points) {
    const auto px = camera.Project(point.p_W);
    if (!px) continue;
    const cv::Point2d at(2.0 * (px->x() - crop.x) + 0.5, 2.0 * (px->y() - crop.y) + 0.5);
    const cv::Scalar colour = point.kind == LaserPointKind::kObject  ? cv::Scalar(0, 255, 0)
                              : point.kind == LaserPointKind::kTable ? cv::Scalar(255, 170, 0)
                                                                     : cv::Scalar(255, 0, 255);
    if (static_cast<int>(point.column_px) % 2 == 0) cv::circle(bottom, at, 2, colour, cv::FILLED, cv::LINE_8);
  }
  cv::Mat figure;
  cv::vconcat(top, bottom, figure);
  cv::line(figure, cv::Point(0, top.rows), cv::Point(figure.cols, top.rows), cv::Scalar(90, 90, 90));
  cv::imwrite(path, figure, {cv::IMWRITE_PNG_COMPRESSION, 9});
}

TEST(LaserSim, TheNutsStripeBreaksAtTheBoreAndIsFilledWithUpperBounds) {
  const OneFrame f = RenderOneFrame(ThesisObject::kHexNut, 0.0);
  std::vector<LaserPoint> on_nut;  // flagged object and seen on the nut by the renderer
  for (const LaserPoint& point : f.points) {
    if (point.kind == LaserPointKind::kObject && LabelledObject(f, point)) on_nut.push_back(point);
  }
  const Accuracy object = DistanceToSurface(f.mesh_W, on_nut, LaserPointKind::kObject);
  const Accuracy upper = DistanceToSurface(f.mesh_W, f.points, LaserPointKind::kUpperBound);
  std::printf(
      "hex nut, laser:0: %zu peaks, %zu object points (mean %.3f mm, max %.3f mm from the true surface), %zu "
      "upper bounds across the bore\n",
      f.peaks.size(), object.count, object.mean_mm, object.max_mm, upper.count);
  EXPECT_GT(object.count, 50U);
  EXPECT_LT(object.mean_mm, 0.1);
  EXPECT_LT(object.max_mm, 1.0);
  const auto [false_object, missed] = Misclassified(f);
  std::printf("hex nut: %zu points flagged object off the nut, %zu nut points flagged table\n", false_object, missed);
  EXPECT_LE(false_object, 10U);  // the stripe on a bump within the silhouette model's skirt at the nut's base
  EXPECT_LE(missed, 3U);
  // Figure 5-10: the stripe on the nut's top breaks over the 30 mm bore; the gap is bridged, and every bridge point
  // is an upper bound: the true surface under it is no higher.
  const Eigen::Vector3d axis_W = f.view.X_WO->linear().col(2);
  const Eigen::Vector3d centre_W = f.view.X_WO->translation();
  std::size_t in_bore = 0;
  for (const LaserPoint& point : f.points) {
    if (point.kind != LaserPointKind::kUpperBound) continue;
    const Eigen::Vector3d r = point.p_W - centre_W;
    in_bore += (r - r.dot(axis_W) * axis_W).norm() < 0.015 ? 1 : 0;
    const std::optional<double> top = MeshTopAt(f.mesh_W, point.p_W.x(), point.p_W.y());
    if (top) {
      EXPECT_LE(*top, point.p_W.z() + 0.0003) << "not an upper bound: " << point.p_W.transpose();
    }
  }
  EXPECT_GT(in_bore, 30U);
  if (const char* dir = std::getenv("GRASP_LASER_FIGURE_DIR"))
    WriteFigure(f, std::string(dir) + "/laser_nut_stripe.png");
}

/// A scan of frames `spacing` apart along −X_w over the X_w range of the starting model (§5.3.2 step 1: the scan
/// begins at the silhouette model's X_w boundary), `margin_m` beyond it on both sides, rendered once per frame
/// through one Renderer (the drop is done once). The object's mesh in w is available before the scan so that the
/// starting model can be made from it (`make_model`).
struct FullScan {
  TriangleMesh mesh_W;
  std::vector<TsaiCamera> cameras;  ///< the true camera of each frame
  std::int32_t object_label = 0;
  LaserScan scan;
  std::unique_ptr<Renderer> renderer;
};

FullScan RenderFullScan(ThesisObject which, const std::function<BeamModel(const TriangleMesh&)>& make_model,
                        double margin_m, double spacing_m, BeamModel& model) {
  FullScan out;
  const SimObject object = MakeSimThesisObject(which);
  SceneOptions scene;
  PhysicsWorld world(object, scene);
  Rng rng(1);
  const DropResult drop = world.Drop(rng);
  out.mesh_W = TransformMesh(drop.X_WO, object.visual_mesh_O);
  model = make_model(out.mesh_W);
  RenderScene render_scene = MakeWorkcellRenderScene(scene);
  render_scene.meshes.push_back(ObjectRenderMesh(object, drop.X_WO, true));
  out.object_label = static_cast<std::int32_t>(render_scene.meshes.size());  // meshes are labelled 1 … M
  out.renderer = std::make_unique<Renderer>(std::move(render_scene));
  const Eigen::Vector2d centre = drop.X_WO.translation().head<2>();
  RenderOptions render;
  render.pixel_noise_stddev = 2.0;
  render.threads = 2;
  Rng noise(7);
  const double x0 = model.block_W.max().x() + margin_m;
  const int count = static_cast<int>(std::ceil((x0 - model.block_W.min().x() + margin_m) / spacing_m)) + 1;
  for (int k = 0; k < count; ++k) {
    const double x_plane = x0 - k * spacing_m;
    const LaserScanPose pose = LaserScanView(x_plane, centre.y());
    TsaiCamera camera = SimEyeInHandCamera();
    camera.SetPoseInWorld(pose.X_WC);
    if (k == 0) {
      out.scan.calibration = TrueCalibration(camera, x_plane);
    }
    out.cameras.push_back(camera);
    LaserSheet sheet;
    sheet.X_WL = pose.X_WL;
    LaserFrame frame;
    frame.image = out.renderer->Render(camera, {}, &sheet, render, &noise);
    frame.displacement_W = Eigen::Vector3d(x_plane - x0, 0.0, 0.0);
    out.scan.frames.push_back(std::move(frame));
  }
  out.scan.speed_mps = spacing_m * 30.0;
  return out;
}

TEST(LaserSim, AFullScanOfTheNutCutsTheHatAndKeepsTheTrueSurfaceInside) {
  const double pitch = 0.001;
  BeamModel model;
  FullScan s = RenderFullScan(
      ThesisObject::kHexNut, [&](const TriangleMesh& mesh_W) { return HatModel(mesh_W, pitch, 0.002, 0.015); }, 0.001,
      0.001, model);
  BeamModel thesis_model = model;
  const Eigen::AlignedBox3d box = BoundingBox(s.mesh_W);
  const double true_volume = SignedVolume(s.mesh_W);

  LaserRefinementOptions options;
  const LaserRefinementDiagnostics d = RefineWithLaser(model, s.scan, options);
  options.cutter.form = CookieCutterForm::kProjections;
  const LaserRefinementDiagnostics t = RefineWithLaser(thesis_model, s.scan, options);
  // The thesis's exact procedure: projections, the table's points dropped, no bridges to the table.
  BeamModel exact_model = HatModel(s.mesh_W, pitch, 0.002, 0.015);
  options.cutter.cut_with_table_points = false;
  options.selection.fill_object_edges = false;
  const LaserRefinementDiagnostics exact = RefineWithLaser(exact_model, s.scan, options);
  // The height map without the bridges to the table.
  BeamModel no_bridge_model = HatModel(s.mesh_W, pitch, 0.002, 0.015);
  options.cutter = CookieCutterOptions{};
  const LaserRefinementDiagnostics no_bridge = RefineWithLaser(no_bridge_model, s.scan, options);
  options = LaserRefinementOptions{};

  // BuildModel's way: each frame's region around the silhouette model only (StripeRegionsOfModel). The same cut and
  // the same object points; its points are the whole images' points there (the table's far from the model are not
  // read).
  {
    BeamModel region_model = HatModel(s.mesh_W, pitch, 0.002, 0.015);
    const std::vector<StripeRegion> regions =
        StripeRegionsOfModel(s.scan, region_model, options.region_margin_m, options.selection.table_z_m);
    std::size_t area = 0;
    std::size_t empty = 0;
    for (std::size_t k = 0; k < regions.size(); ++k) {
      area += regions[k].Area(s.scan.frames[k].image.width, s.scan.frames[k].image.height);
      empty += regions[k].Empty() ? 1 : 0;
    }
    const double fraction = static_cast<double>(area) / static_cast<double>(s.scan.frames.size() * 648U * 488U);
    const LaserRefinementDiagnostics r = RefineWithLaser(region_model, s.scan, options, StripeSearch::kModelRegion);
    std::printf(
        "nut scan, model regions: %.1f %% of the pixels (%zu of %zu frames empty); %zu object / %zu table / %zu "
        "upper-bound points (whole images: %zu / %zu / %zu)\n",
        100.0 * fraction, empty, regions.size(), r.measurement.object_points, r.measurement.table_points,
        r.measurement.upper_bound_points, d.measurement.object_points, d.measurement.table_points,
        d.measurement.upper_bound_points);
    EXPECT_LT(fraction, 0.25);
    EXPECT_EQ(r.measurement.object_points, d.measurement.object_points);
    EXPECT_LT(r.measurement.table_points, d.measurement.table_points);
    const auto same = [](const LaserPoint& a, const LaserPoint& b) {
      return a.frame == b.frame && a.column_px == b.column_px && a.kind == b.kind && a.p_W == b.p_W;
    };
    std::size_t missing = 0;
    for (const LaserPoint& point : r.measurement.points) {
      const bool found = std::any_of(d.measurement.points.begin(), d.measurement.points.end(),
                                     [&](const LaserPoint& q) { return same(point, q); });
      missing += found ? 0 : 1;
    }
    EXPECT_EQ(missing, 0U) << "points of the regions that the whole images do not have";
    for (int stack = 0; stack < 2; ++stack) {
      const BeamStack& a = stack == 0 ? model.along_x : model.along_y;
      const BeamStack& b = stack == 0 ? region_model.along_x : region_model.along_y;
      ASSERT_EQ(a.beams.size(), b.beams.size());
      std::size_t different = 0;
      for (std::size_t i = 0; i < a.beams.size(); ++i) {
        const Beam& p = a.beams[i];
        const Beam& q = b.beams[i];
        different += p.exists != q.exists || p.lo != q.lo || p.hi != q.hi ? 1 : 0;
      }
      EXPECT_EQ(different, 0U) << "beams of stack " << stack << " cut differently";
    }
    EXPECT_EQ(r.cutter.volume_after_m3, d.cutter.volume_after_m3);
  }

  // Accuracy on the points the renderer saw on the nut (the ray from the frame's camera to the point hits the nut).
  std::vector<LaserPoint> on_nut;
  std::size_t false_object = 0;
  for (const LaserPoint& point : d.measurement.points) {
    if (point.kind == LaserPointKind::kUpperBound) continue;
    const TsaiCamera& camera = s.cameras[static_cast<std::size_t>(point.frame)];
    const Eigen::Vector3d eye = camera.X_WC().translation();
    const auto hit = s.renderer->CastRay(Ray{eye, (point.p_W - eye).normalized()});
    const bool truth = hit && hit->label == s.object_label;
    if (truth) on_nut.push_back(point);
    if (!truth && point.kind == LaserPointKind::kObject) ++false_object;
  }
  for (LaserPoint& point : on_nut) point.kind = LaserPointKind::kObject;
  const Accuracy object = DistanceToSurface(s.mesh_W, on_nut, LaserPointKind::kObject);
  std::printf("nut scan: %zu points on the nut, %zu flagged object off it\n", on_nut.size(), false_object);
  EXPECT_LT(false_object, d.measurement.object_points / 50);  // < 2 %: the skirt at the base
  std::printf(
      "nut scan: %zu frames, %zu object / %zu table / %zu upper-bound points; object points from the true "
      "surface: mean %.3f mm, max %.3f mm\n",
      s.scan.frames.size(), d.measurement.object_points, d.measurement.table_points, d.measurement.upper_bound_points,
      object.mean_mm, object.max_mm);
  std::printf(
      "nut volume: true %.2f cm³, hat model %.2f cm³, height map %.2f cm³ (%zu removed, %zu shortened), "
      "projections %.2f cm³\n",
      1e6 * true_volume, 1e6 * d.cutter.volume_before_m3, 1e6 * d.cutter.volume_after_m3, d.cutter.beams_removed,
      d.cutter.beams_shortened, 1e6 * t.cutter.volume_after_m3);
  EXPECT_EQ(d.measurement.stripe_points_per_frame.size(), s.scan.frames.size());
  EXPECT_GT(s.scan.frames.size(), 60U);  // the nut is 55 mm across flats
  EXPECT_LT(object.mean_mm, 0.1);
  EXPECT_LT(object.max_mm, 1.5);  // the stripe across an edge of the nut

  // The hat is gone: no end point higher than the object's top + b_short + a pitch, except where the laser has no
  // data — no point within 0.9 mm (a height-map cell without data whose neighbours have none either): the table
  // behind the nut, hidden from the camera (which rides at +x_w) in the scan's last frames. No data, no cut.
  const double limit = box.max().z() + options.cutter.b_short_m + pitch;
  const auto near_data = [&](const Eigen::Vector3d& p) {
    for (const LaserPoint& point : d.measurement.points) {
      if ((point.p_W.head<2>() - p.head<2>()).norm() < 0.0009) return true;
    }
    return false;
  };
  for (const BeamModel* m : {&model, &thesis_model}) {
    const PointCloud cloud = m->EndPoints();
    std::size_t high_without_data = 0;
    for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
      if (cloud.points(2, i) <= limit) continue;
      const Eigen::Vector3d p = cloud.points.col(i);
      if (m == &model) {
        EXPECT_FALSE(near_data(p)) << "the hat left over laser data at " << p.transpose();
      }
      ++high_without_data;
    }
    std::printf("%s: %zu of %zu end points above the top, all where the laser has no data\n",
                m == &model ? "height map" : "projections", high_without_data, cloud.size());
    EXPECT_LT(high_without_data, cloud.size() / 50);
  }
  EXPECT_LT(d.cutter.volume_after_m3, d.cutter.volume_before_m3 - 10e-6);  // the hat is tens of cm³
  std::printf("nut: excess volume over the true one: hat %.1f cm³, height map %.1f cm³, projections %.1f cm³\n",
              1e6 * (d.cutter.volume_before_m3 - true_volume), 1e6 * (d.cutter.volume_after_m3 - true_volume),
              1e6 * (t.cutter.volume_after_m3 - true_volume));
  std::printf(
      "nut: thesis-exact (projections, no table points, no bridges) %.1f cm³ over; height map without the "
      "bridges %.1f cm³ over\n",
      1e6 * (exact.cutter.volume_after_m3 - true_volume), 1e6 * (no_bridge.cutter.volume_after_m3 - true_volume));
  EXPECT_LE(d.cutter.volume_after_m3, t.cutter.volume_after_m3);
  EXPECT_LE(t.cutter.volume_after_m3, exact.cutter.volume_after_m3);
  EXPECT_LT(d.cutter.volume_after_m3, no_bridge.cutter.volume_after_m3);
  // The true surface stays inside (within b_short + a pitch): every vertex and 5000 random surface points.
  Rng rng(3);
  const PointCloud surface = SampleSurface(s.mesh_W, {.num_points = 5000}, rng);
  std::size_t outside = 0;
  std::size_t outside_thesis = 0;
  const double margin = options.cutter.b_short_m + pitch;
  for (Eigen::Index i = 0; i < surface.points.cols(); ++i) {
    outside += InsideBeamModel(model, surface.points.col(i), margin) ? 0 : 1;
    outside_thesis += InsideBeamModel(thesis_model, surface.points.col(i), margin) ? 0 : 1;
  }
  for (Eigen::Index i = 0; i < s.mesh_W.vertices.cols(); ++i) {
    outside += InsideBeamModel(model, s.mesh_W.vertices.col(i), margin) ? 0 : 1;
  }
  EXPECT_EQ(outside, 0U);
  EXPECT_EQ(outside_thesis, 0U);
}

}  // namespace
}  // namespace grasp
