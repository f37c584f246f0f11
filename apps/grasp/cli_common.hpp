#pragma once
// Shared plumbing of the `grasp` sub-commands: the command table entry, the
// exit-code contract, JSON helpers for Eigen types, and output to a file or stdout.
//
// Exit codes (docs/cli.md): 0 success (also for an outcome such as "no_grasp"),
// 2 bad arguments or bad input (one line on stderr naming the file and the
// problem), 1 internal error.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace grasp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

/// One sub-command: `setup` declares its options on `sub` and returns the
/// function that runs it after parsing (returning an exit code).
struct Command {
  const char* name;
  const char* summary;
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

nlohmann::json ToJson(const Eigen::Vector3d& v);
/// 4 x 4 homogeneous matrix, row-major nested arrays.
nlohmann::json ToJson(const Eigen::Isometry3d& X);
nlohmann::json ToJsonRowMajor(const Eigen::Matrix3d& R);

/// Writes text to `path`, or to stdout when `path` is empty. Throws FileError.
void WriteOutput(const std::string& path, const std::string& text);

}  // namespace grasp::cli
