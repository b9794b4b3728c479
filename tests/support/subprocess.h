// Subprocess: a child process for multi-process tests (a real second DDS participant), with its stdout
// readable line by line. The child is killed (SIGTERM, then SIGKILL) when the object is destroyed.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <poll.h>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace lcerl::testing {

class Subprocess {
 public:
  // kPipe: ReadLine reads the child's stdout; kPipeWithStderr: its stderr too. kParent: the child writes to this
  // process's stdout and stderr, for a child nobody reads (a pipe nobody reads blocks the child once it is full:
  // Fast DDS writes its own errors to stdout).
  enum class Output { kPipe, kPipeWithStderr, kParent };
  explicit Subprocess(std::vector<std::string> argv, Output output) {
    int fds[2] = {-1, -1};
    if (output != Output::kParent && pipe(fds) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (output != Output::kParent) {
      posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
      if (output == Output::kPipeWithStderr) posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
      posix_spawn_file_actions_addclose(&actions, fds[0]);
    }
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    if (fds[1] >= 0) close(fds[1]);
    out_fd_ = fds[0];
  }
  // merge_stderr: the child's stderr goes to the same pipe as its stdout (ReadLine sees both).
  explicit Subprocess(std::vector<std::string> argv, bool merge_stderr = false)
      : Subprocess(std::move(argv), merge_stderr ? Output::kPipeWithStderr : Output::kPipe) {}
  ~Subprocess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGTERM);
      for (int i = 0; i < 100 && !TryWait(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!exited_) kill(pid_, SIGKILL), Wait();
    }
    if (out_fd_ >= 0) close(out_fd_);
  }
  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

  // The next line of the child's stdout (without '\n'), or nullopt on EOF or timeout (at once with kParent).
  std::optional<std::string> ReadLine(std::chrono::milliseconds timeout) {
    if (out_fd_ < 0) return std::nullopt;  // Output::kParent
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (size_t nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{out_fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
      char chunk[65536];
      ssize_t n = read(out_fd_, chunk, sizeof(chunk));
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<size_t>(n));
    }
  }

  // Waits for exit; returns the exit code (128 + signal if killed).
  int Wait() {
    if (exited_) return code_;
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return code_;
  }

  // Waits at most timeout for the exit: its code, or nullopt if the child still runs.
  std::optional<int> WaitFor(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!TryWait()) {
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return code_;
  }

  // True once the child exited (then Wait() returns at once).
  bool TryWait() {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return exited_;
  }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
  bool exited_ = false;
  int code_ = -1;
};

}  // namespace lcerl::testing
