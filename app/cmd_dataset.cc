// Dataset commands: import, info, ls.
#include "app/cli.h"
#include "app/progress.h"
#include "app/table.h"
#include "exporters/bundle_reader.h"
#include "reasoning/tracks.h"
#include "store/database.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iomanip>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ImportOptions {
  std::string db;
  std::string dataset;
  std::string poses = "gt";
  bool replace = false;
  int max_gap = kDefaultMaxInterpolationGap;
  bool json_output = false;
};

int RunImport(const ImportOptions& options, CommandEnv& env) {
  const fs::path root(options.dataset);
  const std::string root_name = options.dataset.empty() || options.dataset.back() == '/' ? options.dataset
                                                                                         : options.dataset + "/";
  const PoseSource source = options.poses == "csv" ? PoseSource::kTrackerCsv : PoseSource::kGroundTruth;

  // Read and check everything first: a bad file fails before the project
  // file is touched.
  DomainBundle domain_bundle;
  std::vector<DemoBundle> demos;
  try {
    domain_bundle = ReadDomainBundle(root);
    const auto ids = ListDemos(root);
    ProgressBar bar("reading", static_cast<int64_t>(ids.size()), env.progress);
    for (const auto& id : ids) {
      demos.push_back(ReadDemoBundle(root, id, domain_bundle.domain, source));
      InterpolateShortGaps(demos.back().tracks, options.max_gap);
      bar.Advance();
    }
  } catch (const BundleError& e) {
    const std::string what = e.what();
    throw CommandError(what.rfind(options.dataset, 0) == 0 ? what : root_name + what);
  }

  auto db = Database::Open(options.db, Database::Mode::kCreate);
  Transaction tx(*db);
  if (db->HasDomain() && db->ReadDomainSha256() != domain_bundle.sha256 && !options.replace)
    throw CommandError(root_name + "domain.json: the domain or its models differ from the ones in " + options.db +
                       " (use --replace to import them anyway)");
  if (!db->HasDomain() || db->ReadDomainSha256() != domain_bundle.sha256)
    db->WriteDomain(domain_bundle.domain, domain_bundle.source_json, domain_bundle.sha256);

  int added = 0, unchanged = 0, replaced = 0;
  int64_t poses = 0, interpolated = 0;
  ProgressBar bar("importing", static_cast<int64_t>(demos.size()), env.progress);
  for (auto& demo : demos) {
    const auto existing = db->ReadDemo(demo.record.info.id);
    if (existing && existing->source_sha256 == demo.record.source_sha256) {
      ++unchanged;
      bar.Advance();
      continue;
    }
    if (existing) {
      if (!options.replace)
        throw CommandError(root_name + "demos/" + demo.record.info.id + ": demo " + demo.record.info.id +
                           " is already imported and its files changed (use --replace to re-import it)");
      db->DeleteDemo(existing->id);
      ++replaced;
    } else {
      ++added;
    }
    const int64_t demo_id = db->WriteDemo(demo.record);
    db->WriteCamera(demo_id, demo.camera);
    if (demo.video) db->WriteVideo(demo_id, *demo.video);
    db->WriteTracks(demo_id, demo.tracks);
    for (const auto& track : demo.tracks.tracks)
      for (const auto& sample : track.samples) {
        poses += sample.known() ? 1 : 0;
        interpolated += sample.status == PoseStatus::kInterpolated ? 1 : 0;
      }
    bar.Advance();
  }
  tx.Commit();
  bar.Finish();

  if (options.json_output) {
    *env.out << json{{"added", added}, {"replaced", replaced}, {"unchanged", unchanged},
                     {"poses", poses}, {"interpolated", interpolated}, {"db", options.db}}
                    .dump(2)
             << "\n";
  } else {
    *env.out << "imported " << root_name << " into " << options.db << ": " << added << " demos added, " << replaced
             << " replaced, " << unchanged << " unchanged; " << poses << " poses written (" << interpolated
             << " interpolated)\n";
  }
  return 0;
}

struct InfoOptions {
  std::string db;
  bool json_output = false;
};

int RunInfo(const InfoOptions& options, CommandEnv& env) {
  auto db = Database::Open(options.db, Database::Mode::kReadOnly);
  const auto demos = db->ReadAllDemos();
  std::vector<std::string> objects;
  std::string domain_name;
  if (db->HasDomain()) {
    const Domain domain = db->ReadDomain();
    domain_name = domain.name;
    for (const auto& o : domain.objects) objects.push_back(o.name);
  }
  std::set<std::string> tasks;
  int64_t frames = 0, expected = 0, observed = 0, interpolated = 0;
  json per_demo = json::array();
  for (const auto& demo : demos) {
    if (!demo.info.task.empty()) tasks.insert(demo.info.task);
    frames += demo.info.num_frames;
    const PoseCounts counts = db->CountPoses(demo.id);
    expected += counts.expected;
    observed += counts.observed;
    interpolated += counts.interpolated;
    per_demo.push_back({{"demo", demo.info.id},
                        {"task", demo.info.task},
                        {"frames", demo.info.num_frames},
                        {"missing_pose_fraction", counts.MissingFraction()},
                        {"interpolated_pose_fraction",
                         counts.expected ? static_cast<double>(counts.interpolated) / counts.expected : 0.0}});
  }
  const double missing = expected ? 1.0 - static_cast<double>(observed) / static_cast<double>(expected) : 0.0;
  const auto runs = db->ReadRuns();
  if (options.json_output) {
    json run_list = json::array();
    for (const auto& run : runs)
      run_list.push_back({{"id", run.id}, {"method", run.method}, {"seed", run.seed}, {"status", run.status},
                          {"started_at", run.started_at}});
    *env.out << json{{"db", options.db},
                     {"domain", domain_name},
                     {"demos", demos.size()},
                     {"tasks", tasks.size()},
                     {"frames", frames},
                     {"objects", objects},
                     {"poses", observed + interpolated},
                     {"missing_pose_fraction", missing},
                     {"interpolated_pose_fraction", expected ? static_cast<double>(interpolated) / expected : 0.0},
                     {"runs", runs.size()},
                     {"run_list", run_list},
                     {"per_demo", per_demo}}
                    .dump(2)
             << "\n";
    return 0;
  }
  std::ostream& out = *env.out;
  out << "project " << options.db << " (schema " << db->SchemaVersion() << ")\n";
  out << "domain   " << (domain_name.empty() ? "(none)" : domain_name) << "\n";
  out << "objects  " << objects.size();
  for (size_t i = 0; i < objects.size(); ++i) out << (i ? ", " : ": ") << objects[i];
  out << "\n";
  out << "demos    " << demos.size() << " (" << tasks.size() << " tasks, " << frames << " frames)\n";
  out << std::fixed << std::setprecision(2);
  out << "poses    " << observed + interpolated << " stored; missing " << 100.0 * missing << "% of "
      << expected << " (object, frame) pairs, " << (expected ? 100.0 * interpolated / expected : 0.0)
      << "% interpolated\n";
  out << "runs     " << runs.size() << "\n";
  for (const auto& run : runs)
    out << "  run " << run.id << ": " << run.method << ", seed " << run.seed << ", " << run.status << ", "
        << run.started_at << "\n";
  if (!demos.empty()) {
    Table table({"demo", "task", "frames", "missing %", "interpolated %"});
    for (const auto& d : per_demo) {
      std::ostringstream m, i;
      m << std::fixed << std::setprecision(2) << 100.0 * d["missing_pose_fraction"].get<double>();
      i << std::fixed << std::setprecision(2) << 100.0 * d["interpolated_pose_fraction"].get<double>();
      table.AddRow({d["demo"].get<std::string>(), d["task"].get<std::string>(),
                    std::to_string(d["frames"].get<int>()), m.str(), i.str()});
    }
    out << "\n";
    table.Print(out);
  }
  return 0;
}

struct LsOptions {
  std::string db;
  std::string what = "demos";
  std::string demo;
  bool json_output = false;
};

int RunLs(LsOptions& options, CommandEnv& env) {
  auto db = Database::Open(options.db, Database::Mode::kReadOnly);
  if (options.what == "demos") {
    json rows = json::array();
    Table table({"demo", "task", "frames", "fps", "segments", "missing %", "goal"});
    for (const auto& demo : db->ReadAllDemos()) {
      const PoseCounts counts = db->CountPoses(demo.id);
      const size_t segments = db->ReadSegments(demo.id).size();
      rows.push_back({{"demo", demo.info.id}, {"task", demo.info.task}, {"frames", demo.info.num_frames},
                      {"fps", demo.info.fps}, {"segments", segments},
                      {"missing_pose_fraction", counts.MissingFraction()},
                      {"goal", demo.info.has_goal ? json(demo.info.goal) : json(nullptr)}});
      std::ostringstream fps, missing;
      fps << demo.info.fps;
      missing << std::fixed << std::setprecision(2) << 100.0 * counts.MissingFraction();
      table.AddRow({demo.info.id, demo.info.task, std::to_string(demo.info.num_frames), fps.str(),
                    std::to_string(segments), missing.str(), demo.info.has_goal ? std::to_string(demo.info.goal.size()) + " atoms" : "-"});
    }
    if (options.json_output) *env.out << rows.dump(2) << "\n";
    else table.Print(*env.out);
    return 0;
  }
  if (options.what == "runs") {
    json rows = json::array();
    Table table({"run", "method", "seed", "status", "started", "params"});
    for (const auto& run : db->ReadRuns()) {
      rows.push_back({{"id", run.id}, {"method", run.method}, {"seed", run.seed}, {"status", run.status},
                      {"started_at", run.started_at}, {"finished_at", run.finished_at},
                      {"params", json::parse(run.params_json)}, {"program_version", run.program_version}});
      table.AddRow({std::to_string(run.id), run.method, std::to_string(run.seed), run.status, run.started_at,
                    run.params_json.size() > 60 ? run.params_json.substr(0, 57) + "..." : run.params_json});
    }
    if (options.json_output) *env.out << rows.dump(2) << "\n";
    else table.Print(*env.out);
    return 0;
  }
  // segments
  if (options.demo.empty()) options.demo = env.current_demo;
  if (options.demo.empty()) throw CommandError("ls segments: name a demo (ls segments DEMO)");
  const auto demo = db->ReadDemo(options.demo);
  if (!demo) throw CommandError("ls segments: no demo \"" + options.demo + "\" in " + options.db);
  const Domain domain = db->ReadDomain();
  json rows = json::array();
  Table table({"#", "object", "start", "end", "origin", "rev"});
  const auto segments = db->ReadSegments(demo->id);
  for (size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    const ObjectModel* object = domain.FindObjectById(s.obj_id);
    const std::string name = object ? object->name : std::to_string(s.obj_id);
    const std::string origin = s.origin == SegmentOrigin::kEdited ? "edited" : "automatic";
    rows.push_back({{"index", i}, {"object", name}, {"start_frame", s.start_frame}, {"end_frame", s.end_frame},
                    {"origin", origin}, {"revision", s.revision}});
    table.AddRow({std::to_string(i), name, std::to_string(s.start_frame), std::to_string(s.end_frame), origin,
                  std::to_string(s.revision)});
  }
  if (options.json_output) *env.out << rows.dump(2) << "\n";
  else table.Print(*env.out);
  return 0;
}

}  // namespace

void AddDatasetCommands(std::vector<CommandSpec>& table) {
  table.push_back({"import", "import a dataset bundle (BOP layout + domain.json, demo.json) into the project file",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto options = std::make_shared<ImportOptions>();
                     AddDbOption(sub, options->db, env);
                     sub.add_option("DATASET", options->dataset, "the dataset folder")->required();
                     sub.add_option("--poses", options->poses, "pose source: gt (scene_gt.json) or csv (poses.csv)")
                         ->check(CLI::IsMember({"gt", "csv"}))
                         ->capture_default_str();
                     sub.add_flag("--replace", options->replace, "re-import demos (and the domain) whose files changed");
                     sub.add_option("--max-gap", options->max_gap, "interpolate missing poses over gaps up to this many frames")
                         ->check(CLI::Range(0, 1000))
                         ->capture_default_str();
                     sub.add_flag("--json", options->json_output, "print the summary as JSON");
                     return [options, &env] { return RunImport(*options, env); };
                   }});
  table.push_back({"info", "summarize the project: demos, tasks, frames, objects, missing poses, runs",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto options = std::make_shared<InfoOptions>();
                     AddDbOption(sub, options->db, env);
                     sub.add_flag("--json", options->json_output, "print as JSON");
                     return [options, &env] { return RunInfo(*options, env); };
                   }});
  table.push_back({"ls", "list demos, runs or a demo's segments",
                   [](CLI::App& sub, CommandEnv& env) -> std::function<int()> {
                     auto options = std::make_shared<LsOptions>();
                     AddDbOption(sub, options->db, env);
                     sub.add_option("WHAT", options->what, "demos, runs or segments")
                         ->check(CLI::IsMember({"demos", "runs", "segments"}))
                         ->capture_default_str();
                     sub.add_option("DEMO", options->demo, "the demo, for ls segments");
                     sub.add_flag("--json", options->json_output, "print as JSON");
                     return [options, &env] { return RunLs(*options, env); };
                   }});
}

}  // namespace motive
