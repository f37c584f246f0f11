#include <cmath>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"

namespace grasp {
namespace {
void CheckFinitePositive(double value, const std::string& where, const char* field, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InvalidArgumentError(fmt::format("{}.{} = {}: expected a finite value > 0 {}", where, field, value, unit));
  }
}
}  // namespace

void KinematicGripperOptions::Validate(const std::string& where) const {
  if (!(min_width_m >= 0.0) || !std::isfinite(min_width_m)) {
    throw InvalidArgumentError(fmt::format("{}.min_width_m = {}: expected a finite value >= 0 m", where, min_width_m));
  }
  if (!(max_width_m > min_width_m) || !std::isfinite(max_width_m)) {
    throw InvalidArgumentError(
        fmt::format("{}.max_width_m = {}: expected a finite value > min_width_m = {} m", where, max_width_m, min_width_m));
  }
  CheckFinitePositive(speed_mps, where, "speed_mps", "m/s");
  CheckFinitePositive(max_force_n, where, "max_force_n", "N");
}

KinematicGripper::KinematicGripper(const KinematicGripperOptions& options, Clock& clock)
    : options_(options), clock_(clock), width_m_(options.max_width_m) {
  options_.Validate();
}

namespace {
KinematicGripperOptions GripperOptionsFrom(const BackendContext& context) {
  const BackendParams& params = context.params;
  KinematicGripperOptions options;
  options.min_width_m = params.Number("min_width_m", options.min_width_m);
  options.max_width_m = params.Number("max_width_m", options.max_width_m);
  options.speed_mps = params.Number("speed_mps", options.speed_mps);
  options.max_force_n = params.Number("max_force_n", options.max_force_n);
  options.Validate(params.Source());
  return options;
}
}  // namespace

KinematicGripper::KinematicGripper(const BackendContext& context)
    : KinematicGripper(GripperOptionsFrom(context), context.clock) {}

void KinematicGripper::SetObjectBetweenJaws(double width_m) {
  if (!(width_m >= options_.min_width_m && width_m <= width_m_)) {
    throw InvalidArgumentError(fmt::format(
        "KinematicGripper::SetObjectBetweenJaws width_m = {}: expected a width in [{}, {}] m (min width, current opening)",
        width_m, options_.min_width_m, width_m_));
  }
  object_width_m_ = width_m;
}

void KinematicGripper::RemoveObject() { object_width_m_.reset(); }

void KinematicGripper::MoveJawsTo(double width_m) {
  clock_.SleepFor(std::abs(width_m - width_m_) / options_.speed_mps);
  width_m_ = width_m;
}

Status KinematicGripper::DoOpen() {
  MoveJawsTo(options_.max_width_m);
  closed_ = false;
  return Status::Ok();
}

Status KinematicGripper::DoClose(double force_n) {
  if (force_n > options_.max_force_n) {
    return Status::Failure(StatusCode::kOutOfRange,
                           fmt::format("grip force {} N exceeds this gripper's {} N", force_n, options_.max_force_n));
  }
  MoveJawsTo(object_width_m_ ? *object_width_m_ : options_.min_width_m);
  closed_ = true;
  return Status::Ok();
}

GripperState KinematicGripper::DoReadState() {
  return GripperState{Status::Ok(), width_m_, closed_ && object_width_m_.has_value()};
}

}  // namespace grasp
