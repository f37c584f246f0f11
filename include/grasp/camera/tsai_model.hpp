#pragma once
// The equations of Tsai's camera model, templated on the scalar (thesis §4.3.2).
//
// Each step of the chain world → camera → undistorted sensor → distorted
// sensor → pixel, and back, is one function here, named after what it maps
// and commented with the thesis equation it implements:
//
//   p_C = R p_W + T                                   (4-5 … 4-7)
//   X_u = f x / z,  Y_u = f y / z                      (4-8, 4-9)
//   X_u = X_d (1 + κ1 r²),  r² = X_d² + Y_d²           (4-10 … 4-14, first term only)
//   X_f = s_x X_d / d'_x + C_x,  Y_f = Y_d / d_y + C_y (4-15 … 4-17)
//
// and back: X_d = d'_x (X_f − C_x) / s_x, Y_d = d_y (Y_f − C_y) (4-22, 4-23).
// Units: metres on the sensor plane, pixels in the image, κ1 in 1/m².
//
// The functions are templates so that a nonlinear solver can differentiate
// them with automatic differentiation (Eigen's AutoDiffScalar here, as COLMAP's
// camera models are written for Ceres jets); TsaiCamera (tsai_camera.hpp) is
// the double-precision face most code uses. Only Eigen is needed.
//
// Undistorted → distorted has no closed form in the usual sense of "apply a
// polynomial": Tsai's distortion is defined from distorted to undistorted, so
// the forward direction solves the radial cubic κ1 r_d³ + r_d − r_u = 0. With
// c = κ1 r_u² and u = r_d / r_u the cubic is c u³ + u − 1 = 0, whose root is
//   c > 0:            u = 2/√(3c)  · sinh(asinh(3/2 √(3c)) / 3)   (the one real root)
//   −4/27 ≤ c < 0:    u = 2/√(3|c|)· sin (asin (3/2 √(3|c|)) / 3) (the root continuous with u(0) = 1)
//   |c| < 1e-4:       u = 1 − c + 3c² − 12c³ + 55c⁴ − 273c⁵      (its Lagrange series; the next
//                                                                  term is < 2e-21)
// — exact in closed form, free of the cancellation of Cardano's formula, and
// smooth for differentiation. For c < −4/27 (strong pincushion distortion,
// far off-axis) no real root exists: the model folds over and the point has no
// image; the functions then report false and return the fold point u = 3/2.
#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "grasp/camera/sensor.hpp"
#include "grasp/core/geometry.hpp"  // RotationFromRpy<T>: Willson's apply_RPY_transform

namespace grasp {

template <typename T>
using Vector2T = Eigen::Matrix<T, 2, 1>;
template <typename T>
using Vector3T = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3T = Eigen::Matrix<T, 3, 3>;

namespace internal {

template <typename T>
T Asinh(const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::asinh(x);
  } else {
    using std::log;
    using std::sqrt;
    // Only called with x >= 0.026 (|c| >= 1e-4), where this form loses nothing.
    return log(x + sqrt(x * x + T(1.0)));
  }
}

/// The root u of c u³ + u − 1 = 0 continuous with u(0) = 1 (see the header
/// overview). Returns false (and the fold point 3/2) when c < −4/27.
template <typename T>
bool SolveRadialCubic(const T& c, T* u) {
  using std::asin;
  using std::sin;
  using std::sinh;
  using std::sqrt;
  constexpr double kSeriesLimit = 1e-4;
  constexpr double kFold = -4.0 / 27.0;
  if (c < T(kSeriesLimit) && c > T(-kSeriesLimit)) {
    // Lagrange inversion of u = 1 − c u³: Σ (−1)^k C(3k, k)/(2k + 1) c^k.
    *u = T(1.0) + c * (T(-1.0) + c * (T(3.0) + c * (T(-12.0) + c * (T(55.0) + c * T(-273.0)))));
    return true;
  }
  if (c > T(0.0)) {
    const T s = sqrt(T(3.0) * c);
    *u = T(2.0) / s * sinh(Asinh<T>(T(1.5) * s) / T(3.0));
    return true;
  }
  if (c < T(kFold)) {
    *u = T(1.5);
    return false;
  }
  const T s = sqrt(T(-3.0) * c);
  T a = T(1.5) * s;
  if (a > T(1.0)) a = T(1.0);  // rounding at exactly c = −4/27
  *u = T(2.0) / s * sin(asin(a) / T(3.0));
  return true;
}

}  // namespace internal

/// (4-5): camera coordinates of a world point, p_C = R p_W + T.
template <typename T>
Vector3T<T> WorldToCamera(const Vector3T<T>& p_W, const Matrix3T<T>& R_CW, const Vector3T<T>& T_CW) {
  return R_CW * p_W + T_CW;
}

/// (4-8), (4-9): the undistorted (ideal pinhole) sensor-plane point [m] of a
/// camera-frame point with z ≠ 0.
template <typename T>
Vector2T<T> CameraToUndistortedSensor(const Vector3T<T>& p_C, const T& f_m) {
  return Vector2T<T>(f_m * p_C.x() / p_C.z(), f_m * p_C.y() / p_C.z());
}

/// (4-10 … 4-14) inverted: the distorted sensor point whose undistorted image
/// is p_u, by the exact root of the radial cubic. Returns false when no
/// distorted point maps to p_u (c = κ1 r_u² < −4/27); *p_d is then the fold point.
template <typename T>
bool UndistortedToDistortedSensor(const Vector2T<T>& p_u, const T& kappa1_per_m2, Vector2T<T>* p_d) {
  const T c = kappa1_per_m2 * (p_u.x() * p_u.x() + p_u.y() * p_u.y());
  T u;
  const bool ok = internal::SolveRadialCubic(c, &u);
  *p_d = p_u * u;
  return ok;
}

/// (4-10 … 4-14): X_u = X_d (1 + κ1 r²), Y_u = Y_d (1 + κ1 r²), r² = X_d² + Y_d².
template <typename T>
Vector2T<T> DistortedToUndistortedSensor(const Vector2T<T>& p_d, const T& kappa1_per_m2) {
  const T r2 = p_d.x() * p_d.x() + p_d.y() * p_d.y();  // (4-14)
  return p_d * (T(1.0) + kappa1_per_m2 * r2);          // (4-10 … 4-13)
}

/// (4-15 … 4-17): pixel (X_f, Y_f) of a distorted sensor point.
template <typename T>
Vector2T<T> DistortedSensorToPixel(const Vector2T<T>& p_d, const T& sx, const T& cx_px, const T& cy_px,
                                   const SensorConstants& sensor) {
  const double dxp = sensor.EffectiveDxM();           // (4-17)
  return Vector2T<T>(sx * p_d.x() / dxp + cx_px,      // (4-15)
                     p_d.y() / sensor.dy_m + cy_px);  // (4-16)
}

/// (4-22), (4-23): distorted sensor point of a pixel. The thesis prints C_x in
/// (4-23); Tsai's Y_d = d_y (Y_f − C_y) is what is computed here.
template <typename T>
Vector2T<T> PixelToDistortedSensor(const Vector2T<T>& pixel, const T& sx, const T& cx_px, const T& cy_px,
                                   const SensorConstants& sensor) {
  const double dxp = sensor.EffectiveDxM();
  return Vector2T<T>(dxp * (pixel.x() - cx_px) / sx,      // (4-22)
                     sensor.dy_m * (pixel.y() - cy_px));  // (4-23), C_y for the printed C_x
}

/// The whole forward chain (4-5 … 4-17). Returns false if the point is not in
/// front of the camera (z ≤ 0) or lies beyond the distortion fold; *pixel is
/// then still filled (with the fold point) so that a solver sees a continuous
/// function.
template <typename T>
bool WorldToPixel(const Vector3T<T>& p_W, const Matrix3T<T>& R_CW, const Vector3T<T>& T_CW, const T& f_m,
                  const T& kappa1_per_m2, const T& sx, const T& cx_px, const T& cy_px, const SensorConstants& sensor,
                  Vector2T<T>* pixel) {
  const Vector3T<T> p_C = WorldToCamera(p_W, R_CW, T_CW);
  const Vector2T<T> p_u = CameraToUndistortedSensor(p_C, f_m);
  Vector2T<T> p_d;
  const bool unfolded = UndistortedToDistortedSensor(p_u, kappa1_per_m2, &p_d);
  *pixel = DistortedSensorToPixel(p_d, sx, cx_px, cy_px, sensor);
  return unfolded && p_C.z() > T(0.0);
}

/// (4-21): R from Tsai's yaw θ, pitch φ and tilt ψ as printed in the thesis
/// (Tsai 1987, eq. 2): R = [Rz(ψ) Ry(θ) Rx(φ)]ᵀ. (The thesis's rendering of
/// the middle row is garbled; this is Tsai's matrix.)
template <typename T>
Matrix3T<T> RotationFromTsaiAngles(const T& yaw_theta, const T& pitch_phi, const T& tilt_psi) {
  return RotationFromRpy(pitch_phi, yaw_theta, tilt_psi).transpose();
}

/// A rotation from three unconstrained parameters, smooth everywhere and equal
/// to the identity at 0: the unit quaternion (1, v/2)/|(1, v/2)|. Used as a
/// local perturbation R = R0 · QuaternionPerturbation(v) in the optimisers.
template <typename T>
Matrix3T<T> QuaternionPerturbation(const Vector3T<T>& v) {
  using std::sqrt;
  const T w0 = T(1.0), x0 = v.x() * T(0.5), y0 = v.y() * T(0.5), z0 = v.z() * T(0.5);
  const T n = sqrt(w0 * w0 + x0 * x0 + y0 * y0 + z0 * z0);
  const T w = w0 / n, x = x0 / n, y = y0 / n, z = z0 / n;
  Matrix3T<T> R;
  R << T(1.0) - T(2.0) * (y * y + z * z), T(2.0) * (x * y - z * w), T(2.0) * (x * z + y * w),  //
      T(2.0) * (x * y + z * w), T(1.0) - T(2.0) * (x * x + z * z), T(2.0) * (y * z - x * w),   //
      T(2.0) * (x * z - y * w), T(2.0) * (y * z + x * w), T(1.0) - T(2.0) * (x * x + y * y);
  return R;
}

}  // namespace grasp
