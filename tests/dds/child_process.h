#pragma once
// Runs a program as a child process with its output captured (for the surefootctl tests).

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace surefoot::testing {

struct ChildResult {
  int exit_code = -1;  // -1: killed after the timeout, or ended by a signal
  std::string out;
  std::string err;
};

/// A running child: an identity. Killed (SIGKILL) and reaped on destruction if still running.
class ChildProcess {
 public:
  /// `env`: variables to set (or override) on top of this process's environment.
  explicit ChildProcess(const std::vector<std::string>& args,
                        const std::map<std::string, std::string>& env = {}) {
    int out_pipe[2];
    int err_pipe[2];
    if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
    posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
    posix_spawn_file_actions_addclose(&actions, err_pipe[0]);
    std::vector<std::string> environment;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry = *e;
      if (env.count(entry.substr(0, entry.find('='))) == 0) environment.push_back(entry);
    }
    for (const auto& [key, value] : env) environment.push_back(key + "=" + value);
    std::vector<char*> argv;
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (const std::string& entry : environment) envp.push_back(const_cast<char*>(entry.c_str()));
    envp.push_back(nullptr);
    const int spawned = posix_spawn(&pid_, args[0].c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    close(out_pipe[1]);
    close(err_pipe[1]);
    out_fd_ = out_pipe[0];
    err_fd_ = err_pipe[0];
    if (spawned != 0) throw std::runtime_error("posix_spawn " + args[0] + ": " + std::strerror(spawned));
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(out_fd_);
    close(err_fd_);
  }

  void Signal(int signal) const { kill(pid_, signal); }

  /// Waits for the exit (collecting output); kills the child after `timeout`.
  ChildResult Wait(std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (true) {
      Drain();
      const pid_t done = waitpid(pid_, &status, WNOHANG);
      if (done == pid_) break;
      if (std::chrono::steady_clock::now() >= deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        pid_ = 0;
        Drain();
        result_.exit_code = -1;
        return result_;
      }
    }
    pid_ = 0;
    Drain();
    result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result_;
  }

  /// Output so far (collects what is pending).
  const ChildResult& Peek() {
    Drain();
    return result_;
  }

 private:
  void Drain() {
    pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
    while (poll(fds, 2, 10) > 0) {
      bool read_any = false;
      for (int i = 0; i < 2; ++i) {
        if ((fds[i].revents & (POLLIN | POLLHUP)) == 0) continue;
        char buffer[4096];
        const ssize_t n = read(fds[i].fd, buffer, sizeof(buffer));
        if (n > 0) {
          (i == 0 ? result_.out : result_.err).append(buffer, static_cast<std::size_t>(n));
          read_any = true;
        }
      }
      if (!read_any) break;
    }
  }

  pid_t pid_ = 0;
  int out_fd_ = -1;
  int err_fd_ = -1;
  ChildResult result_;
};

/// Runs `args` to the end (at most `timeout`).
inline ChildResult RunProgram(const std::vector<std::string>& args,
                              std::chrono::nanoseconds timeout = std::chrono::seconds(20),
                              const std::map<std::string, std::string>& env = {}) {
  ChildProcess child(args, env);
  return child.Wait(timeout);
}

}  // namespace surefoot::testing
