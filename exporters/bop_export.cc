#include "exporters/bop_export.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace motive {
namespace {

// 12 significant digits: millimetre positions below 10 m keep 1e-8 mm, far
// inside the 1e-6 m a round trip must hold, and the files stay readable.
std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.12g", value == 0.0 ? 0.0 : value);  // no "-0"
  return buffer;
}

std::string Joined(const double* values, int count, const char* separator) {
  std::string out;
  for (int i = 0; i < count; ++i) out += (i ? separator : "") + Number(values[i]);
  return out;
}

void RotationRowMajor(const Eigen::Matrix3d& R, double out[9]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = R(r, c);
}

bool Included(const PoseSample& sample, const BopExportOptions& options) {
  return options.observed_only ? sample.status == PoseStatus::kObserved : sample.known();
}

/// X_CO in millimetres: rotation row-major and translation.
struct BopPose {
  double R[9];
  double t[3];
};

BopPose CameraFramePose(const CameraFrame& camera, const Eigen::Isometry3d& X_WO) {
  const Eigen::Isometry3d X_CO = camera.X_CW * X_WO;
  BopPose pose;
  RotationRowMajor(X_CO.linear(), pose.R);
  for (int i = 0; i < 3; ++i) pose.t[i] = X_CO.translation()[i] * 1e3;
  return pose;
}

}  // namespace

std::string SceneGtJson(const DemoTracks& tracks, const DemoCamera& camera, const BopExportOptions& options) {
  if (camera.frames.empty()) throw std::invalid_argument("scene_gt.json: the demo has no camera");
  std::string out = "{\n";
  for (int frame = 0; frame < tracks.num_frames; ++frame) {
    out += "  \"" + std::to_string(frame) + "\": [";
    bool first = true;
    for (const auto& track : tracks.tracks) {
      if (frame >= static_cast<int>(track.samples.size())) continue;
      const PoseSample& sample = track.samples[static_cast<size_t>(frame)];
      if (!Included(sample, options)) continue;
      const BopPose pose = CameraFramePose(camera.At(frame), sample.X_WO);
      out += std::string(first ? "" : ", ") + "{\"obj_id\": " + std::to_string(track.obj_id) + ", \"cam_R_m2c\": [" +
             Joined(pose.R, 9, ", ") + "], \"cam_t_m2c\": [" + Joined(pose.t, 3, ", ") + "]}";
      first = false;
    }
    out += std::string("]") + (frame + 1 < tracks.num_frames ? "," : "") + "\n";
  }
  return out + "}\n";
}

std::string SceneCameraJson(const DemoCamera& camera) {
  if (camera.frames.empty()) throw std::invalid_argument("scene_camera.json: the demo has no camera");
  std::string out = "{\n";
  for (size_t frame = 0; frame < camera.frames.size(); ++frame) {
    const CameraFrame& c = camera.frames[frame];
    double K[9], R[9], t[3];
    RotationRowMajor(c.K, K);
    RotationRowMajor(c.X_CW.linear(), R);
    for (int i = 0; i < 3; ++i) t[i] = c.X_CW.translation()[i] * 1e3;
    out += "  \"" + std::to_string(frame) + "\": {\"cam_K\": [" + Joined(K, 9, ", ") + "], \"cam_R_w2c\": [" +
           Joined(R, 9, ", ") + "], \"cam_t_w2c\": [" + Joined(t, 3, ", ") + "], \"depth_scale\": 1.0}" +
           (frame + 1 < camera.frames.size() ? "," : "") + "\n";
  }
  return out + "}\n";
}

std::string BopResultsHeader() { return "scene_id,im_id,obj_id,score,R,t,time\n"; }

std::string BopResultsRows(long scene_id, const DemoTracks& tracks, const DemoCamera& camera,
                           const BopExportOptions& options) {
  if (camera.frames.empty()) throw std::invalid_argument("results CSV: the demo has no camera");
  std::string out;
  for (int frame = 0; frame < tracks.num_frames; ++frame) {
    for (const auto& track : tracks.tracks) {
      if (frame >= static_cast<int>(track.samples.size())) continue;
      const PoseSample& sample = track.samples[static_cast<size_t>(frame)];
      if (!Included(sample, options)) continue;
      const BopPose pose = CameraFramePose(camera.At(frame), sample.X_WO);
      out += std::to_string(scene_id) + "," + std::to_string(frame) + "," + std::to_string(track.obj_id) + "," +
             Number(sample.score) + "," + Joined(pose.R, 9, " ") + "," + Joined(pose.t, 3, " ") + ",-1\n";
    }
  }
  return out;
}

std::string PoseStatusJson(const DemoTracks& tracks, const DemoCamera& camera, const std::string& track_filter_json) {
  using nlohmann::json;
  if (camera.frames.empty()) throw std::invalid_argument("pose_status.json: the demo has no camera");
  json objects = json::object();
  for (const auto& track : tracks.tracks) {
    json entry = json::object();
    // Inclusive frame ranges of the samples `has` picks.
    const auto ranges_of = [&](const auto& has) {
      json ranges = json::array();
      for (int frame = 0; frame < static_cast<int>(track.samples.size()); ++frame) {
        if (!has(track.samples[static_cast<size_t>(frame)])) continue;
        if (!ranges.empty() && ranges.back()[1].get<int>() == frame - 1)
          ranges.back()[1] = frame;
        else
          ranges.push_back(json::array({frame, frame}));
      }
      return ranges;
    };
    json interpolated = ranges_of([](const PoseSample& s) { return s.status == PoseStatus::kInterpolated; });
    if (!interpolated.empty()) entry["interpolated"] = std::move(interpolated);
    json corrected = ranges_of([](const PoseSample& s) { return s.known() && s.corrected; });
    if (!corrected.empty()) entry["corrected"] = std::move(corrected);
    json rejected = json::array();
    for (const auto& r : track.rejected) {
      const BopPose pose = CameraFramePose(camera.At(r.frame), r.X_WO);
      json R = json::array(), t = json::array();
      for (double v : pose.R) R.push_back(json::parse(Number(v)));
      for (double v : pose.t) t.push_back(json::parse(Number(v)));
      rejected.push_back(json{{"frame", r.frame}, {"cam_R_m2c", R}, {"cam_t_m2c", t},
                              {"score", json::parse(Number(r.score))}, {"reason", r.reason}});
    }
    if (!rejected.empty()) entry["rejected"] = std::move(rejected);
    if (!entry.empty()) objects[std::to_string(track.obj_id)] = std::move(entry);
  }
  json filter = json::parse(track_filter_json.empty() ? "{}" : track_filter_json);
  if (!filter.is_object()) filter = json::object();
  // One line per object: a person reads the file as a list of objects.
  std::string out = "{\n  \"format\": \"motive.pose_status/1\",\n  \"track_filter\": " + filter.dump() +
                    ",\n  \"objects\": {";
  bool first = true;
  for (const auto& [obj_id, entry] : objects.items()) {
    out += std::string(first ? "" : ",") + "\n    " + json(obj_id).dump() + ": " + entry.dump();
    first = false;
  }
  return out + (first ? "}\n}\n" : "\n  }\n}\n");
}

std::string DemoJson(const DemoInfo& info, const std::string& video) {
  using nlohmann::ordered_json;
  ordered_json out{{"fps", info.fps}, {"num_frames", info.num_frames}};
  if (!info.task.empty()) out["task"] = info.task;
  if (info.has_goal) out["goal"] = info.goal;
  if (!info.blocking_object.empty()) out["blocking_object"] = info.blocking_object;
  if (!video.empty()) out["video"] = video;
  return out.dump(2) + "\n";
}

std::string ModelsInfoJson(const Domain& domain) {
  using nlohmann::ordered_json;
  ordered_json out = ordered_json::object();
  auto number = [](double value) { return ordered_json::parse(Number(value)); };
  for (const auto& object : domain.objects) {
    ordered_json entry{{"diameter", number(object.diameter * 1e3)}};
    const Eigen::AlignedBox3d bounds = object.mesh.Bounds();
    const Eigen::Vector3d low = bounds.isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(bounds.min());
    const Eigen::Vector3d high = bounds.isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(bounds.max());
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) entry[std::string("min_") + axes[a]] = number(low[a] * 1e3);
    for (int a = 0; a < 3; ++a) entry[std::string("size_") + axes[a]] = number((high[a] - low[a]) * 1e3);
    if (!object.symmetries.continuous.empty()) {
      ordered_json list = ordered_json::array();
      for (const auto& c : object.symmetries.continuous)
        list.push_back({{"axis", {number(c.axis.x()), number(c.axis.y()), number(c.axis.z())}},
                        {"offset", {number(c.offset.x() * 1e3), number(c.offset.y() * 1e3), number(c.offset.z() * 1e3)}}});
      entry["symmetries_continuous"] = std::move(list);
    }
    if (!object.symmetries.discrete.empty()) {
      ordered_json list = ordered_json::array();
      for (const auto& S : object.symmetries.discrete) {
        ordered_json m = ordered_json::array();
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) m.push_back(number(r < 3 && c == 3 ? S.matrix()(r, c) * 1e3 : S.matrix()(r, c)));
        list.push_back(std::move(m));
      }
      entry["symmetries_discrete"] = std::move(list);
    }
    out[std::to_string(object.obj_id)] = std::move(entry);
  }
  return out.dump(2) + "\n";
}

std::string ExportedDomainJson(const std::string& source_json) {
  using nlohmann::ordered_json;
  ordered_json domain;
  try {
    domain = ordered_json::parse(source_json);
  } catch (const ordered_json::exception& e) {
    throw std::invalid_argument(std::string("the project's domain.json does not parse: ") + e.what());
  }
  if (!domain.is_object() || !domain.contains("objects") || !domain["objects"].is_object())
    throw std::invalid_argument("the project's domain.json has no \"objects\"");
  for (auto& [name, object] : domain["objects"].items())
    if (object.is_object()) object.erase("mesh");
  return domain.dump(2) + "\n";
}

long SceneIdOfDemo(const std::string& demo_id) {
  char* end = nullptr;
  errno = 0;
  const long id = std::strtol(demo_id.c_str(), &end, 10);
  if (demo_id.empty() || *end != '\0' || errno != 0 || id < 0)
    throw std::invalid_argument("demo \"" + demo_id + "\": its id is not a number, so it has no BOP scene_id");
  return id;
}

}  // namespace motive
