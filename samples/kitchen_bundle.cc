// Writing the mockup kitchen as a dataset bundle (FORMATS.md). Numbers are
// printed with fixed precision and objects in a fixed order, so the same
// seed gives byte-identical JSON and CSV files.
#include "samples/kitchen.h"

#include "exporters/bounded_queue.h"
#include "exporters/mp4_writer.h"
#include "reasoning/numeric.h"
#include "reasoning/parallel.h"
#include "render/mesh_io.h"
#include "render/scene_renderer.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;

uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Fixed precision without trailing zeros, and never "-0".
std::string Number(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

double Rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(value * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no negative zero
}

std::string JoinNumbers(const double* values, int count, int decimals, const char* separator) {
  std::string text;
  for (int i = 0; i < count; ++i) {
    if (i) text += separator;
    text += Number(values[i], decimals);
  }
  return text;
}

// Row-major 9 numbers of a rotation and 3 of a translation in mm.
void RotationTranslationMm(const Eigen::Isometry3d& X, double R[9], double t[3]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R[3 * r + c] = X.linear()(r, c);
  for (int i = 0; i < 3; ++i) t[i] = 1000.0 * X.translation()(i);
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << text;
  out.close();
  if (!out) throw std::runtime_error("error while writing " + path.string());
}

std::string DomainJson(const Domain& domain) {
  nlohmann::ordered_json j;
  j["name"] = domain.name;
  j["table"] = {{"min", {domain.table_min.x(), domain.table_min.y()}},
                {"max", {domain.table_max.x(), domain.table_max.y()}}};
  nlohmann::ordered_json regions = nlohmann::ordered_json::object();
  for (const auto& region : domain.regions) {
    nlohmann::ordered_json polygon = nlohmann::ordered_json::array();
    for (const auto& p : region.polygon) polygon.push_back({p.x(), p.y()});
    regions[region.name] = polygon;
  }
  j["regions"] = regions;
  nlohmann::ordered_json predicates = nlohmann::ordered_json::object();
  for (const auto& predicate : domain.region_predicates) predicates[predicate.name] = predicate.regions;
  j["region_predicates"] = predicates;
  nlohmann::ordered_json objects = nlohmann::ordered_json::object();
  for (const auto& object : domain.objects) {
    nlohmann::ordered_json o = {{"obj_id", object.obj_id}};
    if (object.ingredient) o["ingredient"] = true;
    if (object.container) o["container"] = true;
    objects[object.name] = o;
  }
  j["objects"] = objects;
  j["cook_seconds"] = domain.cook_seconds;
  return j.dump(2) + "\n";
}

std::string ModelsInfoJson(const Domain& domain) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& object : domain.objects) {
    const Eigen::AlignedBox3d bounds = object.mesh.Bounds();
    j[std::to_string(object.obj_id)] = {{"diameter", Rounded(1000.0 * object.diameter, 3)},
                                        {"min_x", Rounded(1000.0 * bounds.min().x(), 3)},
                                        {"min_y", Rounded(1000.0 * bounds.min().y(), 3)},
                                        {"min_z", Rounded(1000.0 * bounds.min().z(), 3)},
                                        {"size_x", Rounded(1000.0 * bounds.sizes().x(), 3)},
                                        {"size_y", Rounded(1000.0 * bounds.sizes().y(), 3)},
                                        {"size_z", Rounded(1000.0 * bounds.sizes().z(), 3)}};
    // BOP's form: a unit axis and a point of it, model frame, mm.
    if (!object.symmetries.continuous.empty()) {
      nlohmann::ordered_json continuous = nlohmann::ordered_json::array();
      for (const auto& symmetry : object.symmetries.continuous) {
        const Eigen::Vector3d axis = symmetry.axis.normalized();
        continuous.push_back({{"axis", {Rounded(axis.x(), 6), Rounded(axis.y(), 6), Rounded(axis.z(), 6)}},
                              {"offset",
                               {Rounded(1000.0 * symmetry.offset.x(), 3), Rounded(1000.0 * symmetry.offset.y(), 3),
                                Rounded(1000.0 * symmetry.offset.z(), 3)}}});
      }
      j[std::to_string(object.obj_id)]["symmetries_continuous"] = continuous;
    }
    if (!object.symmetries.discrete.empty()) {
      nlohmann::ordered_json discrete = nlohmann::ordered_json::array();
      for (const auto& S : object.symmetries.discrete) {
        nlohmann::ordered_json matrix = nlohmann::ordered_json::array();
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) matrix.push_back(Rounded((r < 3 && c == 3 ? 1000.0 : 1.0) * S.matrix()(r, c), 6));
        discrete.push_back(matrix);
      }
      j[std::to_string(object.obj_id)]["symmetries_discrete"] = discrete;
    }
  }
  return j.dump(2) + "\n";
}

std::string CameraJson(const CameraFrame& camera, int width, int height) {
  nlohmann::ordered_json j = {{"cx", camera.K(0, 2)}, {"cy", camera.K(1, 2)},  {"depth_scale", 1.0},
                              {"fx", camera.K(0, 0)}, {"fy", camera.K(1, 1)},  {"height", height},
                              {"width", width}};
  return j.dump(2) + "\n";
}

std::string SceneCameraJson(const CameraFrame& camera) {
  double K[9], R[9], t[3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K[3 * r + c] = camera.K(r, c);
  RotationTranslationMm(camera.X_CW, R, t);
  return "{\n  \"0\": {\"cam_K\": [" + JoinNumbers(K, 9, 6, ", ") + "], \"cam_R_w2c\": [" +
         JoinNumbers(R, 9, 8, ", ") + "], \"cam_t_w2c\": [" + JoinNumbers(t, 3, 4, ", ") +
         "], \"depth_scale\": 1.0}\n}\n";
}

std::string DemoJson(const DemoInfo& info) {
  nlohmann::ordered_json j;
  j["fps"] = info.fps;
  j["num_frames"] = info.num_frames;
  j["task"] = info.task;
  j["goal"] = info.goal;
  j["blocking_object"] = info.blocking_object;
  if (!info.video.empty()) j["video"] = info.video;
  return j.dump(2) + "\n";
}

std::string SceneGtJson(const Domain& domain, const CameraFrame& camera, const KitchenDemo& demo) {
  std::string text = "{\n";
  double R[9], t[3];
  for (size_t f = 0; f < demo.X_WO.size(); ++f) {
    text += "  \"" + std::to_string(f) + "\": [";
    for (size_t i = 0; i < domain.objects.size(); ++i) {
      RotationTranslationMm(camera.X_CW * demo.X_WO[f][i], R, t);
      if (i) text += ", ";
      text += "{\"obj_id\": " + std::to_string(domain.objects[i].obj_id) + ", \"cam_R_m2c\": [" +
              JoinNumbers(R, 9, 6, ", ") + "], \"cam_t_m2c\": [" + JoinNumbers(t, 3, 3, ", ") + "]}";
    }
    text += f + 1 < demo.X_WO.size() ? "],\n" : "]\n";
  }
  return text + "}\n";
}

// The random stream `stream` of demo `demo_number`'s tracker output.
std::mt19937_64 TrackerStream(const KitchenOptions& options, uint64_t stream, int demo_number) {
  return std::mt19937_64(Mix(options.seed ^ Mix(stream + static_cast<uint64_t>(demo_number))));
}

// The first stream is the white noise, the scores and the dropouts, as it
// was before the other failure modes; those draw from streams of their own.
constexpr uint64_t kNoiseStream = 0x7261636bull;
constexpr uint64_t kOutlierStream = 0x6f75746cull;
constexpr uint64_t kSpinStream = 0x7370696eull;

// The fraction of rows missing when bursts of mean length `mean_burst`
// start at `rate` per row (the relation the dropout rate is chosen by).
double BurstMissingFraction(double rate, double mean_burst) {
  return rate * mean_burst / (1.0 + rate * mean_burst);
}

// The dropout burst rate at rest when bursts start `factor` times as often
// in the `carried` fraction of the rows, so that `dropout` of all rows are
// missing on average.
double RestingBurstRate(double dropout, double factor, double carried, double mean_burst) {
  const auto missing = [&](double rate) {
    return carried * BurstMissingFraction(std::min(1.0, factor * rate), mean_burst) +
           (1.0 - carried) * BurstMissingFraction(rate, mean_burst);
  };
  double low = 0.0, high = 1.0;
  if (dropout <= 0.0) return 0.0;
  if (missing(high) <= dropout) return high;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (low + high);
    (missing(mid) < dropout ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

// Gross errors of one object's rows, in bursts of 1-3 frames that never
// touch (a clean row follows each), so that `fraction` of the rows are
// outliers: with mean length L and one clean row after each burst, bursts
// starting at rate f / (L (1 - f)) per free row leave f of the rows in one.
class OutlierBursts {
 public:
  OutlierBursts(double fraction, std::mt19937_64& rng) : rng_(rng) {
    const double mean_length = 2.0;
    rate_ = fraction / (mean_length * (1.0 - fraction));
  }

  // Advances by one row: whether it is an outlier, and its error
  // (translation in mm, rotation in the camera frame) and score.
  bool Next(Eigen::Vector3d& offset_mm, Eigen::Matrix3d& R_error, double& score) {
    // Every number is drawn in every row so that one choice does not shift the others.
    const double start = unit_(rng_);
    const int length = std::uniform_int_distribution<int>(1, 3)(rng_);
    Eigen::Vector3d direction(normal_(rng_), normal_(rng_), normal_(rng_));
    const double magnitude_mm = std::uniform_real_distribution<double>(50.0, 300.0)(rng_);
    const bool rotated = unit_(rng_) < 0.25;
    Eigen::Vector3d axis(normal_(rng_), normal_(rng_), normal_(rng_));
    const double angle = std::uniform_real_distribution<double>(30.0, 180.0)(rng_) * kPi / 180.0;
    const Eigen::Vector3d jitter(normal_(rng_), normal_(rng_), normal_(rng_));
    const double score_draw = unit_(rng_);
    if (frames_left_ == 0) {
      if (clean_row_due_) {
        clean_row_due_ = false;  // so that bursts never touch
      } else if (start < rate_) {
        frames_left_ = length;
        if (direction.norm() < 1e-12) direction = Eigen::Vector3d::UnitX();
        if (axis.norm() < 1e-12) axis = Eigen::Vector3d::UnitZ();
        magnitude_mm_ = magnitude_mm;
        direction_ = direction.normalized();
        R_error_ = rotated ? Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix()
                           : Eigen::Matrix3d::Identity();
      }
    }
    if (frames_left_ == 0) return false;
    if (--frames_left_ == 0) clean_row_due_ = true;
    // The same error, its direction varied by a few degrees from frame to frame.
    offset_mm = magnitude_mm_ * (direction_ + 0.03 * jitter).normalized();
    R_error = R_error_;
    score = 0.3 + 0.55 * (1.0 - score_draw);  // in (0.3, 0.85]: lower, but overlapping (0.55, 1]
    return true;
  }

 private:
  std::mt19937_64& rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
  double rate_ = 0.0;
  int frames_left_ = 0;
  bool clean_row_due_ = false;
  double magnitude_mm_ = 0.0;
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R_error_ = Eigen::Matrix3d::Identity();
};

// A tracker's view of the true poses: Gaussian noise on position and
// orientation, scores, and short bursts in which an object is lost (its
// rows are absent). Bursts last 3-12 frames and start at the rate that
// leaves `dropout` of the rows missing on average. The options of real
// trackers' failure modes add: noise correlated over frames, gross-error
// bursts, symmetric objects turned about their axis, dropouts more frequent
// while an object is carried (see KitchenOptions).
std::string PosesCsv(const Domain& domain, const CameraFrame& camera, const KitchenDemo& demo, int demo_number,
                     const KitchenOptions& options) {
  std::mt19937_64 rng = TrackerStream(options, kNoiseStream, demo_number);
  std::normal_distribution<double> position_noise(0.0, options.noise_mm);
  const double rotation_sigma = options.rotation_noise_deg ? *options.rotation_noise_deg * kPi / 180.0
                                                           : options.noise_mm * 0.2 * kPi / 180.0;  // 0.6° at 3 mm
  std::normal_distribution<double> rotation_noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> burst_length(3, 12);
  const double mean_burst = 7.5;
  const size_t num_objects = domain.objects.size();

  // Dropouts: one rate, or one at rest and `factor` times it while carried.
  const auto carried = [&](size_t f, size_t i) {
    return f > 0 && demo.X_WO[f][i].matrix() != demo.X_WO[f - 1][i].matrix();
  };
  double burst_rate = options.dropout / (mean_burst * (1.0 - options.dropout));
  double carried_burst_rate = burst_rate;
  if (options.carried_dropout_factor != 1.0) {
    size_t carried_rows = 0;
    for (size_t f = 0; f < demo.X_WO.size(); ++f)
      for (size_t i = 0; i < num_objects; ++i) carried_rows += carried(f, i) ? 1 : 0;
    const size_t all_rows = demo.X_WO.size() * num_objects;
    const double carried_fraction =
        all_rows == 0 ? 0.0 : static_cast<double>(carried_rows) / static_cast<double>(all_rows);
    burst_rate = RestingBurstRate(options.dropout, options.carried_dropout_factor, carried_fraction, mean_burst);
    carried_burst_rate = std::min(1.0, options.carried_dropout_factor * burst_rate);
  }
  std::vector<int> lost_for(num_objects, 0);

  // Correlated noise: the AR(1) state of each object's position (mm) and rotation (rad) errors.
  const double r = options.noise_correlation;
  const double innovation = std::sqrt(1.0 - r * r);
  std::vector<Eigen::Vector3d> position_error(num_objects, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> rotation_error(num_objects, Eigen::Vector3d::Zero());

  std::mt19937_64 outlier_rng = TrackerStream(options, kOutlierStream, demo_number);
  std::vector<OutlierBursts> outliers;
  outliers.reserve(num_objects);
  if (options.outliers > 0.0)
    for (size_t i = 0; i < num_objects; ++i) outliers.emplace_back(options.outliers, outlier_rng);
  std::mt19937_64 spin_rng = TrackerStream(options, kSpinStream, demo_number);
  std::uniform_real_distribution<double> spin_unit(0.0, 1.0);

  std::string text = "scene_id,im_id,obj_id,score,R,t,time\n";
  double R[9], t[3];
  for (size_t f = 0; f < demo.X_WO.size(); ++f) {
    for (size_t i = 0; i < num_objects; ++i) {
      // Draw every random number in every row so that one choice does not
      // shift the others.
      const bool starts_burst = unit(rng) < (carried_burst_rate != burst_rate && carried(f, i) ? carried_burst_rate
                                                                                               : burst_rate);
      const int length = burst_length(rng);
      Eigen::Vector3d axis(rotation_noise(rng), rotation_noise(rng), rotation_noise(rng));
      Eigen::Vector3d offset_mm(position_noise(rng), position_noise(rng), position_noise(rng));
      double score = 0.55 + 0.45 * (1.0 - unit(rng));  // in (0.55, 1]
      Eigen::Vector3d rotation = rotation_sigma * axis;
      if (r > 0.0) {
        if (f > 0) {
          offset_mm = r * position_error[i] + innovation * offset_mm;
          rotation = r * rotation_error[i] + innovation * rotation;
        }
        position_error[i] = offset_mm;
        rotation_error[i] = rotation;
      }
      Eigen::Vector3d outlier_offset_mm = Eigen::Vector3d::Zero();
      Eigen::Matrix3d R_outlier = Eigen::Matrix3d::Identity();
      double outlier_score = 0.0;
      const bool outlier = !outliers.empty() && outliers[i].Next(outlier_offset_mm, R_outlier, outlier_score);
      const double spin_draw = options.symmetric_spin ? spin_unit(spin_rng) : 0.0;
      if (lost_for[i] == 0 && starts_burst) lost_for[i] = length;
      if (lost_for[i] > 0) {
        --lost_for[i];
        continue;
      }
      Eigen::Isometry3d X_CO = camera.X_CW * demo.X_WO[f][i];
      const ObjectSymmetries& symmetries = domain.objects[i].symmetries;
      if (options.symmetric_spin && !symmetries.continuous.empty()) {
        // X_CO · S for S the turn by θ in (−π, π] about the axis through its offset.
        X_CO = X_CO * SymmetricTurn(symmetries.continuous.front(), kPi - 2.0 * kPi * spin_draw);
      }
      if (rotation.norm() > 0.0)
        X_CO.linear() = X_CO.linear() * Eigen::AngleAxisd(rotation.norm(), rotation.normalized()).toRotationMatrix();
      if (outlier) {
        X_CO.linear() = R_outlier * X_CO.linear();
        offset_mm += outlier_offset_mm;
        score = outlier_score;
      }
      RotationTranslationMm(X_CO, R, t);
      for (int k = 0; k < 3; ++k) t[k] += offset_mm(k);
      text += std::to_string(demo_number) + "," + std::to_string(f) + "," + std::to_string(domain.objects[i].obj_id) +
              "," + Number(score, 3) + "," + JoinNumbers(R, 9, 6, " ") + "," + JoinNumbers(t, 3, 3, " ") + ",-1\n";
    }
  }
  return text;
}

void Validate(const KitchenOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("kitchen: the output folder is empty");
  if (options.demos_per_task < 1) throw std::invalid_argument("kitchen: demos_per_task must be at least 1");
  if (options.max_demos < 0) throw std::invalid_argument("kitchen: max_demos must not be negative");
  if (!(options.noise_mm >= 0.0 && options.noise_mm <= 100.0))
    throw std::invalid_argument("kitchen: noise_mm must lie in [0, 100]");
  if (!(options.dropout >= 0.0 && options.dropout <= 0.5))
    throw std::invalid_argument("kitchen: dropout must lie in [0, 0.5]");
  // The options of the trackers' failure modes name their command-line
  // option and the value given, which is all a user needs to correct it.
  const auto check_range = [](double value, double low, double high, const char* option) {
    if (!(value >= low && value <= high))
      throw std::invalid_argument(std::string("kitchen: ") + option + " must lie in [" + Number(low, 6) + ", " +
                                  Number(high, 6) + "] (got " + Number(value, 6) + ")");
  };
  check_range(options.outliers, 0.0, 0.2, "--outliers");
  check_range(options.carried_dropout_factor, 1.0, 20.0, "--carried-dropout-factor");
  check_range(options.noise_correlation, 0.0, 0.99, "--noise-correlation");
  if (options.rotation_noise_deg) check_range(*options.rotation_noise_deg, 0.0, 30.0, "--rotation-noise-deg");
  if (options.jobs < 1) throw std::invalid_argument("kitchen: jobs must be at least 1");
  if (options.width < 16 || options.height < 16 || options.width % 2 || options.height % 2 ||
      options.width > 4096 || options.height > 4096)
    throw std::invalid_argument("kitchen: width and height must be even numbers in [16, 4096]");
}

// What writing one demo gave.
struct DemoWritten {
  int frames = 0;
  std::string video_codec;  ///< empty without video
};

// Writes demo `number` into `folder`: rgb.mp4 drawn by `renderer` (none
// without video), demo.json, scene_camera.json, scene_gt.json, poses.csv.
// Its bytes follow from the options and the demo alone (its own random
// streams, a fixed encoder thread count), not from which thread or
// renderer made it or what was made before.
DemoWritten WriteDemo(const Domain& domain, const CameraFrame& camera, const KitchenOptions& options, int number,
                      KitchenDemo& demo, Renderer* renderer, const fs::path& folder) {
  DemoWritten written;
  if (renderer) {
    demo.info.video = "rgb.mp4";
    // H.264 where libavcodec has libx264, else MPEG-4 part 2; a fixed
    // thread count, so that the same seed gives the same bytes anywhere.
    Mp4WriterSettings video;
    video.width = options.width;
    video.height = options.height;
    video.fps = demo.info.fps;
    video.threads = 2;
    Mp4Writer writer((folder / demo.info.video).string(), video);
    written.video_codec = writer.codec();
    // Drawing (this thread, the renderer's) and encoding (a thread of its
    // own) overlap; the frames go through in order, so the bytes are those
    // of drawing and encoding one after the other.
    BoundedQueue<cv::Mat> drawn(4), free_frames(4);
    for (int i = 0; i < 4; ++i) free_frames.Push(cv::Mat());
    std::exception_ptr encoder_error;
    std::thread encoder([&] {
      try {
        while (auto image = drawn.Pop()) {
          writer.Write(*image);
          free_frames.Push(std::move(*image));
        }
      } catch (...) {
        encoder_error = std::current_exception();
        drawn.Close();  // stops the drawing
        free_frames.Close();
      }
    });
    std::exception_ptr drawing_error;
    try {
      RenderScene scene;
      scene.domain = &domain;
      scene.clear_color = cv::Scalar(235, 235, 235);
      for (const auto& frame : demo.X_WO) {
        std::optional<cv::Mat> image = free_frames.Pop();
        if (!image) break;  // the encoder failed
        scene.objects.clear();
        for (size_t i = 0; i < domain.objects.size(); ++i)
          scene.objects.push_back({domain.objects[i].obj_id, frame[i]});
        renderer->Render(camera, scene, *image);
        if (!drawn.Push(std::move(*image))) break;
      }
    } catch (...) {
      drawing_error = std::current_exception();
    }
    drawn.Close();
    encoder.join();
    if (drawing_error) std::rethrow_exception(drawing_error);
    if (encoder_error) std::rethrow_exception(encoder_error);
    writer.Finish();
  }
  WriteText(folder / "demo.json", DemoJson(demo.info));
  WriteText(folder / "scene_camera.json", SceneCameraJson(camera));
  WriteText(folder / "scene_gt.json", SceneGtJson(domain, camera, demo));
  WriteText(folder / "poses.csv", PosesCsv(domain, camera, demo, number, options));
  written.frames = demo.info.num_frames;
  return written;
}

}  // namespace

Eigen::Isometry3d SymmetricTurn(const ContinuousSymmetry& symmetry, double theta) {
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.linear() = Eigen::AngleAxisd(theta, symmetry.axis.normalized()).toRotationMatrix();
  S.translation() = symmetry.offset - S.linear() * symmetry.offset;
  return S;
}

KitchenSummary GenerateKitchen(const KitchenOptions& options, const KitchenProgressCallback& progress) {
  Validate(options);
  const fs::path root(options.out_dir);
  fs::create_directories(root / "models");
  fs::create_directories(root / "demos");

  // The meshes go out in millimetres and are read back like any user's, so
  // the demonstrations and the video use exactly what an importer will see.
  Domain domain = KitchenDomain();
  for (auto& object : domain.objects) {
    const fs::path path = root / object.mesh_file;
    WritePlyMesh(path.string(), object.mesh, 1000.0);
    object.mesh = LoadMesh(path.string(), 0.001);
    object.size = object.mesh.Bounds().sizes();
    object.diameter = 0.0;
    for (const auto& a : object.mesh.vertices)
      for (const auto& b : object.mesh.vertices) object.diameter = std::max(object.diameter, (a - b).norm());
  }
  const CameraFrame camera = KitchenCamera(options.width, options.height);
  WriteText(root / "domain.json", DomainJson(domain));
  WriteText(root / "camera.json", CameraJson(camera, options.width, options.height));
  WriteText(root / "models" / "models_info.json", ModelsInfoJson(domain));

  const int all_demos = options.demos_per_task * static_cast<int>(KitchenTasks().size());
  const int total = options.max_demos > 0 ? std::min(options.max_demos, all_demos) : all_demos;
  // Demos left from an earlier, larger run would make the bundle claim demos
  // this run did not make.
  for (const auto& entry : fs::directory_iterator(root / "demos")) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && name.size() == 6 && name.find_first_not_of("0123456789") == std::string::npos &&
        std::stoi(name) > total)
      fs::remove_all(entry.path());
    // A demo a killed run left half-made.
    if (entry.is_directory() && name.size() == 15 && name[0] == '.' && name.substr(7) == ".partial")
      fs::remove_all(entry.path());
  }
  // Each demo is made in a folder of its own beside its place (hidden, so
  // that an importer skips it) and renamed into place when whole: a failure
  // leaves no half-written demo, and an earlier run's demo stays until its
  // replacement is complete.
  const auto staging = [&](const std::string& id) { return root / "demos" / ("." + id + ".partial"); };

  // Up to `jobs` demos at once, each on a renderer (an EGL context) of its
  // own, taken from the idle ones or made when none is idle.
  std::mutex renderers_mutex;
  std::vector<std::unique_ptr<Renderer>> idle_renderers;
  const auto take_renderer = [&]() -> std::unique_ptr<Renderer> {
    std::lock_guard<std::mutex> lock(renderers_mutex);
    if (!idle_renderers.empty()) {
      std::unique_ptr<Renderer> renderer = std::move(idle_renderers.back());
      idle_renderers.pop_back();
      return renderer;
    }
    return std::make_unique<Renderer>(RendererOptions{options.width, options.height});
  };
  const auto give_back = [&](std::unique_ptr<Renderer> renderer) {
    renderer->ReleaseContext();  // so that another thread can draw with it
    std::lock_guard<std::mutex> lock(renderers_mutex);
    idle_renderers.push_back(std::move(renderer));
  };

  std::vector<DemoWritten> written(static_cast<size_t>(total));
  std::vector<std::exception_ptr> errors(static_cast<size_t>(total));
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  int done = 0;
  ParallelFor(static_cast<size_t>(total), options.jobs, [&](size_t index) {
    // After a failure no demo is started; those under way are finished.
    if (failed) return;
    const int number = static_cast<int>(index) + 1;
    std::string id;
    try {
      KitchenDemo demo = DemonstrateKitchenDemo(domain, number, options.demos_per_task, options.seed);
      id = demo.info.id;
      std::unique_ptr<Renderer> renderer;
      if (!options.no_video) renderer = take_renderer();
      fs::remove_all(staging(id));
      fs::create_directories(staging(id));
      written[index] = WriteDemo(domain, camera, options, number, demo, renderer.get(), staging(id));
      if (renderer) give_back(std::move(renderer));
      const fs::path folder = root / "demos" / id;
      fs::remove_all(folder);
      fs::rename(staging(id), folder);
    } catch (const std::runtime_error& e) {
      // The message names the demo's folder, not the hidden one it was made in.
      const std::string message = e.what(), hidden = id.empty() ? std::string() : staging(id).string();
      const size_t at = hidden.empty() ? std::string::npos : message.find(hidden);
      errors[index] = at == std::string::npos
                          ? std::current_exception()
                          : std::make_exception_ptr(std::runtime_error(
                                message.substr(0, at) + (root / "demos" / id).string() + message.substr(at + hidden.size())));
    } catch (...) {
      errors[index] = std::current_exception();
    }
    if (errors[index]) {
      failed = true;
      if (!id.empty()) {
        std::error_code ignored;
        fs::remove_all(staging(id), ignored);
      }
      return;
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(++done, total, id);
    }
  });
  // The first failing demo's error, whatever the order they ran in: every
  // demo before it was started, and each fails or not on its own.
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);

  KitchenSummary summary;
  for (const DemoWritten& demo : written) {
    ++summary.demos;
    summary.frames += demo.frames;
    if (!demo.video_codec.empty()) summary.video_codec = demo.video_codec;
  }
  return summary;
}

}  // namespace motive
