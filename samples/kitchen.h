// The mockup-kitchen dataset (DESIGN.md "The mockup-kitchen dataset"): 24
// tasks of cooking an ingredient F while an object B blocks the pour or the
// way to the stove and is either put into storage (part of the goal) or only
// moved out of the way, demonstrated by a model of a person and written as a
// dataset bundle in the layout of FORMATS.md (BOP scenes, domain.json,
// demo.json, tracker-like poses.csv, optional rendered video).
#pragma once

#include "reasoning/types.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace motive {

struct KitchenOptions {
  std::string out_dir;        ///< created if missing; files are overwritten, numbered demos beyond this run removed
  uint64_t seed = 1;          ///< the same seed gives byte-identical JSON and CSV files
  int demos_per_task = 4;
  int max_demos = 0;          ///< write only the first N demos (0: all 24 × demos_per_task)
  double noise_mm = 3.0;      ///< poses.csv: Gaussian position noise per axis, mm
  double dropout = 0.02;      ///< poses.csv: fraction of rows missing, in short bursts
  // The failure modes of real pose trackers in poses.csv. At their defaults
  // the files are byte-identical to those written before they existed: each
  // draws from a random stream of its own, and only when it is on.
  /// Fraction of rows, in [0, 0.2], with a gross error: a translation of 5-30 cm
  /// in a random direction, held (slightly varied) for a burst of 1-3 frames
  /// of one object, in a quarter of the bursts also a rotation of 30-180°;
  /// those rows score lower on average (the scores' ranges overlap).
  double outliers = 0.0;
  /// Objects with a continuous symmetry are reported turned about their
  /// axis by an angle drawn uniformly at every frame (X_CO · S, the pose an
  /// estimator legitimately returns for a symmetric object).
  bool symmetric_spin = false;
  /// In [1, 20]: dropout bursts start K times as often in the rows of an
  /// object being carried (its true pose differs from the previous frame's)
  /// as at rest, the rates chosen so that `dropout` is still the fraction
  /// missing on average.
  double carried_dropout_factor = 1.0;
  /// In [0, 0.99]: the position and rotation noise of one object follows
  /// e_t = r·e_{t−1} + sqrt(1 − r²)·w_t over frames, so its standard
  /// deviation stays that of white noise (0: white, as before).
  double noise_correlation = 0.0;
  /// Rotation noise per axis, degrees, in [0, 30]; unset: 0.2° per mm of noise_mm.
  std::optional<double> rotation_noise_deg;
  bool no_video = false;      ///< skip rendering rgb.mp4
  int width = 640;            ///< image size (even); cam_K scales with the width
  int height = 480;
  /// Demos made at once (at least 1), each on a thread and, with video, an
  /// EGL context of its own. The files are the same bytes whatever it is.
  int jobs = 1;
};

/// Called after each demo is written: demos done, demos in all, the demo id.
/// With several jobs it is called from their threads, one call at a time,
/// `done` counting up.
using KitchenProgressCallback = std::function<void(int done, int total, const std::string& demo_id)>;

/// One of the 24 tasks: cook `ingredient`, with `blocker` in the way of the
/// `blocked_step` ("pour" or "cook"), the blocker put into storage or not.
struct KitchenTask {
  std::string ingredient;
  std::string blocked_step;
  std::string blocker;
  bool blocker_to_storage = false;

  /// The task string of demo.json, e.g. "potted_meat_can/cook/cracker_box/storage".
  std::string Name() const;
  /// The ground-truth goal, sorted: in(F,bowl), cooked(F), in_workspace(bowl),
  /// and in_storage(B) when the blocker belongs in storage.
  std::vector<std::string> Goal() const;
};

/// The 24 tasks in the order of the demo ids: ingredient, blocked step,
/// blocker, storage-or-not, the last varying fastest.
std::vector<KitchenTask> KitchenTasks();

/// The task of demo number `demo_number` (1-based) with `demos_per_task`
/// demos per task.
const KitchenTask& KitchenTaskOfDemo(int demo_number, int demos_per_task);

/// The kitchen domain of FORMATS.md's example (table, regions, objects,
/// cook_seconds) with the procedural meshes in metres.
Domain KitchenDomain();

/// The world poses of every object of `domain` (in domain order) at every
/// frame of one demonstration, and its ground truth.
struct KitchenDemo {
  DemoInfo info;
  std::vector<std::vector<Eigen::Isometry3d>> X_WO;  ///< [frame][object index]
};

/// Demonstrates demo `demo_number` (1-based): the layout, the motions and
/// the timing follow from `seed` and the demo number alone, so a demo is
/// the same however many others are generated. In the 1st, 3rd, ... demo of
/// a task the blocked path runs just in front of storage, so that a blocker
/// only moved out of the way comes to rest just inside storage (the hard
/// case); in the others it runs through the workspace. A blocker in the goal
/// goes well inside storage (at least 8 cm); one that is not goes to the
/// nearest place clear of the volume the later motions sweep. The second
/// pair of a task is mirrored left-right, so each task uses both stoves.
KitchenDemo DemonstrateKitchenDemo(const Domain& domain, int demo_number, int demos_per_task, uint64_t seed);

/// The model-frame transform S that turns an object by `theta` about the
/// axis of `symmetry` through its offset o (rotation Rot(axis, θ),
/// translation o − Rot·o): X_CO · S is the pose a tracker may report for
/// X_CO, what `symmetric_spin` writes.
Eigen::Isometry3d SymmetricTurn(const ContinuousSymmetry& symmetry, double theta);

/// The static camera of the kitchen for an image of width × height.
CameraFrame KitchenCamera(int width, int height);

struct KitchenSummary {
  int demos = 0;
  int frames = 0;
  std::string video_codec;  ///< "avc1" or "mp4v"; empty without video
};

/// Writes the whole bundle into options.out_dir: domain.json, camera.json,
/// models/ (models_info.json and obj_%06d.ply in mm, read back with LoadMesh
/// for everything that follows) and demos/%06d/ with demo.json,
/// scene_camera.json, scene_gt.json (true poses), poses.csv (noisy, with
/// dropouts) and rgb.mp4. Each demo is written in a hidden folder beside
/// its own and renamed into place when whole, up to options.jobs demos at
/// once. Throws std::invalid_argument for bad options and
/// std::runtime_error when a file cannot be written; after a failure no
/// other demo is started, and the error is that of the first failing demo
/// by number (no half-made demo is left, the whole ones made stay).
KitchenSummary GenerateKitchen(const KitchenOptions& options, const KitchenProgressCallback& progress = {});

}  // namespace motive
