#include "exporters/bop_export.h"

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

long SceneIdOfDemo(const std::string& demo_id) {
  char* end = nullptr;
  errno = 0;
  const long id = std::strtol(demo_id.c_str(), &end, 10);
  if (demo_id.empty() || *end != '\0' || errno != 0 || id < 0)
    throw std::invalid_argument("demo \"" + demo_id + "\": its id is not a number, so it has no BOP scene_id");
  return id;
}

}  // namespace motive
