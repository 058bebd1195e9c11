#include "reasoning/recognition.h"

#include "reasoning/motion_predicate.h"
#include "reasoning/numeric.h"
#include "reasoning/planning.h"
#include "reasoning/polygon2.h"
#include "reasoning/tracks.h"
#include "reasoning/visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>

namespace motive {

namespace {

constexpr double kInfiniteCost = std::numeric_limits<double>::infinity();

// The posteriors of one frame from each curve's log-likelihood and prior:
// normalized with log-sum-exp; a hypothesis with log P = −∞ gets 0. Without
// any finite score (every goal unreachable) the priors stand.
std::vector<double> Posteriors(const std::vector<double>& log_likelihood, const std::vector<double>& log_prior) {
  std::vector<double> score(log_likelihood.size());
  bool any_finite = false;
  for (size_t i = 0; i < score.size(); ++i) {
    score[i] = log_likelihood[i] + log_prior[i];
    any_finite = any_finite || std::isfinite(score[i]);
  }
  if (!any_finite) score = log_prior;
  double top = -kInfiniteCost;
  for (double s : score) top = std::max(top, s);
  std::vector<double> posterior(score.size(), 0.0);
  if (!std::isfinite(top)) return posterior;
  double sum = 0.0;
  for (size_t i = 0; i < score.size(); ++i) sum += posterior[i] = std::exp(score[i] - top);
  for (double& p : posterior) p /= sum;
  return posterior;
}

}  // namespace

// The exact planar optimum C*(p→g) (visibility.h) for many starts p of one
// planar scene: the visibility graph is searched once from the goal
// backwards (Dijkstra with every C-obstacle vertex starting at its straight
// distance to the nearest visible goal point), after which a start costs one
// pass over the vertices it sees. The same graph, candidates and tests as
// ExactShortestPath, summed from the other end (equal to it up to rounding).
// The scene's bounds must not depend on p: p inside them.
class ExactPlanarCostToGo::Field {
 public:
  explicit Field(PlanarScene scene) : scene_(std::move(scene)), obstacles_(PreparedObstacles(scene_)) {
    for (const Polygon2& polygon : scene_.goal_polygons)
      for (size_t i = 0; i < polygon.size(); ++i) goal_edges_.push_back({polygon[i], polygon[(i + 1) % polygon.size()]});
    std::vector<Edge> other_edges;
    for (const Polygon2& obstacle : scene_.obstacles)
      for (size_t i = 0; i < obstacle.size(); ++i) other_edges.push_back({obstacle[i], obstacle[(i + 1) % obstacle.size()]});
    const Polygon2 bounds = {scene_.bounds_min,
                             {scene_.bounds_max.x(), scene_.bounds_min.y()},
                             scene_.bounds_max,
                             {scene_.bounds_min.x(), scene_.bounds_max.y()}};
    for (size_t i = 0; i < bounds.size(); ++i) other_edges.push_back({bounds[i], bounds[(i + 1) % bounds.size()]});
    std::vector<Eigen::Vector2d> candidates;
    for (const Edge& edge : goal_edges_) candidates.push_back(edge.a);
    Eigen::Vector2d at;
    for (size_t i = 0; i < goal_edges_.size(); ++i) {
      for (size_t j = i + 1; j < goal_edges_.size(); ++j)
        if (planar::SegmentsIntersect(goal_edges_[i].a, goal_edges_[i].b, goal_edges_[j].a, goal_edges_[j].b, &at))
          candidates.push_back(at);
      for (const Edge& other : other_edges)
        if (planar::SegmentsIntersect(goal_edges_[i].a, goal_edges_[i].b, other.a, other.b, &at))
          candidates.push_back(at);
    }
    for (const Eigen::Vector2d& c : candidates)
      if (InGoal(c) && InBounds(c) && Free(c)) fixed_goal_points_.push_back(c);

    for (const Polygon2& obstacle : scene_.obstacles)
      for (const auto& v : obstacle)
        if (InBounds(v) && Free(v)) nodes_.push_back(v);
    to_goal_.assign(nodes_.size(), kInfiniteCost);
    std::vector<bool> done(nodes_.size(), false);
    using Entry = std::pair<double, size_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> frontier;
    for (size_t v = 0; v < nodes_.size(); ++v) {
      to_goal_[v] = Direct(nodes_[v]);
      if (std::isfinite(to_goal_[v])) frontier.push({to_goal_[v], v});
    }
    while (!frontier.empty()) {
      const auto [d, u] = frontier.top();
      frontier.pop();
      if (done[u]) continue;
      done[u] = true;
      for (size_t v = 0; v < nodes_.size(); ++v) {
        if (done[v]) continue;
        const double through_u = d + (nodes_[v] - nodes_[u]).norm();
        if (through_u < to_goal_[v] && Visible(nodes_[v], nodes_[u])) {
          to_goal_[v] = through_u;
          frontier.push({through_u, v});
        }
      }
    }
  }

  /// C*(p→g); infinity when the goal is unreachable from p.
  double Cost(const Eigen::Vector2d& p) const {
    if (InGoal(p) && Free(p)) return 0.0;
    double best = Direct(p);
    for (size_t v = 0; v < nodes_.size(); ++v) {
      if (!std::isfinite(to_goal_[v])) continue;
      const double through_v = (nodes_[v] - p).norm() + to_goal_[v];
      if (through_v < best && Visible(p, nodes_[v])) best = through_v;
    }
    return best;
  }

 private:
  struct Edge {
    Eigen::Vector2d a;
    Eigen::Vector2d b;
  };

  // The straight distance from u to the nearest goal point it sees.
  double Direct(const Eigen::Vector2d& u) const {
    double best = kInfiniteCost;
    const auto consider = [&](const Eigen::Vector2d& c, bool checked) {
      const double d = (c - u).norm();
      if (d < best && (checked || (InGoal(c) && InBounds(c) && Free(c))) && Visible(u, c)) best = d;
    };
    for (const Eigen::Vector2d& c : fixed_goal_points_) consider(c, true);
    if (InGoal(u)) consider(u, false);
    for (const Edge& edge : goal_edges_) consider(planar::ClosestPointOnSegment(edge.a, edge.b, u), false);
    return best;
  }

  bool InBounds(const Eigen::Vector2d& p) const { return PlanarInBounds(scene_, p); }
  bool Free(const Eigen::Vector2d& p) const { return PlanarFree(obstacles_, p); }
  bool InGoal(const Eigen::Vector2d& p) const { return PlanarInGoal(scene_, p); }
  bool Visible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const { return PlanarVisible(obstacles_, a, b); }

  PlanarScene scene_;
  std::vector<planar::PreparedConvex> obstacles_;  // scene_.obstacles, prepared
  std::vector<Edge> goal_edges_;
  std::vector<Eigen::Vector2d> fixed_goal_points_;  // candidates in the goal, in bounds and free
  std::vector<Eigen::Vector2d> nodes_;
  std::vector<double> to_goal_;  // C* from each node
};

ExactPlanarCostToGo::ExactPlanarCostToGo(PlanningQuery query) : query_(std::move(query)) {
  if (!query_.planar) throw std::invalid_argument("ExactPlanarCostToGo: the query is not planar");
}

double ExactPlanarCostToGo::Cost(const Eigen::Isometry3d& X_WO) {
  PlanningQuery at = query_;
  at.X_WO_start = X_WO;
  const Eigen::Vector2d p = X_WO.translation().head<2>();
  const bool on_table = (p.array() >= query_.bounds_min.array()).all() && (p.array() <= query_.bounds_max.array()).all();
  // Off the table the bounds grow to include the start: that scene is its own.
  if (!on_table) return ExactShortestPath(at).length;
  if (!field_ || !(rotation_ == X_WO.linear())) {
    field_ = std::make_shared<const Field>(PlanarSceneOf(at));
    rotation_ = X_WO.linear();
    ++fields_built_;
  }
  return field_->Cost(p);
}

uint64_t RecognitionQuerySeed(uint64_t run_seed, std::string_view demo_id, int segment_index, int hypothesis_index,
                              int frame) {
  const uint64_t base = QuerySeed(run_seed, demo_id, segment_index, hypothesis_index, true);
  return SplitMix64(base ^ SplitMix64(static_cast<uint64_t>(static_cast<int64_t>(frame))));
}

std::optional<Recognition> RecognizeSegment(const DemoEvidence& evidence, int index, const SegmentDecision& decision,
                                            const ReasoningParams& params, uint64_t run_seed,
                                            std::string_view demo_id, const CostOracle& plan) {
  if (!evidence.domain || !evidence.tracks || !evidence.segments)
    throw std::invalid_argument("RecognizeSegment: evidence not prepared");
  const Domain& domain = *evidence.domain;
  const DemoTracks& tracks = *evidence.tracks;
  const std::vector<Segment>& segments = *evidence.segments;
  if (index < 0 || index >= static_cast<int>(segments.size()))
    throw std::out_of_range("RecognizeSegment: no segment " + std::to_string(index));
  if (params.recognition_stride < 0)
    throw std::invalid_argument("RecognizeSegment: recognition_stride must be 0 or more");
  if (params.recognition_stride == 0) return std::nullopt;
  if (decision.unreliable || (decision.decision != "task" && decision.decision != "motion")) return std::nullopt;
  const Segment& segment = segments[static_cast<size_t>(index)];

  // The hypotheses Eq. 2 compared, numbered as the decision numbered their
  // queries (region task predicates first, then the motion predicate).
  struct Planned {
    int hypothesis;   // index in decision.hypotheses
    int query_index;  // the decision's hypothesis_index for QuerySeed
  };
  std::vector<Planned> planned;
  bool has_task = false, has_motion = false;
  for (size_t k = 0; k < decision.hypotheses.size(); ++k) {
    const Hypothesis& h = decision.hypotheses[k];
    if (!WasPlanned(h)) continue;
    planned.push_back({static_cast<int>(k), static_cast<int>(planned.size())});
    (h.kind == HypothesisKind::kTask ? has_task : has_motion) = true;
  }
  if (!has_task || !has_motion) return std::nullopt;

  Recognition result;
  result.start_frame = segment.start_frame;
  result.end_frame = segment.end_frame;
  for (int f = segment.start_frame; f < segment.end_frame; f += params.recognition_stride) result.frames.push_back(f);
  result.frames.push_back(segment.end_frame);

  const PlanningQuery base_query = SegmentPlanningQuery(domain, tracks, segment, params);
  const bool exact = base_query.planar;
  result.cost_source = exact ? "exact planar optimum" : "RRT*";
  const Eigen::Isometry3d X_WO_start = SegmentStartPose(tracks, segment);
  const ObjectTrack* track = tracks.Find(segment.obj_id);
  if (!track) throw std::invalid_argument("RecognizeSegment: no track of object " + std::to_string(segment.obj_id));
  const SmoothedTrack smoothed = SmoothTrack(*track, tracks.fps, params.smoothing_half_window);

  // ξ(t): the smoothed position (as C(ξ) measures it), at the start height
  // when planar; the orientation of the nearest known sample.
  const auto pose_at = [&](int frame) {
    Eigen::Isometry3d X_WO = X_WO_start;
    if (const PoseSample* sample = NearestKnownSample(*track, frame)) {
      X_WO = sample->X_WO;
      if (frame >= 0 && frame < smoothed.size() && smoothed.known[static_cast<size_t>(frame)])
        X_WO.translation() = smoothed.position[static_cast<size_t>(frame)];
    }
    if (base_query.planar) X_WO.translation().z() = X_WO_start.translation().z();
    return X_WO;
  };
  // Planar queries hold an orientation while the object's stays within the
  // tolerance of it: walking every frame of the segment, an orientation
  // anchors the frames that follow until one turns further from it. The
  // anchors depend on the track alone, not on the stride, so a frame's cost
  // is the same at any stride; frames sharing an anchor share a search.
  std::vector<Eigen::Matrix3d> held;  // per frame of the segment
  if (base_query.planar) {
    const double tolerance = params.recognition_rotation_tolerance * kPi / 180.0;
    Eigen::Matrix3d anchor = pose_at(segment.start_frame).linear();
    for (int f = segment.start_frame; f <= segment.end_frame; ++f) {
      const Eigen::Matrix3d R = pose_at(f).linear();
      if (Eigen::AngleAxisd(anchor.transpose() * R).angle() > tolerance) anchor = R;
      held.push_back(anchor);
    }
  }

  std::vector<PlanningQuery> queries;
  std::vector<ExactPlanarCostToGo> fields;  // per hypothesis, planar queries
  for (const Planned& p : planned) {
    const Hypothesis& h = decision.hypotheses[static_cast<size_t>(p.hypothesis)];
    PlanningQuery query = base_query;
    if (h.kind == HypothesisKind::kTask) {
      query.goal = TaskGoalRegion(domain, h.atom);
    } else {
      query.goal.kind = GoalRegion::Kind::kClearOfHulls;
      for (int j : decision.blocked) query.goal.hulls.push_back(evidence.swept_hulls[static_cast<size_t>(j)]);
    }
    if (exact) fields.emplace_back(query);
    queries.push_back(std::move(query));
    RecognitionCurve curve;
    curve.hypothesis = p.hypothesis;
    curve.kind = h.kind;
    curve.atom = h.atom;
    // One model per curve: with exact prefix costs, C*(s→g) is the exact
    // planar optimum too (the decision's RRT* estimate where it has none).
    curve.cost_from_start =
        exact && std::isfinite(h.exact_cost_from_start) ? h.exact_cost_from_start : h.cost_from_start;
    result.curves.push_back(std::move(curve));
  }

  for (int frame : result.frames) {
    const bool at_end = frame == segment.end_frame;
    const bool at_start = !at_end && frame == segment.start_frame;
    const double observed = at_end     ? decision.observed_cost
                            : at_start ? 0.0
                                       : SmoothedPathLength(smoothed, segment.start_frame, frame, params.planar);
    result.observed_cost.push_back(observed);
    Eigen::Isometry3d X_WO = pose_at(frame);
    if (exact) X_WO.linear() = held[static_cast<size_t>(frame - segment.start_frame)];
    for (size_t i = 0; i < planned.size(); ++i) {
      const Hypothesis& h = decision.hypotheses[static_cast<size_t>(planned[i].hypothesis)];
      RecognitionCurve& curve = result.curves[i];
      double cost_to_go = 0.0;
      if (at_end) {
        cost_to_go = h.cost_from_end;  // the decision's own Eq. 2
      } else if (at_start) {
        cost_to_go = curve.cost_from_start;
      } else {
        PlanningQuery& query = queries[i];
        query.X_WO_start = X_WO;
        if (exact) {
          // The exact planar optimum decides for itself whether the start is
          // in the goal (under its prism model).
          ++result.planner_queries;
          cost_to_go = fields[i].Cost(X_WO);
        } else if (GoalSatisfied(query, X_WO)) {
          // PlanOptimalPath's own first test: cost 0 without a planner.
          ++result.satisfied_queries;
        } else {
          ++result.planner_queries;
          PlannerOptions options = params.planner;
          options.seed = RecognitionQuerySeed(run_seed, demo_id, index, planned[i].query_index, frame);
          const PlanResult answer = plan(query, options);
          if (PlanFailed(answer.status)) ++result.failed_queries;
          cost_to_go = answer.cost;
        }
      }
      curve.cost_to_go.push_back(cost_to_go);
    }
  }
  for (const ExactPlanarCostToGo& field : fields) result.exact_searches += field.searches();
  ScoreRecognition(result, decision, params);
  return result;
}

void ScoreRecognition(Recognition& recognition, const SegmentDecision& decision, const ReasoningParams& params) {
  const size_t n = recognition.frames.size();
  std::vector<double> log_prior;
  for (RecognitionCurve& curve : recognition.curves) {
    if (curve.hypothesis < 0 || curve.hypothesis >= static_cast<int>(decision.hypotheses.size()) ||
        curve.cost_to_go.size() != n || recognition.observed_cost.size() != n)
      throw std::invalid_argument("ScoreRecognition: the recognition does not fit the decision");
    const Hypothesis& h = decision.hypotheses[static_cast<size_t>(curve.hypothesis)];
    log_prior.push_back(h.log_prior);
    curve.log_likelihood.assign(n, 0.0);
    curve.posterior.assign(n, 0.0);
    for (size_t k = 0; k < n; ++k) {
      const int frame = recognition.frames[k];
      curve.log_likelihood[k] =
          frame == recognition.end_frame
              ? LogLikelihood(params.beta, h.cost_from_start, decision.observed_cost, h.cost_from_end)
          : frame == recognition.start_frame
              ? LogLikelihood(params.beta, curve.cost_from_start, 0.0, curve.cost_from_start)
              : LogLikelihood(params.beta, curve.cost_from_start, recognition.observed_cost[k], curve.cost_to_go[k]);
    }
  }
  for (size_t k = 0; k < n; ++k) {
    std::vector<double> ll;
    for (const RecognitionCurve& curve : recognition.curves) ll.push_back(curve.log_likelihood[k]);
    const std::vector<double> posterior = Posteriors(ll, log_prior);
    for (size_t i = 0; i < recognition.curves.size(); ++i) recognition.curves[i].posterior[k] = posterior[i];
  }

  // The first frame from which the decision's kind leads to the end: more
  // probable than the other kind (a tie is no lead: at the start, with even
  // prior odds, nothing is recognized yet), and at the end by the decision's
  // own rule (a tie to the task).
  const HypothesisKind decided = decision.decision == "task" ? HypothesisKind::kTask : HypothesisKind::kMotion;
  const auto leads = [&](size_t k) {
    if (k + 1 == n) return recognition.LeadingKind(k) == decided;
    double task = 0.0, motion = 0.0;
    for (const RecognitionCurve& curve : recognition.curves)
      (curve.kind == HypothesisKind::kTask ? task : motion) =
          std::max(curve.kind == HypothesisKind::kTask ? task : motion, curve.posterior[k]);
    constexpr double kTie = 1e-9;
    return decided == HypothesisKind::kTask ? task > motion + kTie : motion > task + kTie;
  };
  recognition.recognized_frame.reset();
  recognition.recognized_fraction.reset();
  std::optional<size_t> first;
  for (size_t k = n; k-- > 0;) {
    if (!leads(k)) break;
    first = k;
  }
  if (first) {
    recognition.recognized_frame = recognition.frames[*first];
    const int length = recognition.end_frame - recognition.start_frame;
    recognition.recognized_fraction =
        length > 0 ? static_cast<double>(*recognition.recognized_frame - recognition.start_frame) / length : 0.0;
  }
}

HypothesisKind KindAtFraction(const Recognition& recognition, double fraction) {
  if (recognition.frames.empty()) throw std::invalid_argument("KindAtFraction: an empty recognition");
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int cut = recognition.start_frame +
                  static_cast<int>(std::lround(f * (recognition.end_frame - recognition.start_frame)));
  return recognition.LeadingKind(recognition.FrameIndexAtOrBefore(cut));
}

SegmentDecision DecideAtFraction(const SegmentDecision& decision, double fraction) {
  if (!decision.recognition || decision.recognition->frames.empty()) return decision;
  const Recognition& recognition = *decision.recognition;
  const double f = std::clamp(fraction, 0.0, 1.0);
  const int cut = recognition.start_frame +
                  static_cast<int>(std::lround(f * (recognition.end_frame - recognition.start_frame)));
  const size_t k = recognition.FrameIndexAtOrBefore(cut);
  SegmentDecision d = decision;
  double motion_score = -kInfiniteCost, best_task_score = -kInfiniteCost;
  for (const RecognitionCurve& curve : recognition.curves) {
    const double score = curve.log_likelihood[k] + decision.hypotheses[static_cast<size_t>(curve.hypothesis)].log_prior;
    if (curve.kind == HypothesisKind::kMotion) motion_score = std::max(motion_score, score);
    else best_task_score = std::max(best_task_score, score);
  }
  std::vector<std::string> intended;
  for (const RecognitionCurve& curve : recognition.curves)
    if (curve.kind == HypothesisKind::kTask &&
        curve.log_likelihood[k] + decision.hypotheses[static_cast<size_t>(curve.hypothesis)].log_prior >= motion_score)
      intended.push_back(curve.atom);
  for (const Hypothesis& h : decision.hypotheses)
    if (h.kind == HypothesisKind::kTask && !WasPlanned(h)) intended.push_back(h.atom);
  std::sort(intended.begin(), intended.end());
  intended.erase(std::unique(intended.begin(), intended.end()), intended.end());
  const bool task_wins = recognition.LeadingKind(k) == HypothesisKind::kTask;
  d.intended = intended;
  d.decision = task_wins ? "task" : "motion";
  d.margin = task_wins ? best_task_score - motion_score : motion_score - best_task_score;
  return d;
}

}  // namespace motive
