// The failure modes of real pose trackers that `motive samples kitchen` can
// put into poses.csv (KitchenOptions: outliers, symmetric_spin,
// carried_dropout_factor, noise_correlation, rotation_noise_deg), measured
// against scene_gt.json the way a user of the bundle would; at their defaults
// the bundle is the checked-in sample's, byte for byte.
#include "samples/kitchen.h"

#include "common/files.h"
#include "exporters/bundle_reader.h"
#include "reasoning/numeric.h"
#include "render/mesh_io.h"
#include "samples/procedural_meshes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;

using testing::ReadFile;
using testing::ReadJson;

std::string DemoId(int number) {
  char id[16];
  std::snprintf(id, sizeof id, "%06d", number);
  return id;
}

class FailureTempFolder {
 public:
  explicit FailureTempFolder(const std::string& name)
      : path_(fs::temp_directory_path() / ("motive_tracker_failures_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
  }
  ~FailureTempFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

KitchenOptions SmallFailureRun(const fs::path& out, int demos) {
  KitchenOptions options;
  options.out_dir = out.string();
  options.max_demos = demos;
  options.no_video = true;
  return options;
}

// One pose of a frame and object: rotation, translation in mm (camera frame), score.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double score = 0.0;
};
using Key = std::pair<int, int>;  // (frame, obj_id)

std::map<Key, Pose> ReadPosesCsv(const fs::path& demo) {
  std::map<Key, Pose> poses;
  std::istringstream csv(ReadFile(demo / "poses.csv"));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::vector<std::string> fields;
    std::stringstream parts(line);
    for (std::string field; std::getline(parts, field, ',');) fields.push_back(field);
    EXPECT_EQ(fields.size(), 7u) << line;
    Pose pose;
    pose.score = std::stod(fields[3]);
    std::istringstream R(fields[4]), t(fields[5]);
    for (int k = 0; k < 9; ++k) R >> pose.R(k / 3, k % 3);
    for (int k = 0; k < 3; ++k) t >> pose.t(k);
    poses[{std::stoi(fields[1]), std::stoi(fields[2])}] = pose;
  }
  return poses;
}

std::map<Key, Pose> ReadSceneGt(const fs::path& demo) {
  std::map<Key, Pose> poses;
  const nlohmann::json scene_gt = ReadJson(demo / "scene_gt.json");
  for (const auto& [frame, objects] : scene_gt.items()) {
    for (const auto& o : objects) {
      Pose pose;
      for (int k = 0; k < 9; ++k) pose.R(k / 3, k % 3) = o["cam_R_m2c"][k];
      for (int k = 0; k < 3; ++k) pose.t(k) = o["cam_t_m2c"][k];
      poses[{std::stoi(frame), o["obj_id"].get<int>()}] = pose;
    }
  }
  return poses;
}

// The lines of poses.csv by (frame, obj_id).
std::map<Key, std::string> CsvLines(const fs::path& demo) {
  std::map<Key, std::string> lines;
  std::istringstream csv(ReadFile(demo / "poses.csv"));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    int scene, frame, obj;
    if (std::sscanf(line.c_str(), "%d,%d,%d,", &scene, &frame, &obj) == 3) lines[{frame, obj}] = line;
  }
  return lines;
}

double RotationAngle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

// The declared continuous symmetry axes of models_info.json by obj_id (model frame, unit).
std::map<int, Eigen::Vector3d> DeclaredAxes(const fs::path& root) {
  std::map<int, Eigen::Vector3d> axes;
  const nlohmann::json models_info = ReadJson(root / "models" / "models_info.json");
  for (const auto& [id, info] : models_info.items())
    if (info.contains("symmetries_continuous"))
      for (const auto& s : info["symmetries_continuous"])
        axes[std::stoi(id)] = Eigen::Vector3d(s["axis"][0], s["axis"][1], s["axis"][2]).normalized();
  return axes;
}

TEST(TrackerFailureModes, DefaultsWriteTheCheckedInSampleByteForByte) {
  // samples/kitchen-mini was made with these options (its README), before
  // the failure modes existed; everything but the video must come out the same.
  FailureTempFolder folder("defaults");
  KitchenOptions options = SmallFailureRun(folder.path(), 4);
  options.demos_per_task = 1;
  options.width = 320;
  options.height = 240;
  options.outliers = 0.0;
  options.symmetric_spin = false;
  options.carried_dropout_factor = 1.0;
  options.noise_correlation = 0.0;
  options.rotation_noise_deg.reset();
  GenerateKitchen(options);
  const fs::path mini = fs::path(MOTIVE_SOURCE_DIR) / "samples" / "kitchen-mini";
  ASSERT_TRUE(fs::exists(mini / "domain.json"));
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(folder.path())) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), folder.path());
    SCOPED_TRACE(relative.string());
    ASSERT_TRUE(fs::exists(mini / relative));
    if (relative.filename() == "demo.json") {
      nlohmann::json checked_in = ReadJson(mini / relative);
      checked_in.erase("video");  // this run renders none
      EXPECT_EQ(ReadJson(entry.path()), checked_in);
    } else {
      EXPECT_TRUE(ReadFile(entry.path()) == ReadFile(mini / relative));
    }
    ++compared;
  }
  EXPECT_EQ(compared, 3 + 6 + 4 * 4);  // domain, camera, models_info; 6 meshes; 4 files per demo
}

TEST(TrackerFailureModes, OutliersAreGrossErrorsInBurstsOfOneToThreeFrames) {
  FailureTempFolder folder("outliers");
  KitchenOptions options = SmallFailureRun(folder.path() / "outliers", 4);
  options.dropout = 0.0;  // every row present, so that bursts show whole
  options.outliers = 0.1;
  GenerateKitchen(options);
  KitchenOptions clean = options;
  clean.out_dir = (folder.path() / "clean").string();
  clean.outliers = 0.0;
  GenerateKitchen(clean);

  long rows = 0, outlier_rows = 0, far_rows = 0, bursts = 0, rotated_bursts = 0;
  std::map<int, int> burst_lengths;
  double outlier_score = 0.0, normal_score = 0.0, max_outlier_score = 0.0, min_normal_score = 1.0;
  double nearest_outlier_mm = std::numeric_limits<double>::infinity(), farthest_normal_mm = 0.0;
  for (int n = 1; n <= 4; ++n) {
    const fs::path demo = fs::path(options.out_dir) / "demos" / DemoId(n);
    const auto gt = ReadSceneGt(demo);
    const auto tracked = ReadPosesCsv(demo);
    const auto lines = CsvLines(demo);
    const auto clean_lines = CsvLines(fs::path(clean.out_dir) / "demos" / DemoId(n));
    ASSERT_EQ(tracked.size(), gt.size());
    std::map<int, int> run;  // obj_id → length of the current run of outlier frames
    for (const auto& [key, pose] : tracked) {
      const Pose& truth = gt.at(key);
      const double error_mm = (pose.t - truth.t).norm();
      ++rows;
      if (error_mm > 50.0) ++far_rows;
      // The other rows are those of the tracker without outliers.
      const bool outlier = lines.at(key) != clean_lines.at(key);
      int& length = run[key.second];
      if (outlier) {
        ++outlier_rows;
        nearest_outlier_mm = std::min(nearest_outlier_mm, error_mm);
        outlier_score += pose.score;
        max_outlier_score = std::max(max_outlier_score, pose.score);
        // Only translation or also rotation: a gross rotation is one of 30° or more.
        if (length == 0 && RotationAngle(truth.R.transpose() * pose.R) > 20.0 * kPi / 180.0) ++rotated_bursts;
        ++length;
      } else {
        farthest_normal_mm = std::max(farthest_normal_mm, error_mm);
        normal_score += pose.score;
        min_normal_score = std::min(min_normal_score, pose.score);
        if (length > 0) ++burst_lengths[length], ++bursts;
        length = 0;
      }
    }
    for (const auto& [obj, length] : run)
      if (length > 0) ++burst_lengths[length], ++bursts;
  }
  // The fraction of rows farther than 5 cm from the truth is the option's.
  EXPECT_NEAR(static_cast<double>(far_rows) / rows, 0.1, 0.015) << far_rows << " of " << rows;
  EXPECT_NEAR(static_cast<double>(outlier_rows) / rows, 0.1, 0.015) << outlier_rows << " of " << rows;
  EXPECT_GT(nearest_outlier_mm, 50.0 - 20.0);  // 5 cm at least, give or take the 3 mm noise
  EXPECT_LT(farthest_normal_mm, 25.0);
  ASSERT_GT(bursts, 100);
  for (const auto& [length, count] : burst_lengths) {
    EXPECT_GE(length, 1);
    EXPECT_LE(length, 3) << count << " bursts";
  }
  EXPECT_EQ(burst_lengths.size(), 3u);  // 1, 2 and 3 frames all occur
  const double mean_length = static_cast<double>(outlier_rows) / bursts;
  EXPECT_NEAR(mean_length, 2.0, 0.25);
  EXPECT_NEAR(static_cast<double>(rotated_bursts) / bursts, 0.25, 0.07) << rotated_bursts << " of " << bursts;
  // Lower confidence on average, but not a score a threshold could separate.
  EXPECT_LT(outlier_score / outlier_rows, normal_score / (rows - outlier_rows) - 0.1);
  EXPECT_GT(max_outlier_score, min_normal_score + 0.1);
}

TEST(TrackerFailureModes, OutlierErrorsStayWithinTheirRangeAndBurst) {
  FailureTempFolder folder("outlier_range");
  KitchenOptions options = SmallFailureRun(folder.path(), 2);
  options.dropout = 0.0;
  options.noise_mm = 0.0;  // the gross error alone
  options.outliers = 0.2;
  GenerateKitchen(options);
  int checked = 0;
  for (int n = 1; n <= 2; ++n) {
    const fs::path demo = folder.path() / "demos" / DemoId(n);
    const auto gt = ReadSceneGt(demo);
    const auto tracked = ReadPosesCsv(demo);
    for (const auto& [key, pose] : tracked) {
      const Eigen::Vector3d error = pose.t - gt.at(key).t;
      if (error.norm() < 1e-2) continue;
      ++checked;
      EXPECT_GE(error.norm(), 50.0 - 0.01);
      EXPECT_LE(error.norm(), 300.0 + 0.01);
      const double angle = RotationAngle(gt.at(key).R.transpose() * pose.R);
      EXPECT_TRUE(angle < 1e-4 || (angle > 30.0 * kPi / 180.0 - 1e-4 && angle < kPi + 1e-4)) << angle;
      // Within a burst the error is the same, its direction a few degrees off.
      const auto previous = tracked.find({key.first - 1, key.second});
      if (previous == tracked.end()) continue;
      const Eigen::Vector3d previous_error = previous->second.t - gt.at(previous->first).t;
      if (previous_error.norm() < 1e-2) continue;
      EXPECT_NEAR(previous_error.norm(), error.norm(), 0.01);
      EXPECT_GT(previous_error.normalized().dot(error.normalized()), std::cos(15.0 * kPi / 180.0));
      // The rotation error (camera frame, R_reported = R_error · R_true) is the same.
      const Eigen::Matrix3d R_error = pose.R * gt.at(key).R.transpose();
      const Eigen::Matrix3d previous_R_error = previous->second.R * gt.at(previous->first).R.transpose();
      EXPECT_LT(RotationAngle(previous_R_error.transpose() * R_error), 1e-4);
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(TrackerFailureModes, SymmetricSpinTurnsRoundObjectsAboutTheirDeclaredAxisOnly) {
  FailureTempFolder folder("spin");
  KitchenOptions options = SmallFailureRun(folder.path(), 2);
  options.dropout = 0.0;
  options.symmetric_spin = true;
  GenerateKitchen(options);
  const auto axes = DeclaredAxes(folder.path());
  ASSERT_EQ(axes.size(), 2u);
  std::map<int, std::vector<double>> twists;
  double worst_tilt = 0.0, worst_other = 0.0, worst_offset_mm = 0.0;
  for (int n = 1; n <= 2; ++n) {
    const fs::path demo = folder.path() / "demos" / DemoId(n);
    const auto gt = ReadSceneGt(demo);
    for (const auto& [key, pose] : ReadPosesCsv(demo)) {
      const Pose& truth = gt.at(key);
      const Eigen::Matrix3d R_relative = truth.R.transpose() * pose.R;
      worst_offset_mm = std::max(worst_offset_mm, (pose.t - truth.t).norm());
      const auto axis = axes.find(key.second);
      if (axis == axes.end()) {
        worst_other = std::max(worst_other, RotationAngle(R_relative));
        continue;
      }
      // The axis keeps its direction (to the rotation noise) and the twist about it is arbitrary.
      const Eigen::Vector3d a = axis->second;
      worst_tilt = std::max(worst_tilt, std::acos(std::clamp((R_relative * a).dot(a), -1.0, 1.0)));
      const Eigen::Quaterniond q(R_relative);
      double twist = 2.0 * std::atan2(q.vec().dot(a), q.w());
      if (twist > kPi) twist -= 2.0 * kPi;
      if (twist <= -kPi) twist += 2.0 * kPi;
      twists[key.second].push_back(twist);
    }
  }
  EXPECT_LT(worst_tilt, 4.0 * kPi / 180.0);   // rotation noise 0.6° per axis
  EXPECT_LT(worst_other, 4.0 * kPi / 180.0);  // the others are not turned
  EXPECT_LT(worst_offset_mm, 25.0);           // the axes pass through the origin: positions stay (3 mm noise)
  ASSERT_EQ(twists.size(), 2u);
  for (const auto& [obj, angles] : twists) {
    SCOPED_TRACE(obj);
    // Spread evenly over (−π, π]: every eighth of the circle gets its share.
    std::vector<int> bins(8, 0);
    for (double angle : angles) ++bins[std::min(7, static_cast<int>((angle + kPi) / (2.0 * kPi) * 8.0))];
    for (int count : bins) EXPECT_NEAR(count, angles.size() / 8.0, 0.2 * angles.size() / 8.0);
    // Independent from frame to frame.
    double same_eighth = 0;
    for (size_t k = 1; k < angles.size(); ++k)
      if (std::abs(std::remainder(angles[k] - angles[k - 1], 2.0 * kPi)) < kPi / 8.0) ++same_eighth;
    EXPECT_LT(same_eighth / angles.size(), 0.25);
  }
}

TEST(TrackerFailureModes, ASymmetricTurnKeepsTheAxisWhereItIs) {
  // X · S for an axis through an offset o: R_true · Rot and
  // t_true + R_true (o − Rot o), so that the axis's points stay in place.
  const ContinuousSymmetry symmetry{Eigen::Vector3d(0.0, 0.6, 0.8), Eigen::Vector3d(0.01, -0.02, 0.05)};
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  X_CO.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  X_CO.translation() = Eigen::Vector3d(0.1, -0.2, 0.9);
  for (const double theta : {-kPi + 1e-9, -1.0, 0.0, 0.5, kPi}) {
    const Eigen::Isometry3d S = SymmetricTurn(symmetry, theta);
    const Eigen::Matrix3d Rot = Eigen::AngleAxisd(theta, symmetry.axis).toRotationMatrix();
    EXPECT_TRUE(S.linear().isApprox(Rot, 1e-12));
    const Eigen::Isometry3d reported = X_CO * S;
    EXPECT_TRUE(reported.linear().isApprox(X_CO.linear() * Rot, 1e-12));
    EXPECT_TRUE(reported.translation().isApprox(
        X_CO.translation() + X_CO.linear() * (symmetry.offset - Rot * symmetry.offset), 1e-12));
    for (const double s : {-0.1, 0.0, 0.2}) {
      const Eigen::Vector3d on_axis = symmetry.offset + s * symmetry.axis;
      EXPECT_LT((reported * on_axis - X_CO * on_axis).norm(), 1e-12);
    }
  }
}

TEST(TrackerFailureModes, SymmetricSpinLeavesThePointsOfTheAxisInPlace) {
  FailureTempFolder folder("spin_axis");
  KitchenOptions options = SmallFailureRun(folder.path(), 1);
  options.dropout = 0.0;
  options.noise_mm = 0.0;
  options.symmetric_spin = true;
  GenerateKitchen(options);
  const auto gt = ReadSceneGt(folder.path() / "demos" / DemoId(1));
  int turned = 0;
  for (const auto& [key, pose] : ReadPosesCsv(folder.path() / "demos" / DemoId(1))) {
    if (key.second != 4 && key.second != 13) continue;
    const Pose& truth = gt.at(key);
    const Eigen::Vector3d on_axis(0.0, 0.0, 80.0);  // mm, model frame
    EXPECT_LT((pose.t - truth.t).norm(), 0.01);
    EXPECT_LT(((pose.R * on_axis + pose.t) - (truth.R * on_axis + truth.t)).norm(), 0.01);
    if (RotationAngle(truth.R.transpose() * pose.R) > 0.1) ++turned;
  }
  EXPECT_GT(turned, 100);
}

TEST(TrackerFailureModes, CarriedObjectsDropOutMoreOftenThanResting) {
  FailureTempFolder folder("carried");
  KitchenOptions options = SmallFailureRun(folder.path() / "carried", 4);
  options.dropout = 0.05;
  options.carried_dropout_factor = 10.0;
  GenerateKitchen(options);
  KitchenOptions uniform = options;
  uniform.out_dir = (folder.path() / "uniform").string();
  uniform.carried_dropout_factor = 1.0;
  GenerateKitchen(uniform);

  const Domain domain = ReadDomainBundle(options.out_dir).domain;
  long carried = 0, carried_missing = 0, resting = 0, resting_missing = 0, same_rows = 0, rows = 0;
  for (int n = 1; n <= 4; ++n) {
    const KitchenDemo truth = DemonstrateKitchenDemo(domain, n, options.demos_per_task, options.seed);
    const auto lines = CsvLines(fs::path(options.out_dir) / "demos" / DemoId(n));
    const auto uniform_lines = CsvLines(fs::path(uniform.out_dir) / "demos" / DemoId(n));
    for (size_t f = 0; f < truth.X_WO.size(); ++f) {
      for (size_t i = 0; i < domain.objects.size(); ++i) {
        const bool moving = f > 0 && !truth.X_WO[f][i].isApprox(truth.X_WO[f - 1][i], 0.0);
        const auto line = lines.find({static_cast<int>(f), domain.objects[i].obj_id});
        const bool missing = line == lines.end();
        (moving ? carried : resting) += 1;
        (moving ? carried_missing : resting_missing) += missing ? 1 : 0;
        if (missing) continue;
        ++rows;
        // Only which rows are missing changes: the others are the tracker's as before.
        const auto before = uniform_lines.find(line->first);
        if (before != uniform_lines.end() && before->second == line->second) ++same_rows;
      }
    }
  }
  ASSERT_GT(carried, 500);
  const double carried_fraction = static_cast<double>(carried_missing) / carried;
  const double resting_fraction = static_cast<double>(resting_missing) / resting;
  const double overall = static_cast<double>(carried_missing + resting_missing) / (carried + resting);
  EXPECT_GT(carried_fraction, 3.0 * resting_fraction) << carried_fraction << " against " << resting_fraction;
  EXPECT_NEAR(overall, 0.05, 0.02);
  EXPECT_GT(same_rows, rows * 0.9);
}

TEST(TrackerFailureModes, CorrelatedNoiseHasTheRequestedLagOneAutocorrelation) {
  for (const double r : {0.0, 0.8}) {
    SCOPED_TRACE(r);
    FailureTempFolder folder("correlated");
    KitchenOptions options = SmallFailureRun(folder.path(), 2);
    options.dropout = 0.0;
    options.noise_correlation = r;
    GenerateKitchen(options);
    double lag0 = 0.0, lag1 = 0.0, rotation_lag0 = 0.0, rotation_lag1 = 0.0;
    long count = 0;
    for (int n = 1; n <= 2; ++n) {
      const fs::path demo = folder.path() / "demos" / DemoId(n);
      const auto gt = ReadSceneGt(demo);
      const auto tracked = ReadPosesCsv(demo);
      for (const auto& [key, pose] : tracked) {
        const auto previous = tracked.find({key.first - 1, key.second});
        if (previous == tracked.end()) continue;
        const Eigen::Vector3d error = pose.t - gt.at(key).t;
        const Eigen::Vector3d previous_error = previous->second.t - gt.at(previous->first).t;
        lag0 += error.squaredNorm();
        lag1 += error.dot(previous_error);
        // The rotation noise, as a rotation vector in the model frame.
        const Eigen::AngleAxisd rotation(gt.at(key).R.transpose() * pose.R);
        const Eigen::AngleAxisd previous_rotation(gt.at(previous->first).R.transpose() * previous->second.R);
        const Eigen::Vector3d w = rotation.angle() * rotation.axis();
        const Eigen::Vector3d previous_w = previous_rotation.angle() * previous_rotation.axis();
        rotation_lag0 += w.squaredNorm();
        rotation_lag1 += w.dot(previous_w);
        ++count;
      }
    }
    EXPECT_NEAR(lag1 / lag0, r, 0.05);
    EXPECT_NEAR(rotation_lag1 / rotation_lag0, r, 0.05);
    // The marginal spread stays that of --noise-mm (3 mm) and of its rotation (0.6°).
    EXPECT_NEAR(std::sqrt(lag0 / (3.0 * count)), 3.0, 0.3);
    EXPECT_NEAR(std::sqrt(rotation_lag0 / (3.0 * count)) * 180.0 / kPi, 0.6, 0.06);
  }
}

TEST(TrackerFailureModes, RotationNoiseDegreesSetsTheRotationNoiseAlone) {
  FailureTempFolder folder("rotation_noise");
  KitchenOptions options = SmallFailureRun(folder.path(), 1);
  options.dropout = 0.0;
  options.noise_mm = 0.0;
  options.rotation_noise_deg = 2.0;
  GenerateKitchen(options);
  const fs::path demo = folder.path() / "demos" / DemoId(1);
  const auto gt = ReadSceneGt(demo);
  double squared = 0.0, worst_mm = 0.0;
  long count = 0;
  for (const auto& [key, pose] : ReadPosesCsv(demo)) {
    const Eigen::AngleAxisd rotation(gt.at(key).R.transpose() * pose.R);
    squared += rotation.angle() * rotation.angle();
    worst_mm = std::max(worst_mm, (pose.t - gt.at(key).t).norm());
    ++count;
  }
  EXPECT_NEAR(std::sqrt(squared / (3.0 * count)) * 180.0 / kPi, 2.0, 0.15);
  EXPECT_LT(worst_mm, 0.01);  // no position noise
}

// Whether `mesh` is round about the axis through `offset` (metres), to its
// resolution: its vertices off the axis form rings of one size n ≥ 16 about
// it, and turning it by 360°/n maps every vertex onto a vertex.
bool TurnsOntoItself(const TriangleMesh& mesh, const Eigen::Vector3d& axis, const Eigen::Vector3d& offset) {
  std::map<long, int> ring_size;  // by height along the axis, µm
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = v - offset;
    if ((p - p.dot(axis) * axis).norm() > 1e-9) ++ring_size[std::lround(p.dot(axis) * 1e6)];
  }
  if (ring_size.empty()) return false;
  const int steps = ring_size.begin()->second;
  for (const auto& [height, size] : ring_size)
    if (size != steps) return false;
  if (steps < 16) return false;
  const Eigen::AngleAxisd turn(2.0 * kPi / steps, axis);
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d turned = offset + turn * (v - offset);
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& w : mesh.vertices) nearest = std::min(nearest, (w - turned).norm());
    if (nearest > 2e-6) return false;  // the file keeps micrometres
  }
  return true;
}

TEST(TrackerFailureModes, ModelsInfoDeclaresTheSymmetriesOfTheRoundObjects) {
  FailureTempFolder folder("models_info");
  GenerateKitchen(SmallFailureRun(folder.path(), 1));
  const nlohmann::json info = ReadJson(folder.path() / "models" / "models_info.json");
  const std::set<std::string> round = {"4", "13"};  // tomato_soup_can, bowl
  for (const auto& [id, model] : info.items()) {
    SCOPED_TRACE(id);
    EXPECT_FALSE(model.contains("symmetries_discrete"));  // boxes stand for printed, unsymmetric objects
    EXPECT_EQ(model.contains("symmetries_continuous"), round.count(id) == 1);
    // The mesh as written (mm, read back in metres).
    char file[64];
    std::snprintf(file, sizeof file, "obj_%06d.ply", std::stoi(id));
    const TriangleMesh mesh = LoadMesh((folder.path() / "models" / file).string(), 0.001);
    if (!model.contains("symmetries_continuous")) {
      EXPECT_FALSE(TurnsOntoItself(mesh, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()));
      continue;
    }
    ASSERT_EQ(model["symmetries_continuous"].size(), 1u);
    const auto& symmetry = model["symmetries_continuous"][0];
    EXPECT_EQ(symmetry["axis"], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
    EXPECT_EQ(symmetry["offset"], nlohmann::json::parse("[0.0, 0.0, 0.0]"));
    const Eigen::Vector3d axis(symmetry["axis"][0], symmetry["axis"][1], symmetry["axis"][2]);
    const Eigen::Vector3d offset =
        0.001 * Eigen::Vector3d(symmetry["offset"][0], symmetry["offset"][1], symmetry["offset"][2]);
    EXPECT_TRUE(TurnsOntoItself(mesh, axis, offset));
  }
  // And the domain the generator reasons with has the same.
  for (const auto& object : KitchenDomain().objects)
    EXPECT_EQ(object.symmetries.continuous.size(), object.name == "tomato_soup_can" || object.name == "bowl" ? 1u : 0u)
        << object.name;
}

TEST(TrackerFailureModes, EveryFailureModeTogetherIsDeterministicAndTouchesOnlyPosesCsv) {
  FailureTempFolder a("all_a"), b("all_b"), plain("all_plain");
  const auto all_on = [](const fs::path& out) {
    KitchenOptions options = SmallFailureRun(out, 2);
    options.outliers = 0.05;
    options.symmetric_spin = true;
    options.carried_dropout_factor = 5.0;
    options.noise_correlation = 0.5;
    options.rotation_noise_deg = 1.0;
    return options;
  };
  GenerateKitchen(all_on(a.path()));
  GenerateKitchen(all_on(b.path()));
  GenerateKitchen(SmallFailureRun(plain.path(), 2));
  for (const auto& entry : fs::recursive_directory_iterator(a.path())) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), a.path());
    SCOPED_TRACE(relative.string());
    EXPECT_TRUE(ReadFile(entry.path()) == ReadFile(b.path() / relative));
    if (relative.filename() == "poses.csv")
      EXPECT_FALSE(ReadFile(entry.path()) == ReadFile(plain.path() / relative));
    else
      EXPECT_TRUE(ReadFile(entry.path()) == ReadFile(plain.path() / relative));
  }
  // The bundle still reads back as tracker output, with the declared symmetries.
  const DomainBundle bundle = ReadDomainBundle(a.path());
  for (const auto& object : bundle.domain.objects) {
    SCOPED_TRACE(object.name);
    const bool round = object.name == "tomato_soup_can" || object.name == "bowl";
    ASSERT_EQ(object.symmetries.continuous.size(), round ? 1u : 0u);
    if (round) {
      EXPECT_TRUE(object.symmetries.continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
      EXPECT_LT(object.symmetries.continuous[0].offset.norm(), 1e-12);
    }
    EXPECT_TRUE(object.symmetries.discrete.empty());
  }
  const DemoBundle demo = ReadDemoBundle(a.path(), "000001", bundle.domain, PoseSource::kTrackerCsv);
  EXPECT_EQ(demo.tracks.tracks.size(), 6u);
}

TEST(TrackerFailureModes, RejectsOutOfRangeValuesNamingTheOption) {
  const fs::path never = fs::temp_directory_path() / "motive_tracker_failures_never_written";
  fs::remove_all(never);
  const struct {
    const char* option;
    std::function<void(KitchenOptions&)> set;
  } cases[] = {
      {"--outliers", [](KitchenOptions& o) { o.outliers = 0.3; }},
      {"--outliers", [](KitchenOptions& o) { o.outliers = -0.01; }},
      {"--outliers", [](KitchenOptions& o) { o.outliers = std::nan(""); }},
      {"--carried-dropout-factor", [](KitchenOptions& o) { o.carried_dropout_factor = 0.5; }},
      {"--carried-dropout-factor", [](KitchenOptions& o) { o.carried_dropout_factor = 21.0; }},
      {"--noise-correlation", [](KitchenOptions& o) { o.noise_correlation = 1.0; }},
      {"--noise-correlation", [](KitchenOptions& o) { o.noise_correlation = -0.1; }},
      {"--rotation-noise-deg", [](KitchenOptions& o) { o.rotation_noise_deg = -1.0; }},
      {"--rotation-noise-deg", [](KitchenOptions& o) { o.rotation_noise_deg = 31.0; }},
  };
  for (const auto& c : cases) {
    KitchenOptions options = SmallFailureRun(never, 1);
    c.set(options);
    try {
      GenerateKitchen(options);
      ADD_FAILURE() << c.option << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.option), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("must lie in ["), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(never));
}

// The command line, as a user runs it: a usage error (exit code 2) whose
// first line names the option and its range, the second pointing to the
// help. Needs the built motive binary (the samples suite does not build it:
// skipped where it is missing).
TEST(TrackerFailureModes, TheCommandRejectsOutOfRangeValuesInOneLine) {
  if (!fs::exists(MOTIVE_EXE)) GTEST_SKIP() << "no " << MOTIVE_EXE;
  FailureTempFolder folder("command");
  fs::create_directories(folder.path());
  const std::string out = (folder.path() / "kitchen").string();
  const std::vector<std::pair<std::string, std::string>> cases = {{"--outliers", "0.5"},
                                                                  {"--carried-dropout-factor", "0"},
                                                                  {"--noise-correlation", "1"},
                                                                  {"--rotation-noise-deg", "-2"}};
  for (const auto& [option, value] : cases) {
    SCOPED_TRACE(option);
    const fs::path err = folder.path() / "stderr.txt";
    const std::string command = std::string("'") + MOTIVE_EXE + "' samples kitchen --no-video --max-demos 1 --out '" +
                                out + "' " + option + " " + value + " > /dev/null 2> '" + err.string() + "'";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    const std::string message = ReadFile(err);
    EXPECT_EQ(message.rfind("motive: " + option + ": must be from ", 0), 0u) << message;
    EXPECT_NE(message.find(", not " + value + "\nRun 'motive samples kitchen --help' for usage.\n"), std::string::npos)
        << message;
    EXPECT_FALSE(fs::exists(fs::path(out) / "domain.json"));
  }
  // In range, the options are taken.
  const std::string command = std::string("'") + MOTIVE_EXE + "' samples kitchen --no-video --max-demos 1 --out '" +
                              out + "' --outliers 0.1 --symmetric-spin --carried-dropout-factor 4 " +
                              "--noise-correlation 0.9 --rotation-noise-deg 1.5 > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::exists(fs::path(out) / "demos" / "000001" / "poses.csv"));
}

}  // namespace
}  // namespace motive
