#include "grasp/hardware/clock.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {
double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Clock::~Clock() = default;

SteadyClock::SteadyClock() : origin_s_(SteadySeconds()) {}

double SteadyClock::NowS() const { return SteadySeconds() - origin_s_; }

void SteadyClock::SleepUntil(double t_s) {
  const double wait_s = t_s - NowS();
  if (!(wait_s > 0.0)) return;  // past, or NaN
  if (std::isinf(wait_s)) {
    throw InvalidArgumentError("SteadyClock::SleepUntil: cannot wait forever (t_s = inf)");
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
}

void ManualClock::SleepUntil(double t_s) {
  if (std::isnan(t_s) || std::isinf(t_s)) {
    throw InvalidArgumentError(fmt::format("ManualClock::SleepUntil: t_s = {}: expected a finite time", t_s));
  }
  if (t_s > now_s_) now_s_ = t_s;
}

void ManualClock::Advance(double duration_s) {
  if (!(duration_s >= 0.0) || std::isinf(duration_s)) {
    throw InvalidArgumentError(
        fmt::format("ManualClock::Advance: duration_s = {}: expected a finite duration >= 0 s", duration_s));
  }
  now_s_ += duration_s;
}

}  // namespace grasp
