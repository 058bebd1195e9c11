// The motive command table: one list of commands, each declaring its options
// on a CLI11 subcommand and doing one job, shared by the command line and
// the interactive shell.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace motive {

/// A user error that is not about the command's syntax (exit code 1).
struct CommandError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Where a command writes and what it may assume about its caller.
struct CommandEnv {
  std::ostream* out = nullptr;  ///< results
  std::ostream* err = nullptr;  ///< messages, warnings
  bool progress = false;        ///< draw progress bars on stderr
  std::string default_db = "motive.db";
  /// The shell's current context, filled in where a command leaves it out.
  std::string current_demo;
  int current_segment = -1;
  int current_frame = -1;
  /// The segments the last `find` listed (demo, segment id), for the shell's `next`.
  std::vector<std::pair<std::string, int64_t>> found_segments;
  size_t found_next = 0;
};

/// One entry of the table. `setup` declares the subcommand's options on
/// `sub` and returns the function that runs it once parsed.
struct CommandSpec {
  std::string name;
  std::string summary;
  std::function<std::function<int()>(CLI::App& sub, CommandEnv& env)> setup;
};

/// Every command, in the order `motive --help` lists them.
const std::vector<CommandSpec>& CommandTable();

/// Runs one command line (without the program name): 0 success, 1 failure,
/// 2 usage error. Never exits the process.
int RunCommand(const std::vector<std::string>& args, CommandEnv& env);

/// main(): the command line on std::cout and std::cerr.
int RunCommandLine(int argc, char** argv);

// Registration of each group of commands (app/cmd_*.cc).
void AddDatasetCommands(std::vector<CommandSpec>& table);
void AddSamplesCommands(std::vector<CommandSpec>& table);
void AddReasonCommands(std::vector<CommandSpec>& table);
void AddExportCommands(std::vector<CommandSpec>& table);
void AddOverlayCommands(std::vector<CommandSpec>& table);  // app/cmd_overlay.cc: render
void AddEvalCommands(std::vector<CommandSpec>& table);
void AddPlanCommands(std::vector<CommandSpec>& table);
void AddEditCommands(std::vector<CommandSpec>& table);   // app/cmd_edit.cc
void AddShellCommands(std::vector<CommandSpec>& table);  // app/shell.cc

/// Declares the edit verbs (set, nudge, split, merge, delete, add) as
/// subcommands of `segment`; `db` is the project file `segment --db` names.
/// The returned function is set when a verb was parsed (app/cmd_edit.cc).
std::shared_ptr<std::function<int()>> AddSegmentEditSubcommands(CLI::App& segment, std::shared_ptr<std::string> db,
                                                                 CommandEnv& env);

/// Adds the --db option every command has.
void AddDbOption(CLI::App& sub, std::string& db, const CommandEnv& env);

}  // namespace motive
