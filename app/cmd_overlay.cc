// Pictures and videos of the reasoning: render, export video, explain --png.
#include "app/overlay_commands.h"

#include "app/pipeline.h"
#include "app/progress.h"
#include "exporters/overlay_video.h"
#include "reasoning/parallel.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;

OverlayLayers ParseLayers(const std::string& text, const std::string& command) {
  try {
    return OverlayLayers::Parse(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(command + ": " + e.what());
  }
}

/// The help of --layers: every layer's name (OverlayLayers::Names).
std::string LayersHelp() {
  std::string names;
  for (const std::string& name : OverlayLayers::Names()) names += (names.empty() ? "" : ", ") + name;
  return "what to draw, comma-separated: " + names + "; or all, or none";
}

/// Refuses (a usage error) an output whose name does not end in `extension` (".png"); `what` is "picture" or "video".
void RequireExtension(const std::string& path, const std::string& extension, const std::string& what,
                      const std::string& command) {
  std::string end = fs::path(path).extension().string();
  for (char& c : end) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (end != extension) throw UsageError(command + ": " + path + ": the " + what + "'s name must end in " + extension);
}

void RefuseExistingOutput(const std::string& path, bool force, const std::string& command) {
  if (!force && fs::exists(path)) throw CommandError(command + ": " + path + " exists (use --force to overwrite it)");
}

DemoRecord FindDemo(Database& db, const std::string& name, const std::string& command) {
  if (name.empty()) throw UsageError(command + ": name a demo");
  const auto demo = db.ReadDemo(name);
  if (!demo) throw CommandError(command + ": no demo \"" + name + "\" in " + db.path());
  return *demo;
}

// The run a picture of `demo` shows: the one named, else the newest complete
// one with decisions for the demo, else none (the picture then shows no decisions).
std::optional<RunRecord> PictureRun(Database& db, const CommandEnv& env, int64_t run_id, const DemoRecord& demo,
                                    const std::string& command) {
  return FindDemoRun(db, env, run_id, demo, RunCoverage::kDecisions, command);
}

// What a picture's "wrote" line says of its run.
std::string PictureRunText(const std::optional<RunRecord>& run) {
  return run ? "run " + std::to_string(run->id) : std::string("no run has decisions for it");
}

// Library errors (a frame out of range, a missing video) as one line naming the command.
template <typename Function>
auto AsCommandError(const std::string& command, Function&& function) {
  try {
    return function();
  } catch (const CommandError&) {
    throw;
  } catch (const std::exception& e) {
    throw CommandError(command + ": " + e.what());
  }
}

// ------------------------------------------------------------------- render

struct RenderOptions {
  std::string db, demo, output, layers = "all";
  int frame = -1;
  int64_t run = 0;
  bool force = false;
};

int RunRender(RenderOptions o, CommandEnv& env) {
  if (o.demo.empty()) o.demo = env.current_demo;
  if (o.frame < 0) o.frame = env.current_frame;
  if (o.frame < 0) throw UsageError("render: name a frame (--frame N)");
  const OverlayLayers layers = ParseLayers(o.layers, "render");
  RefuseProjectFileAsOutput(o.output, o.db, "render");  // even one named *.png
  RequireExtension(o.output, ".png", "picture", "render");
  RefuseExistingOutput(o.output, o.force, "render");
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  const DemoRecord demo = FindDemo(*db, o.demo, "render");
  const auto run = PictureRun(*db, env, o.run, demo, "render");
  AsCommandError("render", [&] {
    const cv::Mat image = RenderOverlayFrame(*db, demo, run ? &*run : nullptr, o.frame, layers);
    WritePngFile(o.output, image, o.force);
    return 0;
  });
  *env.err << "wrote " << o.output << " (demo " << demo.info.id << ", frame " << o.frame << ", "
           << PictureRunText(run) << ")\n";
  return 0;
}

// ------------------------------------------------------------- export video

struct VideoOptions {
  std::string db, demo, output, out_dir, layers = "all", codec = "auto";
  int crf = 23;
  bool all = false;
  int64_t run = 0;
  bool force = false;
  int jobs = 0;  ///< with --all: videos made at once (0: all cores)
};

// The "wrote" line of one video.
void PrintWrote(std::ostream& err, const OverlayVideoResult& result, const std::optional<RunRecord>& run) {
  err << "wrote " << result.path << ": " << result.frames << " frames at " << result.fps << " fps, " << result.width
      << "x" << result.height << ", " << result.codec << ", over "
      << (result.video_background ? "the video" : "the rendered scene (no video)") << "; " << PictureRunText(run)
      << "\n";
}

// `export video --all`: up to `jobs` videos at once, each on a connection of
// its own, every one under its temporary name until all are written, then
// renamed into place: a failure leaves none of them (the first failing
// demo's error, in the project's order, whatever order they ran in). One
// progress bar counts the frames of all of them; the "wrote" lines follow in
// the project's order.
void ExportAllVideos(const VideoOptions& o, Database& db, const std::vector<DemoRecord>& demos,
                     const std::vector<std::string>& outputs, OverlayVideoOptions options, int jobs, CommandEnv& env) {
  std::vector<std::optional<RunRecord>> runs;
  int64_t frames = 0;
  for (const DemoRecord& demo : demos) {
    runs.push_back(PictureRun(db, env, o.run, demo, "export video"));
    frames += std::max(0, demo.info.num_frames);
  }
  ProgressBar bar("video frames", frames, env.progress);
  options.on_frame = [&bar] { bar.Advance(); };
  options.leave_partial = true;
  std::vector<std::optional<OverlayVideoResult>> results(demos.size());
  std::vector<std::exception_ptr> errors(demos.size());
  std::atomic<bool> failed{false};
  ParallelFor(demos.size(), jobs, [&](size_t i) {
    if (failed) return;  // after a failure no video is started; those under way finish
    try {
      auto connection = Database::Open(o.db, Database::Mode::kReadOnly);
      results[i] = AsCommandError("export video", [&] {
        return ExportOverlayVideo(*connection, demos[i], runs[i] ? &*runs[i] : nullptr, outputs[i], options);
      });
    } catch (...) {
      errors[i] = std::current_exception();
      failed = true;
    }
  });
  const auto discard = [&] {
    std::error_code ignored;
    for (auto& result : results)
      if (result && !result->partial_path.empty()) fs::remove(result->partial_path, ignored);
  };
  for (const auto& error : errors) {
    if (!error) continue;
    discard();
    std::rethrow_exception(error);
  }
  bar.Finish();
  for (size_t i = 0; i < results.size(); ++i) {
    std::error_code ec;
    fs::rename(results[i]->partial_path, outputs[i], ec);
    if (ec) {
      discard();
      throw CommandError("export video: " + outputs[i] + ": cannot be written (" + ec.message() + ")");
    }
    results[i]->partial_path.clear();
  }
  for (size_t i = 0; i < results.size(); ++i) PrintWrote(*env.err, *results[i], runs[i]);
}

int RunExportVideo(const VideoOptions& o, CommandEnv& env) {
  const OverlayLayers layers = ParseLayers(o.layers, "export video");
  if (o.all == !o.demo.empty()) throw UsageError("export video: name one demo or --all");
  if (!o.all && o.output.empty()) throw UsageError("export video: name the output (-o out.mp4)");
  if (o.all && o.out_dir.empty()) throw UsageError("export video: --all needs --out-dir DIR");
  if (o.all && !o.output.empty()) throw UsageError("export video: with --all name --out-dir, not -o");
  if (!o.all) {
    RefuseProjectFileAsOutput(o.output, o.db, "export video");
    RequireExtension(o.output, ".mp4", "video", "export video");
  }
  auto db = Database::Open(o.db, Database::Mode::kReadOnly);
  std::vector<DemoRecord> demos;
  if (o.all) {
    demos = db->ReadAllDemos();
    if (demos.empty()) throw CommandError("export video: " + db->path() + " has no demos");
  } else {
    demos.push_back(FindDemo(*db, o.demo, "export video"));
  }
  std::vector<std::string> outputs;
  for (const auto& demo : demos) outputs.push_back(o.all ? (fs::path(o.out_dir) / (demo.info.id + ".mp4")).string() : o.output);
  // Every output is checked before any is written.
  for (const auto& path : outputs) {
    RefuseProjectFileAsOutput(path, o.db, "export video");
    RefuseExistingOutput(path, o.force, "export video");
  }
  if (o.run > 0) ReadNamedRun(*db, env, o.run, "export video");  // before any video is written
  if (o.all) fs::create_directories(o.out_dir);

  OverlayVideoOptions options;
  options.layers = layers;
  options.force = o.force;
  options.codec = o.codec;
  options.crf = o.crf;
  if (o.all) {
    const int jobs = JobsOrAllCores(o.jobs);
    ExportAllVideos(o, *db, demos, outputs, options, jobs, env);
    return 0;
  }
  const DemoRecord& demo = demos.front();
  const auto run = PictureRun(*db, env, o.run, demo, "export video");
  ProgressBar bar("video " + demo.info.id, demo.info.num_frames, env.progress);
  options.on_frame = [&bar] { bar.Advance(); };
  const OverlayVideoResult result = AsCommandError("export video", [&] {
    return ExportOverlayVideo(*db, demo, run ? &*run : nullptr, outputs.front(), options);
  });
  bar.Finish();
  PrintWrote(*env.err, result, run);
  return 0;
}

/// Declares the options of `render` (but --db) on `sub`.
void DeclareRenderOptions(CLI::App& sub, RenderOptions& o) {
  sub.add_option("DEMO", o.demo, "the demo (in the shell: the current one)");
  sub.add_option("--frame", o.frame, "the frame (in the shell: the current one)")
      ->check(NonNegativeInteger());
  sub.add_option("-o,--output", o.output, "the picture (.png)")->required();
  sub.add_option("--run", o.run,
                 "the run whose decisions are drawn (default: the newest complete run with decisions for the demo)");
  sub.add_option("--layers", o.layers, LayersHelp())->capture_default_str();
  sub.add_flag("--force", o.force, "overwrite an existing picture");
}

}  // namespace

void AddOverlayCommands(std::vector<CommandSpec>& table) {
  table.push_back(DbCommand<RenderOptions>(
      "render", "one frame of a demo with the reasoning drawn over it, as PNG", {{"DEMO", ArgKind::kDemo, true}},
      DeclareRenderOptions, RunRender));
}

VideoExportHook AddVideoExport(CLI::App& export_cmd, CommandEnv& env) {
  auto o = std::make_shared<VideoOptions>();
  CLI::App* v = export_cmd.add_subcommand(
      "video", "every frame of a demo's video with the reasoning drawn over it, as MP4 (H.264 or MPEG-4)");
  AddDbOption(*v, o->db, env);
  v->add_option("demo", o->demo, "the demo (or --all)");
  v->add_flag("--all", o->all, "every demo, as DIR/ID.mp4");
  v->add_option("-o,--output", o->output, "the video (.mp4)");
  v->add_option("--out-dir", o->out_dir, "with --all: the folder");
  v->add_option("--run", o->run,
                "the run whose decisions are drawn (default: for each demo, the newest complete run with decisions "
                "for it)");
  v->add_option("--layers", o->layers, LayersHelp())->capture_default_str();
  v->add_option("--codec", o->codec, "avc1 (H.264), mp4v (MPEG-4), or auto: avc1 where available")
      ->check(CLI::IsMember({"auto", "avc1", "mp4v"}))
      ->capture_default_str();
  v->add_option("--crf", o->crf, "H.264's quality: lower is better and bigger, 0 is lossless, 23 ffmpeg's default")
      ->check(InRange(0, 51))
      ->capture_default_str();
  v->add_option("--jobs", o->jobs, "with --all: videos made in parallel (default: all cores; the videos are the same)")
      ->check(InRange(1, 256));
  v->add_flag("--force", o->force, "overwrite existing videos");
  return {v, [o, &env] { return RunExportVideo(*o, env); }};
}

void WriteExplanationPng(const std::string& db_path, const std::string& demo_name, int segment, int64_t run_id,
                         const std::string& png, bool force, CommandEnv& env) {
  RefuseProjectFileAsOutput(png, db_path, "explain");
  RequireExtension(png, ".png", "picture", "explain");
  RefuseExistingOutput(png, force, "explain");
  auto db = Database::Open(db_path, Database::Mode::kReadOnly);
  const DemoRecord demo = FindDemo(*db, demo_name, "explain");
  const RunRecord run = SelectDemoRun(*db, env, run_id, demo, RunCoverage::kDecisions, "explain");
  AsCommandError("explain", [&] {
    WritePngFile(png, RenderExplanationPicture(*db, demo, &run, segment, OverlayLayers{}), force);
    return 0;
  });
  *env.err << "wrote " << png << " (demo " << demo.info.id << ", segment " << segment << " at frame "
           << db->ReadSegments(demo.id).at(static_cast<size_t>(segment)).start_frame << ", run " << run.id << ")\n";
}

}  // namespace motive
