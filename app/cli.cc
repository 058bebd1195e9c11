#include "app/cli.h"

#include "app/progress.h"

#include "motive/version.h"
#include "store/store_error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace motive {
namespace {

CommandShape ShapeOf(CLI::App& app) {
  CommandShape shape;
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_positional()) continue;
    for (const auto& name : option->get_lnames()) {
      shape.options.push_back("--" + name);
      if (option->get_type_size() != 0) shape.value_options.insert("--" + name);
    }
    for (const auto& name : option->get_snames()) {
      shape.options.push_back("-" + name);
      if (option->get_type_size() != 0) shape.value_options.insert("-" + name);
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) {
    CommandShape child = ShapeOf(*sub);
    // Options the verb lets fall through to its parent are completed there too.
    if (sub->get_fallthrough()) {
      for (const auto& o : shape.options)
        if (std::find(child.options.begin(), child.options.end(), o) == child.options.end()) child.options.push_back(o);
      child.value_options.insert(shape.value_options.begin(), shape.value_options.end());
    }
    shape.subcommands[sub->get_name()] = std::move(child);
  }
  return shape;
}

bool IsOption(const std::string& word) { return !word.empty() && word[0] == '-'; }

/// CLI11 (2.1) reads an integer option as a C literal (strtoll or strtoull
/// with base 0): "--frame 010" was frame 8, "--frame 09" did not convert,
/// "0x10" was 16, and for an unsigned option "--seed -1" wrapped to 2^64 − 1
/// and a number beyond 64 bits saturated, both silently. motive's integers
/// are decimal: this transform checks the word and drops leading zeros
/// before CLI11 converts it.
std::string DecimalInteger(std::string& text, bool is_unsigned) {
  const bool negative = !text.empty() && text[0] == '-';
  const size_t begin = !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (begin == text.size() || text.find_first_not_of("0123456789", begin) != std::string::npos)
    return "\"" + text + "\" is not a whole number";
  const size_t first = text.find_first_not_of('0', begin);
  const std::string digits = first == std::string::npos ? "0" : text.substr(first);
  if (is_unsigned && negative && digits != "0") return "must be 0 or more, not " + text;
  const std::string normal = (negative && digits != "0" ? "-" : "") + digits;
  errno = 0;
  if (is_unsigned)
    (void)std::strtoull(normal.c_str(), nullptr, 10);
  else
    (void)std::strtoll(normal.c_str(), nullptr, 10);
  if (errno == ERANGE) return text + " is too large";
  text = normal;
  return "";
}

/// Puts DecimalInteger in front of every integer option of `app` and its subcommands.
void MakeIntegersDecimal(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    const bool is_unsigned = type.rfind("UINT", 0) == 0;
    if (!is_unsigned && type.rfind("INT", 0) != 0) continue;
    option->transform(
        CLI::Validator([is_unsigned](std::string& text) { return DecimalInteger(text, is_unsigned); }, "", "decimal"));
  }
  for (CLI::App* sub : app.get_subcommands({})) MakeIntegersDecimal(*sub);
}

/// Parses `args` into `run`: -1 when parsed (run may still be empty), else
/// the exit code after printing help, the version or the usage error. `run`
/// reads the options of `holder`, which must outlive the call of `run`.
int Parse(const std::vector<std::string>& args, CommandEnv& env, std::unique_ptr<CLI::App>& holder,
          std::function<int()>& run) {
  holder = std::make_unique<CLI::App>(
      "motive: finds the motive behind each motion in video demonstrations of manipulation tasks", "motive");
  CLI::App& app = *holder;
  app.set_version_flag("--version", MOTIVE_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  for (const auto& spec : CommandTable()) {
    if (spec.shell_only) continue;
    CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
    auto runner = std::make_shared<std::function<int()>>(spec.setup(*sub, env));
    sub->callback([&run, runner] { run = *runner; });
  }
  MakeIntegersDecimal(app);
  std::ostream& out = *env.out;
  std::ostream& err = *env.err;
  // A first word that names no command: say so (CLI11 says "A subcommand is required").
  const bool asks_for_help = std::any_of(args.begin(), args.end(), [](const std::string& word) {
    return word == "--help" || word == "-h" || word == "--version";
  });
  if (!args.empty() && !IsOption(args[0]) && !asks_for_help) {
    const CommandSpec* spec = FindCommand(args[0]);
    if (spec == nullptr || spec->shell_only) {
      err << "motive: " << (spec == nullptr ? "unknown command \"" + args[0] + "\""
                                            : "\"" + args[0] + "\" works only inside the shell (motive shell)")
          << "\n";
      err << "Run 'motive --help' or 'motive COMMAND --help' for usage.\n";
      return 2;
    }
  }
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    out << MOTIVE_VERSION << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    // --help on a subcommand arrives here as CallForHelp from the subcommand.
    if (e.get_exit_code() == 0) {
      std::ostringstream help;
      app.exit(e, help, help);
      out << help.str();
      return 0;
    }
    err << "motive: " << e.what() << "\n";
    err << "Run 'motive --help' or 'motive COMMAND --help' for usage.\n";
    return 2;
  }
  return -1;
}

}  // namespace

const std::vector<CommandSpec>& CommandTable() {
  static const std::vector<CommandSpec> table = [] {
    std::vector<CommandSpec> t;
    AddSamplesCommands(t);
    AddDatasetCommands(t);
    AddReasonCommands(t);
    AddAtomsCommands(t);
    AddExportCommands(t);
    AddOverlayCommands(t);
    AddEvalCommands(t);
    AddPlanCommands(t);
    AddEditCommands(t);
    AddShellCommands(t);
    return t;
  }();
  return table;
}

const CommandSpec* FindCommand(const std::string& name) {
  for (const auto& spec : CommandTable())
    if (spec.name == name || std::find(spec.aliases.begin(), spec.aliases.end(), name) != spec.aliases.end())
      return &spec;
  return nullptr;
}

const CommandShape* ShapeOfCommand(const std::string& name) {
  static const std::map<std::string, CommandShape> shapes = [] {
    std::map<std::string, CommandShape> result;
    CommandEnv env;  // the runners are never called
    CLI::App app;
    for (const auto& spec : CommandTable()) {
      if (spec.shell_only) continue;
      CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
      spec.setup(*sub, env);
      result[spec.name] = ShapeOf(*sub);
    }
    return result;
  }();
  const auto it = shapes.find(name);
  return it == shapes.end() ? nullptr : &it->second;
}

CommandWords ReadCommandWords(const std::vector<std::string>& words) {
  CommandWords line;
  if (words.empty()) return line;
  line.spec = FindCommand(words[0]);
  if (!line.spec) return line;
  line.shape = ShapeOfCommand(line.spec->name);
  line.args = &line.spec->args;
  std::string pending;
  for (size_t i = 1; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (!pending.empty()) {
      pending.clear();
      continue;
    }
    if (IsOption(w)) {
      if (line.shape && line.shape->value_options.count(w) && w.find('=') == std::string::npos) pending = w;
      continue;
    }
    // The first positional that names a subcommand is the verb (options of
    // the command may come before it).
    if (line.verb.empty() && line.positionals.empty() && line.shape && line.shape->subcommands.count(w)) {
      line.verb = w;
      line.shape = &line.shape->subcommands.at(w);
      const auto args = line.spec->verb_args.find(w);
      static const std::vector<ArgSpec> kNone;
      line.args = args == line.spec->verb_args.end() ? &kNone : &args->second;
      line.args_at = i + 1;
      continue;
    }
    line.positionals.push_back(w);
  }
  line.pending_option = pending;
  return line;
}

std::vector<std::string> WithContextDefaults(const std::vector<std::string>& words, const CommandEnv& env) {
  const CommandWords line = ReadCommandWords(words);
  if (!line.args) return words;
  const std::vector<ArgSpec>& args = *line.args;
  size_t leading = 0;
  while (leading < args.size() && args[leading].from_context) ++leading;
  const size_t given = line.positionals.size();
  // Complete, or short of more than the context has: the command says what is missing.
  if (leading == 0 || given >= args.size() || args.size() - given > leading) return words;
  std::string command = line.spec->name + (line.verb.empty() ? "" : " " + line.verb);
  std::string usage = command;
  bool wants_segment = false;
  for (size_t i = 0; i < leading; ++i) {
    usage += " " + args[i].name;
    wants_segment = wants_segment || args[i].kind == ArgKind::kSegment;
  }
  std::vector<std::string> filled;
  for (size_t i = 0; i < args.size() - given; ++i) {
    if (args[i].kind == ArgKind::kDemo) {
      if (env.current_demo.empty())
        throw CommandError(command + (wants_segment ? ": name the demo and segment (" + usage +
                                                          "), or choose them with `open` and `seg` in the shell"
                                                    : ": name the demo (" + usage + "), or `open` one in the shell"));
      filled.push_back(env.current_demo);
    } else if (args[i].kind == ArgKind::kSegment) {
      if (env.current_segment < 0)
        throw CommandError(command + ": name the segment (" + usage + "), or choose one with `seg N` in the shell");
      filled.push_back(std::to_string(env.current_segment));
    }
  }
  std::vector<std::string> result(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(line.args_at));
  result.insert(result.end(), filled.begin(), filled.end());
  result.insert(result.end(), words.begin() + static_cast<std::ptrdiff_t>(line.args_at), words.end());
  return result;
}

void ThrowWriteFailure(const StoreError& error, const std::string& doing, const std::string& consequence) {
  if (!error.write_failed()) throw error;
  const int system_errno = error.system_errno();
  const std::string cause = system_errno == EFBIG ? "the file-size limit was reached"
                            : system_errno != 0   ? std::strerror(system_errno)
                                                  : "";
  throw CommandError(std::string(error.kind() == StoreError::Kind::kDiskFull ? "disk full" : "a write failed") +
                     " while " + doing + (cause.empty() ? "" : " (" + cause + ")") + ": " + consequence);
}

void PrintJson(const CommandEnv& env, const nlohmann::json& value) { *env.out << value.dump(2) << "\n"; }

void AddDbOption(CLI::App& sub, std::string& db, const CommandEnv& env) {
  db = env.default_db;
  sub.add_option("--db", db, "the project file (SQLite)")
      ->capture_default_str()
      ->check([](const std::string& path) {
        return path.empty() ? std::string("the project file name is empty") : std::string();
      });
}

CLI::Validator NonNegativeInteger() {
  return CLI::Validator(
      [](std::string& text) {
        return !text.empty() && text[0] == '-' ? "must be 0 or more, not " + text : std::string();
      },
      "", "non-negative");
}

void RefuseProjectFileAsOutput(const std::string& output, const std::string& db, const std::string& command) {
  namespace fs = std::filesystem;
  if (output.empty() || output == "-" || db.empty()) return;
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    if (fs::equivalent(output, db + suffix, ec) && !ec)
      throw CommandError(command + ": " + output + " is " +
                         (*suffix == '\0' ? "the project file" : "the project file's SQLite journal") + " (--db " +
                         db + "); write the output to another file");
  }
}

namespace {

/// What RunCommand does before it runs the command: -1 when `run` is ready
/// to be called (it reads the options of `app`), else the exit code, its
/// message printed.
int Prepare(const std::vector<std::string>& args, CommandEnv& env, std::unique_ptr<CLI::App>& app,
            std::function<int()>& run) {
  if (const int code = Parse(args, env, app, run); code >= 0) return code;
  // Parsed as given (usage errors and help come first); then what the
  // command leaves out is filled in from the shell's context, and parsed again.
  try {
    const std::vector<std::string> filled = WithContextDefaults(args, env);
    if (filled != args) {
      run = nullptr;
      if (const int code = Parse(filled, env, app, run); code >= 0) return code;
    }
  } catch (const CommandError& e) {
    *env.err << "error: " << e.what() << "\n";
    return 1;
  }
  return run ? -1 : 2;
}

}  // namespace

int CheckCommandLine(const std::vector<std::string>& args, CommandEnv& env) {
  std::unique_ptr<CLI::App> app;
  std::function<int()> run;
  const int code = Prepare(args, env, app, run);
  return code >= 0 ? code : 0;
}

int RunCommand(const std::vector<std::string>& args, CommandEnv& env) {
  std::ostream& err = *env.err;
  std::unique_ptr<CLI::App> app;
  std::function<int()> run;
  try {
    if (const int code = Prepare(args, env, app, run); code >= 0) return code;
  } catch (const std::exception& e) {  // a bug (CheckCommandLine lets it out, for the fuzzer): fail, not abort
    err << "error: " << e.what() << "\n";
    return 1;
  }
  env.edit_focus.reset();
  int code = 1;
  try {
    code = run();
  } catch (const CLI::ParseError& e) {
    err << "motive: " << e.what() << "\n";
    code = 2;
  } catch (const StoreError& e) {
    // Every write is one transaction, rolled back on the way here.
    err << "error: " << e.what() << (e.write_failed() ? ": nothing was changed" : "") << "\n";
    code = 1;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    code = 1;
  }
  // An edit points the shell's context at the segment it leaves in focus.
  if (env.edit_focus && !env.current_demo.empty() && env.current_demo == env.edit_focus->first)
    env.current_segment = env.edit_focus->second;
  env.edit_focus.reset();
  return code;
}

int RunCommandLine(int argc, char** argv) {
  CommandEnv env;
  env.out = &std::cout;
  env.err = &std::cerr;
  env.progress = ProgressBar::StderrIsTerminal();  // never into logs or pipes
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) args.push_back("--help");
  return RunCommand(args, env);
}

}  // namespace motive
