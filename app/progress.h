// A progress bar on standard error when it is a terminal; silent on a pipe.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace motive {

class ProgressBar {
 public:
  /// `enabled` false makes every call a no-op (pipes, --json, the shell's scripts).
  ProgressBar(std::string label, int64_t total, bool enabled);
  ~ProgressBar();
  /// Thread-safe.
  void Advance(int64_t steps = 1);
  void Finish();

  /// Whether standard error is a terminal.
  static bool StderrIsTerminal();

 private:
  void Draw(bool force);
  std::string label_;
  int64_t total_;
  int64_t done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace motive
