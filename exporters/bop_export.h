// Poses back to BOP (FORMATS.md "Dataset bundle"): a demo's known poses,
// interpolated ones included, in the camera frame and millimetres
// (X_CO = X_CW · X_WO), as scene_gt.json, scene_camera.json and BOP19
// results rows, so that interpolated or corrected tracks can go on to other
// BOP tools. What bundle_reader.h reads back gives the same world poses.
#pragma once

#include "reasoning/types.h"

#include <string>

namespace motive {

/// Which poses an export includes.
struct BopExportOptions {
  bool observed_only = false;  ///< leave out interpolated poses
};

/// scene_gt.json: every frame key "0".."N-1", each with the list of the
/// frame's known poses {obj_id, cam_R_m2c (9, row-major), cam_t_m2c (mm)},
/// in track order; a frame without known poses has an empty list.
std::string SceneGtJson(const DemoTracks& tracks, const DemoCamera& camera, const BopExportOptions& options);

/// scene_camera.json: cam_K, cam_R_w2c, cam_t_w2c (mm); frame "0" alone for
/// a static camera.
std::string SceneCameraJson(const DemoCamera& camera);

/// The BOP19 results header "scene_id,im_id,obj_id,score,R,t,time".
std::string BopResultsHeader();
/// One row per known pose (frame order, then track order): the stored score
/// (0 for interpolated poses, as reasoning/tracks.h fills them), time -1.
std::string BopResultsRows(long scene_id, const DemoTracks& tracks, const DemoCamera& camera,
                           const BopExportOptions& options);

/// demos/ID/pose_status.json (docs/formats-extra.md, "Bundles that export
/// bop writes"): per object, the frames whose poses are interpolated and the
/// rejected observations (camera frame, mm, with score and reason), and the
/// track filter parameters the statuses were decided with
/// (`track_filter_json`, a JSON object). Every pose of SceneGtJson without
/// options not listed as interpolated is observed. ApplyPoseStatusJson
/// (exporters/bundle_reader.h) reads it back.
std::string PoseStatusJson(const DemoTracks& tracks, const DemoCamera& camera, const std::string& track_filter_json);

/// demo.json of a demo (FORMATS.md): fps, num_frames, and task, goal,
/// blocking_object where the demo has them; "video" when `video` is not empty.
std::string DemoJson(const DemoInfo& info, const std::string& video);

/// models/models_info.json (BOP): per obj_id of the domain, diameter, min_x..z
/// and size_x..z of the mesh (mm), and the declared symmetries.
std::string ModelsInfoJson(const Domain& domain);

/// domain.json as the project imported it (`source_json`), with the objects'
/// "mesh" keys taken out: the export writes every mesh as models/obj_NNNNNN.ply,
/// where a bundle without the key has it. Throws std::invalid_argument when
/// the text is not a JSON object with "objects".
std::string ExportedDomainJson(const std::string& source_json);

/// The BOP scene id of a demo: its id as a number; throws
/// std::invalid_argument for an id that is not a number.
long SceneIdOfDemo(const std::string& demo_id);

}  // namespace motive
