#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace cdik::parameters::testing {
namespace {

using Clock = std::chrono::steady_clock;

int decodeStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv, bool merge_stderr) {
  if (argv.empty()) throw std::runtime_error("ChildProcess: empty command");
  int in_pipe[2];
  int out_pipe[2];
  // O_CLOEXEC: other children started later must not inherit these ends (a held write end would hide EOF).
  if (pipe2(in_pipe, O_CLOEXEC) != 0 || pipe2(out_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("ChildProcess: pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  if (merge_stderr) posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  const int error = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(in_pipe[0]);
  close(out_pipe[1]);
  stdin_fd_ = in_pipe[1];
  stdout_fd_ = out_pipe[0];
  if (error != 0) {
    close(stdin_fd_);
    close(stdout_fd_);
    throw std::runtime_error("ChildProcess: cannot start " + argv[0] + ": " + std::strerror(error));
  }
  // A child that exits early must not kill the test with SIGPIPE when the test writes to it.
  signal(SIGPIPE, SIG_IGN);
}

ChildProcess::~ChildProcess() {
  if (!exit_code_) terminate();
  if (stdin_fd_ >= 0) close(stdin_fd_);
  if (stdout_fd_ >= 0) close(stdout_fd_);
}

bool ChildProcess::fillBuffer(Duration timeout) {
  if (eof_) return false;
  pollfd descriptor{stdout_fd_, POLLIN, 0};
  const int ready = poll(&descriptor, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) return false;
  char chunk[4096];
  const ssize_t count = read(stdout_fd_, chunk, sizeof(chunk));
  if (count <= 0) {
    eof_ = true;
    return false;
  }
  buffer_.append(chunk, static_cast<std::size_t>(count));
  return true;
}

std::optional<std::string> ChildProcess::readLine(Duration timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    const std::size_t newline = buffer_.find('\n');
    if (newline != std::string::npos) {
      std::string line = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      return line;
    }
    const auto left = std::chrono::duration_cast<Duration>(deadline - Clock::now());
    if (left.count() <= 0 || eof_) return std::nullopt;
    fillBuffer(left);
  }
}

std::optional<std::string> ChildProcess::waitForLine(const std::function<bool(const std::string&)>& wanted,
                                                     Duration timeout, std::vector<std::string>* seen) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<Duration>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    std::optional<std::string> line = readLine(left);
    if (!line) return std::nullopt;
    if (seen) seen->push_back(*line);
    if (wanted(*line)) return line;
  }
}

std::string ChildProcess::readAll(Duration timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (!eof_) {
    const auto left = std::chrono::duration_cast<Duration>(deadline - Clock::now());
    if (left.count() <= 0) break;
    fillBuffer(left);
  }
  std::string all = std::move(buffer_);
  buffer_.clear();
  return all;
}

void ChildProcess::writeStdin(const std::string& text) {
  if (stdin_fd_ < 0) return;
  const ssize_t written = write(stdin_fd_, text.data(), text.size());
  (void)written;  // a child that is gone shows up in its exit code
}

void ChildProcess::closeStdin() {
  if (stdin_fd_ >= 0) close(stdin_fd_);
  stdin_fd_ = -1;
}

std::optional<int> ChildProcess::wait(Duration timeout) {
  if (exit_code_) return exit_code_;
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      exit_code_ = decodeStatus(status);
      return exit_code_;
    }
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int ChildProcess::terminate(Duration grace) {
  if (exit_code_) return *exit_code_;
  kill(pid_, SIGTERM);
  if (const auto code = wait(grace)) return *code;
  kill(pid_, SIGKILL);
  return wait(Duration(10000)).value_or(-1);
}

CommandResult runCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout, bool merge_stderr) {
  ChildProcess process(argv, merge_stderr);
  process.closeStdin();
  CommandResult result;
  result.output = process.readAll(timeout);
  const std::optional<int> code = process.wait(std::chrono::milliseconds(2000));
  result.exit_code = code ? *code : -1;
  return result;
}

}  // namespace cdik::parameters::testing
