// export: decisions and goals of a run (more formats join this command).
#include "app/cli.h"
#include "app/pipeline.h"
#include "exporters/decisions_export.h"

namespace motive {
namespace {

struct ExportTableOptions {
  std::string db, demo, format = "json", output;
  int64_t run = 0;
  bool force = false;
};

int RunExportTable(const ExportTableOptions& o, CommandEnv& env, bool goals_only) {
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  const RunRecord run = SelectRun(*db, o.run, goals_only ? "export goals" : "export decisions");
  const auto demos = SelectDemos(*db, o.demo, true, "export");
  nlohmann::json decisions = DecisionsJson(*db, run, demos);
  std::string text;
  if (o.format == "csv") {
    text = goals_only ? GoalsCsv(decisions) : DecisionsCsv(decisions);
  } else {
    if (goals_only) {
      nlohmann::json goals = {{"format", "motive.goals/1"}, {"run", decisions["run"]}, {"demos", nlohmann::json::array()}};
      for (auto& d : decisions["demos"]) {
        nlohmann::json g = {{"demo", d["demo"]}, {"task", d["task"]}, {"goal", d["goal"]}};
        if (d.contains("true_goal")) g["true_goal"] = d["true_goal"];
        goals["demos"].push_back(g);
      }
      decisions = goals;
    }
    text = decisions.dump(2) + "\n";
  }
  if (o.output.empty() || o.output == "-") {
    *env.out << text;
  } else {
    WriteOutputFile(o.output, text, o.force);
    *env.err << "wrote " << o.output << " (run " << run.id << ", " << decisions["demos"].size() << " demos)\n";
  }
  return 0;
}

void AddTableOptions(CLI::App& sub, ExportTableOptions& o, CommandEnv& env) {
  AddDbOption(sub, o.db, env);
  sub.add_option("--run", o.run, "the run (default: the newest complete run)");
  sub.add_option("--demo", o.demo, "one demo (default: all)");
  sub.add_option("--format", o.format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  sub.add_option("-o,--output", o.output, "the output file (default: standard output)");
  sub.add_flag("--force", o.force, "overwrite an existing output file");
}

}  // namespace

void AddExportCommands(std::vector<CommandSpec>& table) {
  table.push_back({"export", "export a run's decisions or goals (JSON, CSV)",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     sub.require_subcommand(1);
                     auto decisions = std::make_shared<ExportTableOptions>();
                     auto goals = std::make_shared<ExportTableOptions>();
                     CLI::App* d = sub.add_subcommand("decisions", "per-segment decisions with all their evidence (FORMATS.md)");
                     AddTableOptions(*d, *decisions, env);
                     CLI::App* g = sub.add_subcommand("goals", "the recognized goal of each demo");
                     AddTableOptions(*g, *goals, env);
                     return [&sub, d, g, decisions, goals, &env]() -> int {
                       if (sub.got_subcommand(d)) return RunExportTable(*decisions, env, false);
                       if (sub.got_subcommand(g)) return RunExportTable(*goals, env, true);
                       throw CommandError("export: name what to export (decisions, goals)");
                     };
                   }});
}

}  // namespace motive
