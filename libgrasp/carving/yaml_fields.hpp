#pragma once
// Private to grasp::carving: the YAML field readers and writers the capture
// folder (capture_io.cpp) and the viewpoint-calibration file
// (viewpoint_calibration_io.cpp) share. Every reader throws
// InvalidArgumentError with a one-line message naming `where` (the file and
// the key path) and what was expected.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>

namespace grasp::carving_yaml {

/// `node` is a mapping whose keys are all in `allowed`, none given twice.
void CheckKeys(const YAML::Node& node, const std::string& where, std::initializer_list<const char*> allowed);
/// map[key], or "where.key is missing".
YAML::Node Required(const YAML::Node& map, const std::string& where, const char* key);
/// A finite number.
double Number(const YAML::Node& node, const std::string& where);
/// A whole number in [0, 1e9].
int Count(const YAML::Node& node, const std::string& where);
/// A scalar as text.
std::string Text(const YAML::Node& node, const std::string& where);
/// A list of exactly n finite numbers.
Eigen::VectorXd Numbers(const YAML::Node& node, const std::string& where, int n);
/// Four rows of four numbers, the last [0, 0, 0, 1], a rigid transform.
Eigen::Isometry3d PoseFromRows(const YAML::Node& node, const std::string& where);

/// The shortest text that reads back as exactly `value`.
std::string Num(double value);
/// X as four flow rows of four numbers (what PoseFromRows reads).
void EmitPose(YAML::Emitter& y, const Eigen::Isometry3d& X);

}  // namespace grasp::carving_yaml
