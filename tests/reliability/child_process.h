// Runs the motive executable in a child process (fork/exec), optionally
// killing it with SIGKILL after a delay: the harness of the crash and
// concurrency tests.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace motive::testing {

struct ChildResult {
  bool killed = false;  ///< the child was still running when SIGKILL was sent
  int exit_code = -1;   ///< when it exited by itself
  double seconds = 0.0;
  std::string err;  ///< its standard error
};

/// A started child; Wait() or Kill() ends it.
class Child {
 public:
  /// Starts MOTIVE_EXE with `args`; stdout goes to /dev/null, stderr to
  /// `err_file`, standard input comes from `in_file` (else /dev/null).
  Child(const std::vector<std::string>& args, std::string err_file, const std::string& in_file = "")
      : err_file_(std::move(err_file)) {
    start_ = std::chrono::steady_clock::now();
    pid_ = ::fork();
    if (pid_ == 0) {
      const int null_fd = ::open("/dev/null", O_WRONLY);
      const int err_fd = ::open(err_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in_fd = ::open(in_file.empty() ? "/dev/null" : in_file.c_str(), O_RDONLY);
      ::dup2(in_fd, 0);
      ::dup2(null_fd, 1);
      ::dup2(err_fd, 2);
      std::vector<char*> argv;
      std::string exe = MOTIVE_EXE;
      argv.push_back(exe.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0 && !reaped_) Kill();
  }

  /// Sends SIGKILL (unless the child already exited; a zombie keeps its pid
  /// until reaped, so this never hits another process) and reaps it.
  ChildResult Kill() {
    int status = 0;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) return Finish(status, false);
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status, 0);
    const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    return Finish(status, killed);
  }

  ChildResult Wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    return Finish(status, false);
  }

  /// Whether it is still running, without reaping it.
  bool Running() {
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == 0;
  }

 private:
  ChildResult Finish(int status, bool killed) {
    reaped_ = true;
    ChildResult result;
    result.killed = killed;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::ifstream in(err_file_);
    std::ostringstream text;
    text << in.rdbuf();
    result.err = text.str();
    return result;
  }

  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string err_file_;
  std::chrono::steady_clock::time_point start_;
};

inline void SleepSeconds(double seconds) {
  if (seconds <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(seconds);
  ts.tv_nsec = static_cast<long>((seconds - static_cast<double>(ts.tv_sec)) * 1e9);
  ::nanosleep(&ts, nullptr);
}

/// Runs the child to its end.
inline ChildResult RunChild(const std::vector<std::string>& args, const std::string& err_file,
                            const std::string& in_file = "") {
  Child child(args, err_file, in_file);
  return child.Wait();
}

/// Runs the child and kills it after `seconds` (if it is still running).
inline ChildResult RunChildKilledAfter(const std::vector<std::string>& args, const std::string& err_file,
                                       double seconds) {
  Child child(args, err_file);
  SleepSeconds(seconds);
  return child.Kill();
}

}  // namespace motive::testing
