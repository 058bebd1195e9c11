// Plain data types shared by every module: the domain, object models, pose
// tracks, segments and decisions. Units are metres and radians; poses follow
// Drake's monogram notation (X_WO: pose of object O in world frame W).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace motive {

/// A triangle mesh in the object's frame, metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  bool empty() const { return vertices.empty() || triangles.empty(); }
  /// Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3d Bounds() const;
};

/// A continuous symmetry (BOP `symmetries_continuous`): the object looks the
/// same after any rotation about `axis` through `offset` (model frame).
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();      ///< unit vector, model frame
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();     ///< a point of the axis, model frame, metres
};

/// The symmetries models_info.json declares for an object. A tracker's
/// rotation of the object is known only up to these: X_WO and X_WO · S look
/// the same for every S they generate.
struct ObjectSymmetries {
  std::vector<ContinuousSymmetry> continuous;
  /// BOP `symmetries_discrete`: model-frame transforms (translation in
  /// metres), the identity not listed.
  std::vector<Eigen::Isometry3d> discrete;

  bool empty() const { return continuous.empty() && discrete.empty(); }
};

/// One object of the domain, with its model.
struct ObjectModel {
  std::string name;
  int obj_id = 0;            ///< BOP obj_id.
  bool ingredient = false;   ///< May be poured into a container.
  bool container = false;    ///< May receive ingredients.
  std::string mesh_file;     ///< Path of the mesh as given in the bundle (informational).
  TriangleMesh mesh;         ///< Metres, object frame.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< Extent of the mesh bounds, metres.
  double diameter = 0.0;     ///< Largest distance between two vertices, metres.
  ObjectSymmetries symmetries;  ///< from models_info.json; empty when none declared
};

/// A simple polygon in the table plane (world x, y), counter-clockwise.
using Polygon2 = std::vector<Eigen::Vector2d>;

struct Region {
  std::string name;
  Polygon2 polygon;
};

/// A region predicate R(X): X rests with its footprint centre inside one of
/// the named regions.
struct RegionPredicate {
  std::string name;                  ///< e.g. "in_storage"
  std::vector<std::string> regions;  ///< names of Region entries
};

/// The task domain (domain.json plus the object models).
struct Domain {
  std::string name;
  Eigen::Vector2d table_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d table_max = Eigen::Vector2d::Zero();
  std::vector<Region> regions;
  std::vector<RegionPredicate> region_predicates;
  std::vector<ObjectModel> objects;
  double cook_seconds = 0.0;

  const ObjectModel* FindObject(std::string_view name) const;
  const ObjectModel* FindObjectById(int obj_id) const;
  /// The object's name, or "object N" for an obj_id the domain lacks.
  std::string ObjectName(int obj_id) const;
  const Region* FindRegion(std::string_view name) const;
  const RegionPredicate* FindRegionPredicate(std::string_view name) const;
};

/// Whether a pose was seen by the tracker, filled in by interpolation, or
/// is unknown. Stored as these integers. kRejected marks an observation that
/// track filtering judged a gross error: it is kept as data (ObjectTrack's
/// `rejected`) and never used as a pose.
enum class PoseStatus : int { kMissing = 0, kObserved = 1, kInterpolated = 2, kRejected = 3 };

struct PoseSample {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double score = 0.0;
  PoseStatus status = PoseStatus::kMissing;
  /// Set or interpolated by hand (`motive pose set`, `pose interpolate`),
  /// not by the tracker or the import.
  bool corrected = false;

  bool known() const { return status != PoseStatus::kMissing; }
};

/// An observation that track filtering rejected (FORMATS.md pose status
/// `rejected`): what the tracker reported, and why it was not believed.
struct RejectedPose {
  int frame = 0;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< as reported
  double score = 0.0;
  std::string reason;  ///< e.g. "0.21 m from its neighbours' robust fit"
};

/// The poses of one object over every frame of a demo (index = frame).
/// `samples` holds the poses motive uses (observed or interpolated);
/// `rejected` the observations it does not, in frame order. A rejected
/// frame's sample is missing, or interpolated over.
struct ObjectTrack {
  int obj_id = 0;
  std::vector<PoseSample> samples;
  std::vector<RejectedPose> rejected;

  /// Whether the tracker reported the object at all in the demo (observed
  /// or rejected): an object never observed is not in the scene (FORMATS.md).
  bool present() const;
};

/// All pose tracks of a demo.
struct DemoTracks {
  int num_frames = 0;
  double fps = 0.0;
  std::vector<ObjectTrack> tracks;

  const ObjectTrack* Find(int obj_id) const;
  ObjectTrack* Find(int obj_id);
  /// The track of `obj_id` when that object is in the scene, else nullptr.
  const ObjectTrack* FindPresent(int obj_id) const;
};

/// The camera of one frame: intrinsics and the world's pose in the camera
/// frame (OpenCV convention: x right, y down, z forward), metres.
struct CameraFrame {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
};

/// The camera of a demo: one entry for a static camera, else one per frame.
struct DemoCamera {
  std::vector<CameraFrame> frames;
  int width = 0;
  int height = 0;

  /// The camera at `frame` (the only one for a static camera).
  const CameraFrame& At(int frame) const;
};

/// Ground truth and metadata of a demo (demo.json).
struct DemoInfo {
  std::string id;                 ///< the demo folder name, e.g. "000001"
  std::string task;               ///< may be empty
  double fps = 0.0;
  int num_frames = 0;
  std::vector<std::string> goal;  ///< ground-truth atoms, sorted; may be empty
  bool has_goal = false;          ///< demo.json had a "goal" key
  std::string blocking_object;    ///< may be empty
  std::string video;              ///< path relative to the demo folder; may be empty
};

enum class SegmentOrigin : int { kAutomatic = 0, kEdited = 1 };

/// A manipulation segment: one object moved over [start_frame, end_frame]
/// (both inclusive).
struct Segment {
  int64_t id = 0;  ///< store id; 0 when not stored
  int obj_id = 0;
  int start_frame = 0;
  int end_frame = 0;
  SegmentOrigin origin = SegmentOrigin::kAutomatic;
  int revision = 0;
};

/// A planned path: world positions of the moved object's origin.
using Path3 = std::vector<Eigen::Vector3d>;

enum class HypothesisKind : int { kTask = 0, kMotion = 1 };

/// One hypothesis g of a segment with its evidence (paper Eq. 2).
struct Hypothesis {
  HypothesisKind kind = HypothesisKind::kTask;
  std::string atom;  ///< the task predicate; empty for the motion predicate
  double cost_from_start = std::numeric_limits<double>::quiet_NaN();  ///< C*(s→g)
  double cost_from_end = std::numeric_limits<double>::quiet_NaN();    ///< C*(q→g)
  double log_likelihood = std::numeric_limits<double>::quiet_NaN();   ///< log P(ξ|g)
  double log_prior = 0.0;                                             ///< log P(g)
  /// e.g. "from start: reached the goal region; from end: starts in the goal region", "not planned (easy case)"
  std::string planner_status;
  /// Of its two planner queries (C*(s→g), C*(q→g)), how many the planner did
  /// not solve (planning.h PlanFailed): their costs are estimates or infinite,
  /// not C*. 0 when not planned.
  int failed_queries = 0;
  /// The exact planar optimum of the C*(s→g) query (reasoning/visibility.h),
  /// metres, beside the planner's cost_from_start: NaN where the query is not
  /// planar, was not planned, or has no path in the exact planar model.
  double exact_cost_from_start = std::numeric_limits<double>::quiet_NaN();
  Path3 path_from_start;
  Path3 path_from_end;
};

/// One compared hypothesis's curve over a segment's prefixes (Recognition).
struct RecognitionCurve {
  int hypothesis = 0;  ///< index into SegmentDecision::hypotheses
  HypothesisKind kind = HypothesisKind::kTask;
  std::string atom;  ///< empty for the motion predicate
  /// C*(s→g) of the prefixes between the first and the last frame: the
  /// decision's, or the exact planar optimum when the prefix costs are exact
  /// (so that a curve compares costs of one model).
  double cost_from_start = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> cost_to_go;      ///< C*(ξ(t)→g) per frame, metres
  std::vector<double> log_likelihood;  ///< log P(ξ_{s→t} | g) per frame
  std::vector<double> posterior;       ///< P(g | ξ_{s→t}) per frame, over the curves with the prior
};

/// How a segment's decision unfolds over its motion (FORMATS.md
/// `recognition`): paper Eq. 2 on every prefix ξ_{s→t},
///   log P(ξ_{s→t} | g) = β · (C*(s→g) − C(ξ_{s→t}) − C*(ξ(t)→g)),
/// with the prior, normalized over the hypotheses the decision compared.
/// The costs (frames, observed_cost, cost_to_go) are measured once; the
/// scores (log_likelihood, posterior, recognized_*) follow from them for any
/// β and prior (ScoreRecognition, reasoning/recognition.h).
struct Recognition {
  int start_frame = 0;
  int end_frame = 0;
  std::vector<int> frames;               ///< start, start + stride, ..., end (the end always)
  std::vector<double> observed_cost;     ///< C(ξ_{s→t}) per frame, metres
  std::vector<RecognitionCurve> curves;  ///< the compared hypotheses, in the decision's order
  /// Where C*(ξ(t)→g) came from: "exact planar optimum" (planar queries:
  /// the visibility graph, searched once per hypothesis) or "RRT*" (3-D
  /// queries: the decision's planner, seeded per prefix query).
  std::string cost_source;
  /// Of the prefix queries (neither the first nor the last frame, which
  /// reuse the decision's costs): how many were answered (planner or exact
  /// model), how many started in the goal (cost 0, no planning), and how
  /// many the planner failed (their costs are estimates, kept as such).
  int planner_queries = 0;
  int satisfied_queries = 0;
  int failed_queries = 0;
  /// With the exact planar optimum: the backward searches of the visibility
  /// graph those queries took (one per hypothesis while the object's
  /// orientation holds).
  int exact_searches = 0;
  /// The first frame from which the decision's hypothesis (the best task
  /// predicate for "task", the motion predicate for "motion") stays the most
  /// probable to the end: strictly (a tie, as at the start with even prior
  /// odds, is no recognition), except at the last frame, where the
  /// decision's own rule holds (a tie to the task); nullopt when it never does.
  std::optional<int> recognized_frame;
  /// (recognized_frame − start_frame) / (end_frame − start_frame); 0 for a
  /// one-frame segment; nullopt with recognized_frame.
  std::optional<double> recognized_fraction;

  /// The posterior of a kind per frame, summed over its curves (FORMATS.md's
  /// "task" and "motion" series).
  std::vector<double> KindPosterior(HypothesisKind kind) const;
  /// The index into `frames` of the last frame at or before `frame`
  /// (0 before the start).
  size_t FrameIndexAtOrBefore(int frame) const;
  /// Which kind is the most probable at frames[k]: the best task predicate
  /// against the motion predicate, a tie to the task.
  HypothesisKind LeadingKind(size_t k) const;
};

/// The judgement of one segment and everything it rests on.
struct SegmentDecision {
  int segment_index = 0;
  std::vector<std::string> task_predicates;  ///< atoms that became true over the segment
  std::vector<int> blocked;   ///< later segments whose swept hull the object intersected at s
  std::vector<int> unblocks;  ///< of those, the ones it no longer intersects at q
  double observed_cost = 0.0;                ///< C(ξ), metres
  std::vector<Hypothesis> hypotheses;
  std::string decision;                      ///< "task", "motion" or "none"
  std::vector<std::string> intended;         ///< the task predicates judged intended
  double margin = 0.0;                       ///< posterior log-odds of the decision
  std::string reason;                        ///< one sentence: why (easy case, comparison)
  /// Whether the tracking noise measured in the demo could flip the decision
  /// (FORMATS.md `uncertain`), and one sentence saying why or why not.
  bool uncertain = false;
  std::string uncertainty;
  /// Whether the decision rests on a planner query that failed (a compared
  /// hypothesis has failed_queries > 0; FORMATS.md `unreliable`): Eq. 2
  /// cannot judge it, so the achieved task predicates stand and `margin` is
  /// NaN (not the ±infinity of a certain decision).
  bool unreliable = false;
  /// Eq. 2 on every prefix of the segment's motion (FORMATS.md
  /// `recognition`): for a decision that compared hypotheses by Eq. 2 and
  /// rests on no failed query, when recognition_stride > 0; else none.
  std::optional<Recognition> recognition;
};

}  // namespace motive
