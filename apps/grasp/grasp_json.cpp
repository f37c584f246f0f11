#include "grasp_json.hpp"

#include <fmt/format.h>
#include <cmath>

#include <nlohmann/json.hpp>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp::cli {
namespace {

double Number(const nlohmann::json& value, const std::string& what) {
  if (!value.is_number()) throw InvalidArgumentError(fmt::format("{}: expected a number", what));
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InvalidArgumentError(fmt::format("{}: expected a finite number", what));
  return number;
}

Eigen::Isometry3d IsometryFromJson(const nlohmann::json& rows, const std::string& what) {
  if (!rows.is_array() || rows.size() != 4) throw InvalidArgumentError(what + ": expected a 4x4 array");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!rows[r].is_array() || rows[r].size() != 4) throw InvalidArgumentError(what + ": expected a 4x4 array");
    for (int c = 0; c < 4; ++c) m(r, c) = Number(rows[r][c], fmt::format("{}[{}][{}]", what, r, c));
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.matrix() = m;
  CheckRigidTransform(X, what.c_str());
  return X;
}

}  // namespace

GraspCommand GraspCommandFromJson(std::string_view text, const std::string& source) {
  const nlohmann::json plan = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (plan.is_discarded()) throw FileError(fmt::format("{}: not a JSON file (expected `grasp plan` output)", source));
  if (!plan.is_object() || !plan.contains("grasps") || !plan["grasps"].is_array()) {
    throw InvalidArgumentError(fmt::format("{}: no \"grasps\" array (expected `grasp plan` output)", source));
  }
  if (plan["grasps"].empty()) {
    const auto status = plan.find("status");
    throw InvalidArgumentError(
        fmt::format("{}: the plan has no grasp (status {})", source,
                    status != plan.end() && status->is_string() ? status->get<std::string>() : std::string("?")));
  }
  const nlohmann::json& best = plan["grasps"][0];
  if (!best.is_object() || !best.contains("X_WG") || !best.contains("approach_point")) {
    throw InvalidArgumentError(fmt::format("{}: grasps[0] needs \"X_WG\" and \"approach_point\"", source));
  }
  GraspCommand command;
  command.X_WG = IsometryFromJson(best["X_WG"], fmt::format("{}: grasps[0].X_WG", source));
  const nlohmann::json& a = best["approach_point"];
  const std::string where = fmt::format("{}: grasps[0].approach_point", source);
  if (!a.is_array() || a.size() != 3) throw InvalidArgumentError(where + ": expected [x, y, z]");
  command.approach_point_W = Eigen::Vector3d(Number(a[0], where), Number(a[1], where), Number(a[2], where));
  return command;
}

GraspCommand ReadGraspCommand(const std::string& path) {
  FileReadLimits limits;
  limits.max_bytes = kMaxTextFileBytes;
  limits.text = true;
  return GraspCommandFromJson(ReadFileBytes(path, "grasp JSON", limits), path);
}

}  // namespace grasp::cli
