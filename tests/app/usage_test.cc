// What a user reads when a command line is wrong or asks for help: an
// unknown command or subcommand named with the nearest one suggested, on the
// command line and in the shell; usage errors exit 2; range checks in words;
// help texts with usage lines that read like a person wrote them, --db listed
// wherever it works; bench_planning's --help and its refusal of what it does
// not take. None of these needs a project: the commands fail or print before
// they open one.
#include "app/cli.h"
#include "app/shell.h"

#include "common/files.h"
#include "common/run_motive.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunInProcess;

const std::string kCommandsHelp = "Run 'motive --help' for the list of commands.\n";

std::string HelpOf(const std::string& command) { return "Run 'motive " + command + " --help' for usage.\n"; }

/// The lines of `text` (without their newlines).
std::vector<std::string> LinesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

size_t Columns(const std::string& line) {
  size_t columns = 0;
  for (char c : line) columns += (static_cast<unsigned char>(c) & 0xC0) == 0x80 ? 0 : 1;
  return columns;
}

TEST(UnknownCommand, IsNamedWithTheNearestCommandAndExitsTwo) {
  const CommandResult r = RunInProcess({"explan", "000001", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "motive: unknown command 'explan' (did you mean 'explain'?)\n" + kCommandsHelp);
  EXPECT_EQ(r.out, "");
  // Asking for its help does not hide it.
  EXPECT_EQ(RunInProcess({"explan", "--help"}).err, r.err);
  // Far from every command: no suggestion.
  EXPECT_EQ(RunInProcess({"frobnicate"}).err, "motive: unknown command 'frobnicate'\n" + kCommandsHelp);
  // The start of a command is near it too; two at the same distance are both named.
  EXPECT_EQ(RunInProcess({"expl"}).err, "motive: unknown command 'expl' (did you mean 'explain'?)\n" + kCommandsHelp);
  EXPECT_EQ(RunInProcess({"unod"}).err, "motive: unknown command 'unod' (did you mean 'undo'?)\n" + kCommandsHelp);
  EXPECT_EQ(RunInProcess({"rdo"}).err,
            "motive: unknown command 'rdo' (did you mean 'redo'?)\n" + kCommandsHelp);
  // `motive help COMMAND` is the command's --help, as in the shell.
  const CommandResult help = RunInProcess({"help", "explain"});
  EXPECT_EQ(help.code, 0) << help.err;
  EXPECT_EQ(help.out, RunInProcess({"explain", "--help"}).out);
  // The built binary exits with the same code.
  const fs::path dir = testing::MakeTempDir("usage_exit");
  const CommandResult binary = testing::RunExecutable({"explan", "000001", "0"}, dir);
  EXPECT_EQ(binary.code, 2);
  EXPECT_EQ(binary.err, r.err);
  fs::remove_all(dir);
}

TEST(UnknownCommand, AnUnknownSubcommandIsNamedWithItsCommand) {
  struct Case {
    std::vector<std::string> args;
    std::string message, help;
  };
  const std::vector<Case> cases = {
      {{"export", "decsions"}, "unknown command 'export decsions' (did you mean 'export decisions'?)", "export"},
      {{"export", "decsions", "--help"}, "unknown command 'export decsions' (did you mean 'export decisions'?)",
       "export"},
      {{"segment", "nudgee", "000001", "0", "--end", "1"},
       "unknown command 'segment nudgee' (did you mean 'segment nudge'?)", "segment"},
      {{"segment", "--db", "p.db", "splt", "000001", "0"},
       "unknown command 'segment splt' (did you mean 'segment split'?)", "segment"},
      {{"ls", "rnus"}, "unknown command 'ls rnus' (did you mean 'ls runs'?)", "ls"},
      {{"ls", "--json", "demso"}, "unknown command 'ls demso' (did you mean 'ls demos'?)", "ls"},
      {{"samples", "kichen"}, "unknown command 'samples kichen' (did you mean 'samples kitchen'?)", "samples"},
      {{"export", "everything"},
       "unknown command 'export everything' (export takes atoms, bop, decisions, goals, pddl or video)", "export"},
      {{"ls", "things"}, "unknown command 'ls things' (ls takes demos, runs or segments)", "ls"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.args[1]);
    const CommandResult r = RunInProcess(c.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "motive: " + c.message + "\n" + HelpOf(c.help));
  }
  // A misspelt command with a subcommand: both are corrected.
  EXPECT_EQ(RunInProcess({"exprot", "decsions"}).err,
            "motive: unknown command 'exprot' (did you mean 'export decisions'?)\n" + kCommandsHelp);
  // The words that are commands stay commands.
  EXPECT_EQ(UnknownCommandMessage({"export", "decisions", "--run", "2"}, false), "");
  EXPECT_EQ(UnknownCommandMessage({"ls", "runs"}, false), "");
  EXPECT_EQ(UnknownCommandMessage({"segment", "--all"}, false), "");
  EXPECT_EQ(UnknownCommandMessage({"explain", "000001", "0"}, false), "");
}

TEST(UnknownCommand, TheShellSuggestsItsVerbsToo) {
  EXPECT_EQ(UnknownCommandMessage({"opne", "000001"}, true), "unknown command 'opne' (did you mean 'open'?)");
  EXPECT_EQ(UnknownCommandMessage({"frobnicate"}, true), "unknown command 'frobnicate' (help lists the commands)");
  // The command line does not suggest what only the shell has.
  EXPECT_EQ(UnknownCommandMessage({"opne", "000001"}, false), "unknown command 'opne'");
}

// The shell as a user drives it with a script (tests/app/shell_test.cc): each
// unknown command is the same one line as on the command line, without the
// pointer to --help, and the script goes on.
TEST(UnknownCommand, TheShellPrintsOneLineAndGoesOn) {
  const fs::path dir = testing::MakeTempDir("usage_shell");
  const std::string db = (dir / "none.db").string();
  const CommandResult r = testing::RunExecutable(
      {"shell", "--db", db}, "explan 000001 0\nexport decsions\nopne 000001\nhelp explan\nset beta 10\ncontext\n", dir);
  EXPECT_EQ(r.code, 1) << "the shell ends with 1 after a failed line";
  EXPECT_EQ(r.err,
            "line 1: motive: unknown command 'explan' (did you mean 'explain'?)\n"
            "line 2: motive: unknown command 'export decsions' (did you mean 'export decisions'?)\n"
            "line 3: motive: unknown command 'opne' (did you mean 'open'?)\n"
            "line 4: motive: unknown command 'explan' (did you mean 'explain'?)\n");
  EXPECT_NE(r.out.find("beta=10"), std::string::npos) << "the lines after the errors ran\n" << r.out;
  fs::remove_all(dir);
}

TEST(UsageErrors, RangeChecksPrintReadableBounds) {
  struct Case {
    std::vector<std::string> args;
    std::string message, help;
  };
  const std::vector<Case> cases = {
      {{"explain", "000001", "-1"}, "SEGMENT: must be 0 or more, not -1", "explain"},
      {{"reason", "--all", "--jobs", "0"}, "--jobs: must be from 1 to 256, not 0", "reason"},
      {{"eval", "--splits", "1001"}, "--splits: must be from 1 to 1000, not 1001", "eval"},
      {{"eval", "--max-missing", "1.5"}, "--max-missing: must be from 0 to 1, not 1.5", "eval"},
      {{"eval", "--max-missing", "lots"}, "--max-missing: \"lots\" is not a number", "eval"},
      {{"import", "data", "--max-gap", "5000"}, "--max-gap: must be from 0 to 1000, not 5000", "import"},
      {{"export", "video", "000001", "-o", "v.mp4", "--crf", "52"}, "--crf: must be from 0 to 51, not 52",
       "export video"},
      {{"samples", "kitchen", "--out", "k", "--dropout", "0.7"}, "--dropout: must be from 0 to 0.5, not 0.7",
       "samples kitchen"},
      {{"samples", "kitchen", "--out", "k", "--noise-correlation", "1"},
       "--noise-correlation: must be from 0 to 0.99, not 1", "samples kitchen"},
      {{"plan", "dir", "--max-expansions", "0"}, "--max-expansions: must be 1 or more, not 0", "plan"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.message);
    const CommandResult r = RunInProcess(c.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "motive: " + c.message + "\n" + HelpOf(c.help));
  }
  EXPECT_FALSE(fs::exists("k"));
}

/// Every command line that asks for help: `motive --help`, each command's and each subcommand's.
std::vector<std::vector<std::string>> HelpRequests() {
  std::vector<std::vector<std::string>> requests = {{"--help"}};
  for (const auto& spec : CommandTable()) {
    if (spec.shell_only) continue;
    requests.push_back({spec.name, "--help"});
    if (const CommandShape* shape = ShapeOfCommand(spec.name))
      for (const auto& [verb, child] : shape->subcommands) requests.push_back({spec.name, verb, "--help"});
  }
  return requests;
}

TEST(HelpText, UsageLinesNameTheArgumentsAsTheTableDoes) {
  const auto usage = [](const std::vector<std::string>& args) {
    const CommandResult r = RunInProcess(args);
    EXPECT_EQ(r.code, 0) << r.err;
    for (const auto& line : LinesOf(r.out))
      if (line.rfind("Usage: ", 0) == 0) return line;
    return std::string("no usage line in:\n" + r.out);
  };
  EXPECT_EQ(usage({"explain", "--help"}), "Usage: motive explain [OPTIONS] DEMO SEGMENT");
  EXPECT_EQ(usage({"segment", "nudge", "--help"}), "Usage: motive segment nudge [OPTIONS] DEMO SEG");
  EXPECT_EQ(usage({"segment", "add", "--help"}), "Usage: motive segment add [OPTIONS] DEMO");
  EXPECT_EQ(usage({"label", "--help"}), "Usage: motive label [OPTIONS] DEMO SEG JUDGEMENT");
  EXPECT_EQ(usage({"ls", "--help"}), "Usage: motive ls [OPTIONS] [WHAT] [DEMO]");
  EXPECT_EQ(usage({"find", "--help"}), "Usage: motive find [OPTIONS] [FILTER...]");
  EXPECT_EQ(usage({"import", "--help"}), "Usage: motive import [OPTIONS] DATASET");
  EXPECT_EQ(usage({"plan", "--help"}), "Usage: motive plan [OPTIONS] DIR");
  EXPECT_EQ(usage({"export", "bop", "--help"}), "Usage: motive export bop [OPTIONS] [DEMO]");
  EXPECT_EQ(usage({"export", "--help"}), "Usage: motive export SUBCOMMAND [OPTIONS] [ARGUMENTS]");
  EXPECT_EQ(usage({"samples", "--help"}), "Usage: motive samples kitchen [OPTIONS]");
  EXPECT_EQ(usage({"--help"}), "Usage: motive COMMAND [OPTIONS] [ARGUMENTS]");
}

TEST(HelpText, EveryHelpReadsAsWritten) {
  for (const auto& args : HelpRequests()) {
    const std::string name = args.size() == 3 ? args[0] + " " + args[1] : args[0];
    SCOPED_TRACE(name);
    const CommandResult r = RunInProcess(args);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    // CLI11's own marks: counts of positionals, type names, its capitalized phrases, std::to_string bounds.
    for (const char* mark : {"(0x)", "(1x)", "(2x)", "TARGET", "ARGS", "TEXT:", "TEXT=", "TEXT REQUIRED", " INT",
                             " UINT", " FLOAT", "REQUIRED", "Excludes:", "Needs:", "Print this help message",
                             "not in range", "179769", "0.000000", "[1 - ", "Positionals:", "SUBCOMMANDS"})
      EXPECT_EQ(r.out.find(mark), std::string::npos) << "\"" << mark << "\" in:\n" << r.out;
    const auto lines = LinesOf(r.out);
    ASSERT_FALSE(lines.empty());
    for (const auto& line : lines) EXPECT_LE(Columns(line), 100u) << line;
    EXPECT_NE(r.out.find("\nUsage: motive"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("  -h, --help"), std::string::npos) << r.out;
  }
}

TEST(HelpText, EveryCommandThatTakesDbListsIt) {
  for (const auto& args : HelpRequests()) {
    if (args.size() < 2) continue;
    const CommandShape* shape = ShapeOfCommand(args[0]);
    ASSERT_NE(shape, nullptr) << args[0];
    const CommandShape& of = args.size() == 3 ? shape->subcommands.at(args[1]) : *shape;
    const bool takes_db = std::find(of.options.begin(), of.options.end(), "--db") != of.options.end();
    if (!takes_db) continue;
    const CommandResult r = RunInProcess(args);
    EXPECT_NE(r.out.find("\n  --db FILE "), std::string::npos) << args[0] << " " << args[1] << ":\n" << r.out;
  }
  // The edit verbs among them (they take segment's --db before the verb and their own after it).
  for (const std::string verb : {"set", "nudge", "split", "merge", "delete", "add"}) {
    const CommandResult r = RunInProcess({"segment", verb, "--help"});
    EXPECT_NE(r.out.find("  --db FILE "), std::string::npos) << verb << ":\n" << r.out;
  }
  // The ranges are in the help, as the option's value.
  const CommandResult reason = RunInProcess({"reason", "--help"});
  EXPECT_NE(reason.out.find("  --jobs 1..256 "), std::string::npos) << reason.out;
}

TEST(UsageErrors, TheParsersOwnReadAsMotiveWritesThem) {
  struct Case {
    std::vector<std::string> args;
    std::string message, help;
  };
  const std::vector<Case> cases = {
      {{"info", "--bogus"}, "unknown option --bogus", "info"},
      {{"info", "one", "two"}, "unexpected arguments 'one' and 'two'", "info"},
      {{"segment", "set", "000001", "0", "1", "--end", "3"}, "segment set: too many arguments (segment set DEMO SEG)",
       "segment set"},
      {{"export"}, "export: name the subcommand: atoms, bop, decisions, goals, pddl or video", "export"},
      {{"export", "--db", "p.db"}, "export: name the subcommand: atoms, bop, decisions, goals, pddl or video", "export"},
      {{"export", "--db", "p.db", "goals"}, "unknown option --db; unexpected argument 'p.db'", "export"},
      {{"--json"}, "name a command first (motive COMMAND [OPTIONS] [ARGUMENTS])", ""},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.message);
    const CommandResult r = RunInProcess(c.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "motive: " + c.message + "\n" + (c.help.empty() ? kCommandsHelp : HelpOf(c.help)));
  }
}

// bench_planning took --help for its number of scenes and printed NaN results.
TEST(BenchPlanning, HelpIsHelpAndWhatItDoesNotTakeIsAUsageError) {
  const fs::path bench = fs::path(MOTIVE_EXE).parent_path().parent_path() / "bench" / "bench_planning";
  if (!fs::exists(bench)) GTEST_SKIP() << "no " << bench << " (build the bench_planning target)";
  const fs::path dir = testing::MakeTempDir("bench_usage");
  const auto run = [&](const std::string& arguments) {
    const fs::path out = dir / "out.txt", err = dir / "err.txt";
    const std::string command = testing::ShellQuote(bench.string()) + " " + arguments + " > " +
                                testing::ShellQuote(out.string()) + " 2> " + testing::ShellQuote(err.string());
    const int status = std::system(command.c_str());
    return CommandResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing::ReadFile(out), testing::ReadFile(err)};
  };
  const CommandResult help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_EQ(help.out.rfind("Usage: bench_planning [SCENES] [ITERATIONS]\n", 0), 0u) << help.out;
  EXPECT_EQ(help.out.find("nan"), std::string::npos) << help.out;
  EXPECT_EQ(run("-h").out, help.out);
  const std::string pointer = "\nRun 'bench_planning --help' for usage.\n";
  const CommandResult option = run("--scenes 5");
  EXPECT_EQ(option.code, 2);
  EXPECT_EQ(option.err, "bench_planning: unknown option --scenes" + pointer);
  EXPECT_EQ(option.out, "");
  const CommandResult word = run("many");
  EXPECT_EQ(word.code, 2);
  EXPECT_EQ(word.err, "bench_planning: SCENES must be a whole number from 1 to 1000000000, not \"many\"" + pointer);
  const CommandResult zero = run("2 0");
  EXPECT_EQ(zero.code, 2);
  EXPECT_EQ(zero.err, "bench_planning: ITERATIONS must be a whole number from 1 to 1000000000, not \"0\"" + pointer);
  const CommandResult three = run("2 100 7");
  EXPECT_EQ(three.code, 2);
  EXPECT_EQ(three.err, "bench_planning: unexpected argument '7' (bench_planning [SCENES] [ITERATIONS])" + pointer);
  // Two small scenes run and print numbers, not NaN.
  const CommandResult small = run("2 50");
  EXPECT_EQ(small.code, 0) << small.err;
  EXPECT_NE(small.out.find("scenes: 2"), std::string::npos) << small.out;
  EXPECT_EQ(small.out.find("nan"), std::string::npos) << small.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motive
