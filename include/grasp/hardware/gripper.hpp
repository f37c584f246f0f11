#pragma once
// Gripper: the hardware interface of the parallel-jaw gripper (thesis §3.1).
//
// The thesis uses a Robohand RPL-4 pneumatic parallel gripper at 40 psi,
// giving a grip force of about 26 N, with two 102 mm × 60 mm jaws (§3.1); the
// planner allows openings up to the max gripper separation of 70 mm (§6.4.4).
// A pneumatic gripper is commanded open or closed; closing squeezes with a
// force until the jaws meet the object or their stop. Success of a grasp is
// judged afterwards by whether the gripper still holds the object (§7, §8).
//
//   Status s = gripper.Open();
//   s = gripper.Close(/*force_n=*/26.0);
//   GripperState g = gripper.ReadState();    // g.width_m, g.holding
//
// Commands block until the jaws stop (on the device's Clock). Close with a
// force that is not > 0 and finite throws InvalidArgumentError (status.hpp's
// rule); a force beyond what the device can exert is a kOutOfRange Status.
#include "grasp/hardware/status.hpp"

namespace grasp {

struct GripperState {
  Status status;
  double width_m = 0.0;  ///< jaw opening [m]; meaningful only if status is ok
  bool holding = false;  ///< the jaws are closed on an object
};

class Gripper {
 public:
  virtual ~Gripper();
  Gripper() = default;
  Gripper(const Gripper&) = delete;
  Gripper& operator=(const Gripper&) = delete;

  /// Opens the jaws fully, releasing anything held.
  Status Open() { return DoOpen(); }
  /// Closes the jaws, squeezing with force_n [N] (> 0; the thesis: ~26 N).
  Status Close(double force_n);
  /// Width and holding state. A backend answering ok with a negative or NaN
  /// width is reported as kFault.
  GripperState ReadState();

 protected:
  virtual Status DoOpen() = 0;
  virtual Status DoClose(double force_n) = 0;
  virtual GripperState DoReadState() = 0;
};

}  // namespace grasp
