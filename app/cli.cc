#include "app/cli.h"

#include "app/progress.h"

#include "motive/version.h"
#include "store/store_error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

namespace motive {
namespace {

CommandShape ShapeOf(CLI::App& app) {
  CommandShape shape;
  shape.requires_subcommand = app.get_require_subcommand_min() > 0;
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_positional()) continue;
    for (const auto& name : option->get_lnames()) {
      shape.options.push_back("--" + name);
      if (option->get_expected_max() != 0) shape.value_options.insert("--" + name);  // flags expect none
    }
    for (const auto& name : option->get_snames()) {
      shape.options.push_back("-" + name);
      if (option->get_expected_max() != 0) shape.value_options.insert("-" + name);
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

// ------------------------------------------------------------------- help

/// Words joined as "a, b or c".
std::string JoinOr(const std::vector<std::string>& words, const std::string& last = " or ") {
  std::string text;
  for (size_t i = 0; i < words.size(); ++i)
    text += (i == 0 ? "" : i + 1 == words.size() ? last : ", ") + words[i];
  return text;
}

/// The columns `text` takes on a terminal: its UTF-8 characters ("±N" is two).
size_t DisplayWidth(const std::string& text) {
  size_t width = 0;
  for (char c : text) width += (static_cast<unsigned char>(c) & 0xC0) == 0x80 ? 0 : 1;
  return width;
}

/// Text wrapped to `width` columns, its lines after the first (and those after
/// a newline of its own) indented by `indent`.
std::string Wrap(const std::string& text, size_t indent, size_t width, size_t first_column) {
  std::string out;
  size_t column = first_column;
  std::istringstream lines(text);
  bool first_line = true;
  for (std::string line; std::getline(lines, line);) {
    if (!first_line) {
      out += "\n" + std::string(indent, ' ');
      column = indent;
    }
    first_line = false;
    // Spaces a line of the text starts with are kept (the import --set list).
    const size_t lead = line.find_first_not_of(' ');
    if (lead == std::string::npos) continue;
    out += line.substr(0, lead);
    column += lead;
    const size_t line_indent = column;
    std::istringstream words(line.substr(lead));
    bool first_word = true;
    for (std::string word; words >> word;) {
      if (!first_word && column + 1 + DisplayWidth(word) > width) {
        out += "\n" + std::string(line_indent, ' ');
        column = line_indent;
      } else if (!first_word) {
        out += " ";
        ++column;
      }
      out += word;
      column += DisplayWidth(word);
      first_word = false;
    }
  }
  return out;
}

std::string Upper(std::string text) {
  for (char& c : text) c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

/// The table's arguments of `app`, a command or a subcommand of one; null when it declares none.
const std::vector<ArgSpec>* ArgSpecsOf(const CLI::App* app) {
  const CLI::App* parent = app->get_parent();
  if (parent == nullptr) return nullptr;
  if (parent->get_parent() == nullptr) {
    const CommandSpec* spec = FindCommand(app->get_name());
    return spec && !spec->shell_only && !spec->args.empty() ? &spec->args : nullptr;
  }
  if (parent->get_parent()->get_parent() != nullptr) return nullptr;
  const CommandSpec* spec = FindCommand(parent->get_name());
  if (!spec) return nullptr;
  const auto it = spec->verb_args.find(app->get_name());
  return it == spec->verb_args.end() || it->second.empty() ? nullptr : &it->second;
}

/// One positional option of a command as its help shows it: the argument
/// names it takes ("DEMO SEG" for the edit verbs' one option) and whether the
/// command line may leave them out.
struct PositionalText {
  const CLI::Option* option = nullptr;
  std::string names;  ///< "DEMO SEG", "FILTER..."
  bool optional = false;
};

std::vector<PositionalText> PositionalsOf(const CLI::App* app) {
  const std::vector<ArgSpec>* specs = ArgSpecsOf(app);
  std::vector<PositionalText> result;
  size_t next = 0;
  for (const CLI::Option* option : app->get_options([](const CLI::Option* o) { return o->get_positional(); })) {
    PositionalText text;
    text.option = option;
    const bool vector = option->get_items_expected_max() >= CLI::detail::expected_max_vector_size;
    const size_t take = vector ? (specs && next < specs->size() ? specs->size() - next : 1)
                               : static_cast<size_t>(std::max(1, option->get_items_expected_max()));
    bool from_context = false;
    if (specs && next + take <= specs->size()) {
      for (size_t i = next; i < next + take; ++i) {
        const ArgSpec& arg = (*specs)[i];
        text.names += (text.names.empty() ? "" : " ") + arg.name + (arg.repeated ? "..." : "");
        from_context = from_context || arg.from_context;
      }
      next += take;
    } else {
      text.names = Upper(option->get_name()) + (vector ? "..." : "");
    }
    // Left out on the command line only where the command runs without it;
    // the shell's context fills what is `from_context`.
    text.optional = !option->get_required() && !from_context;
    result.push_back(text);
  }
  return result;
}

/// The value an option takes, as its help writes it: "FILE", "N", "1..256",
/// "json|csv"; empty for a flag.
std::string ValueText(const CLI::Option* option) {
  const std::string type = option->get_type_name();
  // A flag expects no value (CLI11 2.1 gives it a type size of 1 all the same).
  if (option->get_expected_max() == 0 || option->get_lnames() == std::vector<std::string>{"version"}) return "";
  std::vector<std::string> parts;
  std::istringstream in(type);
  for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
  const std::string base = parts.empty() ? "" : parts[0];
  for (size_t i = 1; i < parts.size(); ++i) {
    const std::string& check = parts[i];
    if (check.size() > 2 && check.front() == '{' && check.back() == '}') {
      std::string choices = check.substr(1, check.size() - 2);
      std::replace(choices.begin(), choices.end(), ',', '|');
      if (choices.size() <= 24) return choices;
    }
    if (check.find("..") != std::string::npos && check.find_first_not_of("0123456789.-e+") == std::string::npos)
      return check;
  }
  const std::string name = option->get_lnames().empty() ? option->get_name() : option->get_lnames()[0];
  static const std::map<std::string, std::string> kNames = {
      {"db", "FILE"},        {"png", "FILE"},        {"chart", "FILE"},          {"env", "FILE"},
      {"state", "FILE"},     {"out", "DIR"},         {"out-dir", "DIR"},         {"set", "NAME=VALUE"},
      {"note", "TEXT"},      {"layers", "LAYERS"},   {"methods", "METHODS"},     {"train-tasks", "TASKS"},
      {"demo", "DEMO"},      {"object", "OBJECT"},   {"run", "ID"},              {"shard", "K/N"},
      {"prefix", "FRACTIONS"}, {"domain", "FILE"},   {"demos", "FILE"},          {"split", "SPLIT"}};
  if (const auto it = kNames.find(name); it != kNames.end()) return it->second;
  if (name == "output") return option->get_description().find("folder") != std::string::npos ? "DIR" : "FILE";
  if (base == "INT" || base == "UINT") return "N";
  if (base == "FLOAT") return "X";
  if (name == "start" || name == "end") return "±N";  // segment nudge's deltas
  return Upper(name);
}

/// An option's description with what CLI11 lists beside its name, in words
/// and brackets: "[required]", "[default: motive.db]", "[not with --all]".
std::string OptionDescription(const CLI::Option* option) {
  std::string description = option->get_description();
  std::vector<std::string> notes;
  if (option->get_required() && !option->get_positional()) notes.push_back("required");
  if (option->get_expected_max() != 0 && !option->get_default_str().empty())
    notes.push_back("default: " + option->get_default_str());
  std::vector<std::string> excluded;
  for (const CLI::Option* other : option->get_excludes()) excluded.push_back(other->get_name());
  if (!excluded.empty()) notes.push_back("not with " + JoinOr(excluded));
  if (notes.empty()) return description;
  std::string joined;
  for (const auto& note : notes) joined += (joined.empty() ? "" : "; ") + note;
  return description + (description.empty() ? "" : " ") + "[" + joined + "]";
}

/// The help of every command (and `motive --help`): a description, usage
/// lines with the table's argument names ("Usage: motive explain [OPTIONS]
/// DEMO SEGMENT", where CLI11 wrote "[TARGET(0x)]"), the arguments, the
/// options with their values, defaults and ranges in words, the
/// subcommands; every description wrapped to 100 columns.
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return CLI::Formatter::make_help(app, name, mode);
    const bool root = app->get_parent() == nullptr;
    std::vector<std::pair<std::string, std::string>> arguments, options, subcommands;
    for (const PositionalText& p : PositionalsOf(app)) {
      std::string description = OptionDescription(p.option);
      // The edit verbs' TARGET says "DEMO SEG: the demo and ...": the names are the row's already.
      if (description.rfind(p.names + ": ", 0) == 0) description = description.substr(p.names.size() + 2);
      arguments.emplace_back(p.names, description);
    }
    const CLI::Option* help = app->get_help_ptr();
    for (const CLI::Option* option : app->get_options([](const CLI::Option* o) { return o->nonpositional(); })) {
      if (option == help) continue;
      options.emplace_back(OptionName(option), option == app->get_version_ptr() ? "print the version and exit"
                                                                                 : OptionDescription(option));
    }
    if (help) options.emplace_back("-h, --help", "print this help and exit");
    const std::vector<const CLI::App*> subs =
        app->get_subcommands([](const CLI::App* sub) { return !sub->get_name().empty(); });
    for (const CLI::App* sub : subs) subcommands.emplace_back(sub->get_name(), sub->get_description());

    size_t column = 0;
    for (const auto* rows : {&arguments, &options, &subcommands})
      for (const auto& row : *rows) column = std::max(column, DisplayWidth(row.first));
    column = std::min<size_t>(column + 4, 30);

    std::ostringstream out;
    std::string description = app->get_description();
    if (!root && !description.empty()) {
      description[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(description[0])));
      if (description.back() != '.') description += ".";
    }
    out << Wrap(description, 0, kWidth, 0) << "\n\n";
    out << Usage(app, name, !options.empty() && (options.size() > 1 || !help), subs);
    Section(out, "Arguments", arguments, column);
    Section(out, "Options", options, column);
    Section(out, root ? "Commands" : "Subcommands", subcommands, column);
    if (!subs.empty())
      out << "\n"
          << (root ? "Run 'motive COMMAND --help' for the options and arguments of a command."
                   : "Run '" + name + " SUBCOMMAND --help' for the options and arguments of a subcommand.")
          << "\n";
    if (!app->get_footer().empty()) out << "\n" << Wrap(app->get_footer(), 0, kWidth, 0) << "\n";
    return out.str();
  }

 private:
  static constexpr size_t kWidth = 100;

  static std::string OptionName(const CLI::Option* option) {
    std::string names;
    for (const auto& n : option->get_snames()) names += (names.empty() ? "-" : ", -") + n;
    for (const auto& n : option->get_lnames()) names += (names.empty() ? "--" : ", --") + n;
    const std::string value = ValueText(option);
    return names + (value.empty() ? "" : " " + value);
  }

  static std::string Usage(const CLI::App* app, const std::string& name, bool has_options,
                           const std::vector<const CLI::App*>& subs) {
    const std::string options = has_options ? " [OPTIONS]" : "";
    std::string positionals;
    for (const PositionalText& p : PositionalsOf(app)) {
      if (!p.optional) {
        positionals += " " + p.names;
        continue;
      }
      // Each optional name its own bracket: "[WHAT] [DEMO]".
      std::istringstream words(p.names);
      for (std::string word; words >> word;) positionals += " [" + word + "]";
    }
    if (app->get_parent() == nullptr) return "Usage: " + name + " COMMAND [OPTIONS] [ARGUMENTS]\n";
    if (subs.empty()) return "Usage: " + name + options + positionals + "\n";
    if (subs.size() == 1 && app->get_require_subcommand_min() > 0)
      return Usage(subs[0], name + " " + subs[0]->get_name(), true, {});
    const std::string sub = "SUBCOMMAND";
    if (app->get_require_subcommand_min() > 0) return "Usage: " + name + " " + sub + " [OPTIONS] [ARGUMENTS]\n";
    return "Usage: " + name + options + positionals + "\n   or: " + name + " " + sub + " [OPTIONS] [ARGUMENTS]\n";
  }

  static void Section(std::ostream& out, const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& rows, size_t column) {
    if (rows.empty()) return;
    out << "\n" << title << ":\n";
    for (const auto& [name, description] : rows) {
      std::string line = "  " + name;
      if (DisplayWidth(line) + 2 > column) {
        out << line << "\n";
        line.clear();
      }
      line += std::string(column - DisplayWidth(line), ' ');
      out << line << Wrap(description, column, kWidth, column) << "\n";
    }
  }
};

/// "motive export", "motive segment nudge": the command the words name, and
/// its subcommand if any; empty when the first word names no command.
std::string CommandPath(const std::vector<std::string>& args) {
  if (args.empty() || IsOption(args[0])) return "";
  const CommandWords line = ReadCommandWords(args);
  if (!line.spec || line.spec->shell_only) return "";
  return line.spec->name + (line.verb.empty() ? "" : " " + line.verb);
}

/// Prints a usage error as every one is printed and gives its code, 2:
/// "motive: MESSAGE", then (outside the shell) where the usage is told.
int ReportUsageError(const CommandEnv& env, const std::string& message, const std::string& command) {
  *env.err << "motive: " << message << "\n";
  if (!env.in_shell)
    *env.err << (command.empty() ? std::string("Run 'motive --help' for the list of commands.")
                                 : "Run 'motive " + command + " --help' for usage.")
             << "\n";
  return 2;
}

/// The words of CLI11's "The following arguments were not expected: ..." in
/// the order they were typed (CLI11 lists what it did not take last first).
std::vector<std::string> UnexpectedWords(const std::string& message) {
  std::vector<std::string> words;
  std::istringstream in(message.substr(message.find(": ") + 2));
  for (std::string word; in >> word;) words.insert(words.begin(), word);
  return words;
}

/// The synopsis of the command the words name, with the table's names of its
/// arguments ("segment set DEMO SEG"); empty when the table declares none.
std::string ArgumentsSynopsis(const std::vector<std::string>& args) {
  const CommandWords line = ReadCommandWords(args);
  if (!line.spec || !line.args || line.args->empty()) return "";
  std::string synopsis = line.spec->name + (line.verb.empty() ? "" : " " + line.verb);
  for (const ArgSpec& arg : *line.args) synopsis += " " + arg.name + (arg.repeated ? "..." : "");
  return synopsis;
}

/// "export: name the subcommand: bop, decisions, goals, pddl or video".
std::string NameTheSubcommand(const std::string& command, const CommandShape& shape) {
  std::vector<std::string> verbs;
  for (const auto& [name, child] : shape.subcommands) verbs.push_back(name);
  return command + ": name the subcommand: " + JoinOr(verbs);
}

/// CLI11's message for a parse error, in motive's words where CLI11's read badly.
std::string ParseErrorMessage(const CLI::ParseError& error, const std::vector<std::string>& args) {
  const std::string what = error.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&error) != nullptr) {
    std::vector<std::string> options, arguments;
    for (const std::string& word : UnexpectedWords(what))
      (IsOption(word) && word.size() > 1 && !std::isdigit(static_cast<unsigned char>(word[1])) ? options : arguments)
          .push_back(word);
    std::vector<std::string> parts;
    if (!options.empty())
      parts.push_back((options.size() == 1 ? "unknown option " : "unknown options ") + JoinOr(options, " and "));
    if (!arguments.empty()) {
      std::vector<std::string> quoted;
      for (const auto& word : arguments) quoted.push_back("'" + word + "'");
      const std::string synopsis = ArgumentsSynopsis(args);
      parts.push_back((arguments.size() == 1 ? "unexpected argument " : "unexpected arguments ") +
                      JoinOr(quoted, " and ") + (synopsis.empty() ? "" : " (" + synopsis + ")"));
    }
    std::string message;
    for (const auto& part : parts) message += (message.empty() ? "" : "; ") + part;
    return message;
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) != nullptr && what.find("At Most") != std::string::npos) {
    const std::string synopsis = ArgumentsSynopsis(args);
    const std::string command = CommandPath(args);
    if (!synopsis.empty()) return command + ": too many arguments (" + synopsis + ")";
  }
  if (what == "A subcommand is required") {
    const CommandWords line = ReadCommandWords(args);
    if (line.spec && line.shape && !line.shape->subcommands.empty() && line.verb.empty())
      return NameTheSubcommand(line.spec->name, *line.shape);
    return "name a command first (motive COMMAND [OPTIONS] [ARGUMENTS])";
  }
  return what;
}

/// What is wrong with a line before CLI11 reads it: an unknown command or
/// subcommand, a shell verb on the command line, a command named without the
/// subcommand it needs. Empty when nothing is.
std::string ProblemBeforeParsing(const std::vector<std::string>& args, const CommandEnv& env) {
  if (args.empty() || IsOption(args[0])) return "";
  if (std::string unknown = UnknownCommandMessage(args, env.in_shell); !unknown.empty()) return unknown;
  const CommandSpec* spec = FindCommand(args[0]);
  if (spec->shell_only)
    return env.in_shell ? "'" + args[0] + "' is a verb of the shell: " + spec->usage
                        : "'" + args[0] + "' works only inside the shell (motive shell)";
  const CommandWords line = ReadCommandWords(args);
  const bool asks_for_help = std::any_of(args.begin(), args.end(), [](const std::string& word) {
    return word == "--help" || word == "-h";
  });
  // Only where the line holds nothing else CLI11 would name first (`export --db P`: --db is not export's).
  const bool only_known_options = line.shape && std::all_of(args.begin() + 1, args.end(), [&](const std::string& w) {
    const auto& known = line.shape->options;
    return IsOption(w) && std::find(known.begin(), known.end(), w.substr(0, w.find('='))) != known.end();
  });
  if (only_known_options && line.shape->requires_subcommand && line.verb.empty() && !asks_for_help)
    return NameTheSubcommand(spec->name, *line.shape);
  return "";
}

/// Parses `args` into `run`: -1 when parsed (run may still be empty), else
/// the exit code after printing help, the version or the usage error. `run`
/// reads the options of `holder`, which must outlive the call of `run`.
int Parse(const std::vector<std::string>& args, CommandEnv& env, std::unique_ptr<CLI::App>& holder,
          std::function<int()>& run) {
  // `motive help [COMMAND]` is `motive [COMMAND] --help`, as in the shell.
  if (!env.in_shell && !args.empty() && args[0] == "help") {
    std::vector<std::string> asked(args.begin() + 1, args.end());
    asked.push_back("--help");
    return Parse(asked, env, holder, run);
  }
  holder = std::make_unique<CLI::App>(
      "motive finds the motive behind each motion in video demonstrations of manipulation tasks.", "motive");
  CLI::App& app = *holder;
  app.formatter(std::make_shared<HelpFormatter>());  // before the subcommands: each takes its parent's
  app.set_version_flag("--version", MOTIVE_VERSION, "print the version and exit");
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
  // `help open` in the shell: a verb of the shell has no options to list.
  if (env.in_shell && !args.empty())
    if (const CommandSpec* spec = FindCommand(args[0]); spec && spec->shell_only && args.size() == 2 &&
                                                        (args[1] == "--help" || args[1] == "-h")) {
      out << (spec->usage.empty() ? spec->name : spec->usage) << ": " << spec->summary << "\n";
      return 0;
    }
  if (const std::string problem = ProblemBeforeParsing(args, env); !problem.empty())
    return ReportUsageError(env, problem, CommandPath(args));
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
    return ReportUsageError(env, ParseErrorMessage(e, args), CommandPath(args));
  }
  return -1;
}

}  // namespace

void AddMergeCommands(std::vector<CommandSpec>& table);  // app/cmd_merge.cc: merge
void AddPoseCommands(std::vector<CommandSpec>& table);   // app/cmd_pose.cc: pose set|reject|interpolate

const std::vector<CommandSpec>& CommandTable() {
  static const std::vector<CommandSpec> table = [] {
    std::vector<CommandSpec> t;
    AddSamplesCommands(t);
    AddDatasetCommands(t);
    AddReasonCommands(t);
    AddMergeCommands(t);
    AddAtomsCommands(t);
    AddExportCommands(t);
    AddOverlayCommands(t);
    AddEvalCommands(t);
    AddPlanCommands(t);
    AddEditCommands(t);
    AddPoseCommands(t);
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

namespace {

/// The optimal string alignment distance of `a` and `b`: the insertions,
/// deletions, substitutions and swaps of two neighbours that make one the other.
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// The names nearest to `word`: those at the smallest edit distance, if it is
/// at most a third of the word's length (at least 1); else those `word` begins
/// (two letters at least), if there are at most three.
std::vector<std::string> Nearest(const std::string& word, const std::vector<std::string>& names) {
  size_t best = std::numeric_limits<size_t>::max();
  for (const auto& name : names) best = std::min(best, EditDistance(word, name));
  std::vector<std::string> nearest;
  if (best <= std::max<size_t>(1, word.size() / 3)) {
    for (const auto& name : names)
      if (EditDistance(word, name) == best && std::find(nearest.begin(), nearest.end(), name) == nearest.end())
        nearest.push_back(name);
    return nearest;
  }
  if (word.size() < 2) return {};
  for (const auto& name : names)
    if (name.rfind(word, 0) == 0 && std::find(nearest.begin(), nearest.end(), name) == nearest.end())
      nearest.push_back(name);
  return nearest.size() <= 3 ? nearest : std::vector<std::string>{};
}

/// The commands a line may begin with: the table's (in the shell its verbs and their aliases too).
std::vector<std::string> CommandNames(bool in_shell) {
  std::vector<std::string> names;
  for (const auto& spec : CommandTable()) {
    if (spec.shell_only && !in_shell) continue;
    if (in_shell && spec.name == "shell") continue;
    names.push_back(spec.name);
    if (in_shell) names.insert(names.end(), spec.aliases.begin(), spec.aliases.end());
  }
  return names;
}

/// The second words a command takes as part of its name: its subcommands
/// (export decisions, segment nudge) or the words of its first argument (ls runs).
std::vector<std::string> VerbsOf(const CommandSpec& spec) {
  std::vector<std::string> verbs;
  if (const CommandShape* shape = ShapeOfCommand(spec.name))
    for (const auto& [name, child] : shape->subcommands) verbs.push_back(name);
  if (!spec.args.empty() && spec.args[0].kind == ArgKind::kWord) verbs = spec.args[0].words;
  return verbs;
}

std::string Quoted(const std::vector<std::string>& names) {
  std::vector<std::string> quoted;
  for (const auto& name : names) quoted.push_back("'" + name + "'");
  return JoinOr(quoted);
}

/// The first word after the command that is neither an option nor an
/// option's value; empty when there is none, or when an option before it is
/// not one the command has (CLI11 then names that option).
std::string FirstPositional(const std::vector<std::string>& words, const CommandShape& shape) {
  for (size_t i = 1; i < words.size(); ++i) {
    const std::string& word = words[i];
    if (!IsOption(word)) return word;
    const std::string option = word.substr(0, word.find('='));
    if (std::find(shape.options.begin(), shape.options.end(), option) == shape.options.end()) return "";
    if (shape.value_options.count(option) && word.find('=') == std::string::npos) ++i;
  }
  return "";
}

}  // namespace

std::string UnknownCommandMessage(const std::vector<std::string>& words, bool in_shell) {
  if (words.empty() || IsOption(words[0])) return "";
  const CommandSpec* spec = FindCommand(words[0]);
  if (spec == nullptr) {
    std::vector<std::string> nearest = Nearest(words[0], CommandNames(in_shell));
    // "exprot decsions": the nearest subcommand of the nearest command too.
    if (nearest.size() == 1 && words.size() > 1 && !IsOption(words[1]))
      if (const CommandSpec* near = FindCommand(nearest[0])) {
        const std::vector<std::string> verbs = VerbsOf(*near);
        const std::vector<std::string> verb =
            std::find(verbs.begin(), verbs.end(), words[1]) != verbs.end() ? std::vector<std::string>{words[1]}
                                                                             : Nearest(words[1], verbs);
        if (verb.size() == 1) nearest[0] += " " + verb[0];
      }
    return "unknown command '" + words[0] + "'" +
           (!nearest.empty() ? " (did you mean " + Quoted(nearest) + "?)"
            : in_shell       ? std::string(" (help lists the commands)")
                             : std::string());
  }
  if (spec->shell_only) return "";
  const std::vector<std::string> verbs = VerbsOf(*spec);
  const CommandShape* shape = ShapeOfCommand(spec->name);
  if (verbs.empty() || !shape) return "";
  const std::string second = FirstPositional(words, *shape);
  if (second.empty() || std::find(verbs.begin(), verbs.end(), second) != verbs.end()) return "";
  std::vector<std::string> nearest = Nearest(second, verbs);
  for (auto& name : nearest) name = spec->name + " " + name;
  return "unknown command '" + spec->name + " " + second + "' (" +
         (nearest.empty() ? spec->name + " takes " + JoinOr(verbs) : "did you mean " + Quoted(nearest) + "?") + ")";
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
        throw UsageError(command + (wants_segment ? ": name the demo and segment (" + usage +
                                                          "), or choose them with `open` and `seg` in the shell"
                                                    : ": name the demo (" + usage + "), or `open` one in the shell"));
      filled.push_back(env.current_demo);
    } else if (args[i].kind == ArgKind::kSegment) {
      if (env.current_segment < 0)
        throw UsageError(command + ": name the segment (" + usage + "), or choose one with `seg N` in the shell");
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

namespace {

std::string NumberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/// A number in [min, max] (either may be infinite), in words where it is not.
CLI::Validator NumberBetween(double min, double max, const std::string& description) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || std::isnan(value))
          return "\"" + text + "\" is not a number";
        if (value >= min && value <= max) return "";
        if (max == std::numeric_limits<double>::infinity())
          return "must be " + NumberText(min) + " or more, not " + text;
        return "must be from " + NumberText(min) + " to " + NumberText(max) + ", not " + text;
      },
      description, "range");
}

}  // namespace

CLI::Validator InRange(double min, double max) {
  return NumberBetween(min, max, NumberText(min) + ".." + NumberText(max));
}

CLI::Validator AtLeast(double min) { return NumberBetween(min, std::numeric_limits<double>::infinity(), ""); }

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
  } catch (const UsageError& e) {
    return ReportUsageError(env, e.what(), CommandPath(args));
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
    code = ReportUsageError(env, e.what(), CommandPath(args));
  } catch (const UsageError& e) {
    code = ReportUsageError(env, e.what(), CommandPath(args));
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
