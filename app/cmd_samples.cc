// samples: generate the mockup-kitchen dataset.
#include "app/cli.h"
#include "app/progress.h"
#include "reasoning/parallel.h"
#include "samples/kitchen.h"

#include <algorithm>
#include <filesystem>
#include <ostream>

namespace motive {
namespace {

struct KitchenCommandOptions {
  KitchenOptions kitchen;
  bool force = false;
  int jobs = 0;  ///< 0: all cores
};

int RunKitchen(const KitchenCommandOptions& o, CommandEnv& env) {
  namespace fs = std::filesystem;
  const fs::path out(o.kitchen.out_dir);
  if (fs::exists(out / "domain.json") && !o.force)
    throw CommandError(o.kitchen.out_dir + ": already holds a dataset (domain.json); use --force to overwrite it");
  const int total = o.kitchen.max_demos > 0 ? std::min(o.kitchen.max_demos, 24 * o.kitchen.demos_per_task)
                                            : 24 * o.kitchen.demos_per_task;
  KitchenOptions kitchen = o.kitchen;
  kitchen.jobs = JobsOrAllCores(o.jobs);
  ProgressBar bar("generating", total, env.progress);
  KitchenSummary summary;
  try {
    summary = GenerateKitchen(kitchen, [&](int, int, const std::string&) { bar.Advance(); });
  } catch (const std::invalid_argument& e) {
    throw CommandError(std::string("samples kitchen: ") + e.what());
  }
  bar.Finish();
  *env.out << "wrote the mockup kitchen to " << o.kitchen.out_dir << ": " << summary.demos << " demos, "
           << summary.frames << " frames"
           << (summary.video_codec.empty() ? ", no video" : ", video " + summary.video_codec) << " (seed "
           << o.kitchen.seed << ")\n";
  return 0;
}

/// Declares `samples` and its subcommand `kitchen` with its options on `sub`.
void DeclareKitchenOptions(CLI::App& sub, KitchenCommandOptions& o, const CommandEnv&) {
  sub.require_subcommand(1);
  CLI::App* k = sub.add_subcommand("kitchen", "24 tasks × 4 demos of cooking with a blocking object");
  k->add_option("--out", o.kitchen.out_dir, "the output folder")->required();
  k->add_option("--seed", o.kitchen.seed, "the generator's seed")->capture_default_str();
  k->add_option("--demos-per-task", o.kitchen.demos_per_task, "demos per task")
      ->check(InRange(1, 100))->capture_default_str();
  k->add_option("--max-demos", o.kitchen.max_demos, "write only the first N demos (0: all)")
      ->check(InRange(0, 10000));
  k->add_option("--noise-mm", o.kitchen.noise_mm, "poses.csv position noise (mm, per axis)")
      ->check(InRange(0, 100))->capture_default_str();
  k->add_option("--dropout", o.kitchen.dropout, "poses.csv fraction of missing poses")
      ->check(InRange(0, 0.5))->capture_default_str();
  // The trackers' failure modes (GenerateKitchen checks the same ranges).
  k->add_option("--outliers", o.kitchen.outliers,
                "poses.csv fraction of rows with a gross error (5-30 cm, a quarter also "
                "30-180 deg), in bursts of 1-3 frames")
      ->check(InRange(0, 0.2))
      ->capture_default_str();
  k->add_flag("--symmetric-spin", o.kitchen.symmetric_spin,
              "poses.csv: objects with a continuous symmetry turned about its axis by a random "
              "angle at every frame");
  k->add_option("--carried-dropout-factor", o.kitchen.carried_dropout_factor,
                "poses.csv dropouts K times as frequent while an object is carried as at rest, "
                "--dropout on average")
      ->check(InRange(1, 20))
      ->capture_default_str();
  k->add_option("--noise-correlation", o.kitchen.noise_correlation,
                "poses.csv noise correlation from frame to frame (AR(1) coefficient)")
      ->check(InRange(0, 0.99))
      ->capture_default_str();
  k->add_option_function<double>(
      "--rotation-noise-deg", [&o](const double& degrees) { o.kitchen.rotation_noise_deg = degrees; },
      "poses.csv rotation noise (deg, per axis; default 0.2 per mm of --noise-mm)")
      ->check(InRange(0, 30));
  k->add_flag("--no-video", o.kitchen.no_video, "skip rendering rgb.mp4");
  k->add_option("--width", o.kitchen.width, "video width")->check(InRange(32, 4096))->capture_default_str();
  k->add_option("--height", o.kitchen.height, "video height")->check(InRange(32, 4096))->capture_default_str();
  k->add_option("--jobs", o.jobs, "demos made in parallel (default: all cores; the files are the same)")
      ->check(InRange(1, 256));
  k->add_flag("--force", o.force, "overwrite an existing dataset in --out");
}

}  // namespace

void AddSamplesCommands(std::vector<CommandSpec>& table) {
  table.push_back(OptionsCommand<KitchenCommandOptions>(
      "samples", "generate a sample dataset (the mockup kitchen of the paper's experiments)", {},
      DeclareKitchenOptions, RunKitchen));
}

}  // namespace motive
