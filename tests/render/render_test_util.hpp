#pragma once
// Shared helpers of the grasp::render tests: boxes, cameras, image access.
#include <Eigen/Geometry>
#include <cstdint>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "grasp/camera/dot_grid.hpp"
#include "grasp/camera/sensor.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/hardware/image.hpp"

namespace grasp::testing {

/// A closed, outward-oriented box of the given half extents, centred on the origin of its frame. [m]
inline TriangleMesh CentredBoxMesh(const Eigen::Vector3d& half) { return MakeBoxMesh(Eigen::AlignedBox3d(-half, half)); }

/// A camera of the thesis's Dragonfly2 (648 × 488, 7.4 µm, §3.1) with focal length f_m and radial distortion κ1,
/// the image centre a few pixels off the middle, at eye_W looking at target_W, image +X along the projection of
/// x_hint_W (so image rows go down along x_hint × optical axis).
inline TsaiCamera LookAtCamera(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W, double f_m = 6e-3,
                               double kappa1_per_m2 = 1500.0,
                               const Eigen::Vector3d& x_hint_W = Eigen::Vector3d::UnitX()) {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), f_m);
  camera.kappa1_per_m2 = kappa1_per_m2;
  camera.cx_px = 326.3;  // off the middle (323.5, 243.5), as a calibrated camera would be
  camera.cy_px = 240.9;
  const Eigen::Vector3d z = (target_W - eye_W).normalized();
  const Eigen::Vector3d x = (x_hint_W - x_hint_W.dot(z) * z).normalized();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x, z.cross(x), z;
  X_WC.translation() = eye_W;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

/// The same camera with its image cut to the window of w × h pixels whose top-left pixel is (x0, y0): pixel (x, y) of
/// the crop is pixel (x0 + x, y0 + y) of the original (the image centre moves by the offset). Keeps tests fast.
inline TsaiCamera CropCamera(TsaiCamera camera, int x0, int y0, int w, int h) {
  camera.cx_px -= x0;
  camera.cy_px -= y0;
  camera.sensor.width_px = w;
  camera.sensor.height_px = h;
  return camera;
}

inline Eigen::Isometry3d Pose(const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p_W;
  return X;
}

inline Eigen::Matrix3d RotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
inline Eigen::Matrix3d RotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
inline Eigen::Matrix3d RotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

/// R − max(G, B) at a pixel, ≥ 0: how red it is.
inline int Redness(const Image& image, int x, int y) {
  const int r = image.At(x, y, 0), g = image.At(x, y, 1), b = image.At(x, y, 2);
  return std::max(0, r - std::max(g, b));
}

inline cv::Mat ToBgr(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

/// Writes the image as <dir>/<name>.png when GRASP_RENDER_IMAGE_DIR is set (for looking at the output; never in CI).
inline void MaybeWriteImage(const Image& image, const std::string& name) {
  const char* dir = std::getenv("GRASP_RENDER_IMAGE_DIR");
  if (dir == nullptr || *dir == '\0') return;
  SaveImageFile(std::string(dir) + "/" + name + ".png", ToBgr(image));  // the library's one image writer
}

}  // namespace grasp::testing
