// Reads a dataset bundle (FORMATS.md: BOP layout plus domain.json and
// demo.json) into plain data, in metres and the world frame
// (X_WO = X_CW⁻¹ · X_CO). Every problem is a BundleError whose message names
// the file (relative to the bundle), the frame, line or key, and what is
// wrong, in one line of at most about 500 bytes whatever the file holds
// (control characters written \xNN, the rest cut with "..."), e.g.
//   demos/000003/scene_gt.json: frame "17", obj_id 2: cam_R_m2c has 8 numbers, expected 9
// The Parse* functions work on text alone, for tests and fuzzing.
#pragma once

#include "reasoning/types.h"
#include "store/database.h"

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

namespace motive {

struct BundleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// kResultsFile: the demo's rows of a DatasetResults (none: not observed).
enum class PoseSource { kGroundTruth, kTrackerCsv, kResultsFile };

/// domain.json without meshes; `file` names it in messages.
Domain ParseDomainJson(const std::string& text, const std::string& file);

/// demo.json; `demo_id` is the folder name. Every goal atom must parse; with
/// a domain, each must also be an atom of its vocabulary and blocking_object
/// one of its objects, e.g.
///   demos/000007/demo.json: goal[2] "in_storage(toaster)": toaster is not an object of domain.json
DemoInfo ParseDemoJson(const std::string& text, const std::string& file, const std::string& demo_id,
                       const Domain* domain = nullptr);

/// How ParseSceneCamera reads a scene_camera.json; the default is the bundle's rules.
struct SceneCameraRules {
  /// The BOP layout's: frames (im_ids) may be listed sparsely. One listed
  /// frame, or all listed alike, is a static camera; otherwise a frame
  /// without an entry has the camera of the listed frame before it (of the
  /// first listed, before that), and `listed` says which were listed. An
  /// entry without cam_R_w2c/cam_t_w2c is refused unless `static_X_CW`.
  bool sparse = false;
  /// The scene's static camera pose from elsewhere (demos.json), for
  /// entries without cam_R_w2c/cam_t_w2c; an entry with them is then refused
  /// (the pose is given in one place). `static_from` names the elsewhere.
  std::optional<Eigen::Isometry3d> static_X_CW;
  std::string static_from;
  std::vector<bool>* listed = nullptr;  ///< out, sparse and moving only: per frame, whether the file lists it
};

/// scene_camera.json: either frame "0" only (a static camera) or every frame
/// (the bundle's rules; `rules` for the BOP layout's).
DemoCamera ParseSceneCamera(const std::string& text, const std::string& file, int num_frames,
                            const SceneCameraRules& rules = SceneCameraRules());

/// Per-frame object poses in the camera frame, metres: frame → obj_id → X_CO.
using CameraFramePoses = std::vector<std::map<int, Eigen::Isometry3d>>;
/// Per-frame scores of CSV poses, parallel to CameraFramePoses.
using FrameScores = std::vector<std::map<int, double>>;

/// scene_gt.json (objects absent from a frame, or with cam_t_m2c all -1,
/// were not observed).
CameraFramePoses ParseSceneGt(const std::string& text, const std::string& file, int num_frames,
                              const Domain& domain);

namespace detail {
/// ParseSceneGt's two readers, for tests that compare them. The strict one
/// reads a well-formed, valid file without a JSON document (strict_json.h):
/// the same poses, bit for bit, as the document reader, or nullopt for
/// anything it does not take (escapes, other fields, any problem), which
/// ParseSceneGt then hands to the document reader and its messages.
std::optional<CameraFramePoses> ParseSceneGtStrict(const std::string& text, int num_frames, const Domain& domain);
CameraFramePoses ParseSceneGtDocument(const std::string& text, const std::string& file, int num_frames,
                                      const Domain& domain);
}  // namespace detail

/// poses.csv (BOP19 results); the highest score per (im_id, obj_id) wins.
CameraFramePoses ParsePosesCsv(const std::string& text, const std::string& file, int num_frames,
                               const Domain& domain, long scene_id, FrameScores* scores);

/// The rows of one scene of a results file for the whole dataset.
struct SceneResults {
  /// (im_id, obj_id) → the highest-scoring row's (score, X_CO in metres); objects of the domain only.
  std::map<std::pair<int, int>, std::pair<double, Eigen::Isometry3d>> best;
  int rows = 0;            ///< every row of the scene, objects of other datasets included
  int max_im_id = -1;      ///< the highest im_id, checked against the demo's num_frames
  int max_im_line = 0;     ///< the first line with it
  std::string sha256;      ///< over the kept rows' lines, for the demo's source hash
};

/// A BOP19 results file for the whole dataset (`import --poses FILE.csv`).
struct DatasetResults {
  std::string file;                            ///< as named in messages
  std::string sha256;                          ///< over the whole file
  std::map<std::string, SceneResults> scenes;  ///< demo id → its rows; demos without rows absent
  int64_t rows = 0;
  int64_t skipped_rows = 0;                    ///< rows of obj_ids not in domain.json
  std::set<long long> skipped_obj_ids;
};

/// Streams a results file once, with poses.csv's checks (shared line
/// parser): scene_id is a demo of `demo_ids` as a number ("000048" is scene
/// 48), else an error naming the line; the highest score per (im_id, obj_id)
/// wins within a scene; rows of obj_ids not in the domain are counted and
/// skipped (an estimator's results cover all the objects of its dataset, as
/// models_info.json does). im_id is checked against num_frames by
/// ReadDemoBundle, e.g.
///   results.csv: line 7: scene_id 2 is not a demo of the dataset (no folder under demos/ has that number)
/// (`demos_folder` names the folder of the demo folders: DatasetLayout::demos).
DatasetResults ReadDatasetResults(const std::filesystem::path& path, const std::string& file, const Domain& domain,
                                  const std::vector<std::string>& demo_ids,
                                  const std::string& demos_folder = "demos");

/// What models/models_info.json says of one object of the domain.
struct ModelInfo {
  std::optional<double> diameter;  ///< metres
  /// BOP `symmetries_continuous` (axis normalized, offset in metres) and
  /// `symmetries_discrete` (4×4 row-major, mm in the file; the identity dropped).
  ObjectSymmetries symmetries;
};

/// models/models_info.json: obj_id (as text) → {diameter, symmetries_continuous,
/// symmetries_discrete, ...}. Entries of obj_ids the domain does not have are
/// skipped (models of other datasets); the others are checked, e.g.
///   models/models_info.json: obj_id 13: symmetries_continuous[0].axis is zero
std::map<int, ModelInfo> ParseModelsInfo(const std::string& text, const std::string& file, const Domain& domain);

/// World-frame tracks (all domain objects, one sample per frame) from
/// camera-frame poses and the camera.
DemoTracks ToWorldTracks(const CameraFramePoses& poses, const FrameScores* scores,
                         const DemoCamera& camera, const Domain& domain, double fps);

/// Where the parts of a dataset are. The default is the bundle (FORMATS.md):
/// ROOT/domain.json, and ROOT/demos/ID/ with a demo.json each. BopLayout()
/// is the BOP toolkit's own layout (`import BOP_ROOT --split SPLIT --domain
/// FILE [--demos FILE]`, docs/formats-extra.md): scenes ROOT/SPLIT/SCENE/,
/// frames numbered by im_id (sparse, often from 1), no demo.json: a scene's
/// metadata is its entry of demos.json, with defaults for what it leaves out.
struct DatasetLayout {
  std::string demos = "demos";  ///< the folder of the demo (scene) folders, relative to the root
  /// The domain file, opened and named in messages as given; empty: ROOT/domain.json.
  std::string domain_file;
  bool bop = false;
  std::string demos_file;  ///< BOP: demos.json as named in messages; empty when none is given
  /// BOP: a scene's entry of demos.json: its key as written ("48" or "000048") and the object's text.
  struct DemoEntry {
    std::string key;
    std::string json;
  };
  std::map<std::string, DemoEntry> demo_entries;  ///< BOP: demo id → its entry; ReadDemosFile fills it
};

/// BOP: the frame rate of a scene whose demos.json entry has no "fps".
inline constexpr double kBopDefaultFps = 30.0;

DatasetLayout BopLayout(const std::string& split, const std::string& domain_file);

/// The domain of a bundle with its object models (meshes read with assimp).
struct DomainBundle {
  Domain domain;
  std::string source_json;
  std::string sha256;  ///< over domain.json, models_info.json and the meshes
};
/// Meshes are found relative to the root (models/obj_NNNNNN.ply, or an object's "mesh").
DomainBundle ReadDomainBundle(const std::filesystem::path& root, const DatasetLayout& layout = DatasetLayout());

/// The demo folder names under demos/ (the layout's folder), sorted.
std::vector<std::string> ListDemos(const std::filesystem::path& root, const DatasetLayout& layout = DatasetLayout());

/// BOP: reads demos.json (`path`, named `layout->demos_file`) into
/// `layout->demo_entries`: an object of scene → {fps, num_frames, task, goal,
/// blocking_object, video, cam_R_w2c, cam_t_w2c}, a scene named by its folder
/// ("000048") or its number ("48"). A key that is no scene of `demo_ids`, two
/// keys of one scene, an entry that is no object or has an unknown key are
/// errors naming the key; the fields are checked by ReadDemoBundle, e.g.
///   demos.json: scene "000049" is not a scene of test/ (no folder test/000049)
void ReadDemosFile(const std::filesystem::path& path, const std::vector<std::string>& demo_ids, DatasetLayout* layout);

struct DemoBundle {
  DemoRecord record;  ///< id 0; info, size, hash, pose source filled
  DemoCamera camera;
  /// Observed poses only (interpolation is the caller's choice), unless the
  /// demo folder has a pose_status.json (`export bop` writes one): then every
  /// pose has the status it had in the project that exported it, rejected
  /// observations included, and `statuses_given` is set.
  DemoTracks tracks;
  std::optional<VideoRecord> video;
  bool statuses_given = false;
  /// With `statuses_given`: the track filter parameters the statuses were
  /// decided with, as a JSON object (pose_status.json's "track_filter").
  std::string given_track_filter_json;
  /// BOP: why the scene's rgb/ is no video (images for only some frames, or
  /// not PNG), named relative to the root; empty otherwise.
  std::string video_note;
};

/// pose_status.json (docs/formats-extra.md, "Bundles that export bop
/// writes"), checked against the demo's poses and applied to `tracks`: the
/// listed interpolated frames must have a pose (it becomes interpolated,
/// score 0), a rejected observation's frame may not keep an observed pose.
/// Returns the "track_filter" object's JSON text ("{}" when absent). E.g.
///   demos/000003/pose_status.json: objects."2".interpolated[0]: frame 12 has no pose in scene_gt.json
std::string ApplyPoseStatusJson(const std::string& text, const std::string& file, const DemoCamera& camera,
                                const Domain& domain, const std::string& pose_file, DemoTracks& tracks);

/// Reads one demo; checks the video's frame count against num_frames.
/// kResultsFile takes its poses from `results` (required then).
DemoBundle ReadDemoBundle(const std::filesystem::path& root, const std::string& demo_id,
                          const Domain& domain, PoseSource source, const DatasetResults* results = nullptr,
                          const DatasetLayout& layout = DatasetLayout());

}  // namespace motive
