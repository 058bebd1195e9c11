// The motive command table: one list of commands, each declaring its options
// on a CLI11 subcommand, the kinds of its positional arguments and which of
// them the shell's context fills in, and doing one job; shared by the
// command line and the interactive shell, whose own verbs (open, seg, set,
// next, ...) are entries of the same table.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace motive {

struct DemoRecord;
struct RunRecord;
struct StoredGoal;
struct StoreError;

/// A user error that is not about the command's syntax (exit code 1).
struct CommandError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A write to the project file that failed (a full disk, an I/O error) as
/// the one line a user acts on: "disk full while DOING (No space left on
/// device): CONSEQUENCE", e.g. DOING "importing demo 000023 into k.db" and
/// CONSEQUENCE "nothing was imported". Any other StoreError is rethrown
/// as it is.
[[noreturn]] void ThrowWriteFailure(const StoreError& error, const std::string& doing, const std::string& consequence);

/// Where a command writes and what it may assume about its caller.
struct CommandEnv {
  std::ostream* out = nullptr;  ///< results
  std::ostream* err = nullptr;  ///< messages, warnings
  bool progress = false;        ///< draw progress bars on stderr
  std::string default_db = "motive.db";
  /// The shell's current context. The table's dispatcher (RunCommand) fills
  /// it in where a command declares a positional `from_context` and leaves
  /// it out.
  std::string current_demo;
  int current_segment = -1;
  int current_frame = -1;
  /// The segments the last `find` listed (demo, segment id), for the shell's `next`.
  std::vector<std::pair<std::string, int64_t>> found_segments;
  size_t found_next = 0;
  /// The shell's session parameters (name → value text), passed to `reason`
  /// and `segment` as --set.
  std::map<std::string, std::string> session_params;
  /// The segment an edit leaves in focus (demo, index; -1 when none); the
  /// dispatcher makes it the current segment when its demo is the current one.
  std::optional<std::pair<std::string, int>> edit_focus;
  /// Set by the shell's `quit`.
  bool quit = false;
};

/// What a positional argument names; completion offers the candidates of its kind.
enum class ArgKind {
  kText,       ///< anything (no candidates)
  kDemo,       ///< a demo id of the project
  kSegment,    ///< a segment index of the demo named before it, else of the current demo
  kFrame,      ///< a frame number (no candidates)
  kPath,       ///< a file or folder (completed as a file name)
  kJudgement,  ///< intended, unintended or unsure
  kParam,      ///< a reasoning or segmentation parameter name
  kFindTerm,   ///< a `find` term KEY OP VALUE
  kCommand,    ///< a command of the table
  kWord,       ///< one of ArgSpec::words
};

/// One positional argument of a command.
struct ArgSpec {
  std::string name;               ///< as usage messages write it: DEMO, SEG
  ArgKind kind = ArgKind::kText;
  /// Left out, it is the shell's current demo (kDemo) or segment (kSegment).
  /// Only leading arguments come from the context.
  bool from_context = false;
  std::vector<std::string> words = {};  ///< the choices of a kWord argument
  bool repeated = false;           ///< takes any number of words (the last argument only)
};

/// One entry of the table: a command of `motive` (with `setup`) or a verb of
/// the shell alone (with `shell_run`).
struct CommandSpec {
  std::string name;
  std::string summary;
  /// Declares the subcommand's options on `sub` and returns the function
  /// that runs it once parsed.
  std::function<std::function<int()>(CLI::App& sub, CommandEnv& env)> setup;
  /// The positional arguments, in order.
  std::vector<ArgSpec> args = {};
  /// The positional arguments of the subcommands (verb → arguments).
  std::map<std::string, std::vector<ArgSpec>> verb_args = {};
  /// A verb of the shell, not of the command line: `shell_run` runs it on
  /// the words of its line (the verb first).
  bool shell_only = false;
  std::function<int(const std::vector<std::string>& words, CommandEnv& env)> shell_run = {};
  std::vector<std::string> aliases = {};  ///< other names of a shell verb
  std::string usage = {};            ///< its synopsis in the shell's help (empty: not listed)
};

/// Every command, in the order `motive --help` lists them, then the shell's verbs.
const std::vector<CommandSpec>& CommandTable();

/// The entry named `name` (or one of its aliases); null when none is.
const CommandSpec* FindCommand(const std::string& name);

/// The options and subcommands of a command of the table, as its setup declares them.
struct CommandShape {
  std::vector<std::string> options;
  std::set<std::string> value_options;  ///< options that take a value
  std::map<std::string, CommandShape> subcommands;
};

/// The shape of the command `name`; null for a shell verb or an unknown name.
const CommandShape* ShapeOfCommand(const std::string& name);

/// A command line read by the table's declarations, without parsing it.
struct CommandWords {
  const CommandSpec* spec = nullptr;    ///< null: no such command
  const CommandShape* shape = nullptr;  ///< of the command, or of its verb
  std::string verb;                     ///< the subcommand named, if any
  const std::vector<ArgSpec>* args = nullptr;  ///< the positionals declared (of the verb, if any)
  size_t args_at = 1;                   ///< the index just after the command (and its verb)
  std::vector<std::string> positionals;  ///< the words that are neither options nor their values
  std::string pending_option;           ///< the last word is this option, waiting for its value
};

/// Reads `words` (the command first) against the table.
CommandWords ReadCommandWords(const std::vector<std::string>& words);

/// The command line with the positionals it leaves out filled in from the
/// shell's context, where the command declares them `from_context`. Throws
/// CommandError when the context does not have them either.
std::vector<std::string> WithContextDefaults(const std::vector<std::string>& words, const CommandEnv& env);

/// Runs one command line (without the program name): 0 success, 1 failure,
/// 2 usage error. Never exits the process.
int RunCommand(const std::vector<std::string>& args, CommandEnv& env);

/// Reads one command line as RunCommand does and runs nothing: its options
/// parsed, then what it leaves out filled in from the shell's context. 0 when
/// RunCommand would run it (or would print help or the version instead), 2 on
/// a usage error (a verb of the shell alone is one: it is not a command line),
/// 1 when the shell's context cannot fill what it leaves out; the messages go
/// to env.err as RunCommand writes them. Never throws for what the line holds.
int CheckCommandLine(const std::vector<std::string>& args, CommandEnv& env);

/// main(): the command line on std::cout and std::cerr.
int RunCommandLine(int argc, char** argv);

// Registration of each group of commands (app/cmd_*.cc).
void AddDatasetCommands(std::vector<CommandSpec>& table);
void AddSamplesCommands(std::vector<CommandSpec>& table);
void AddReasonCommands(std::vector<CommandSpec>& table);
void AddAtomsCommands(std::vector<CommandSpec>& table);  // app/cmd_atoms.cc: atoms
void AddExportCommands(std::vector<CommandSpec>& table);
void AddOverlayCommands(std::vector<CommandSpec>& table);  // app/cmd_overlay.cc: render
void AddEvalCommands(std::vector<CommandSpec>& table);
void AddPlanCommands(std::vector<CommandSpec>& table);
void AddEditCommands(std::vector<CommandSpec>& table);   // app/cmd_edit.cc
void AddShellCommands(std::vector<CommandSpec>& table);  // app/shell.cc: `shell` and the shell's verbs

/// Declares the edit verbs (set, nudge, split, merge, delete, add) as
/// subcommands of `segment`; `db` is the project file `segment --db` names.
/// The returned function is set when a verb was parsed (app/cmd_edit.cc).
std::shared_ptr<std::function<int()>> AddSegmentEditSubcommands(CLI::App& segment, std::shared_ptr<std::string> db,
                                                                 CommandEnv& env);

/// Adds the --db option every command has (an empty name is a usage error:
/// SQLite would open a temporary database and lose everything written to it).
void AddDbOption(CLI::App& sub, std::string& db, const CommandEnv& env);

/// The check of a frame number or a segment index: a whole number ≥ 0
/// ("--frame: must be 0 or more, not -1").
CLI::Validator NonNegativeInteger();

/// Refuses (a CommandError starting with `command`) an output path that is
/// the project file `db` itself or one of its SQLite journals (-wal, -shm):
/// not even --force may make an export overwrite the project it reads.
void RefuseProjectFileAsOutput(const std::string& output, const std::string& db, const std::string& command);

/// A command with its options in an `Options` struct, declared by `declare`
/// (which is given the environment too), run by `run`.
template <typename Options>
CommandSpec OptionsCommand(std::string name, std::string summary, std::vector<ArgSpec> args,
                           std::function<void(CLI::App&, Options&, const CommandEnv&)> declare,
                           std::function<int(const Options&, CommandEnv&)> run) {
  CommandSpec spec;
  spec.name = std::move(name);
  spec.summary = std::move(summary);
  spec.args = std::move(args);
  spec.setup = [declare = std::move(declare), run = std::move(run)](CLI::App& sub,
                                                                     CommandEnv& env) -> std::function<int()> {
    auto options = std::make_shared<Options>();
    declare(sub, *options, env);
    return [options, run, &env] { return run(*options, env); };
  };
  return spec;
}

/// The common command: its options in an `Options` struct with a `db`
/// member (declared first, as --db), the rest declared by `declare`, run by
/// `run`.
template <typename Options>
CommandSpec DbCommand(std::string name, std::string summary, std::vector<ArgSpec> args,
                      std::function<void(CLI::App&, Options&)> declare,
                      std::function<int(const Options&, CommandEnv&)> run) {
  return OptionsCommand<Options>(
      std::move(name), std::move(summary), std::move(args),
      [declare = std::move(declare)](CLI::App& sub, Options& options, const CommandEnv& env) {
        AddDbOption(sub, options.db, env);
        declare(sub, options);
      },
      std::move(run));
}

/// Prints `value` on the command's output as indented JSON (two spaces), with a newline.
void PrintJson(const CommandEnv& env, const nlohmann::json& value);

/// The goal that run `run_id` (0: the newest complete run with a goal for the
/// demo) recognized for the demo `demo` of the project `db_path` (empty: the
/// shell's current demo), with the demo and the run: what `goal` and `export
/// pddl` start from (app/cmd_reason.cc). Throws CommandError, starting with
/// `command`, where there is no such demo, run or goal, saying how to make
/// the goal; the error for no demo at all shows `usage`.
std::tuple<DemoRecord, RunRecord, StoredGoal> ReadDemoGoal(const std::string& db_path, const std::string& demo,
                                                           int64_t run_id, const CommandEnv& env,
                                                           const std::string& command, const std::string& usage);

}  // namespace motive
