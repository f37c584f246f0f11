#pragma once
// Laser: the hardware interface of the line laser (thesis §3.1, §4.2, §5.3).
//
// The thesis mounts a 5 mW line laser on the end effector at 240° from the
// positive z axis, its line parallel to the camera's y axis (§3.1); equation
// (4-4) gives its frame in the robot frame r — the flange F of arm.hpp — as H_r^l. The light is a
// plane: in libgrasp it is the X_L–Y_L plane of the laser frame L (normal Z_L),
// so a point p_F lies on it when (X_FL⁻¹ p_F).z() = 0. The laser-scan
// modelling (§5.3.3) intersects camera rays with that plane.
//
// Usage:
//   Status s = laser.SetOn(true);
//   Eigen::Isometry3d X_FL = laser.PlanePose();   // fixed to the flange
#include <Eigen/Geometry>

#include "grasp/hardware/status.hpp"

namespace grasp {

class Laser {
 public:
  virtual ~Laser();
  Laser() = default;
  Laser(const Laser&) = delete;
  Laser& operator=(const Laser&) = delete;

  /// Switches the laser on or off (the thesis's computer-controlled laser, §3.1).
  Status SetOn(bool on) { return DoSetOn(on); }
  /// Whether the laser is on, as last commanded successfully.
  bool IsOn() const { return DoIsOn(); }
  /// X_FL: the laser frame L in the flange frame F (the thesis r, eq. 4-4); the light
  /// plane is L's X–Y plane. Aborts (GRASP_CHECK) if a backend returns a
  /// non-rigid transform: that is a backend bug, not an outcome.
  Eigen::Isometry3d PlanePose() const;

 protected:
  virtual Status DoSetOn(bool on) = 0;
  virtual bool DoIsOn() const = 0;
  virtual Eigen::Isometry3d DoPlanePose() const = 0;
};

}  // namespace grasp
