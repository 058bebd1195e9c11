// A tiny hand-built dataset bundle for tests: three objects (a box, a can, a
// bowl) on FORMATS.md's example table, a static camera, and demos whose
// ground truth is known. Tests mutate its files to provoke errors.
#pragma once

#include "common/files.h"  // MakeTempDir, WriteFile, ReadFile
#include "render/mesh_io.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace motive::testing {

/// An axis-aligned box with its origin at the centre of the bottom face.
inline TriangleMesh BoxMesh(double sx, double sy, double sz) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy, (i & 4 ? sz : 0.0));
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh.triangles.emplace_back(f[0], f[1], f[2]);
  return mesh;
}

struct MiniObject {
  std::string name;
  int obj_id;
  Eigen::Vector3d size;
  const char* flag;  // "ingredient", "container" or nullptr
};

inline std::vector<MiniObject> MiniObjects() {
  return {{"cracker_box", 2, {0.06, 0.158, 0.21}, nullptr},
          {"tomato_soup_can", 4, {0.066, 0.066, 0.101}, "ingredient"},
          {"bowl", 13, {0.159, 0.159, 0.053}, "container"}};
}

inline std::string MiniDomainJson() {
  return R"({
  "name": "mini_kitchen",
  "table": {"min": [0.0, 0.0], "max": [1.2, 0.8]},
  "regions": {
    "workspace":   [[0.3, 0.0], [0.9, 0.0], [0.9, 0.35], [0.3, 0.35]],
    "storage":     [[0.3, 0.55], [0.9, 0.55], [0.9, 0.8], [0.3, 0.8]],
    "stove_left":  [[0.0, 0.3], [0.25, 0.3], [0.25, 0.6], [0.0, 0.6]],
    "stove_right": [[0.95, 0.3], [1.2, 0.3], [1.2, 0.6], [0.95, 0.6]]
  },
  "region_predicates": {
    "in_workspace": ["workspace"],
    "in_storage": ["storage"],
    "on_stove": ["stove_left", "stove_right"]
  },
  "objects": {
    "cracker_box":     {"obj_id": 2},
    "tomato_soup_can": {"obj_id": 4, "ingredient": true},
    "bowl":            {"obj_id": 13, "container": true}
  },
  "cook_seconds": 0.2
})";
}

/// The static camera of the mini bundle: above the table, looking down.
inline Eigen::Isometry3d MiniX_CW() {
  // Camera at (0.6, 0.4, 1.5) looking straight down: x right = world x,
  // y down = world -y, z forward = world -z.
  Eigen::Matrix3d R_CW;
  R_CW << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
  X_CW.linear() = R_CW;
  X_CW.translation() = -(R_CW * Eigen::Vector3d(0.6, 0.4, 1.5));
  return X_CW;
}

inline nlohmann::json PoseJson(const Eigen::Isometry3d& X_CO, int obj_id) {
  std::vector<double> R, t;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R.push_back(X_CO.linear()(r, c));
  for (int i = 0; i < 3; ++i) t.push_back(X_CO.translation()(i) * 1000.0);
  return {{"obj_id", obj_id}, {"cam_R_m2c", R}, {"cam_t_m2c", t}};
}

/// World positions of the mini objects at `frame`: the box slides from the
/// workspace into storage over frames 5..15; the others rest.
inline Eigen::Vector3d MiniPosition(int obj_id, int frame, int num_frames) {
  if (obj_id == 2) {
    const double t = std::clamp((frame - 5) / 10.0, 0.0, 1.0);
    return Eigen::Vector3d(0.6, 0.2 + t * 0.45, 0.0);
  }
  if (obj_id == 4) return Eigen::Vector3d(0.4, 0.15, 0.0);
  (void)num_frames;
  return Eigen::Vector3d(0.8, 0.15, 0.0);
}

/// Writes a complete bundle with `num_demos` demos of `num_frames` frames.
/// Frame 7 of every demo lacks the can (a dropout the importer interpolates).
inline void WriteMiniBundle(const std::filesystem::path& root, int num_demos = 2, int num_frames = 30) {
  namespace fs = std::filesystem;
  WriteFile(root / "domain.json", MiniDomainJson());
  nlohmann::json info = nlohmann::json::object();
  for (const auto& o : MiniObjects()) {
    char name[32];
    std::snprintf(name, sizeof(name), "obj_%06d.ply", o.obj_id);
    fs::create_directories(root / "models");
    WritePlyMesh((root / "models" / name).string(), BoxMesh(o.size.x(), o.size.y(), o.size.z()), 1000.0);
    info[std::to_string(o.obj_id)] = {{"diameter", o.size.norm() * 1000.0},
                                      {"min_x", -o.size.x() * 500.0}, {"min_y", -o.size.y() * 500.0}, {"min_z", 0.0},
                                      {"size_x", o.size.x() * 1000.0}, {"size_y", o.size.y() * 1000.0},
                                      {"size_z", o.size.z() * 1000.0}};
  }
  WriteFile(root / "models" / "models_info.json", info.dump(2));
  WriteFile(root / "camera.json", R"({"width": 640, "height": 480})");
  const Eigen::Isometry3d X_CW = MiniX_CW();
  for (int d = 1; d <= num_demos; ++d) {
    char id[16];
    std::snprintf(id, sizeof(id), "%06d", d);
    const fs::path folder = root / "demos" / id;
    nlohmann::json demo = {{"fps", 30.0},
                           {"num_frames", num_frames},
                           {"task", "tomato_soup_can/pour/cracker_box/storage"},
                           {"goal", {"in_storage(cracker_box)", "in_workspace(bowl)"}},
                           {"blocking_object", "cracker_box"}};
    WriteFile(folder / "demo.json", demo.dump(2));
    std::vector<double> R_w2c, t_w2c;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R_w2c.push_back(X_CW.linear()(r, c));
    for (int i = 0; i < 3; ++i) t_w2c.push_back(X_CW.translation()(i) * 1000.0);
    nlohmann::json camera = {{"0", {{"cam_K", {600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0}},
                                    {"cam_R_w2c", R_w2c}, {"cam_t_w2c", t_w2c}, {"depth_scale", 1.0}}}};
    WriteFile(folder / "scene_camera.json", camera.dump(2));
    nlohmann::json gt = nlohmann::json::object();
    std::ostringstream csv;
    csv << "scene_id,im_id,obj_id,score,R,t,time\n";
    for (int f = 0; f < num_frames; ++f) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& o : MiniObjects()) {
        if (o.obj_id == 4 && f == 7) continue;
        Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
        X_WO.translation() = MiniPosition(o.obj_id, f, num_frames);
        const Eigen::Isometry3d X_CO = X_CW * X_WO;
        list.push_back(PoseJson(X_CO, o.obj_id));
        csv << d << "," << f << "," << o.obj_id << ",0.9,";
        for (int k = 0; k < 9; ++k) csv << (k ? " " : "") << X_CO.linear()(k / 3, k % 3);
        csv << ",";
        for (int k = 0; k < 3; ++k) csv << (k ? " " : "") << X_CO.translation()(k) * 1000.0;
        csv << ",-1\n";
      }
      gt[std::to_string(f)] = list;
    }
    WriteFile(folder / "scene_gt.json", gt.dump());
    WriteFile(folder / "poses.csv", csv.str());
  }
}

}  // namespace motive::testing
