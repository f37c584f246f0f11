#pragma once
// Runs the built `grasp` binary (path in GRASP_CLI_PATH) and captures its exit
// code, stdout and stderr, for the CLI contract tests.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace grasp::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// A fresh scratch directory for one test, under the build tree's temp dir.
inline std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "grasp_cli_tests" /
             (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline CliResult RunCli(const std::vector<std::string>& args) {
  const auto dir = std::filesystem::temp_directory_path() / "grasp_cli_tests" / "_captured";
  std::filesystem::create_directories(dir);
  static int calls = 0;  // unique within the process; the pid makes it unique across processes
  const auto stem = std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const auto out_path = dir / (stem + ".out");
  const auto err_path = dir / (stem + ".err");
  std::string command = ShellQuote(GRASP_CLI_PATH);
  for (const auto& a : args) {
    command += ' ';
    command += ShellQuote(a);
  }
  // Appended piece by piece: `" >" + ShellQuote(...)` trips a false -Wrestrict in GCC 12.
  command += " >";
  command += ShellQuote(out_path.string());
  command += " 2>";
  command += ShellQuote(err_path.string());
  command += " </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = ReadFile(out_path);
  result.err = ReadFile(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return result;
}

/// Number of lines in `text` (a final line without '\n' counts).
inline int LineCount(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines + (!text.empty() && text.back() != '\n');
}

}  // namespace grasp::testing
