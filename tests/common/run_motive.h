// How the tests run motive commands, in one place. Two ways:
//
//   RunInProcess(args)            the command table (app/cli.h RunCommand) in
//                                 this process, standard output and error
//                                 caught in string streams. Fast; what most
//                                 tests use. No standard input, no
//                                 environment of its own, no exit(): the code
//                                 is RunCommand's return value (0 success,
//                                 1 failure, 2 usage error).
//   RunExecutable(args, dir)      the built binary (MOTIVE_EXE, defined for
//   RunExecutable(args, in, dir)  every test target by motive_add_test) in a
//                                 child shell, as a user runs it: for what
//                                 only a real process shows (the shell reading
//                                 a script on standard input, modules loaded
//                                 beside the binary, environment variables the
//                                 child inherits, a cache built once for all
//                                 of ctest's test processes).
//
// Both return a CommandResult {code, out, err}. The child's exit status is
// decoded as WEXITSTATUS when it exited, else -1 (killed by a signal). Tests
// that kill a child on purpose use reliability/child_process.h instead.
//
// Also here: ShellQuote (one word for /bin/sh), Cat (two argument lists as
// one, e.g. a command followed by the tests' fast planner settings) and
// CachedCommands (command lines run once per motive binary into a folder of
// the build tree that every test process shares, e.g. a generated, imported
// and reasoned sample project).
#pragma once

#include "app/cli.h"
#include "common/mini_bundle.h"  // ReadFile, WriteFile

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace motive::testing {

/// What a command did: its exit code and everything it wrote.
struct CommandResult {
  int code = 0;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// One command line (without the program name) through the command table,
/// in this process.
inline CommandResult RunInProcess(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CommandEnv env;
  env.out = &out;
  env.err = &err;
  const int code = RunCommand(args, env);
  return {code, out.str(), err.str()};
}

/// `args --db DB` through the command table, in this process: a command on
/// the project file `db`.
inline CommandResult RunInProcessOnDb(std::vector<std::string> args, const std::string& db) {
  args.push_back("--db");
  args.push_back(db);
  return RunInProcess(args);
}

/// `word` as one single-quoted word for /bin/sh.
inline std::string ShellQuote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

namespace detail {

/// Runs MOTIVE_EXE with `args` through std::system, standard input from
/// `stdin_path`, standard output and error into dir/stdout.txt and
/// dir/stderr.txt (overwritten each call).
inline CommandResult RunExecutableFrom(const std::vector<std::string>& args, const std::string& stdin_path,
                                       const std::filesystem::path& dir, const std::string& shell_prefix = "") {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::string command = shell_prefix + ShellQuote(MOTIVE_EXE);
  for (const auto& a : args) command += " " + ShellQuote(a);
  command += " < " + stdin_path + " > " + ShellQuote(out.string()) + " 2> " + ShellQuote(err.string());
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(out), ReadFile(err)};
}

}  // namespace detail

/// The built motive binary with `args`, standard input from /dev/null. It
/// leaves only dir/stdout.txt and dir/stderr.txt behind, so a test may check
/// that a command wrote nothing else in `dir`.
inline CommandResult RunExecutable(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  return detail::RunExecutableFrom(args, "/dev/null", dir);
}

/// The built motive binary with `args`, standard input the text `input`
/// (through dir/stdin.txt, which it writes besides stdout.txt and
/// stderr.txt).
inline CommandResult RunExecutable(const std::vector<std::string>& args, const std::string& input,
                                   const std::filesystem::path& dir) {
  const auto in = dir / "stdin.txt";
  WriteFile(in, input);
  return detail::RunExecutableFrom(args, ShellQuote(in.string()), dir);
}

/// The built motive binary with `args` after the /bin/sh words
/// `shell_prefix` (e.g. "ulimit -f 64; trap '' XFSZ; exec " for a file-size
/// limit, or a command that runs it as another user), standard input from
/// /dev/null. Output and error go to dir/stdout.txt and dir/stderr.txt, so
/// `dir` must be writable by whoever runs it.
inline CommandResult RunExecutableWithPrefix(const std::string& shell_prefix, const std::vector<std::string>& args,
                                             const std::filesystem::path& dir) {
  return detail::RunExecutableFrom(args, "/dev/null", dir, shell_prefix);
}

/// `a` followed by `b`.
inline std::vector<std::string> Cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// Runs the command lines `steps(folder)` with the built binary once per
/// motive binary, in folder = MOTIVE_BINARY_DIR/test-cache/NAME_STAMP (STAMP:
/// the binary's modification time, so a rebuild starts afresh), and returns
/// the folder. ctest runs each test in its own process, several at once: the
/// file lock test-cache/NAME.lock makes the first one run the steps while the
/// others wait, and a file `done` marks the folder complete (one that a
/// failed attempt left is emptied and the steps run again). Throws
/// std::runtime_error "preparing WHAT failed (COMMAND): its stderr" when a
/// step exits with another code than 0.
inline std::filesystem::path CachedCommands(
    const std::string& name, const std::string& what,
    const std::function<std::vector<std::vector<std::string>>(const std::filesystem::path& folder)>& steps) {
  namespace fs = std::filesystem;
  const auto stamp = fs::last_write_time(MOTIVE_EXE).time_since_epoch().count();
  const fs::path cache = fs::path(MOTIVE_BINARY_DIR) / "test-cache" / (name + "_" + std::to_string(stamp));
  fs::create_directories(cache.parent_path());
  const std::string lock_path = (cache.parent_path() / (name + ".lock")).string();
  struct Lock {
    int fd;
    ~Lock() {
      ::flock(fd, LOCK_UN);
      ::close(fd);
    }
  };
  const int fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + lock_path);
  const Lock lock{fd};
  ::flock(lock.fd, LOCK_EX);
  if (!fs::exists(cache / "done")) {
    fs::remove_all(cache);
    fs::create_directories(cache);
    for (const auto& step : steps(cache)) {
      const CommandResult r = RunExecutable(step, cache);
      if (r.code != 0) throw std::runtime_error("preparing " + what + " failed (" + step.at(0) + "): " + r.err);
    }
    WriteFile(cache / "done", "ok\n");
  }
  return cache;
}

}  // namespace motive::testing
