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
#include "exporters/sha256.h"
#include "render/mesh_io.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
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
  bool all = false, force = false, observed_only = false, no_video = false;
};

/// The demo's video as it was imported, for the bundle: (name in the demo
/// folder, bytes) per file; a video file as rgb.EXT, an image sequence as
/// rgb/NAME. Refused, naming the file, when it is gone or changed.
std::vector<std::pair<std::string, std::string>> VideoFiles(const VideoRecord& video, const std::string& demo) {
  const std::string advice = " (export bop --no-video leaves the videos out)";
  std::vector<std::pair<std::string, std::string>> files;
  const fs::path path(video.path);
  std::error_code error;
  if (video.codec == "images") {
    if (!fs::is_directory(path, error))
      throw CommandError("export bop: demo " + demo + ": its frames " + video.path + " are gone" + advice);
    std::vector<fs::path> frames;
    for (const auto& entry : fs::directory_iterator(path, error))
      if (entry.is_regular_file()) frames.push_back(entry.path());
    std::sort(frames.begin(), frames.end());
    if (static_cast<int>(frames.size()) != video.frame_count)
      throw CommandError("export bop: demo " + demo + ": " + video.path + " has " + std::to_string(frames.size()) +
                         " files, the project " + std::to_string(video.frame_count) + " frames" + advice);
    for (const auto& frame : frames)
      files.emplace_back("rgb/" + frame.filename().string(), ReadTextFile(frame.string(), "export bop", "a frame of demo " + demo));
    return files;
  }
  if (!fs::is_regular_file(path, error))
    throw CommandError("export bop: demo " + demo + ": its video " + video.path + " is gone" + advice);
  std::string bytes = ReadTextFile(video.path, "export bop", "the video of demo " + demo);
  if (Sha256Hex(bytes) != video.sha256)
    throw CommandError("export bop: demo " + demo + ": its video " + video.path + " changed since it was imported" + advice);
  const std::string extension = path.extension().string();
  files.emplace_back("rgb" + (extension.empty() ? std::string(".mp4") : extension), std::move(bytes));
  return files;
}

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
  // A bundle that imports again (FORMATS.md): the domain and its models first.
  const Domain domain = db->ReadDomain();
  try {
    outputs.emplace_back(root / "domain.json", ExportedDomainJson(db->ReadDomainSourceJson()));
    outputs.emplace_back(root / "models" / "models_info.json", ModelsInfoJson(domain));
    for (const auto& object : domain.objects) {
      char name[32];
      std::snprintf(name, sizeof(name), "obj_%06d.ply", object.obj_id);
      outputs.emplace_back(root / "models" / name, PlyMeshText(object.mesh, 1000.0, name));
    }
  } catch (const std::exception& e) {
    throw CommandError(std::string("export bop: ") + e.what());
  }
  std::string results = BopResultsHeader();
  int64_t poses = 0, videos = 0;
  std::optional<std::pair<int, int>> image_size;  // camera.json's, where every demo has one size
  bool one_size = true;
  for (const auto& demo : demos) {
    const DemoTracks tracks = db->ReadTracks(demo.id);
    const DemoCamera camera = db->ReadCamera(demo.id);
    if (camera.frames.empty()) throw CommandError("export bop: demo " + demo.info.id + " has no camera in " + o.db);
    const long scene_id = SceneIdOfDemo(demo.info.id);
    const fs::path folder = root / "demos" / demo.info.id;
    const std::string rows = BopResultsRows(scene_id, tracks, camera, options);
    std::string video_name;
    if (!o.no_video)
      if (const auto video = db->ReadVideo(demo.id)) {
        for (auto& [name, bytes] : VideoFiles(*video, demo.info.id)) outputs.emplace_back(folder / name, std::move(bytes));
        video_name = video->codec == "images" ? "rgb" : outputs.back().first.filename().string();
        ++videos;
      }
    if (!image_size) image_size.emplace(demo.width, demo.height);
    one_size = one_size && *image_size == std::make_pair(demo.width, demo.height);
    outputs.emplace_back(folder / "demo.json", DemoJson(demo.info, video_name));
    outputs.emplace_back(folder / "scene_gt.json", SceneGtJson(tracks, camera, options));
    outputs.emplace_back(folder / "scene_camera.json", SceneCameraJson(camera));
    outputs.emplace_back(folder / "poses.csv", BopResultsHeader() + rows);
    // With every known pose exported, their statuses go too, so that the bundle imports as it is here.
    if (!o.observed_only)
      outputs.emplace_back(folder / "pose_status.json", PoseStatusJson(tracks, camera, demo.track_filter_json));
    results += rows;
    for (const auto& track : tracks.tracks)
      for (const auto& sample : track.samples)
        poses += (o.observed_only ? sample.status == PoseStatus::kObserved : sample.known()) ? 1 : 0;
  }
  outputs.emplace_back(root / "results.csv", results);
  // The image size of demos without a video: camera.json's where they share one (else 2·cx × 2·cy,
  // FORMATS.md, which the export's cam_K keeps).
  if (image_size && one_size)
    outputs.emplace_back(root / "camera.json", "{\"width\": " + std::to_string(image_size->first) +
                                                    ", \"height\": " + std::to_string(image_size->second) + "}\n");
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
           << (o.observed_only ? " observed" : " known") << " poses" << (o.observed_only ? "" : " with their statuses")
           << ", " << videos << (videos == 1 ? " video" : " videos") << "), domain.json, models/ and "
           << (root / "results.csv").string() << ": a bundle that motive import reads\n";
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
                         "bop", "a bundle that imports again: poses (interpolated ones included, with their statuses) as BOP "
                         "scene_gt.json, scene_camera.json and results CSV, demo.json, the video, domain.json, models/");
                     AddDbOption(*b, bop->db, env);
                     b->add_option("demo", bop->demo, "the demo (or --all)");
                     b->add_flag("--all", bop->all, "every demo");
                     b->add_option("-o,--output", bop->output, "the output folder")->required();
                     b->add_flag("--observed-only", bop->observed_only, "leave out interpolated poses");
                     b->add_flag("--no-video", bop->no_video, "leave out the demos' videos");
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
