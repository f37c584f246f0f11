#pragma once
// Runs the built `grasp` binary (path in GRASP_CLI_PATH) and captures its exit
// code, stdout and stderr, for the CLI contract tests.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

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
  long peak_rss_kib = 0;   ///< RunCliLimited only: the child's peak resident memory
  bool timed_out = false;  ///< RunCliLimited only: killed at the deadline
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

/// Runs the CLI in `cwd` (fork + exec, no shell), with stdin from /dev/null,
/// stdout to `stdout_path` (a scratch file when empty) and stderr captured;
/// kills it after `timeout_s` and reports its peak resident memory.
inline CliResult RunCliLimited(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                               double timeout_s, const std::string& stdout_path = "") {
  const auto dir = std::filesystem::temp_directory_path() / "grasp_cli_tests" / "_captured";
  std::filesystem::create_directories(dir);
  static int calls = 0;
  const auto stem = "limited_" + std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const std::string out_path = stdout_path.empty() ? (dir / (stem + ".out")).string() : stdout_path;
  const std::string err_path = (dir / (stem + ".err")).string();
  std::vector<std::string> argv_strings = {GRASP_CLI_PATH};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  CliResult result;
  int status = 0;
  struct rusage usage {};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &usage);
      result.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.peak_rss_kib = usage.ru_maxrss;
  if (stdout_path.empty()) {
    result.out = ReadFile(out_path);
    std::filesystem::remove(out_path);
  }
  result.err = ReadFile(err_path);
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
