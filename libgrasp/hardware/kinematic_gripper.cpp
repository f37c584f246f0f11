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
  WithErrorContext(where, [&] { ValidateGripperModel(gripper); });
  CheckFinitePositive(speed_mps, where, "speed_mps", "m/s");
}

KinematicGripper::KinematicGripper(const KinematicGripperOptions& options, Clock& clock)
    : options_(options), clock_(clock), width_m_(options.gripper.max_opening_m) {
  options_.Validate();
}

namespace {
KinematicGripperOptions GripperOptionsFrom(const BackendContext& context) {
  const BackendParams& params = context.params;
  KinematicGripperOptions options;
  for (const char* moved : {"min_width_m", "max_width_m", "max_force_n"}) {
    if (params.Has(moved)) {
      throw InvalidArgumentError(fmt::format(
          "{}.{}: the jaws' opening and force are the cell's: set cell.gripper.max_opening_m / grip_force_n in the "
          "workcell file",
          params.Source(), moved));
    }
  }
  options.gripper = context.model.gripper;
  options.speed_mps = params.Number("speed_mps", options.speed_mps);
  options.Validate(params.Source());
  return options;
}
}  // namespace

KinematicGripper::KinematicGripper(const BackendContext& context)
    : KinematicGripper(GripperOptionsFrom(context), context.clock) {}

void KinematicGripper::SetObjectBetweenJaws(double width_m) {
  if (!(width_m >= 0.0 && width_m <= width_m_)) {
    throw InvalidArgumentError(fmt::format(
        "KinematicGripper::SetObjectBetweenJaws width_m = {}: expected a width in [0, {}] m (the current opening)",
        width_m, width_m_));
  }
  object_width_m_ = width_m;
}

void KinematicGripper::RemoveObject() { object_width_m_.reset(); }

void KinematicGripper::MoveJawsTo(double width_m) {
  clock_.SleepFor(std::abs(width_m - width_m_) / options_.speed_mps);
  width_m_ = width_m;
}

Status KinematicGripper::DoOpen() {
  MoveJawsTo(options_.gripper.max_opening_m);
  closed_ = false;
  return Status::Ok();
}

Status KinematicGripper::DoClose(double force_n) {
  if (force_n > options_.gripper.grip_force_n) {
    return Status::Failure(StatusCode::kOutOfRange,
                           fmt::format("grip force {} N exceeds this gripper's {} N", force_n, options_.gripper.grip_force_n));
  }
  MoveJawsTo(object_width_m_ ? *object_width_m_ : 0.0);
  closed_ = true;
  return Status::Ok();
}

GripperState KinematicGripper::DoReadState() {
  return GripperState{Status::Ok(), width_m_, closed_ && object_width_m_.has_value()};
}

}  // namespace grasp
