// Dataset commands: import, info, ls.
#include "app/cli.h"
#include "app/pipeline.h"
#include "app/progress.h"
#include "app/table.h"
#include "exporters/bundle_reader.h"
#include "reasoning/parallel.h"
#include "reasoning/symmetry.h"
#include "reasoning/text_format.h"
#include "reasoning/track_filter.h"
#include "reasoning/tracks.h"
#include "store/database.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <limits>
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
  std::vector<std::string> set;  ///< filter_NAME=VALUE
  bool json_output = false;
  std::string split;   ///< BOP layout: the split folder, e.g. "test"
  std::string domain;  ///< BOP layout: domain.json
  std::string demos;   ///< BOP layout: demos.json (optional)
  int jobs = 0;        ///< demos read and filtered in parallel; 0: all cores
};

/// The dataset's layout from --split, --domain and --demos: usage errors
/// for a combination that names no layout.
DatasetLayout LayoutFrom(const ImportOptions& options) {
  if (options.split.empty()) {
    if (!options.domain.empty() || !options.demos.empty())
      throw UsageError("import: --domain and --demos read a BOP dataset's split: give --split SPLIT too");
    return DatasetLayout();
  }
  const std::string& split = options.split;
  if (split == "." || split == ".." || split.find('/') != std::string::npos)
    throw UsageError("import --split " + split + ": name a folder of the dataset (test, train_pbr, ...)");
  if (options.domain.empty())
    throw UsageError("import --split " + split +
                     ": name the domain with --domain FILE (a BOP dataset has no domain.json of ours)");
  DatasetLayout layout = BopLayout(split, options.domain);
  layout.demos_file = options.demos;
  return layout;
}

/// BOP layout: the note on the scenes demos.json leaves out (imported with
/// the defaults); empty when it has them all.
std::string DefaultsNote(const ImportOptions& options, const DatasetLayout& layout, const std::vector<std::string>& ids) {
  long long without = 0;
  for (const auto& id : ids) without += layout.demo_entries.count(id) ? 0 : 1;
  if (without == 0) return {};
  std::ostringstream fps;
  fps << kBopDefaultFps;
  const std::string scenes = Counted(without, "scene");
  return "note: " +
         (options.demos.empty() ? "no --demos: " + scenes
                                : scenes + " of " + std::to_string(ids.size()) + " not in " + options.demos + ":") +
         " imported with fps " + fps.str() + ", no task and no goal\n";
}

/// The track filter's parameters from --set filter_NAME=VALUE assignments.
/// An unknown name, a malformed assignment or a value out of range is a usage
/// error (exit 2) that names the assignment.
ParamSet FilterParamsFrom(const std::vector<std::string>& assignments) {
  ParamSet params = TrackFilterParams().ToParamSet();
  std::string names;
  for (const auto& spec : params.List()) names += (names.empty() ? "" : ", ") + spec.name;
  for (const auto& assignment : assignments) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CLI::ValidationError("--set " + assignment, "expected NAME=VALUE (import takes " + names + ")");
    const std::string name = assignment.substr(0, eq);
    if (!params.Has(name))
      throw CLI::ValidationError("--set " + assignment,
                                 "unknown track filter parameter \"" + name + "\" (import takes " + names + ")");
    try {
      params.SetFromString(name, assignment.substr(eq + 1));
    } catch (const std::exception& e) {
      throw UsageError("--set " + assignment + ": " + e.what());
    }
  }
  return params;
}

json ParamsJson(const ParamSet& params) {
  json out = json::object();
  for (const auto& spec : params.List()) out[spec.name] = spec.value;
  return out;
}

/// How the filter parameters a demo was imported with differ from `now`;
/// empty when they are the same. A parameter the stored set lacks (one added
/// since) counts as its default.
std::string FilterDifference(const std::string& stored_json, const ParamSet& now) {
  json stored;
  try {
    stored = json::parse(stored_json);
  } catch (const json::exception&) {
    stored = json::object();
  }
  if (!stored.is_object() || stored.empty())
    return "it was imported without track filtering (by a motive of schema version 2)";
  const ParamSet defaults = TrackFilterParams().ToParamSet();
  std::string differences;
  auto add = [&](const std::string& text) { differences += (differences.empty() ? "" : ", ") + text; };
  auto text_of = [](double value) {
    std::ostringstream s;
    s << value;
    return s.str();
  };
  for (const auto& spec : now.List()) {
    const auto it = stored.find(spec.name);
    const double before = it != stored.end() && it->is_number() ? it->get<double>() : defaults.Get(spec.name);
    if (before != spec.value) add(spec.name + " " + text_of(before) + " then, " + text_of(spec.value) + " now");
  }
  for (const auto& [name, value] : stored.items())
    if (!now.Has(name)) add(name + " " + value.dump() + " then, unknown now");
  return differences.empty() ? std::string() : "its track filter parameters differ: " + differences;
}

bool SameSymmetries(const ObjectSymmetries& a, const ObjectSymmetries& b) {
  if (a.continuous.size() != b.continuous.size() || a.discrete.size() != b.discrete.size()) return false;
  for (size_t i = 0; i < a.continuous.size(); ++i)
    if (!a.continuous[i].axis.isApprox(b.continuous[i].axis, 1e-9) ||
        (a.continuous[i].offset - b.continuous[i].offset).norm() > 1e-9)
      return false;
  for (size_t i = 0; i < a.discrete.size(); ++i)
    if ((a.discrete[i].matrix() - b.discrete[i].matrix()).cwiseAbs().maxCoeff() > 1e-9) return false;
  return true;
}

/// Filters one demo's tracks as import does (gross errors out, then short gaps interpolated), unless its bundle
/// gives the statuses (`export bop`): those are kept. Fills the record's track filter JSON; returns the number of
/// observations rejected.
int FilterDemo(const Domain& domain, const TrackFilterParams& filter_params, const std::string& filter_json,
               int max_gap, DemoBundle& demo) {
  int rejected = 0;
  if (demo.statuses_given) {
    // A bundle of `export bop`: its poses keep the statuses they had (filtered, interpolated or
    // corrected there), and no filter runs again over them.
    for (const auto& track : demo.tracks.tracks) rejected += static_cast<int>(track.rejected.size());
    demo.record.track_filter_json = demo.given_track_filter_json;
  } else {
    // Gross errors out first, so that interpolation covers their frames.
    for (const auto& summary : FilterTracks(domain, demo.tracks, filter_params)) rejected += summary.rejected;
    demo.record.track_filter_json = filter_json;
    InterpolateShortGaps(demo.tracks, max_gap);
  }
  return rejected;
}

int RunImport(const ImportOptions& options, CommandEnv& env) {
  const fs::path root(options.dataset);
  const std::string root_name = options.dataset.empty() || options.dataset.back() == '/' ? options.dataset
                                                                                         : options.dataset + "/";
  // --poses gt, csv, or a results file for the whole dataset (anything else; it must exist).
  const bool results_file = options.poses != "gt" && options.poses != "csv";
  const PoseSource source = results_file            ? PoseSource::kResultsFile
                            : options.poses == "csv" ? PoseSource::kTrackerCsv
                                                     : PoseSource::kGroundTruth;
  DatasetLayout layout = LayoutFrom(options);
  const ParamSet filter_set = FilterParamsFrom(options.set);
  const TrackFilterParams filter_params = TrackFilterParams::FromParamSet(filter_set);
  const std::string filter_json = ParamsJson(filter_set).dump();

  // Read and check everything first: a bad file fails before the project
  // file is touched.
  DomainBundle domain_bundle;
  std::vector<DemoBundle> demos;
  std::vector<int> rejected_of;  // per demo: observations the filter rejected
  DatasetResults results;
  std::string notes;  // what the results file leaves out
  try {
    domain_bundle = ReadDomainBundle(root, layout);
    const auto ids = ListDemos(root, layout);
    if (layout.bop && !options.demos.empty()) ReadDemosFile(options.demos, ids, &layout);
    if (results_file) {
      results = ReadDatasetResults(options.poses, options.poses, domain_bundle.domain, ids, layout.demos);
      int without = 0;
      for (const auto& id : ids) without += results.scenes.count(id) ? 0 : 1;
      // A sparse run may leave demos out: they are imported with no observation, and said so.
      // Said once the import has succeeded (a failing import writes its one error line only).
      if (without > 0)
        notes += "warning: " + options.poses + " has no rows for " + Counted(without, "demo") + " of " +
                 std::to_string(ids.size()) + "; imported without observations\n";
      if (results.skipped_rows > 0) {
        std::string list;
        for (const long long obj_id : results.skipped_obj_ids) list += (list.empty() ? "" : ", ") + std::to_string(obj_id);
        notes += "note: " + options.poses + ": skipped " + Counted(results.skipped_rows, "row") +
                 " of obj_ids not in " + (options.domain.empty() ? std::string("domain.json") : options.domain) +
                 " (" + list + ")\n";
      }
    }
    if (layout.bop) notes += DefaultsNote(options, layout, ids);
    // Demos are read, checked and filtered in parallel, each into its own slot; what they say is taken in id
    // order, and the first demo in id order that fails is the one reported, as when they were read one by one.
    ProgressBar bar("reading", static_cast<int64_t>(ids.size()), env.progress);
    demos.resize(ids.size());
    rejected_of.assign(ids.size(), 0);
    std::vector<std::exception_ptr> failure(ids.size());
    std::atomic<size_t> first_failed{ids.size()};  // no demo after it needs reading
    const int jobs = JobsOrAllCores(options.jobs);
    ParallelFor(ids.size(), jobs, [&](size_t k) {
      if (k > first_failed.load()) return;
      try {
        demos[k] =
            ReadDemoBundle(root, ids[k], domain_bundle.domain, source, results_file ? &results : nullptr, layout);
        rejected_of[k] = FilterDemo(domain_bundle.domain, filter_params, filter_json, options.max_gap, demos[k]);
      } catch (...) {
        failure[k] = std::current_exception();
        size_t seen = first_failed.load();
        while (k < seen && !first_failed.compare_exchange_weak(seen, k)) {
        }
      }
      bar.Advance();
    });
    if (first_failed.load() < ids.size()) std::rethrow_exception(failure[first_failed.load()]);
    size_t without_video = 0;
    std::string video_note;  // the first scene's, as the example
    for (const DemoBundle& demo : demos)
      if (!demo.video_note.empty() && without_video++ == 0) video_note = demo.video_note;
    if (without_video == 1) notes += "note: " + root_name + video_note + "\n";
    if (without_video > 1)
      notes += "note: " + Counted(static_cast<long long>(without_video), "scene") + " imported without video, e.g. " +
               root_name + video_note + "\n";
  } catch (const BundleError& e) {
    // Files outside the dataset folder (results, --domain, --demos) are named as given.
    const std::string what = e.what();
    auto names = [&](const std::string& file) { return !file.empty() && what.rfind(file + ":", 0) == 0; };
    const bool named = what.rfind(options.dataset, 0) == 0 || (results_file && names(options.poses)) ||
                       names(options.domain) || names(options.demos);
    throw CommandError(named ? what : root_name + what);
  }

  auto db = Database::Open(options.db, Database::Mode::kCreate);
  // What the import was writing when it failed: the message names it.
  std::string writing = "the domain";
  int added = 0, unchanged = 0, replaced = 0;
  int64_t poses = 0, interpolated = 0, rejected = 0;
  ProgressBar bar("importing", static_cast<int64_t>(demos.size()), env.progress);
  try {
    Transaction tx(*db);
    if (db->HasDomain() && db->ReadDomainSha256() != domain_bundle.sha256 && !options.replace)
      throw CommandError((layout.domain_file.empty() ? root_name + "domain.json" : layout.domain_file) +
                         ": the domain or its models differ from the ones in " + options.db +
                         " (use --replace to import them anyway)");
    if (!db->HasDomain() || db->ReadDomainSha256() != domain_bundle.sha256) {
      db->WriteDomain(domain_bundle.domain, domain_bundle.source_json, domain_bundle.sha256);
    } else {
      // The same files, imported before this program read their symmetries
      // (a project made with schema version 2): fill them in.
      const Domain stored = db->ReadDomain();
      bool same = stored.objects.size() == domain_bundle.domain.objects.size();
      for (size_t i = 0; same && i < stored.objects.size(); ++i) {
        const ObjectModel* object = domain_bundle.domain.FindObjectById(stored.objects[i].obj_id);
        same = object != nullptr && SameSymmetries(object->symmetries, stored.objects[i].symmetries);
      }
      if (!same) db->WriteDomain(domain_bundle.domain, domain_bundle.source_json, domain_bundle.sha256);
    }

    for (size_t k = 0; k < demos.size(); ++k) {
      auto& demo = demos[k];
      writing = "demo " + demo.record.info.id;
      const auto existing = db->ReadDemo(demo.record.info.id);
      const bool same_files = existing && existing->source_sha256 == demo.record.source_sha256;
      const std::string filter_change =
          !existing || demo.statuses_given ? "" : FilterDifference(existing->track_filter_json, filter_set);
      if (same_files && filter_change.empty()) {
        ++unchanged;
        bar.Advance();
        continue;
      }
      if (existing) {
        if (!options.replace)
          throw CommandError(root_name + layout.demos + "/" + demo.record.info.id + ": demo " + demo.record.info.id +
                             " is already imported and " +
                             (same_files ? filter_change : std::string("its files changed")) +
                             " (use --replace to re-import it)");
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
      rejected += rejected_of[k];
      bar.Advance();
    }
    writing = std::to_string(added + replaced) + (added + replaced == 1 ? " demo" : " demos");
    tx.Commit();
  } catch (const StoreError& e) {
    // The transaction is rolled back; a file this import created goes too.
    const bool removed = db->DiscardIfNewAndEmpty();
    ThrowWriteFailure(e, "importing " + writing + " into " + options.db,
                      removed ? "nothing was imported, and the new project file was removed" : "nothing was imported");
  } catch (...) {
    db->DiscardIfNewAndEmpty();
    throw;
  }
  bar.Finish();
  *env.err << notes;

  if (options.json_output) {
    *env.out << json{{"added", added},
                     {"replaced", replaced},
                     {"unchanged", unchanged},
                     {"poses", poses},
                     {"interpolated", interpolated},
                     {"rejected", rejected},
                     {"track_filter", json::parse(filter_json)},
                     {"db", options.db}}
                    .dump(2)
             << "\n";
  } else {
    *env.out << "imported " << root_name << " into " << options.db << ": " << Counted(added, "demo") << " added, " << replaced
             << " replaced, " << unchanged << " unchanged; " << poses << " poses written (" << interpolated
             << " interpolated); " << rejected << " observation" << (rejected == 1 ? "" : "s")
             << " rejected as gross errors\n";
  }
  return 0;
}

struct InfoOptions {
  std::string db;
  bool noise = false;  ///< measure the tracking noise from the stored tracks (reads every pose)
  bool json_output = false;
};

double MedianOf(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

json NumberOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

std::string Fixed(double value, int digits) { return FormatFixed(value, digits, {"-", "-", "-"}); }

/// A pose score for a table, never shown higher than it is: three decimals
/// rounded down (0.99998 is 0.999, not 1), and below 0.001 two significant
/// digits (2.4e-04).
std::string ScoreText(double score) {
  std::ostringstream s;
  if (score != 0 && std::fabs(score) < 1e-3)
    s << std::scientific << std::setprecision(1) << score;
  else
    s << std::fixed << std::setprecision(3) << std::floor(score * 1000.0) / 1000.0;
  return s.str();
}

/// What info says of one object over every demo.
struct ObjectSummary {
  int demos_present = 0;
  std::vector<double> position_sigma;  ///< m, one per demo whose noise was measured
  std::vector<double> rotation_sigma;  ///< rad
};

int RunInfo(const InfoOptions& options, CommandEnv& env) {
  auto db = Database::Open(options.db, Database::Mode::kReadOnly);
  // One snapshot: every count below comes from the same commit.
  ReadSnapshot snapshot(*db);
  const auto demos = db->ReadAllDemos();
  std::vector<std::string> objects;
  std::string domain_name;
  Domain domain;
  if (db->HasDomain()) {
    domain = db->ReadDomain();
    domain_name = domain.name;
    for (const auto& o : domain.objects) objects.push_back(o.name);
  }
  std::map<int, ObjectSummary> summaries;
  std::set<std::string> tasks;
  int64_t frames = 0, expected = 0, observed = 0, interpolated = 0, rejected = 0, observed_frames = 0;
  double min_score = std::numeric_limits<double>::infinity(), max_score = -min_score;
  json per_demo = json::array();
  for (const auto& demo : demos) {
    if (!demo.info.task.empty()) tasks.insert(demo.info.task);
    frames += demo.info.num_frames;
    const PoseCounts counts = db->CountPoses(demo.id);
    expected += counts.expected;
    observed += counts.observed;
    interpolated += counts.interpolated;
    rejected += counts.rejected;
    const std::vector<int> present = db->ReadPresentObjects(demo.id);
    json absent = json::array();
    for (const auto& object : domain.objects) {
      if (!std::binary_search(present.begin(), present.end(), object.obj_id)) {
        absent.push_back(object.name);
        continue;
      }
      ++summaries[object.obj_id].demos_present;
    }
    if (options.noise) {
      // The tracking noise, measured at rest from the stored (filtered) tracks.
      const DemoTracks tracks = db->ReadTracks(demo.id);
      for (const auto& object : domain.objects) {
        const ObjectTrack* track = tracks.FindPresent(object.obj_id);
        if (track == nullptr) continue;
        const TrackNoise noise = EstimateTrackNoise(*track, tracks.fps, object.symmetries);
        if (!noise.measured) continue;
        summaries[object.obj_id].position_sigma.push_back(noise.position_sigma);
        summaries[object.obj_id].rotation_sigma.push_back(noise.rotation_sigma);
      }
    }
    const Database::ObservedPoseStats stats = db->ReadObservedPoseStats(demo.id);
    observed_frames += stats.frames;
    if (std::isfinite(stats.min_score)) {
      min_score = std::min(min_score, stats.min_score);
      max_score = std::max(max_score, stats.max_score);
    }
    per_demo.push_back({{"demo", demo.info.id},
                        {"task", demo.info.task},
                        {"frames", demo.info.num_frames},
                        {"pose_source", demo.pose_source},
                        {"observed_frames", stats.frames},
                        {"observed_poses", counts.observed},
                        {"score_min", NumberOrNull(stats.min_score)},
                        {"score_max", NumberOrNull(stats.max_score)},
                        {"missing_pose_fraction", counts.MissingFraction()},
                        {"interpolated_pose_fraction",
                         counts.expected ? static_cast<double>(counts.interpolated) / counts.expected : 0.0},
                        {"rejected_poses", counts.rejected},
                        {"absent", absent}});
  }
  snapshot.End();
  const double missing = expected ? 1.0 - static_cast<double>(observed) / static_cast<double>(expected) : 0.0;
  json object_list = json::array();
  for (const auto& object : domain.objects) {
    const ObjectSummary& summary = summaries[object.obj_id];
    const double position_mm = 1e3 * MedianOf(summary.position_sigma);
    const double rotation_deg = MedianOf(summary.rotation_sigma) * 180.0 / M_PI;
    json entry = {{"name", object.name},
                  {"obj_id", object.obj_id},
                  {"symmetries", json::parse(SymmetriesToJson(object.symmetries))},
                  {"symmetries_text", DescribeSymmetries(object.symmetries)},
                  {"demos_present", summary.demos_present}};
    if (options.noise)
      entry["noise"] = {{"position_sigma_mm", NumberOrNull(position_mm)},
                        {"rotation_sigma_deg", NumberOrNull(rotation_deg)},
                        {"demos_measured", summary.position_sigma.size()}};
    object_list.push_back(std::move(entry));
  }
  const auto runs = db->ReadRuns();
  if (options.json_output) {
    json run_list = json::array();
    for (const auto& run : runs)
      run_list.push_back({{"id", run.id}, {"method", run.method}, {"seed", run.seed}, {"status", run.status},
                          {"started_at", run.started_at}});
    PrintJson(env, json{{"db", options.db},
                        {"domain", domain_name},
                        {"demos", demos.size()},
                        {"tasks", tasks.size()},
                        {"frames", frames},
                        {"objects", objects},
                        {"object_list", object_list},
                        {"poses", observed + interpolated},
                        {"rejected_poses", rejected},
                        {"observed_frames", observed_frames},
                        {"score_min", NumberOrNull(min_score)},
                        {"score_max", NumberOrNull(max_score)},
                        {"missing_pose_fraction", missing},
                        {"interpolated_pose_fraction", expected ? static_cast<double>(interpolated) / expected : 0.0},
                        {"runs", runs.size()},
                        {"run_list", run_list},
                        {"per_demo", per_demo}});
    return 0;
  }
  std::ostream& out = *env.out;
  out << "project " << options.db << " (schema " << db->SchemaVersion() << ")\n";
  out << "domain   " << (domain_name.empty() ? "(none)" : domain_name) << "\n";
  out << "objects  " << objects.size();
  for (size_t i = 0; i < objects.size(); ++i) out << (i ? ", " : ": ") << objects[i];
  out << "\n";
  out << "demos    " << demos.size() << " (" << Counted(static_cast<long long>(tasks.size()), "task") << ", "
      << Counted(frames, "frame") << ")\n";
  out << std::fixed << std::setprecision(2);
  out << "poses    " << observed + interpolated << " stored; missing " << 100.0 * missing << "% of "
      << expected << " (object, frame) pairs of the objects in each scene, "
      << (expected ? 100.0 * interpolated / expected : 0.0) << "% interpolated; " << rejected
      << " observation" << (rejected == 1 ? "" : "s") << " rejected as gross errors\n";
  out << "observed " << observed_frames << " of " << frames << " frames have an observed pose";
  if (std::isfinite(min_score)) out << "; scores " << ScoreText(min_score) << " .. " << ScoreText(max_score);
  out << "\n";
  out << "runs     " << runs.size() << "\n";
  for (const auto& run : runs)
    out << "  run " << run.id << ": " << run.method << ", seed " << run.seed << ", " << run.status << ", "
        << run.started_at << "\n";
  if (!domain.objects.empty()) {
    std::vector<std::string> header = {"object", "obj_id", "symmetries", "in demos"};
    if (options.noise) header.insert(header.end(), {"noise σ mm", "noise σ °"});
    Table table(header);
    for (const auto& o : object_list) {
      const std::string text = o["symmetries_text"].get<std::string>();
      std::vector<std::string> row = {o["name"].get<std::string>(), std::to_string(o["obj_id"].get<int>()),
                                      text.empty() ? "-" : text, std::to_string(o["demos_present"].get<int>())};
      if (options.noise) {
        const json& noise = o["noise"];
        row.push_back(noise["position_sigma_mm"].is_number() ? Fixed(noise["position_sigma_mm"].get<double>(), 1) : "-");
        row.push_back(noise["rotation_sigma_deg"].is_number() ? Fixed(noise["rotation_sigma_deg"].get<double>(), 2) : "-");
      }
      table.AddRow(row);
    }
    out << "\n";
    table.Print(out);
    if (options.noise)
      out << "(noise σ: per axis, the median over the demos of the spread of the observed poses while the object "
             "rests; rotation modulo its symmetries)\n";
  }
  if (!demos.empty()) {
    Table table({"demo", "task", "frames", "observed", "scores", "missing %", "interpolated %", "rejected", "absent"});
    for (const auto& d : per_demo) {
      std::string absent;
      for (const auto& name : d["absent"]) absent += (absent.empty() ? "" : ", ") + name.get<std::string>();
      const std::string scores = d["score_min"].is_number() ? ScoreText(d["score_min"].get<double>()) + ".." +
                                                                  ScoreText(d["score_max"].get<double>())
                                                            : "-";
      table.AddRow({d["demo"].get<std::string>(), d["task"].get<std::string>(),
                    std::to_string(d["frames"].get<int>()), std::to_string(d["observed_frames"].get<int64_t>()), scores,
                    Fixed(100.0 * d["missing_pose_fraction"].get<double>(), 2),
                    Fixed(100.0 * d["interpolated_pose_fraction"].get<double>(), 2),
                    std::to_string(d["rejected_poses"].get<int64_t>()), absent.empty() ? "-" : absent});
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

int RunLs(LsOptions options, CommandEnv& env) {
  auto db = Database::Open(options.db, Database::Mode::kReadOnly);
  if (options.what == "demos") {
    json rows = json::array();
    Table table({"demo", "task", "frames", "fps", "segments", "missing %", "rejected", "goal"});
    for (const auto& demo : db->ReadAllDemos()) {
      const PoseCounts counts = db->CountPoses(demo.id);
      const size_t segments = db->ReadSegments(demo.id).size();
      rows.push_back({{"demo", demo.info.id}, {"task", demo.info.task}, {"frames", demo.info.num_frames},
                      {"fps", demo.info.fps}, {"segments", segments},
                      {"missing_pose_fraction", counts.MissingFraction()},
                      {"rejected_poses", counts.rejected},
                      {"goal", demo.info.has_goal ? json(demo.info.goal) : json(nullptr)}});
      std::ostringstream fps, missing;
      fps << demo.info.fps;
      missing << std::fixed << std::setprecision(2) << 100.0 * counts.MissingFraction();
      table.AddRow({demo.info.id, demo.info.task, std::to_string(demo.info.num_frames), fps.str(),
                    std::to_string(segments), missing.str(), std::to_string(counts.rejected), demo.info.has_goal ? std::to_string(demo.info.goal.size()) + " atoms" : "-"});
    }
    if (options.json_output) *env.out << rows.dump(2) << "\n";
    else table.Print(*env.out);
    return 0;
  }
  if (options.what == "runs") {
    // Each run with the demos it covers (a goal or decisions) and its whole parameters.
    json rows = json::array();
    Table table({"run", "method", "seed", "status", "started", "demos", "differs from the defaults"});
    std::ostringstream params;
    for (const auto& run : db->ReadRuns()) {
      const std::vector<std::string> demos = db->ReadRunDemoNames(run.id);
      const json parsed = json::parse(run.params_json, nullptr, false);
      rows.push_back({{"id", run.id}, {"method", run.method}, {"seed", run.seed}, {"status", run.status},
                      {"started_at", run.started_at}, {"finished_at", run.finished_at},
                      {"params", parsed.is_discarded() ? json(run.params_json) : parsed},
                      {"program_version", run.program_version}, {"note", run.note},
                      {"demo_count", demos.size()}, {"demos", demos}});
      const std::string differs = RunParamsText(run);
      table.AddRow({std::to_string(run.id), run.method, std::to_string(run.seed), run.status, run.started_at,
                    std::to_string(demos.size()) + (demos.empty() ? "" : ": " + CompactDemoList(demos)),
                    differs.empty() ? "-" : differs});
      params << "run " << run.id << " parameters: " << run.params_json << "\n";
    }
    if (options.json_output) {
      *env.out << rows.dump(2) << "\n";
    } else {
      table.Print(*env.out);
      if (!rows.empty()) *env.out << "\n" << params.str();
    }
    return 0;
  }
  // segments
  if (options.demo.empty()) options.demo = env.current_demo;
  if (options.demo.empty()) throw UsageError("ls segments: name a demo (ls segments DEMO)");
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
  table.push_back(DbCommand<ImportOptions>(
      "import",
      "import a dataset bundle (BOP layout + domain.json, demo.json), or a BOP dataset as the BOP toolkit lays it "
      "out (--split, --domain), into the project file",
      {{"DATASET", ArgKind::kPath}},
      [](CLI::App& sub, ImportOptions& o) {
        sub.add_option("DATASET", o.dataset, "the dataset folder")->required();
        sub.add_option("--split", o.split,
                       "read DATASET as a BOP dataset: one demo per scene folder DATASET/SPLIT/SCENE/ (frames are "
                       "im_ids; needs --domain)");
        sub.add_option("--domain", o.domain, "with --split: the domain.json of the BOP dataset's objects");
        sub.add_option("--demos", o.demos,
                       "with --split: demos.json, each scene's fps, task, goal, blocking_object (and a static camera "
                       "pose); scenes it leaves out get fps 30, no task or goal");
        sub.add_option("--poses", o.poses,
                       "pose source: gt (scene_gt.json), csv (each demo's poses.csv) or FILE.csv (one BOP19 "
                       "results file for the whole dataset)")
            ->capture_default_str();
        sub.add_flag("--replace", o.replace, "re-import demos (and the domain) whose files changed");
        sub.add_option("--max-gap", o.max_gap, "interpolate missing poses over gaps up to this many frames")
            ->check(InRange(0, 1000))
            ->capture_default_str();
        std::string filter_help =
            "a track filter parameter, repeatable (filter_enabled=0 keeps every observation):";
        const ParamSet filter_defaults = TrackFilterParams().ToParamSet();
        for (const auto& spec : filter_defaults.List()) {
          std::ostringstream line;
          line << "\n  " << spec.name << " (default " << spec.value << ", " << spec.min << ".." << spec.max
               << "): " << spec.help;
          filter_help += line.str();
        }
        sub.add_option("--set", o.set, filter_help);
        sub.add_option("--jobs", o.jobs, "demos read, checked and filtered in parallel (default: all cores)")
            ->check(InRange(1, 256));
        sub.add_flag("--json", o.json_output, "print the summary as JSON");
      },
      RunImport));
  table.push_back(DbCommand<InfoOptions>(
      "info",
      "summarize the project: demos, tasks, frames, objects with their symmetries and tracking noise, "
      "missing and rejected poses, runs",
      {},
      [](CLI::App& sub, InfoOptions& o) {
        sub.add_flag("--noise", o.noise,
                     "also measure each object's tracking noise at rest from the stored tracks (median "
                     "over demos; reads every pose)");
        sub.add_flag("--json", o.json_output, "print as JSON");
      },
      RunInfo));
  table.push_back(DbCommand<LsOptions>(
      "ls", "list demos, runs or a demo's segments",
      {{"WHAT", ArgKind::kWord, false, {"demos", "runs", "segments"}}, {"DEMO", ArgKind::kDemo}},
      [](CLI::App& sub, LsOptions& o) {
        sub.add_option("WHAT", o.what, "demos, runs or segments")
            ->check(CLI::IsMember({"demos", "runs", "segments"}))
            ->capture_default_str();
        sub.add_option("DEMO", o.demo, "the demo, for ls segments");
        sub.add_flag("--json", o.json_output, "print as JSON");
      },
      RunLs));
}

}  // namespace motive
