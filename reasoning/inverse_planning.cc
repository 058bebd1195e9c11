#include "reasoning/inverse_planning.h"

#include "reasoning/recognition.h"

#include "reasoning/atoms.h"
#include "reasoning/polygon2.h"
#include "reasoning/rest_poses.h"
#include "reasoning/visibility.h"
#include "reasoning/tracks.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace motive {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// log σ(x), stable for large |x|.
double LogSigmoid(double x) { return x >= 0 ? -std::log1p(std::exp(-x)) : x - std::log1p(std::exp(x)); }
}  // namespace

double ReasoningParams::LogPriorTask() const { return LogSigmoid(task_log_odds); }
double ReasoningParams::LogPriorMotion() const { return LogSigmoid(-task_log_odds); }

namespace {

/// Every parameter of ReasoningParams, declared once.
const ParamTable<ReasoningParams>& ReasoningParamsTable() {
  static const ParamTable<ReasoningParams> table = [] {
    ParamTable<ReasoningParams> t;
    t.Add("beta", &ReasoningParams::beta, 0.0, 1e4,
          "rationality β of Eq. 2, per metre of path");
    t.Add("task_log_odds", &ReasoningParams::task_log_odds, -100.0, 100.0,
          "prior log-odds of the task predicate against the motion predicate");
    t.Add("planner_iterations", [](ReasoningParams& p) -> int& { return p.planner.iterations; }, 1, 1e7,
          "RRT* iterations per query");
    t.Add("planner_range", [](ReasoningParams& p) -> double& { return p.planner.range; }, 0.0, 10.0,
          "RRT* max extension, m (0: OMPL default)");
    t.Add("planner_goal_bias", [](ReasoningParams& p) -> double& { return p.planner.goal_bias; }, 0.0, 1.0,
          "RRT* goal bias");
    t.Add("planner_collision_resolution",
          [](ReasoningParams& p) -> double& { return p.planner.collision_resolution; }, 1e-4, 1.0,
          "motion validation step, m");
    t.Add("planner_simplify", [](ReasoningParams& p) -> bool& { return p.planner.simplify; }, 0, 1,
          "1: shortcut the solution path");
    t.Add("planar", &ReasoningParams::planar, 0, 1,
          "1: plan and measure x-y translation only");
    t.Add("max_lift", &ReasoningParams::max_lift, 0.0, 5.0,
          "3-D planning: highest lift above the start, m");
    t.Add("smoothing_half_window", &ReasoningParams::smoothing_half_window, 0, 60,
          "frames each side when smoothing positions for C(ξ) and swept hulls");
    t.Add("swept_hull_max_poses", &ReasoningParams::swept_hull_max_poses, 2, 10000,
          "poses of a trajectory used for its swept hull");
    t.Add("planner_exact", &ReasoningParams::exact_costs, 0, 1,
          "1: planar queries take the exact planar optimum (visibility graph) instead of RRT*");
    t.Add("recognition_stride", &ReasoningParams::recognition_stride, 0, 10000,
          "online recognition: Eq. 2 on every k-th prefix of a decided segment (0: none)");
    t.Add("recognition_rotation_tolerance", &ReasoningParams::recognition_rotation_tolerance, 0.0, 180.0,
          "online recognition: degrees the object may turn before a planar hypothesis's visibility graph is searched "
          "again");
    return t;
  }();
  return table;
}

}  // namespace

ParamSet ReasoningParams::ToParamSet() const { return ReasoningParamsTable().ToParamSet(*this); }

ReasoningParams ReasoningParams::FromParamSet(const ParamSet& p) { return ReasoningParamsTable().FromParamSet(p); }

void ReasoningParams::Set(std::string_view name, double value) { ReasoningParamsTable().Set(*this, name, value); }

DemoEvidence PrepareDemo(const Domain& domain, const DemoTracks& tracks,
                         const std::vector<Segment>& segments, const ReasoningParams& params,
                         const MotionGeometry& geometry) {
  DemoEvidence evidence;
  evidence.domain = &domain;
  for (const ObjectModel& model : domain.objects) {
    const ObjectTrack* track = tracks.FindPresent(model.obj_id);
    evidence.noise.push_back(track != nullptr && tracks.fps > 0.0
                                 ? EstimateTrackNoise(*track, tracks.fps, model.symmetries)
                                 : TrackNoise{});
    evidence.noise.back().at_rest.clear();  // not needed past here
  }
  evidence.input_tracks = &tracks;
  evidence.rest_tracks = std::make_shared<const DemoTracks>(RestRobustTracks(domain, tracks, segments));
  evidence.tracks = evidence.rest_tracks.get();
  evidence.segments = &segments;
  evidence.timeline = EvaluatePredicates(domain, *evidence.tracks, segments);
  evidence.task_predicates = AllTaskPredicates(domain, segments, evidence.timeline);
  evidence.swept_hulls =
      SegmentSweptHulls(domain, *evidence.tracks, segments, geometry, params.smoothing_half_window);
  return evidence;
}

double ObservedCost(const DemoTracks& tracks, const Segment& segment, bool planar,
                    int smoothing_half_window) {
  const ObjectTrack* track = tracks.Find(segment.obj_id);
  if (!track) return 0.0;
  const SmoothedTrack smoothed = SmoothTrack(*track, tracks.fps, smoothing_half_window);
  return SmoothedPathLength(smoothed, segment.start_frame, segment.end_frame, planar);
}

double LogLikelihood(double beta, double cost_from_start, double observed_cost,
                     double cost_from_end) {
  if (!std::isfinite(cost_from_start) || !std::isfinite(cost_from_end)) return -kInfinity;
  return beta * (cost_from_start - observed_cost - cost_from_end);
}

namespace {

std::string JoinAtoms(const std::vector<std::string>& atoms) {
  std::string text;
  for (const auto& a : atoms) text += (text.empty() ? "" : ", ") + a;
  return text;
}

// Later segments named by object and frames, not by index: the sentence is
// stored, and an edit elsewhere in the demo renumbers segments (a split, a
// merge) without making it untrue. ("the bowl's move over frames 40–80")
std::string DescribeSegments(const Domain& domain, const std::vector<Segment>& segments,
                             const std::vector<int>& indices) {
  std::vector<std::string> parts;
  for (int i : indices) {
    if (i < 0 || i >= static_cast<int>(segments.size())) continue;
    const Segment& s = segments[static_cast<size_t>(i)];
    const ObjectModel* model = domain.FindObjectById(s.obj_id);
    const std::string name = model != nullptr ? model->name : "object " + std::to_string(s.obj_id);
    parts.push_back("the " + name + "'s move over frames " + std::to_string(s.start_frame) + "–" +
                    std::to_string(s.end_frame));
  }
  std::string text;
  for (size_t k = 0; k < parts.size(); ++k)
    text += (k == 0 ? "" : (k + 1 == parts.size() ? " and " : ", ")) + parts[k];
  return text;
}

std::string Number(double value) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << value;
  return out.str();
}

}  // namespace

PlanningQuery SegmentPlanningQuery(const Domain& domain, const DemoTracks& tracks, const Segment& segment,
                                   const ReasoningParams& params) {
  const ObjectModel* model = domain.FindObjectById(segment.obj_id);
  if (!model) throw std::invalid_argument("segment of unknown object " + std::to_string(segment.obj_id));
  PlanningQuery query;
  query.obj_id = segment.obj_id;
  query.moved_mesh = &model->mesh;
  query.bounds_min = domain.table_min;
  query.bounds_max = domain.table_max;
  query.planar = params.planar;
  query.max_lift = params.max_lift;
  for (const ObjectModel& other : domain.objects) {
    if (other.obj_id == segment.obj_id || other.mesh.empty()) continue;
    const ObjectTrack* track = tracks.Find(other.obj_id);
    const PoseSample* sample = track ? NearestKnownSample(*track, segment.start_frame) : nullptr;
    if (sample) query.obstacles.push_back({other.obj_id, &other.mesh, sample->X_WO});
  }
  return query;
}

GoalRegion TaskGoalRegion(const Domain& domain, const std::string& atom) {
  const RegionPredicate* predicate = domain.FindRegionPredicate(ParseAtom(atom).name);
  if (!predicate) throw std::invalid_argument("TaskGoalRegion: " + atom + " is not a region atom");
  GoalRegion goal;
  goal.kind = GoalRegion::Kind::kInsidePolygons;
  for (const std::string& region_name : predicate->regions) {
    const Region* region = domain.FindRegion(region_name);
    if (!region) throw std::invalid_argument("TaskGoalRegion: no region " + region_name + " for " + atom);
    goal.polygons.push_back(region->polygon);
  }
  return goal;
}

void PlanHypothesis(Hypothesis& h, PlanningQuery query, const GoalRegion& goal, const Eigen::Isometry3d& X_WO_start,
                    const Eigen::Isometry3d& X_WO_end, double observed_cost, const ReasoningParams& params,
                    uint64_t run_seed, std::string_view demo_id, int segment_index, int hypothesis_index,
                    const CostOracle& plan) {
  query.goal = goal;
  PlannerOptions options = params.planner;
  // One query answered: its result, its status in words, and whether the
  // planner failed it. The exact planar optimum proves what it says (an
  // unreachable goal included), so it never fails.
  struct Answer {
    PlanResult result;
    std::string status;
    bool failed = false;
  };
  const auto solve = [&](const PlanningQuery& q, const PlannerOptions& o) -> Answer {
    Answer answer;
    if (!params.exact_costs || !q.planar) {
      answer.result = plan(q, o);
      answer.status = ToString(answer.result.status);
      answer.failed = PlanFailed(answer.result.status);
      return answer;
    }
    const ExactPlanarPath exact = ExactShortestPath(q);
    PlanResult& result = answer.result;
    result.status = !exact.reachable ? PlanStatus::kNoSolution
                    : exact.length == 0.0 ? PlanStatus::kAlreadySatisfied
                                          : PlanStatus::kExactSolution;
    result.cost = exact.length;
    for (const Eigen::Vector2d& p : exact.path)
      result.path.emplace_back(p.x(), p.y(), q.X_WO_start.translation().z());
    answer.status = !exact.reachable ? "unreachable in the exact planar model"
                    : exact.length == 0.0 ? ToString(PlanStatus::kAlreadySatisfied)
                                          : "exact planar optimum";
    return answer;
  };
  query.X_WO_start = X_WO_start;
  options.seed = QuerySeed(run_seed, demo_id, segment_index, hypothesis_index, false);
  const Answer from_start = solve(query, options);
  // The exact planar optimum of the same query, beside the planner's estimate
  // (a visibility graph: cheap). Infinite (stored as null) where the exact
  // planar model has no path.
  const bool has_mesh = query.moved_mesh != nullptr && !query.moved_mesh->empty();
  h.exact_cost_from_start = !query.planar || !has_mesh ? kNaN
                            : params.exact_costs        ? from_start.result.cost
                                                        : ExactShortestPath(query).length;
  query.X_WO_start = X_WO_end;
  options.seed = QuerySeed(run_seed, demo_id, segment_index, hypothesis_index, true);
  const Answer from_end = solve(query, options);
  h.cost_from_start = from_start.result.cost;
  h.cost_from_end = from_end.result.cost;
  h.path_from_start = from_start.result.path;
  h.path_from_end = from_end.result.path;
  h.planner_status = "from start: " + from_start.status + "; from end: " + from_end.status;
  h.failed_queries = (from_start.failed ? 1 : 0) + (from_end.failed ? 1 : 0);
  h.log_likelihood = LogLikelihood(params.beta, h.cost_from_start, observed_cost, h.cost_from_end);
}

bool WasPlanned(const Hypothesis& h) { return !h.planner_status.empty() && h.planner_status.rfind("not planned", 0) != 0; }

void DecideOnFailedPlanning(SegmentDecision& decision) {
  int planned = 0, failed = 0;
  std::string which;
  for (const Hypothesis& h : decision.hypotheses) {
    if (!WasPlanned(h)) continue;
    planned += 2;
    failed += h.failed_queries;
    if (h.failed_queries > 0)
      which += (which.empty() ? "" : "; ") + (h.kind == HypothesisKind::kTask ? h.atom : std::string("clearing the way")) +
               " (" + h.planner_status + ")";
  }
  decision.decision = "task";
  decision.intended = SortedUnique(decision.task_predicates);
  decision.margin = kNaN;
  decision.unreliable = true;
  decision.reason = "The planner did not solve " + std::to_string(failed) + " of the " + std::to_string(planned) +
                    " queries Eq. 2 compares (" + which +
                    "), so Eq. 2 cannot judge the segment and its achieved task predicates stand.";
}

namespace {

SegmentDecision DecideSegmentByEq2(const DemoEvidence& evidence, int index, const ReasoningParams& params,
                                   uint64_t run_seed, std::string_view demo_id, const MotionGeometry& geometry,
                                   const CostOracle& plan);

// Observed frames of the rest that ends just before `frame` (direction −1)
// or begins just after it (+1): a run of frames outside the object's segments.
int RestObservations(const DemoTracks& tracks, const std::vector<Segment>& segments, int obj_id, int frame,
                     int direction) {
  const ObjectTrack* track = tracks.Find(obj_id);
  if (!track) return 0;
  const int n = static_cast<int>(track->samples.size());
  const auto moving = [&](int f) {
    for (const Segment& s : segments)
      if (s.obj_id == obj_id && s.start_frame <= f && f <= s.end_frame) return true;
    return false;
  };
  int count = 0;
  for (int f = frame + direction; f >= 0 && f < n && !moving(f); f += direction)
    count += track->samples[static_cast<size_t>(f)].status == PoseStatus::kObserved ? 1 : 0;
  return count;
}

std::string Millimetres(double metres) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(metres < 0.01 ? 1 : 0) << 1000.0 * metres << " mm";
  return out.str();
}

}  // namespace

void AssessUncertainty(const DemoEvidence& evidence, int index, const ReasoningParams& params,
                       const MotionGeometry& geometry, SegmentDecision& decision) {
  const Domain& domain = *evidence.domain;
  const DemoTracks& tracks = *evidence.tracks;
  const DemoTracks& input = evidence.input_tracks ? *evidence.input_tracks : tracks;
  const std::vector<Segment>& segments = *evidence.segments;
  const Segment& segment = segments[static_cast<size_t>(index)];
  decision.uncertain = false;
  const auto noise_of = [&](int obj_id) -> const TrackNoise* {
    for (size_t k = 0; k < domain.objects.size() && k < evidence.noise.size(); ++k)
      if (domain.objects[k].obj_id == obj_id) return &evidence.noise[k];
    return nullptr;
  };
  const TrackNoise* noise = noise_of(segment.obj_id);
  const ObjectModel* model = domain.FindObjectById(segment.obj_id);
  if (!noise || !noise->measured || !model) {
    decision.uncertainty =
        "The tracking noise of this object could not be measured (too little rest), so its effect is not known.";
    return;
  }
  const double sigma = noise->position_sigma;
  const auto rest_error = [&](int frame, int direction) {
    const int n = std::clamp(RestObservations(input, segments, segment.obj_id, frame, direction), 1, 30);
    return 2.0 * sigma * std::sqrt(2.0) / std::sqrt(static_cast<double>(n));
  };
  const double delta_s = rest_error(segment.start_frame, -1);
  const double delta_q = rest_error(segment.end_frame, +1);
  const int smoothing = 2 * std::max(params.smoothing_half_window, 0) + 1;
  const auto hull_error = [&](int obj_id) {
    const TrackNoise* other = noise_of(obj_id);
    const double other_sigma = other && other->measured ? other->position_sigma : sigma;
    return 2.0 * other_sigma * std::sqrt(2.0) / std::sqrt(static_cast<double>(smoothing));
  };
  std::string heading = "The measured tracking noise (σ " + Millimetres(sigma) + ", so s within ±" +
                        Millimetres(delta_s) + " and q within ±" + Millimetres(delta_q) + ")";
  std::vector<std::string> flips;

  Eigen::Isometry3d X_s, X_q;
  try {
    X_s = SegmentStartPose(tracks, segment);
    X_q = SegmentEndPose(tracks, segment);
  } catch (const std::invalid_argument&) {
    decision.uncertainty = "The object has no known pose, so the noise's effect is not known.";
    return;
  }
  // Region edges within the noise of s or q.
  for (const RegionPredicate& predicate : domain.region_predicates) {
    for (const std::string& region_name : predicate.regions) {
      const Region* region = domain.FindRegion(region_name);
      if (!region || region->polygon.size() < 3) continue;
      const double at_s = planar::DistanceToBoundary(region->polygon, X_s.translation().head<2>());
      const double at_q = planar::DistanceToBoundary(region->polygon, X_q.translation().head<2>());
      if (at_q < delta_q)
        flips.push_back("q lies " + Millimetres(at_q) + " from the edge of " + region_name);
      else if (at_s < delta_s)
        flips.push_back("s lies " + Millimetres(at_s) + " from the edge of " + region_name);
    }
  }
  // Blocking tests within the noise: shift the object in x and y.
  if (!model->mesh.empty()) {
    for (size_t j = static_cast<size_t>(index) + 1; j < segments.size() && j < evidence.swept_hulls.size(); ++j) {
      if (segments[j].obj_id == segment.obj_id || evidence.swept_hulls[j].empty()) continue;
      const double dh = hull_error(segments[j].obj_id);
      bool flips_here = false;
      for (const auto& [X, delta] : {std::pair{X_s, delta_s + dh}, std::pair{X_q, delta_q + dh}}) {
        const bool base = geometry.intersects(model->mesh, X, evidence.swept_hulls[j]);
        for (const Eigen::Vector2d& shift : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                            Eigen::Vector2d(0, -1)}) {
          Eigen::Isometry3d X_shifted = X;
          X_shifted.translation().head<2>() += delta * shift;
          if (geometry.intersects(model->mesh, X_shifted, evidence.swept_hulls[j]) != base) {
            flips_here = true;
            break;
          }
        }
        if (flips_here) break;
      }
      if (flips_here) {
        const ObjectModel* other = domain.FindObjectById(segments[j].obj_id);
        flips.push_back("whether it blocks the " + (other ? other->name : std::string("other object")) +
                        "'s move over frames " + std::to_string(segments[j].start_frame) + "–" +
                        std::to_string(segments[j].end_frame) + " changes within the noise");
      }
    }
  }
  // Eq. 2's comparison.
  std::string margin_text;
  if (std::isfinite(decision.margin)) {
    double dh = 0.0;
    for (int j : decision.blocked) dh = std::max(dh, hull_error(segments[static_cast<size_t>(j)].obj_id));
    const double bound = params.beta * 2.0 * (delta_s + delta_q + dh);
    if (decision.margin < bound)
      flips.push_back("the margin " + Number(decision.margin) + " is below the " + Number(bound) +
                      " by which the noise can move Eq. 2's comparison");
    else
      margin_text = "; the margin " + Number(decision.margin) + " exceeds the " + Number(bound) +
                    " by which it can move Eq. 2's comparison";
  }
  if (flips.empty()) {
    decision.uncertainty =
        heading + " cannot flip it: no region edge or blocking test lies within the noise" + margin_text + ".";
    return;
  }
  decision.uncertain = true;
  std::string text;
  for (size_t k = 0; k < flips.size(); ++k) text += (k == 0 ? "" : "; ") + flips[k];
  decision.uncertainty = heading + " could flip it: " + text + ".";
}

SegmentDecision DecideSegment(const DemoEvidence& evidence, int index, const ReasoningParams& params,
                              uint64_t run_seed, std::string_view demo_id,
                              const MotionGeometry& geometry, const CostOracle& plan) {
  SegmentDecision decision = DecideSegmentByEq2(evidence, index, params, run_seed, demo_id, geometry, plan);
  AssessUncertainty(evidence, index, params, geometry, decision);
  decision.recognition = RecognizeSegment(evidence, index, decision, params, run_seed, demo_id, plan);
  return decision;
}

namespace {

SegmentDecision DecideSegmentByEq2(const DemoEvidence& evidence, int index, const ReasoningParams& params,
                                   uint64_t run_seed, std::string_view demo_id, const MotionGeometry& geometry,
                                   const CostOracle& plan) {
  if (!evidence.domain || !evidence.tracks || !evidence.segments)
    throw std::invalid_argument("DecideSegment: evidence not prepared");
  const Domain& domain = *evidence.domain;
  const DemoTracks& tracks = *evidence.tracks;
  const std::vector<Segment>& segments = *evidence.segments;
  if (index < 0 || index >= static_cast<int>(segments.size()))
    throw std::out_of_range("DecideSegment: no segment " + std::to_string(index));
  const Segment& segment = segments[static_cast<size_t>(index)];

  SegmentDecision decision;
  decision.segment_index = index;
  decision.task_predicates = evidence.task_predicates[static_cast<size_t>(index)];
  const BlockingRelation blocking =
      FindBlocking(domain, tracks, segments, evidence.swept_hulls, index, geometry);
  decision.blocked = blocking.blocked;
  decision.unblocks = blocking.unblocks;
  decision.observed_cost =
      ObservedCost(tracks, segment, params.planar, params.smoothing_half_window);

  std::vector<std::string> region_atoms, latched_atoms;
  for (const std::string& atom : decision.task_predicates)
    (IsRegionAtom(domain, atom) ? region_atoms : latched_atoms).push_back(atom);

  const auto unplanned = [&](HypothesisKind kind, const std::string& atom, const char* status) {
    Hypothesis h;
    h.kind = kind;
    h.atom = atom;
    h.log_prior = kind == HypothesisKind::kTask ? params.LogPriorTask() : params.LogPriorMotion();
    h.planner_status = status;
    return h;
  };
  const bool unblocks = !decision.unblocks.empty();
  const std::string unblocked_text = DescribeSegments(domain, segments, decision.unblocks);

  // Easy cases (paper, "Motion Reasoning"): one explanation only.
  if (!unblocks || region_atoms.empty()) {
    for (const std::string& atom : decision.task_predicates)
      decision.hypotheses.push_back(unplanned(
          HypothesisKind::kTask, atom,
          IsRegionAtom(domain, atom) ? "not planned (easy case)" : "not planned (no spatial goal)"));
    if (unblocks)
      decision.hypotheses.push_back(unplanned(HypothesisKind::kMotion, "", "not planned (easy case)"));
    decision.margin = kInfinity;
    if (!decision.task_predicates.empty()) {
      decision.decision = "task";
      decision.intended = decision.task_predicates;
      decision.reason = unblocks
                            ? "It unblocks " + unblocked_text + " but achieves only " +
                                  JoinAtoms(latched_atoms) +
                                  ", which has no spatial goal and is intended whenever achieved."
                            : "It unblocks no later segment, so its task predicates (" +
                                  JoinAtoms(decision.task_predicates) + ") are intended.";
    } else if (unblocks) {
      decision.decision = "motion";
      decision.reason =
          "It achieves no task predicate but unblocks " + unblocked_text + ": it clears the way.";
    } else {
      decision.decision = "none";
      decision.reason = "It achieves no task predicate and unblocks no later segment.";
    }
    return decision;
  }

  // The hard case: compare each region task predicate with the motion predicate.
  const PlanningQuery query = SegmentPlanningQuery(domain, tracks, segment, params);
  const Eigen::Isometry3d X_WO_start = SegmentStartPose(tracks, segment);
  const Eigen::Isometry3d X_WO_end = SegmentEndPose(tracks, segment);
  const auto plan_hypothesis = [&](Hypothesis& h, const GoalRegion& goal, int hypothesis_index) {
    PlanHypothesis(h, query, goal, X_WO_start, X_WO_end, decision.observed_cost, params, run_seed, demo_id, index,
                   hypothesis_index, plan);
  };

  std::vector<double> task_scores;
  int hypothesis_index = 0;
  for (const std::string& atom : region_atoms) {
    Hypothesis h = unplanned(HypothesisKind::kTask, atom, "");
    plan_hypothesis(h, TaskGoalRegion(domain, atom), hypothesis_index++);
    task_scores.push_back(h.log_likelihood + h.log_prior);
    decision.hypotheses.push_back(std::move(h));
  }
  for (const std::string& atom : latched_atoms)
    decision.hypotheses.push_back(
        unplanned(HypothesisKind::kTask, atom, "not planned (no spatial goal)"));
  Hypothesis motion = unplanned(HypothesisKind::kMotion, "", "");
  GoalRegion clear;
  clear.kind = GoalRegion::Kind::kClearOfHulls;
  for (int j : decision.blocked) clear.hulls.push_back(evidence.swept_hulls[static_cast<size_t>(j)]);
  plan_hypothesis(motion, clear, hypothesis_index);
  const double motion_score = motion.log_likelihood + motion.log_prior;
  const double motion_log_likelihood = motion.log_likelihood;
  decision.hypotheses.push_back(std::move(motion));

  // A failed query leaves Eq. 2 without evidence: no decision, however large
  // the difference its estimate or its infinity makes.
  if (std::any_of(decision.hypotheses.begin(), decision.hypotheses.end(),
                  [](const Hypothesis& h) { return h.failed_queries > 0; })) {
    DecideOnFailedPlanning(decision);
    return decision;
  }

  const auto best = std::max_element(task_scores.begin(), task_scores.end());
  const double best_task_score = *best;
  const std::string& best_atom = region_atoms[static_cast<size_t>(best - task_scores.begin())];
  const double best_task_log_likelihood =
      decision.hypotheses[static_cast<size_t>(best - task_scores.begin())].log_likelihood;
  const std::string latched_note =
      latched_atoms.empty() ? ""
                            : " " + JoinAtoms(latched_atoms) +
                                  " has no spatial goal and is intended whenever achieved.";

  if (!std::isfinite(best_task_score) && !std::isfinite(motion_score)) {
    // Without evidence either way the achieved predicates stand, as they
    // would without motion reasoning.
    decision.decision = "task";
    decision.intended = decision.task_predicates;
    decision.margin = 0.0;
    decision.reason = "Planning failed for every hypothesis, so the achieved task predicates stand." +
                      latched_note;
    return decision;
  }
  for (size_t k = 0; k < region_atoms.size(); ++k)
    if (task_scores[k] >= motion_score) decision.intended.push_back(region_atoms[k]);
  decision.intended = SortedUnique(SetUnion(SortedUnique(decision.intended), latched_atoms));
  const bool task_wins = best_task_score >= motion_score;
  decision.decision = task_wins ? "task" : "motion";
  decision.margin = task_wins ? best_task_score - motion_score : motion_score - best_task_score;
  const std::string comparison =
      "The path of " + Number(decision.observed_cost) + " m is better explained by " +
      (task_wins ? best_atom + " (log P = " + Number(best_task_log_likelihood) +
                       ") than by clearing the way for " + unblocked_text + " (log P = " +
                       Number(motion_log_likelihood) + ")."
                 : "clearing the way for " + unblocked_text + " (log P = " +
                       Number(motion_log_likelihood) + ") than by " + best_atom + " (log P = " +
                       Number(best_task_log_likelihood) + ").");
  decision.reason = comparison + latched_note;
  return decision;
}

}  // namespace

}  // namespace motive
