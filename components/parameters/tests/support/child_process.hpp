#pragma once
// A real child process for multi-process tests: its stdin and stdout are pipes (stderr is inherited, or merged
// into stdout), and it is terminated and reaped when the handle goes away, so a failed test leaves no server
// running.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace cdik::parameters::testing {

class ChildProcess {
 public:
  using Duration = std::chrono::milliseconds;

  /// Starts argv[0] (a path) with the given arguments. Throws std::runtime_error when it cannot.
  explicit ChildProcess(const std::vector<std::string>& argv, bool merge_stderr = false);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The next stdout line (without '\n'), or nullopt at EOF or after `timeout`.
  std::optional<std::string> readLine(Duration timeout);
  /// Reads lines until one satisfies `wanted` (returned); nullopt at EOF or timeout. Every line read is
  /// appended to `seen` when given.
  std::optional<std::string> waitForLine(const std::function<bool(const std::string&)>& wanted, Duration timeout,
                                         std::vector<std::string>* seen = nullptr);
  /// Everything until EOF (or `timeout`).
  std::string readAll(Duration timeout);

  void writeStdin(const std::string& text);
  void closeStdin();

  /// The exit code once the process ended within `timeout` (128 + signal when killed), else nullopt.
  std::optional<int> wait(Duration timeout);
  /// SIGTERM, then SIGKILL if it has not ended within `grace`; returns the exit code.
  int terminate(Duration grace = Duration(3000));

  pid_t pid() const { return pid_; }

 private:
  bool fillBuffer(Duration timeout);

  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int stdout_fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
  std::optional<int> exit_code_;
};

struct CommandResult {
  int exit_code = -1;  ///< -1: did not finish in time (then it was killed)
  std::string output;  ///< stdout (and stderr when merged)
};

/// Runs a command to completion and collects its output.
CommandResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                         bool merge_stderr = true);

}  // namespace cdik::parameters::testing
