#include "yaml_fields.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

namespace grasp::carving_yaml {

void CheckKeys(const YAML::Node& node, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!node.IsMap()) throw InvalidArgumentError(fmt::format("{}: expected a mapping", where));
  std::set<std::string> seen;
  for (const auto& entry : node) {
    const auto key = entry.first.as<std::string>();
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) == allowed.end()) {
      std::string list;
      for (const char* a : allowed) list += fmt::format("{}{}", list.empty() ? "" : ", ", a);
      throw InvalidArgumentError(fmt::format("{}: unknown key '{}'; expected one of {}", where, key, list));
    }
    if (!seen.insert(key).second) throw InvalidArgumentError(fmt::format("{}.{}: given twice", where, key));
  }
}

YAML::Node Required(const YAML::Node& map, const std::string& where, const char* key) {
  const YAML::Node node = map[key];
  if (!node) throw InvalidArgumentError(fmt::format("{}.{} is missing", where, key));
  return node;
}

double Number(const YAML::Node& node, const std::string& where) {
  double value = 0.0;
  if (!node.IsScalar()) throw InvalidArgumentError(fmt::format("{}: expected a number", where));
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InvalidArgumentError(fmt::format("{}: expected a number", where));
  }
  if (!std::isfinite(value)) throw InvalidArgumentError(fmt::format("{} = {}: expected a finite number", where, value));
  return value;
}

int Count(const YAML::Node& node, const std::string& where) {
  const double value = Number(node, where);
  if (value < 0.0 || value > 1e9 || value != std::floor(value)) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected a whole number ≥ 0", where, value));
  }
  return static_cast<int>(value);
}

std::string Text(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw InvalidArgumentError(fmt::format("{}: expected a string", where));
  return node.as<std::string>();
}

Eigen::VectorXd Numbers(const YAML::Node& node, const std::string& where, int n) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    throw InvalidArgumentError(fmt::format("{}: expected a list of {} numbers", where, n));
  }
  Eigen::VectorXd values(n);
  for (int i = 0; i < n; ++i) values[i] = Number(node[i], fmt::format("{}[{}]", where, i));
  return values;
}

Eigen::Isometry3d PoseFromRows(const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence() || node.size() != 4) {
    throw InvalidArgumentError(fmt::format("{}: expected 4 rows of 4 numbers", where));
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) m.row(r) = Numbers(node[r], fmt::format("{}[{}]", where, r), 4).transpose();
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12) {
    throw InvalidArgumentError(fmt::format("{}: the last row must be [0, 0, 0, 1]", where));
  }
  Eigen::Isometry3d X;
  X.matrix() = m;
  CheckRigidTransform(X, where.c_str());
  return X;
}

std::string Num(double value) { return fmt::format("{}", value); }

void EmitPose(YAML::Emitter& y, const Eigen::Isometry3d& X) {
  y << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    y << YAML::Flow << YAML::BeginSeq;
    for (int c = 0; c < 4; ++c) y << Num(X.matrix()(r, c));
    y << YAML::EndSeq;
  }
  y << YAML::EndSeq;
}

}  // namespace grasp::carving_yaml
