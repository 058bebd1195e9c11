// The mockup-kitchen generator: the bundle it writes follows FORMATS.md and
// reads back with the importer, the same seed gives the same bytes, and the
// demonstrations show what the tasks say (goal, blocking, the hard case).
#include "samples/kitchen.h"

#include "common/files.h"
#include "exporters/bundle_reader.h"
#include "reasoning/atoms.h"
#include "reasoning/polygon2.h"
#include "reasoning/predicates.h"
#include "reasoning/reason_demo.h"
#include "reasoning/segmentation.h"
#include "reasoning/tracks.h"
#include "reasoning/visibility.h"
#include "render/mesh_io.h"
#include "samples/demonstrator.h"
#include "samples/procedural_meshes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;

using testing::ReadFile;
using testing::ReadJson;

// A fresh folder under the system's temporary directory, removed afterwards.
class TempFolder {
 public:
  explicit TempFolder(const std::string& name)
      : path_(fs::temp_directory_path() / ("motive_samples_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

KitchenOptions SmallRun(const fs::path& out, uint64_t seed, int demos) {
  KitchenOptions options;
  options.out_dir = out.string();
  options.seed = seed;
  options.max_demos = demos;
  options.no_video = true;
  return options;
}

// Every JSON and CSV file of a bundle, by relative path.
std::map<std::string, std::string> TextFiles(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".json" || ext == ".csv") files[fs::relative(entry.path(), root).string()] = ReadFile(entry.path());
  }
  return files;
}

size_t Index(const Domain& domain, const std::string& name) {
  for (size_t i = 0; i < domain.objects.size(); ++i)
    if (domain.objects[i].name == name) return i;
  throw std::logic_error("no object " + name);
}

bool InRegion(const Domain& domain, const std::string& region, const Eigen::Isometry3d& X_WO) {
  return PointInPolygon(domain.FindRegion(region)->polygon, X_WO.translation().head<2>());
}

TEST(ProceduralMeshes, AreClosedOutwardAndYcbSized) {
  const std::map<std::string, Eigen::Vector3d> sizes = {
      {"cracker_box", {0.060, 0.158, 0.210}},    {"sugar_box", {0.038, 0.089, 0.175}},
      {"tomato_soup_can", {0.066, 0.066, 0.101}}, {"mustard_bottle", {0.058, 0.095, 0.190}},
      {"potted_meat_can", {0.050, 0.097, 0.082}}, {"bowl", {0.159, 0.159, 0.053}}};
  for (const auto& [name, size] : sizes) {
    SCOPED_TRACE(name);
    const TriangleMesh mesh = MakeKitchenObjectMesh(name);
    const Eigen::AlignedBox3d bounds = mesh.Bounds();
    EXPECT_TRUE(bounds.sizes().isApprox(size, 0.01)) << bounds.sizes().transpose();
    EXPECT_NEAR(bounds.min().z(), 0.0, 1e-12);  // rests on the table
    EXPECT_NEAR(bounds.center().x(), 0.0, 1e-9);
    EXPECT_NEAR(bounds.center().y(), 0.0, 1e-9);
    // Closed and consistently oriented: every directed edge once, with its reverse.
    std::map<std::pair<int, int>, int> edges;
    double volume = 0.0;
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
      const Eigen::Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
      EXPECT_GT((b - a).cross(c - a).norm(), 1e-10) << "degenerate triangle";
      volume += a.dot(b.cross(c)) / 6.0;
    }
    for (const auto& [edge, count] : edges) {
      EXPECT_EQ(count, 1);
      EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
    }
    EXPECT_GT(volume, 0.5 * size.prod() * 0.5);  // outward normals give a positive volume
    EXPECT_LT(volume, size.prod() * 1.001);
  }
  EXPECT_THROW(MakeKitchenObjectMesh("spoon"), std::invalid_argument);
}

TEST(Demonstrator, MinimumJerkStartsAndEndsAtRest) {
  EXPECT_DOUBLE_EQ(MinimumJerkProgress(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinimumJerkProgress(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinimumJerkProgress(0.5), 0.5);
  EXPECT_LT(MinimumJerkProgress(0.05), 0.002);  // slow start
  EXPECT_GT(MinimumJerkProgress(0.95), 0.998);  // slow end
}

TEST(Demonstrator, PlannedPathGoesAroundAnObstacle) {
  const Polygon2 square = {{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}};
  const Polygon2 wall = {{0.4, 0.1}, {0.6, 0.1}, {0.6, 0.7}, {0.4, 0.7}};
  const auto path = PlanPlanarPath({0.1, 0.4}, {0.9, 0.4}, {square}, {wall}, 0.01, {0.0, 0.0}, {1.2, 0.8});
  ASSERT_GE(path.size(), 3u);
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    length += (path[i] - path[i - 1]).norm();
    for (int s = 0; s <= 50; ++s) {
      const Eigen::Vector2d p = path[i - 1] + (path[i] - path[i - 1]) * (s / 50.0);
      Polygon2 placed = square;
      for (auto& q : placed) q += p;
      EXPECT_TRUE(ConvexPolygonsClear(placed, wall, 0.009));
    }
  }
  // Around an end of the wall, not a long detour: about 2·√(0.27² + 0.33²) + 0.26 ≈ 1.11.
  EXPECT_GT(length, 1.1);
  EXPECT_LT(length, 1.18);
  EXPECT_THROW(PlanPlanarPath({0.1, 0.4}, {0.9, 0.4}, {square}, {{{0.4, -1}, {0.6, -1}, {0.6, 2}, {0.4, 2}}}, 0.01,
                              {0.0, 0.0}, {1.2, 0.8}),
               std::runtime_error);
}

TEST(KitchenTasks, AreTheTwentyFourOfTheDesign) {
  const auto tasks = KitchenTasks();
  ASSERT_EQ(tasks.size(), 24u);
  std::set<std::string> names;
  for (const auto& task : tasks) names.insert(task.Name());
  EXPECT_EQ(names.size(), 24u);
  EXPECT_EQ(tasks[0].Name(), "tomato_soup_can/pour/cracker_box/storage");
  EXPECT_EQ(KitchenTaskOfDemo(96, 4).Name(), "potted_meat_can/cook/sugar_box/none");
  const KitchenTask task{"potted_meat_can", "cook", "cracker_box", true};
  EXPECT_EQ(task.Goal(), (std::vector<std::string>{"cooked(potted_meat_can)", "in(potted_meat_can,bowl)",
                                                    "in_storage(cracker_box)", "in_workspace(bowl)"}));
  EXPECT_THROW(KitchenTaskOfDemo(97, 4), std::invalid_argument);
}

TEST(KitchenCamera, IsAProperRotationThatSeesTheWholeTable) {
  const CameraFrame camera = KitchenCamera(640, 480);
  EXPECT_NEAR(camera.X_CW.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE((camera.X_CW.linear() * camera.X_CW.linear().transpose()).isIdentity(1e-12));
  EXPECT_DOUBLE_EQ(camera.K(0, 2), 320.0);
  EXPECT_DOUBLE_EQ(camera.K(1, 2), 240.0);
  const Domain domain = KitchenDomain();
  for (double x : {domain.table_min.x(), domain.table_max.x()})
    for (double y : {domain.table_min.y(), domain.table_max.y()})
      for (double z : {0.0, 0.2}) {
        const Eigen::Vector3d p_C = camera.X_CW * Eigen::Vector3d(x, y, z);
        ASSERT_GT(p_C.z(), 0.0);
        const Eigen::Vector3d uv = camera.K * p_C / p_C.z();
        EXPECT_GT(uv.x(), 0.0);
        EXPECT_LT(uv.x(), 640.0);
        EXPECT_GT(uv.y(), 0.0);
        EXPECT_LT(uv.y(), 480.0);
      }
  // Image up is world up: a point above the table centre is higher in the picture.
  const Eigen::Vector3d low = camera.X_CW * Eigen::Vector3d(0.6, 0.4, 0.0);
  const Eigen::Vector3d high = camera.X_CW * Eigen::Vector3d(0.6, 0.4, 0.2);
  EXPECT_LT(high.y() / high.z(), low.y() / low.z());
}

TEST(GenerateKitchen, WritesABundleInTheFormatOfFormatsMd) {
  TempFolder folder("format");
  const KitchenSummary summary = GenerateKitchen(SmallRun(folder.path(), 1, 3));
  EXPECT_EQ(summary.demos, 3);
  const fs::path& root = folder.path();

  const auto domain = ReadJson(root / "domain.json");
  EXPECT_EQ(domain["name"], "mockup_kitchen");
  EXPECT_EQ(domain["table"]["max"], nlohmann::json::parse("[1.2, 0.8]"));
  EXPECT_EQ(domain["regions"]["storage"], nlohmann::json::parse("[[0.3, 0.55], [0.9, 0.55], [0.9, 0.8], [0.3, 0.8]]"));
  EXPECT_EQ(domain["region_predicates"]["on_stove"], nlohmann::json::parse(R"(["stove_left", "stove_right"])"));
  EXPECT_EQ(domain["objects"]["potted_meat_can"], nlohmann::json::parse(R"({"obj_id": 9, "ingredient": true})"));
  EXPECT_EQ(domain["objects"]["bowl"], nlohmann::json::parse(R"({"obj_id": 13, "container": true})"));
  EXPECT_EQ(domain["cook_seconds"], 2.0);

  const auto camera = ReadJson(root / "camera.json");
  EXPECT_EQ(camera["width"], 640);
  EXPECT_EQ(camera["height"], 480);

  const auto models = ReadJson(root / "models" / "models_info.json");
  EXPECT_EQ(models.size(), 6u);
  EXPECT_NEAR(models["2"]["size_z"].get<double>(), 210.0, 0.01);  // millimetres
  EXPECT_NEAR(models["13"]["size_x"].get<double>(), 159.0, 0.1);
  EXPECT_NEAR(models["4"]["min_z"].get<double>(), 0.0, 1e-9);
  const TriangleMesh cracker = LoadMesh((root / "models" / "obj_000002.ply").string(), 0.001);
  EXPECT_NEAR(cracker.Bounds().sizes().z(), 0.210, 1e-5);

  for (const char* id : {"000001", "000002", "000003"}) {
    SCOPED_TRACE(id);
    const fs::path demo = root / "demos" / id;
    const auto info = ReadJson(demo / "demo.json");
    EXPECT_EQ(info["fps"], 30.0);
    const int frames = info["num_frames"];
    EXPECT_GT(frames, 300);
    EXPECT_EQ(info["blocking_object"], "cracker_box");
    EXPECT_FALSE(info.contains("video"));  // none written
    EXPECT_FALSE(fs::exists(demo / "rgb.mp4"));

    const auto scene_camera = ReadJson(demo / "scene_camera.json");
    ASSERT_EQ(scene_camera.size(), 1u);
    EXPECT_EQ(scene_camera["0"]["cam_K"].size(), 9u);
    EXPECT_EQ(scene_camera["0"]["cam_R_w2c"].size(), 9u);
    EXPECT_EQ(scene_camera["0"]["cam_t_w2c"].size(), 3u);
    EXPECT_EQ(scene_camera["0"]["depth_scale"], 1.0);

    const auto gt = ReadJson(demo / "scene_gt.json");
    ASSERT_EQ(static_cast<int>(gt.size()), frames);
    for (int f : {0, frames / 2, frames - 1}) {
      const auto& objects = gt[std::to_string(f)];
      ASSERT_EQ(objects.size(), 6u);
      for (const auto& o : objects) {
        EXPECT_EQ(o["cam_R_m2c"].size(), 9u);
        EXPECT_EQ(o["cam_t_m2c"].size(), 3u);
      }
    }

    std::istringstream csv(ReadFile(demo / "poses.csv"));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "scene_id,im_id,obj_id,score,R,t,time");
    int rows = 0;
    while (std::getline(csv, line)) {
      std::vector<std::string> fields;
      std::stringstream row(line);
      for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
      ASSERT_EQ(fields.size(), 7u) << line;
      EXPECT_EQ(std::stoi(fields[0]), std::stoi(id));
      const double score = std::stod(fields[3]);
      EXPECT_GT(score, 0.0);
      EXPECT_LE(score, 1.0);
      std::istringstream R(fields[4]), t(fields[5]);
      int count = 0;
      for (double v; R >> v;) ++count;
      EXPECT_EQ(count, 9);
      count = 0;
      for (double v; t >> v;) ++count;
      EXPECT_EQ(count, 3);
      ++rows;
    }
    EXPECT_GT(rows, frames * 6 * 0.9);
    EXPECT_LE(rows, frames * 6);
  }
  EXPECT_FALSE(fs::exists(root / "demos" / "000004"));

  // A smaller run into the same folder leaves no demo of the larger one.
  GenerateKitchen(SmallRun(folder.path(), 1, 1));
  EXPECT_EQ(ListDemos(root), std::vector<std::string>{"000001"});
}

TEST(GenerateKitchen, SameSeedSameBytesOtherSeedOtherDemos) {
  TempFolder a("seed_a"), b("seed_b"), c("seed_c");
  GenerateKitchen(SmallRun(a.path(), 7, 2));
  GenerateKitchen(SmallRun(b.path(), 7, 2));
  GenerateKitchen(SmallRun(c.path(), 8, 2));
  const auto files_a = TextFiles(a.path());
  EXPECT_EQ(files_a.size(), 3u + 2u * 4u);
  EXPECT_TRUE(files_a == TextFiles(b.path()));
  const auto files_c = TextFiles(c.path());
  EXPECT_EQ(files_a.at("domain.json"), files_c.at("domain.json"));
  EXPECT_NE(files_a.at("demos/000001/scene_gt.json"), files_c.at("demos/000001/scene_gt.json"));
  EXPECT_NE(files_a.at("demos/000002/poses.csv"), files_c.at("demos/000002/poses.csv"));
}

TEST(GenerateKitchen, ReadsBackWithTheImporterAsTheTruePoses) {
  TempFolder folder("import");
  KitchenOptions options = SmallRun(folder.path(), 3, 2);
  GenerateKitchen(options);
  const DomainBundle bundle = ReadDomainBundle(folder.path());
  ASSERT_EQ(bundle.domain.objects.size(), 6u);
  EXPECT_EQ(ListDemos(folder.path()), (std::vector<std::string>{"000001", "000002"}));

  const Domain& domain = bundle.domain;
  const KitchenDemo expected = DemonstrateKitchenDemo(domain, 2, options.demos_per_task, options.seed);
  const DemoBundle gt = ReadDemoBundle(folder.path(), "000002", domain, PoseSource::kGroundTruth);
  EXPECT_EQ(gt.record.info.task, "tomato_soup_can/pour/cracker_box/storage");
  EXPECT_EQ(gt.record.info.goal, expected.info.goal);
  ASSERT_EQ(gt.tracks.num_frames, expected.info.num_frames);
  double worst = 0.0;
  for (size_t i = 0; i < domain.objects.size(); ++i) {
    const ObjectTrack* track = gt.tracks.Find(domain.objects[i].obj_id);
    ASSERT_NE(track, nullptr);
    for (int f = 0; f < gt.tracks.num_frames; ++f) {
      const PoseSample& sample = track->samples[static_cast<size_t>(f)];
      ASSERT_TRUE(sample.known());
      worst = std::max(worst, (sample.X_WO.translation() - expected.X_WO[f][i].translation()).norm());
    }
  }
  EXPECT_LT(worst, 1e-5);  // metres: the files keep micrometres

  const DemoBundle tracked = ReadDemoBundle(folder.path(), "000002", domain, PoseSource::kTrackerCsv);
  const double missing = MissingFraction(tracked.tracks);
  EXPECT_GT(missing, 0.0);
  EXPECT_LT(missing, 0.06);
  // The noise is that of the options: about 3 mm per axis.
  double squared = 0.0;
  int count = 0;
  for (size_t i = 0; i < domain.objects.size(); ++i) {
    const ObjectTrack* track = tracked.tracks.Find(domain.objects[i].obj_id);
    for (int f = 0; f < tracked.tracks.num_frames; ++f) {
      const PoseSample& sample = track->samples[static_cast<size_t>(f)];
      if (!sample.known()) continue;
      squared += (sample.X_WO.translation() - expected.X_WO[f][i].translation()).squaredNorm();
      ++count;
    }
  }
  const double per_axis_mm = 1000.0 * std::sqrt(squared / (3.0 * count));
  EXPECT_NEAR(per_axis_mm, 3.0, 0.3);
}

TEST(GenerateKitchen, DropoutsComeInBurstsAtTheRequestedRate) {
  // In memory: the tracker rows of 12 demos, as written to poses.csv.
  TempFolder folder("dropout");
  KitchenOptions options = SmallRun(folder.path(), 5, 12);
  GenerateKitchen(options);
  long expected_rows = 0, rows = 0, bursts = 0;
  for (int n = 1; n <= 12; ++n) {
    char id[16];
    std::snprintf(id, sizeof id, "%06d", n);
    const fs::path demo = folder.path() / "demos" / id;
    const int frames = ReadJson(demo / "demo.json")["num_frames"];
    expected_rows += 6L * frames;
    std::map<int, std::vector<bool>> seen;
    std::istringstream csv(ReadFile(demo / "poses.csv"));
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
      int scene, frame, obj;
      ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%d,", &scene, &frame, &obj), 3);
      auto& mask = seen[obj];
      mask.resize(static_cast<size_t>(frames), false);
      mask[static_cast<size_t>(frame)] = true;
      ++rows;
    }
    for (const auto& [obj, mask] : seen)
      for (size_t f = 0; f < mask.size(); ++f)
        if (!mask[f] && (f == 0 || mask[f - 1])) ++bursts;
  }
  const double missing = 1.0 - static_cast<double>(rows) / static_cast<double>(expected_rows);
  EXPECT_GT(missing, 0.012);
  EXPECT_LT(missing, 0.03);
  // Bursts of several frames, not scattered single rows.
  const double mean_burst = (expected_rows - rows) / static_cast<double>(bursts);
  EXPECT_GT(mean_burst, 4.0);
  EXPECT_LT(mean_burst, 11.0);

  options.out_dir = (folder.path() / "clean").string();
  options.dropout = 0.0;
  options.max_demos = 1;
  GenerateKitchen(options);
  const std::string csv = ReadFile(folder.path() / "clean" / "demos" / "000001" / "poses.csv");
  const int frames = ReadJson(folder.path() / "clean" / "demos" / "000001" / "demo.json")["num_frames"];
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6 * frames);
}

TEST(GenerateKitchen, RejectsBadOptions) {
  KitchenOptions options;
  EXPECT_THROW(GenerateKitchen(options), std::invalid_argument);  // no folder
  options.out_dir = (fs::temp_directory_path() / "motive_samples_never_written").string();
  options.width = 641;
  EXPECT_THROW(GenerateKitchen(options), std::invalid_argument);
  options.width = 640;
  options.dropout = 0.9;
  EXPECT_THROW(GenerateKitchen(options), std::invalid_argument);
  options.dropout = 0.02;
  options.demos_per_task = 0;
  EXPECT_THROW(GenerateKitchen(options), std::invalid_argument);
  EXPECT_FALSE(fs::exists(options.out_dir));
}

// A demo's true poses as tracks, every pose observed.
DemoTracks TruePoseTracks(const Domain& domain, const KitchenDemo& demo) {
  DemoTracks tracks;
  tracks.num_frames = demo.info.num_frames;
  tracks.fps = demo.info.fps;
  for (size_t i = 0; i < domain.objects.size(); ++i) {
    ObjectTrack track;
    track.obj_id = domain.objects[i].obj_id;
    for (const auto& frame : demo.X_WO) track.samples.push_back({frame[i], 1.0, PoseStatus::kObserved});
    tracks.tracks.push_back(std::move(track));
  }
  return tracks;
}

// What every demonstration of the full dataset must show, checked in the
// world frame on the true poses of all 96 demos.
class AllKitchenDemos : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    domain_ = new Domain(KitchenDomain());
    demos_ = new std::vector<KitchenDemo>();
    for (int n = 1; n <= 96; ++n) demos_->push_back(DemonstrateKitchenDemo(*domain_, n, 4, 1));
  }
  static void TearDownTestSuite() {
    delete demos_;
    delete domain_;
  }
  static Domain* domain_;
  static std::vector<KitchenDemo>* demos_;
};
Domain* AllKitchenDemos::domain_ = nullptr;
std::vector<KitchenDemo>* AllKitchenDemos::demos_ = nullptr;

TEST_F(AllKitchenDemos, GoalsMatchTheirTasks) {
  std::map<std::string, int> per_task;
  for (const auto& demo : *demos_) {
    const KitchenTask& task = KitchenTaskOfDemo(std::stoi(demo.info.id), 4);
    EXPECT_EQ(demo.info.task, task.Name());
    ++per_task[demo.info.task];
    EXPECT_EQ(demo.info.blocking_object, task.blocker);
    std::vector<std::string> goal = {"cooked(" + task.ingredient + ")", "in(" + task.ingredient + ",bowl)",
                                     "in_workspace(bowl)"};
    if (task.blocker_to_storage) goal.push_back("in_storage(" + task.blocker + ")");
    std::sort(goal.begin(), goal.end());
    EXPECT_EQ(demo.info.goal, goal) << demo.info.id;
    for (const auto& atom : demo.info.goal) EXPECT_TRUE(IsValidAtom(*domain_, atom)) << atom;
  }
  EXPECT_EQ(per_task.size(), 24u);
  for (const auto& [task, count] : per_task) EXPECT_EQ(count, 4) << task;
}

TEST_F(AllKitchenDemos, BlockerEndsWhereItsGoalSaysAndTheHardCaseIsCommon) {
  int not_goal = 0, not_goal_in_storage = 0;
  std::set<std::string> stoves_of_a_task[24];
  for (const auto& demo : *demos_) {
    const int number = std::stoi(demo.info.id);
    const KitchenTask& task = KitchenTaskOfDemo(number, 4);
    const size_t b = Index(*domain_, task.blocker);
    const Eigen::Isometry3d& X_WB_end = demo.X_WO.back()[b];
    // B moved at all, and off the table's surface never.
    EXPECT_GT((X_WB_end.translation() - demo.X_WO.front()[b].translation()).norm(), 0.05) << demo.info.id;
    const bool in_storage = InRegion(*domain_, "storage", X_WB_end);
    if (task.blocker_to_storage) {
      EXPECT_TRUE(in_storage) << demo.info.id;
      EXPECT_GT(X_WB_end.translation().y(), 0.62) << "well inside storage: " << demo.info.id;
    } else {
      ++not_goal;
      if (in_storage) ++not_goal_in_storage;
    }
    const size_t bowl = Index(*domain_, "bowl");
    for (const auto& frame : demo.X_WO) {
      for (const char* stove : {"stove_left", "stove_right"}) {
        if (InRegion(*domain_, stove, frame[bowl])) stoves_of_a_task[(number - 1) / 4].insert(stove);
      }
    }
  }
  EXPECT_EQ(not_goal, 48);
  EXPECT_GE(3 * not_goal_in_storage, not_goal) << not_goal_in_storage << " of " << not_goal;
  for (const auto& stoves : stoves_of_a_task) EXPECT_EQ(stoves.size(), 2u) << "each task uses both stoves";
}

TEST_F(AllKitchenDemos, RestingObjectsNeverOverlapAndNothingSinks) {
  for (const auto& demo : *demos_) {
    for (size_t f = 0; f < demo.X_WO.size(); f += 3) {
      const auto& frame = demo.X_WO[f];
      std::vector<Polygon2> resting(frame.size());
      std::vector<bool> at_rest(frame.size());
      for (size_t i = 0; i < frame.size(); ++i) {
        at_rest[i] = std::abs(frame[i].translation().z()) < 1e-9 &&
                     (f == 0 || frame[i].isApprox(demo.X_WO[f - 1][i], 1e-12));
        resting[i] = FootprintOf(domain_->objects[i].mesh, frame[i]);
        EXPECT_GE(frame[i].translation().z(), -1e-9);
      }
      for (size_t i = 0; i < frame.size(); ++i)
        for (size_t j = i + 1; j < frame.size(); ++j)
          if (at_rest[i] && at_rest[j]) {
            ASSERT_TRUE(ConvexPolygonsClear(resting[i], resting[j], 0.005))
                << demo.info.id << " frame " << f << ": " << domain_->objects[i].name << " and "
                << domain_->objects[j].name;
          }
    }
  }
}

TEST_F(AllKitchenDemos, PredicatesOnTheTruePosesGiveTheGoalFacts) {
  const SegmentationParams params;
  for (const auto& demo : *demos_) {
    SCOPED_TRACE(demo.info.id);
    const KitchenTask& task = KitchenTaskOfDemo(std::stoi(demo.info.id), 4);
    const DemoTracks tracks = TruePoseTracks(*domain_, demo);
    const std::vector<Segment> segments = SegmentDemo(*domain_, tracks, params);
    // B once, F once (carried, poured, set down), the bowl twice.
    std::map<int, int> per_object;
    for (const auto& s : segments) ++per_object[s.obj_id];
    EXPECT_EQ(per_object[domain_->FindObject(task.blocker)->obj_id], 1);
    EXPECT_EQ(per_object[domain_->FindObject(task.ingredient)->obj_id], 1);
    EXPECT_EQ(per_object[13], 2);
    EXPECT_EQ(per_object.size(), 3u);
    const PredicateTimeline timeline = EvaluatePredicates(*domain_, tracks, segments);
    const auto& final_state = timeline.atoms.back();
    for (const auto& atom : demo.info.goal) EXPECT_TRUE(SetContains(final_state, atom)) << atom;
    EXPECT_FALSE(SetContains(final_state, "in(" + std::string(task.ingredient == "tomato_soup_can"
                                                                  ? "potted_meat_can"
                                                                  : "tomato_soup_can") +
                                              ",bowl)"));
    for (const auto& atom : final_state)
      EXPECT_TRUE(atom.rfind("in_storage(", 0) != 0 || atom == "in_storage(" + task.blocker + ")") << atom;
  }
}

// The sample's demonstrations are legible (the paper's assumption): with
// exact optimal costs on the true poses, Eq. 2 recovers every demo's goal,
// and a blocker's decision is never a near tie (at least 1 cm of optimal
// path between its hypotheses). A layout that lets clearing the way cost
// what storing costs fails here, whatever the planner's noise.
TEST_F(AllKitchenDemos, IntentShowsInTheMotionWithExactCosts) {
  const CostOracle exact = [](const PlanningQuery& query, const PlannerOptions&) {
    const ExactPlanarPath optimum = ExactShortestPath(query);
    PlanResult result;
    if (!optimum.reachable) return result;
    result.cost = optimum.length;
    result.status = optimum.length == 0.0 ? PlanStatus::kAlreadySatisfied : PlanStatus::kExactSolution;
    for (const auto& p : optimum.path) result.path.emplace_back(p.x(), p.y(), query.X_WO_start.translation().z());
    return result;
  };
  const ReasoningParams params;
  int hard_decisions = 0;
  for (const auto& demo : *demos_) {
    SCOPED_TRACE(demo.info.id + " " + demo.info.task);
    const DemoTracks tracks = TruePoseTracks(*domain_, demo);
    const std::vector<Segment> segments = SegmentDemo(*domain_, tracks, SegmentationParams{});
    const DemoReasoning reasoning = ReasonDemo(*domain_, demo.info, tracks, segments, params, 1, exact);
    EXPECT_EQ(reasoning.goal, demo.info.goal);
    const int blocker = domain_->FindObject(demo.info.blocking_object)->obj_id;
    for (size_t k = 0; k < segments.size(); ++k) {
      if (segments[k].obj_id != blocker || !std::isfinite(reasoning.decisions[k].margin)) continue;
      ++hard_decisions;
      EXPECT_GT(reasoning.decisions[k].margin, params.beta * 0.01) << reasoning.decisions[k].reason;
    }
  }
  // Every blocker both achieves in_storage and clears the way in the layouts by storage.
  EXPECT_GE(hard_decisions, 48);
}

TEST(GenerateKitchen, WritesAVideoWithOneFramePerPose) {
  TempFolder folder("video");
  KitchenOptions options = SmallRun(folder.path(), 1, 1);
  options.no_video = false;
  options.width = 160;
  options.height = 120;
  const KitchenSummary summary = GenerateKitchen(options);
  EXPECT_TRUE(summary.video_codec == "avc1" || summary.video_codec == "mp4v") << summary.video_codec;
  const fs::path demo = folder.path() / "demos" / "000001";
  const auto info = ReadJson(demo / "demo.json");
  EXPECT_EQ(info["video"], "rgb.mp4");
  cv::VideoCapture capture((demo / "rgb.mp4").string());
  ASSERT_TRUE(capture.isOpened());
  int frames = 0;
  cv::Mat image, first;
  while (capture.read(image)) {
    if (frames == 0) first = image.clone();
    ++frames;
  }
  EXPECT_EQ(frames, info["num_frames"].get<int>());
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.cols, 160);
  EXPECT_EQ(first.rows, 120);
  // Something is drawn: the picture is not one flat colour.
  cv::Scalar mean, deviation;
  cv::meanStdDev(first, mean, deviation);
  EXPECT_GT(deviation[0] + deviation[1] + deviation[2], 10.0);
}

}  // namespace
}  // namespace motive
