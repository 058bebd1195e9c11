#include "app/cli.h"

#include "app/progress.h"

#include "motive/version.h"

#include <iostream>
#include <sstream>

namespace motive {

const std::vector<CommandSpec>& CommandTable() {
  static const std::vector<CommandSpec> table = [] {
    std::vector<CommandSpec> t;
    AddSamplesCommands(t);
    AddDatasetCommands(t);
    AddReasonCommands(t);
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

void AddDbOption(CLI::App& sub, std::string& db, const CommandEnv& env) {
  db = env.default_db;
  sub.add_option("--db", db, "the project file (SQLite)")->capture_default_str();
}

int RunCommand(const std::vector<std::string>& args, CommandEnv& env) {
  CLI::App app{"motive: finds the motive behind each motion in video demonstrations of manipulation tasks", "motive"};
  app.set_version_flag("--version", MOTIVE_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  std::function<int()> run;
  for (const auto& spec : CommandTable()) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
    auto runner = std::make_shared<std::function<int()>>(spec.setup(*sub, env));
    sub->callback([&run, runner] { run = *runner; });
  }
  std::ostream& out = *env.out;
  std::ostream& err = *env.err;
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
  if (!run) return 2;
  try {
    return run();
  } catch (const CLI::ParseError& e) {
    err << "motive: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return 1;
  }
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
