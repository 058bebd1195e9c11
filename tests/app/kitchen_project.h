// A small reasoned project for the annotation tests: three demos (three
// tasks; in the second the cracker box is moved out of the way) of the
// generated kitchen sample, imported and reasoned with a short planner
// budget. Built once per motive binary (cached in the build tree under a
// file lock, since ctest runs each test in its own process) and copied into
// each test's folder.
#pragma once

#include "app/cli.h"
#include "common/mini_bundle.h"
#include "store/database.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace motive::testing {

/// The parameters every test reasons with (fast, and the same configuration
/// so that re-running `reason` reuses the run).
inline const std::vector<std::string>& FastReasonArgs() {
  static const std::vector<std::string> args = {"--set", "planner_iterations=300", "--jobs", "2"};
  return args;
}

struct CommandResult {
  int code = 0;
  std::string out;
  std::string err;
};

/// One command line through the command table, in this process.
inline CommandResult RunInProcess(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CommandEnv env;
  env.out = &out;
  env.err = &err;
  const int code = RunCommand(args, env);
  return {code, out.str(), err.str()};
}

inline std::string ShellQuote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

/// The built motive binary with `args`, standard input from `input`.
inline CommandResult RunExecutable(const std::vector<std::string>& args, const std::string& input,
                                   const std::filesystem::path& dir) {
  const auto in = dir / "stdin.txt", out = dir / "stdout.txt", err = dir / "stderr.txt";
  WriteFile(in, input);
  std::string command = ShellQuote(MOTIVE_EXE);
  for (const auto& a : args) command += " " + ShellQuote(a);
  command += " < " + ShellQuote(in.string()) + " > " + ShellQuote(out.string()) + " 2> " + ShellQuote(err.string());
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(out), ReadFile(err)};
}

/// A path to a fresh copy (in `dir`) of the reasoned two-demo kitchen project.
inline std::string KitchenProjectCopy(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const auto stamp = fs::last_write_time(MOTIVE_EXE).time_since_epoch().count();
  const fs::path cache = fs::path(MOTIVE_BINARY_DIR) / "test-cache" / ("kitchen3_" + std::to_string(stamp));
  const fs::path cached_db = cache / "kitchen.db";
  fs::create_directories(cache.parent_path());
  const std::string lock_path = (cache.parent_path() / "kitchen3.lock").string();
  const int lock = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  if (lock < 0) throw std::runtime_error("cannot open " + lock_path);
  ::flock(lock, LOCK_EX);
  if (!fs::exists(cache / "done")) {
    fs::remove_all(cache);
    fs::create_directories(cache);
    const std::string data = (cache / "kitchen").string();
    const std::vector<std::vector<std::string>> steps = {
        {"samples", "kitchen", "--out", data, "--no-video", "--demos-per-task", "1", "--max-demos", "3"},
        {"import", data, "--db", cached_db.string()}};
    for (const auto& step : steps) {
      const CommandResult r = RunExecutable(step, "", cache);
      if (r.code != 0) {
        ::flock(lock, LOCK_UN);
        ::close(lock);
        throw std::runtime_error("preparing the kitchen project failed: " + r.err);
      }
    }
    std::vector<std::string> reason = {"reason", "--all", "--db", cached_db.string()};
    reason.insert(reason.end(), FastReasonArgs().begin(), FastReasonArgs().end());
    const CommandResult r = RunExecutable(reason, "", cache);
    if (r.code != 0) {
      ::flock(lock, LOCK_UN);
      ::close(lock);
      throw std::runtime_error("reasoning about the kitchen project failed: " + r.err);
    }
    WriteFile(cache / "done", "ok\n");
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  const fs::path copy = dir / "kitchen.db";
  fs::copy_file(cached_db, copy, fs::copy_options::overwrite_existing);
  return copy.string();
}

/// `reason --all` with the tests' configuration.
inline std::vector<std::string> ReasonArgs(const std::string& db) {
  std::vector<std::string> args = {"reason", "--all", "--db", db};
  args.insert(args.end(), FastReasonArgs().begin(), FastReasonArgs().end());
  return args;
}

}  // namespace motive::testing
