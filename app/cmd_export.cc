// export: decisions and goals of a run, the goal as PDDL for another
// kitchen, and poses back to BOP.
#include "app/atoms_commands.h"
#include "app/cli.h"
#include "app/table.h"
#include "app/overlay_commands.h"
#include "app/pipeline.h"
#include "exporters/bop_export.h"
#include "exporters/bundle_reader.h"
#include "exporters/decisions_export.h"
#include "exporters/output_files.h"
#include "exporters/pddl.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;

std::string ReadTextFile(const std::string& path, const std::string& command, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(command + ": " + path + ": " + (fs::exists(path) ? "cannot be read" : "missing") + " (" + what + ")");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ExportTableOptions {
  std::string db, demo, format = "json", output;
  int64_t run = 0;
  bool force = false;
};

int RunExportTable(const ExportTableOptions& o, CommandEnv& env, bool goals_only) {
  const std::string command = goals_only ? "export goals" : "export decisions";
  RefuseProjectFileAsOutput(o.output, o.db, command);
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  const auto demos = SelectDemos(*db, o.demo, true, "export");
  // Each demo from the newest complete run that covers it, unless --run names one.
  const RunCoverage coverage = goals_only ? RunCoverage::kGoal : RunCoverage::kAny;
  const std::vector<DemoRun> demo_runs = FindDemoRuns(*db, env, o.run, demos, coverage, command);
  if (demo_runs.empty() && o.run <= 0) {
    if (!o.demo.empty()) SelectDemoRun(*db, env, 0, demos.at(0), coverage, command);  // throws, saying what to run
    throw CommandError(command + ": no complete run " + (goals_only ? "has a goal for" : "covers") +
                       " any demo of " + db->path() + " (" + ReasonHintForUncovered(*db, env, "", coverage) + ")");
  }
  const RunRecord top = o.run > 0 ? ReadNamedRun(*db, env, o.run, command) : NewestRun(demo_runs);
  std::map<int64_t, RunRecord> runs;
  std::map<int64_t, std::vector<DemoRecord>> demos_of_run;
  for (const auto& r : demo_runs) {
    runs[r.run.id] = r.run;
    demos_of_run[r.run.id].push_back(r.demo);
  }
  // One export per run, its demo entries put back in the order of the demos.
  nlohmann::json run_list = nlohmann::json::array();
  std::map<std::string, nlohmann::json> entries;
  for (const auto& [id, run_demos] : demos_of_run) {
    nlohmann::json part = DecisionsJson(*db, runs[id], run_demos);
    run_list.push_back(part["run"]);
    for (auto& d : part["demos"]) {
      const std::string name = d["demo"].get<std::string>();
      entries[name] = std::move(d);
    }
  }
  nlohmann::json decisions = DecisionsJson(*db, top, {});
  decisions["runs"] = run_list;
  for (const auto& demo : demos)
    if (const auto it = entries.find(demo.info.id); it != entries.end()) decisions["demos"].push_back(it->second);
  std::string text;
  if (o.format == "csv") {
    text = goals_only ? GoalsCsv(decisions) : DecisionsCsv(decisions);
  } else {
    if (goals_only) {
      nlohmann::json goals = {{"format", "motive.goals/1"},
                              {"run", decisions["run"]},
                              {"runs", decisions["runs"]},
                              {"demos", nlohmann::json::array()}};
      for (auto& d : decisions["demos"]) {
        nlohmann::json g = {{"demo", d["demo"]}, {"task", d["task"]}, {"goal", d["goal"]}, {"run", d["run"]}};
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
    std::string run_ids;
    for (const auto& [id, run] : runs) run_ids += (run_ids.empty() ? "" : ", ") + std::to_string(id);
    if (runs.empty()) run_ids = std::to_string(top.id);
    const std::string demos_written = Counted(static_cast<long long>(decisions["demos"].size()), "demo");
    if (runs.size() > 1)
      *env.err << "wrote " << o.output << " (" << demos_written << ", from runs " << run_ids << ")\n";
    else
      *env.err << "wrote " << o.output << " (run " << run_ids << ", " << demos_written << ")\n";
  }
  return 0;
}

void AddTableOptions(CLI::App& sub, ExportTableOptions& o, CommandEnv& env) {
  AddDbOption(sub, o.db, env);
  sub.add_option("--run", o.run, "the run (default: for each demo, the newest complete run that covers it)");
  sub.add_option("--demo", o.demo, "one demo (default: all)");
  sub.add_option("--format", o.format, "the output's format")
      ->check(CLI::IsMember({"json", "csv"}))
      ->capture_default_str();
  sub.add_option("-o,--output", o.output, "the output file (default: standard output)");
  sub.add_flag("--force", o.force, "overwrite an existing output file");
}

// --------------------------------------------------------------- export pddl

struct ExportPddlOptions {
  std::string db, demo, env_file, state_file, output;
  int64_t run = 0;
  bool force = false;
};

int RunExportPddl(const ExportPddlOptions& o, CommandEnv& env) {
  const auto [demo, run, goal] = ReadDemoGoal(o.db, o.demo, o.run, env, "export pddl",
                                              "export pddl DEMO --env OTHER/domain.json -o DIR");
  if (goal.stale) {
    auto db = Database::Open(o.db, Database::Mode::kReadOnly);
    *env.err << "warning: the goal of demo " << demo.info.id << " in run " << run.id
             << " is stale: segments were edited since (to update it: " << ReasonHintForRun(*db, env, run, demo, o.run > 0)
             << ")\n";
  }
  if (goal.atoms.empty()) *env.err << "warning: the recognized goal of demo " << demo.info.id << " is empty\n";

  const Domain kitchen = ParseDomainJson(ReadTextFile(o.env_file, "export pddl", "the other kitchen's domain.json"), o.env_file);
  const KitchenState state =
      o.state_file.empty()
          ? DefaultKitchenState(kitchen)
          : ParseStateJson(ReadTextFile(o.state_file, "export pddl", "the state file"), o.state_file, kitchen);
  PddlExportSource source{demo.info.id, run.id, run.method, o.db, o.env_file, o.state_file};
  const PddlFiles files = MakePddlExport(kitchen, state, goal.atoms, source);
  for (const char* name : {"domain.pddl", "problem.pddl"})
    RefuseProjectFileAsOutput((fs::path(o.output) / name).string(), o.db, "export pddl");
  WritePddlFiles(o.output, files, o.force);
  *env.err << "wrote " << (fs::path(o.output) / "domain.pddl").string() << " and "
           << (fs::path(o.output) / "problem.pddl").string() << " (demo " << demo.info.id << ", run " << run.id
           << ", " << goal.atoms.size() << " goal atoms)\n";

  // Check the files as a reader would see them: parse them back and plan.
  const StripsDomain parsed_domain = ParsePddlDomain(files.domain_text, "domain.pddl");
  const StripsProblem parsed_problem = ParsePddlProblem(files.problem_text, "problem.pddl", parsed_domain);
  const TaskPlanResult plan = SolveTaskPlan(parsed_domain, parsed_problem);
  if (plan.status == TaskPlanStatus::kSolved)
    *env.err << "a plan of " << plan.plan.size() << " actions reaches the goal from the given state (motive plan "
             << o.output << ")\n";
  else
    *env.err << "warning: no plan reaches the goal from the given state: " << plan.reason << "\n";
  return 0;
}

// ---------------------------------------------------------------- export bop

struct ExportBopOptions {
  std::string db, demo, output;
  bool all = false, force = false, observed_only = false;
};

int RunExportBop(ExportBopOptions o, CommandEnv& env) {
  if (o.demo.empty() && !o.all) o.demo = env.current_demo;
  if (o.output.empty()) throw UsageError("export bop: no output folder given (-o DIR)");
  if (o.demo.empty() && !o.all) throw UsageError("export bop: name a demo (export bop DEMO) or use --all");
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  const auto demos = SelectDemos(*db, o.demo, o.all, "export bop");
  const fs::path root(o.output);
  if (fs::exists(root) && !fs::is_directory(root)) throw CommandError("export bop: " + o.output + ": exists and is not a folder");
  const BopExportOptions options{o.observed_only};

  // Every file is made before any is written, so that a refusal or an error
  // leaves the folder as it was.
  std::vector<std::pair<fs::path, std::string>> outputs;
  std::string results = BopResultsHeader();
  int64_t poses = 0;
  for (const auto& demo : demos) {
    const DemoTracks tracks = db->ReadTracks(demo.id);
    const DemoCamera camera = db->ReadCamera(demo.id);
    if (camera.frames.empty()) throw CommandError("export bop: demo " + demo.info.id + " has no camera in " + o.db);
    const long scene_id = SceneIdOfDemo(demo.info.id);
    const fs::path folder = root / "demos" / demo.info.id;
    const std::string rows = BopResultsRows(scene_id, tracks, camera, options);
    outputs.emplace_back(folder / "scene_gt.json", SceneGtJson(tracks, camera, options));
    outputs.emplace_back(folder / "scene_camera.json", SceneCameraJson(camera));
    outputs.emplace_back(folder / "poses.csv", BopResultsHeader() + rows);
    results += rows;
    for (const auto& track : tracks.tracks)
      for (const auto& sample : track.samples)
        poses += (o.observed_only ? sample.status == PoseStatus::kObserved : sample.known()) ? 1 : 0;
  }
  outputs.emplace_back(root / "results.csv", results);
  for (const auto& [path, text] : outputs) RefuseProjectFileAsOutput(path.string(), o.db, "export bop");
  // All of them or none, the folders made only if they are written.
  OutputFiles files(o.force, /*create_folders=*/true);
  for (auto& [path, text] : outputs) {
    try {
      files.Add(path.string(), std::move(text));
    } catch (const std::runtime_error& e) {
      throw CommandError(std::string("export bop: ") + e.what());
    }
  }
  files.Write();
  *env.err << "wrote " << demos.size() << " BOP scene" << (demos.size() == 1 ? "" : "s") << " (" << poses
           << (o.observed_only ? " observed" : " known") << " poses) and " << (root / "results.csv").string() << "\n";
  return 0;
}

}  // namespace

void AddExportCommands(std::vector<CommandSpec>& table) {
  table.push_back({"export",
                   "export a run's decisions or goals (JSON, CSV), a goal as PDDL, poses as BOP files, the "
                   "reasoning drawn over a demo's video (MP4)",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     sub.require_subcommand(1);
                     auto decisions = std::make_shared<ExportTableOptions>();
                     auto goals = std::make_shared<ExportTableOptions>();
                     auto pddl = std::make_shared<ExportPddlOptions>();
                     auto bop = std::make_shared<ExportBopOptions>();
                     CLI::App* d = sub.add_subcommand("decisions", "per-segment decisions with all their evidence (FORMATS.md)");
                     AddTableOptions(*d, *decisions, env);
                     CLI::App* g = sub.add_subcommand("goals", "the recognized goal of each demo");
                     AddTableOptions(*g, *goals, env);
                     CLI::App* p = sub.add_subcommand(
                         "pddl", "a demo's recognized goal as a PDDL domain and problem for another kitchen");
                     AddDbOption(*p, pddl->db, env);
                     p->add_option("demo", pddl->demo, "the demo (in the shell: the current one)");
                     p->add_option("--env", pddl->env_file, "the other kitchen's domain.json")->required();
                     p->add_option("--state", pddl->state_file,
                                   "where the other kitchen's objects are (motive.state/1; default: all in its workspace)");
                     p->add_option("--run", pddl->run, "the run (default: the newest complete run with a goal for the demo)");
                     p->add_option("-o,--output", pddl->output, "the output folder (domain.pddl, problem.pddl)")->required();
                     p->add_flag("--force", pddl->force, "overwrite existing files");
                     CLI::App* b = sub.add_subcommand(
                         "bop", "poses (interpolated ones included) as BOP scene_gt.json, scene_camera.json and results CSV");
                     AddDbOption(*b, bop->db, env);
                     b->add_option("demo", bop->demo, "the demo (or --all)");
                     b->add_flag("--all", bop->all, "every demo");
                     b->add_option("-o,--output", bop->output, "the output folder")->required();
                     b->add_flag("--observed-only", bop->observed_only, "leave out interpolated poses");
                     b->add_flag("--force", bop->force, "overwrite existing files");
                     const VideoExportHook video = AddVideoExport(sub, env);  // app/cmd_overlay.cc
                     const AtomsExportHook atoms = AddAtomsExport(sub, env);  // app/cmd_atoms.cc
                     return [&sub, d, g, p, b, decisions, goals, pddl, bop, video, atoms, &env]() -> int {
                       if (sub.got_subcommand(video.sub)) return video.run();
                       if (sub.got_subcommand(atoms.sub)) return atoms.run();
                       if (sub.got_subcommand(d)) return RunExportTable(*decisions, env, false);
                       if (sub.got_subcommand(g)) return RunExportTable(*goals, env, true);
                       if (sub.got_subcommand(p)) return RunExportPddl(*pddl, env);
                       if (sub.got_subcommand(b)) return RunExportBop(*bop, env);
                       throw UsageError("export: name what to export (decisions, goals, pddl, bop, video, atoms)");
                     };
                   }});
  // The demo the verbs name (completion offers the project's; the shell's context fills pddl's).
  table.back().verb_args = {{"pddl", {{"DEMO", ArgKind::kDemo, true}}},
                            {"bop", {{"DEMO", ArgKind::kDemo}}},
                            {"video", {{"DEMO", ArgKind::kDemo}}}};
  table.back().verb_args["atoms"] = AtomsExportArgs();
}

}  // namespace motive
