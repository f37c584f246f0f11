#pragma once
// Clocks: where hardware devices read the time and wait.
//
// Devices never call std::chrono directly: they are given a Clock, so the same
// device code runs in real time against a robot (SteadyClock) and instantly
// and deterministically in a dry run or a test (ManualClock, whose waits just
// advance its time). The thesis's laser scan (§5.3.2, Table 5-1: robot speed
// v_laser = 30 mm/s, camera at f_laser_cam = 30 fps) is exactly such a
// timing relation between arm and camera; a shared clock keeps it.
//
// Times are seconds since an arbitrary origin of that clock. Not thread-safe.
namespace grasp {

class Clock {
 public:
  virtual ~Clock();
  /// The current time [s].
  virtual double NowS() const = 0;
  /// Blocks (or, for a simulated clock, advances) until NowS() >= t_s [s].
  /// Returns at once if t_s is already past.
  virtual void SleepUntil(double t_s) = 0;
  /// SleepUntil(NowS() + duration_s); duration_s ≤ 0 returns at once.
  void SleepFor(double duration_s) { SleepUntil(NowS() + duration_s); }
};

/// Wall time from std::chrono::steady_clock, origin at construction; waits sleep.
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double NowS() const override;
  void SleepUntil(double t_s) override;

 private:
  double origin_s_;
};

/// Simulated time: starts at start_s and moves only when someone waits or
/// calls Advance, so device timing in tests is exact and takes no wall time.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(double start_s = 0.0) : now_s_(start_s) {}
  double NowS() const override { return now_s_; }
  void SleepUntil(double t_s) override;
  /// Moves time forward by duration_s ≥ 0 [s]; throws InvalidArgumentError otherwise.
  void Advance(double duration_s);

 private:
  double now_s_;
};

}  // namespace grasp
