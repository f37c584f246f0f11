#include "cli_common.hpp"

#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp::cli {

nlohmann::json ToJson(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json ToJson(const Eigen::Isometry3d& X) {
  nlohmann::json rows = nlohmann::json::array();
  const Eigen::Matrix4d m = X.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

nlohmann::json ToJsonRowMajor(const Eigen::Matrix3d& R) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({R(r, 0), R(r, 1), R(r, 2)});
  return rows;
}

void WriteOutput(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text << '\n';
    return;
  }
  std::ofstream out(path);
  if (!out) throw FileError(fmt::format("{}: cannot open for writing", path));
  out << text << '\n';
  if (!out) throw FileError(fmt::format("{}: write failed", path));
}

}  // namespace grasp::cli
