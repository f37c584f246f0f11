#pragma once
// Status: how a hardware device reports the outcome of a command.
//
// A real workcell fails in ordinary ways: the arm is asked for a pose outside
// its reach, a frame does not arrive in time, a recorded image set runs out.
// These are outcomes, not bugs (docs/architecture.md, "errors, three tiers"),
// so every device command of grasp::hardware returns a Status, never a bare
// bool and never an exception. The thesis's execution sequence (§3.2, §6.4.6)
// logs such a reason and carries on; a Status carries the code to branch on and
// a one-line reason to log.
//
// The rule for what throws instead (docs/hardware.md, "the status rule"): an
// argument that no device could ever accept — NaN, a non-unit rotation, a
// speed, timeout or force ≤ 0 — is a bug in the caller and throws
// grasp::InvalidArgumentError from the public method before the backend sees
// it. Whatever depends on the particular device or the world — reach, range,
// time, frames, faults — is a Status.
#include <string>
#include <string_view>
#include <utility>

namespace grasp {

enum class StatusCode {
  kOk,          ///< the command did what was asked
  kOutOfReach,  ///< the target pose lies outside the arm's workspace
  kOutOfRange,  ///< a value (width, force, …) is beyond what this device can do
  kTimeout,     ///< the command did not finish within its time limit
  kNoFrame,     ///< the camera has no image to deliver (none left, unreadable, dropped)
  kFault,       ///< the device reported a fault or lost its connection
};

/// "ok", "out of reach", "out of range", "timeout", "no frame", "fault".
std::string_view StatusCodeName(StatusCode code);

/// The outcome of a device command: a code and, unless ok, a one-line reason.
struct [[nodiscard]] Status {
  StatusCode code = StatusCode::kOk;
  std::string reason;  ///< one line naming the value and the limit; empty when ok

  bool IsOk() const { return code == StatusCode::kOk; }
  /// "ok" or "<code name>: <reason>".
  std::string ToString() const;

  static Status Ok() { return Status{}; }
  static Status Failure(StatusCode code, std::string reason) { return Status{code, std::move(reason)}; }
};

}  // namespace grasp
