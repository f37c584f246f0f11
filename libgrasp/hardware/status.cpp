#include "grasp/hardware/status.hpp"

namespace grasp {

std::string_view StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kOutOfReach: return "out of reach";
    case StatusCode::kOutOfRange: return "out of range";
    case StatusCode::kTimeout: return "timeout";
    case StatusCode::kNoFrame: return "no frame";
    case StatusCode::kFault: return "fault";
  }
  return "unknown status";
}

std::string Status::ToString() const {
  if (IsOk()) return "ok";
  std::string text(StatusCodeName(code));
  if (!reason.empty()) text += ": " + reason;
  return text;
}

}  // namespace grasp
