#pragma once
// A program run by a test as a child process (surefootd, surefootctl, surefoot-sim emulate). Its
// stdout and stderr go to files, never to pipes, so a chatty child never blocks on output nobody
// reads: by default two private temporary files (removed with the ChildProcess), or one named log
// file that is kept (stdout and stderr interleaved, for reading after a failed run). Signal() sends
// a signal (SIGTERM asks the daemon to stop); the destructor kills (SIGKILL) and reaps a child
// still left. An identity (non-copyable).

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace surefoot::testing {

/// How a child ended and what it printed.
struct ChildResult {
  int exit_code = -1;  // -1: killed after the timeout, or ended by a signal
  std::string out;
  std::string err;
};

class ChildProcess {
 public:
  /// Starts args[0] with `args` (args[0] a path). `env`: variables to set (or override) on top of
  /// this process's environment. `log_path` empty: stdout and stderr to temporary files of their
  /// own; otherwise both to that file (kept), and Peek().out holds it all. Throws
  /// std::runtime_error when a file cannot be made or the program cannot be started.
  explicit ChildProcess(const std::vector<std::string>& args,
                        const std::map<std::string, std::string>& env = {},
                        std::string log_path = {}) {
    if (args.empty()) throw std::runtime_error("ChildProcess: no program");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (log_path.empty()) {
      out_path_ = MakeTemporary();
      err_path_ = MakeTemporary();
      owns_files_ = true;
      posix_spawn_file_actions_addopen(&actions, 1, out_path_.c_str(), O_WRONLY | O_TRUNC, 0600);
      posix_spawn_file_actions_addopen(&actions, 2, err_path_.c_str(), O_WRONLY | O_TRUNC, 0600);
    } else {
      out_path_ = std::move(log_path);
      posix_spawn_file_actions_addopen(&actions, 1, out_path_.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    }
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
    const int spawned =
        posix_spawn(&pid_, args[0].c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) {
      pid_ = 0;
      RemoveFiles();
      throw std::runtime_error("posix_spawn " + args[0] + ": " + std::strerror(spawned));
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0 && !status_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    RemoveFiles();
  }

  pid_t pid() const { return pid_; }
  void Signal(int signal) const { kill(pid_, signal); }

  /// The exit code once it exited (-signal if a signal ended it), nullopt if it still runs after
  /// `timeout` (it is left running).
  std::optional<int> WaitFor(std::chrono::nanoseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!status_) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return status_;
  }
  bool running() { return !WaitFor(std::chrono::nanoseconds(0)).has_value(); }

  /// Waits for the exit, killing the child (SIGKILL) after `timeout`; with its output.
  ChildResult Wait(std::chrono::nanoseconds timeout) {
    std::optional<int> code = WaitFor(timeout);
    if (!code) {
      kill(pid_, SIGKILL);
      code = WaitFor(std::chrono::seconds(10));
    }
    ChildResult result = Peek();
    result.exit_code = code && *code >= 0 ? *code : -1;
    return result;
  }

  /// What it printed so far.
  ChildResult Peek() const {
    ChildResult result;
    result.out = Read(out_path_);
    if (!err_path_.empty()) result.err = Read(err_path_);
    return result;
  }
  /// All it printed so far: stdout, then stderr.
  std::string Log() const {
    const ChildResult printed = Peek();
    return printed.out + printed.err;
  }

 private:
  static std::string MakeTemporary() {
    const char* dir = std::getenv("TMPDIR");
    std::string path = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") +
                       "/surefoot-child-XXXXXX";
    const int fd = mkstemp(path.data());
    if (fd < 0) throw std::runtime_error("mkstemp " + path + ": " + std::strerror(errno));
    close(fd);
    return path;
  }
  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  void RemoveFiles() {
    if (!owns_files_) return;
    unlink(out_path_.c_str());
    unlink(err_path_.c_str());
  }

  std::string out_path_;
  std::string err_path_;
  bool owns_files_ = false;
  pid_t pid_ = 0;
  std::optional<int> status_;
};

/// Runs `args` to the end (killed after `timeout`).
inline ChildResult RunProgram(const std::vector<std::string>& args,
                              std::chrono::nanoseconds timeout = std::chrono::seconds(20),
                              const std::map<std::string, std::string>& env = {}) {
  ChildProcess child(args, env);
  return child.Wait(timeout);
}

}  // namespace surefoot::testing
