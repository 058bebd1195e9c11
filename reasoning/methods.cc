#include "reasoning/methods.h"

#include "reasoning/atoms.h"
#include "reasoning/pooling.h"
#include "reasoning/reason_demo.h"
#include "reasoning/recognition.h"
#include "reasoning/tracks.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace motive {

namespace {

using nlohmann::json;

constexpr double kInfinite = std::numeric_limits<double>::infinity();

std::string RegionAt(const Domain& domain, const Eigen::Vector3d& position) {
  for (const Region& region : domain.regions)
    if (PointInPolygon(region.polygon, position.head<2>())) return region.name;
  return "";
}

std::string MarginText(double value) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << value;
  return out.str();
}

/// The planner queries a decision made: its hypotheses that were planned
/// (as `motive reason` reports them).
int CountQueries(const SegmentDecision& d) {
  int n = 0;
  for (const auto& h : d.hypotheses) n += WasPlanned(h) ? 2 : 0;  // from s and from q
  return n;
}

int CountPlanned(const std::vector<Hypothesis>& hypotheses) {
  int n = 0;
  for (const Hypothesis& h : hypotheses) n += WasPlanned(h) ? 2 : 0;
  return n;
}

}  // namespace

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string> names = {"final-state", "task-predicates", "rnn",
                                                 "dgm",         "ours-no-motion",  "ours"};
  return names;
}

bool IsMethodName(std::string_view name) {
  const auto& names = MethodNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}


std::unique_ptr<DemoCase> PrepareCase(const Domain& domain, DemoInfo info, DemoTracks tracks,
                                      std::vector<Segment> segments, const ReasoningParams& params,
                                      const MotionGeometry& geometry) {
  auto demo = std::make_unique<DemoCase>();
  demo->domain = &domain;
  demo->info = std::move(info);
  demo->tracks = std::move(tracks);
  demo->segments = std::move(segments);
  demo->evidence = PrepareDemo(domain, demo->tracks, demo->segments, params, geometry);
  for (int i = 0; i < static_cast<int>(demo->segments.size()); ++i) {
    const Segment& segment = demo->segments[static_cast<size_t>(i)];
    demo->blocking.push_back(
        FindBlocking(domain, *demo->evidence.tracks, demo->segments, demo->evidence.swept_hulls, i, geometry));
    std::string start, end;
    try {
      start = RegionAt(domain, SegmentStartPose(*demo->evidence.tracks, segment).translation());
      end = RegionAt(domain, SegmentEndPose(*demo->evidence.tracks, segment).translation());
    } catch (const std::invalid_argument&) {
      // No known pose of the object: its regions are unknown, like "none".
    }
    demo->start_region.push_back(start);
    demo->end_region.push_back(end);
  }
  const int frames = demo->evidence.timeline.num_frames();
  if (frames > 0) demo->final_state = demo->evidence.timeline.At(frames - 1);
  return demo;
}

void PlanCosts(DemoCase& demo, const ReasoningParams& params, uint64_t run_seed,
               const MotionGeometry& geometry, const CostOracle& plan) {
  const Domain& domain = *demo.domain;
  demo.ours_decisions.clear();
  demo.task_hypotheses.clear();
  demo.planner_queries = 0;
  for (int i = 0; i < static_cast<int>(demo.segments.size()); ++i) {
    SegmentDecision d = DecideSegment(demo.evidence, i, params, run_seed, demo.info.id, geometry, plan);
    demo.planner_queries += CountPlanned(d.hypotheses);
    std::vector<Hypothesis> task;
    const bool hard = std::any_of(d.hypotheses.begin(), d.hypotheses.end(), WasPlanned);
    if (hard) {
      for (const Hypothesis& h : d.hypotheses)
        if (h.kind == HypothesisKind::kTask && WasPlanned(h)) task.push_back(h);
    } else {
      // Ours needs no planning here; ours-no-motion still weighs the task
      // predicate alone, with the seeds ours would use (hypothesis k = the
      // k-th region atom).
      const Segment& segment = demo.segments[static_cast<size_t>(i)];
      PlanningQuery query;
      bool query_built = false;
      int k = 0;
      for (const std::string& atom : d.task_predicates) {
        if (!IsRegionAtom(domain, atom)) continue;
        if (!query_built) {
          query = SegmentPlanningQuery(domain, *demo.evidence.tracks, segment, params);
          query_built = true;
        }
        Hypothesis h;
        h.kind = HypothesisKind::kTask;
        h.atom = atom;
        h.log_prior = params.LogPriorTask();
        PlanHypothesis(h, query, TaskGoalRegion(domain, atom), SegmentStartPose(*demo.evidence.tracks, segment),
                       SegmentEndPose(*demo.evidence.tracks, segment), d.observed_cost, params, run_seed, demo.info.id, i, k,
                       plan);
        demo.planner_queries += 2;
        task.push_back(std::move(h));
        ++k;
      }
    }
    demo.task_hypotheses.push_back(std::move(task));
    demo.ours_decisions.push_back(std::move(d));
  }
  demo.planned = true;
}

namespace {

SegmentDecision RedecideByEq2(const SegmentDecision& planned, const ReasoningParams& params);

}  // namespace

SegmentDecision RedecideSegment(const SegmentDecision& planned, const ReasoningParams& params) {
  SegmentDecision d = RedecideByEq2(planned, params);
  // The prefixes' costs stand; their scores follow the new β and prior.
  if (d.recognition) {
    if (d.unreliable || (d.decision != "task" && d.decision != "motion")) d.recognition.reset();
    else ScoreRecognition(*d.recognition, d, params);
  }
  return d;
}

namespace {

SegmentDecision RedecideByEq2(const SegmentDecision& planned, const ReasoningParams& params) {
  SegmentDecision d = planned;
  for (Hypothesis& h : d.hypotheses) {
    h.log_prior = h.kind == HypothesisKind::kTask ? params.LogPriorTask() : params.LogPriorMotion();
    if (WasPlanned(h))
      h.log_likelihood = LogLikelihood(params.beta, h.cost_from_start, d.observed_cost, h.cost_from_end);
  }
  const bool hard = std::any_of(d.hypotheses.begin(), d.hypotheses.end(), WasPlanned);
  if (!hard) return d;  // an easy case: neither β nor the prior enters

  std::vector<const Hypothesis*> region;
  std::vector<std::string> latched;
  const Hypothesis* motion = nullptr;
  for (const Hypothesis& h : d.hypotheses) {
    if (h.kind == HypothesisKind::kMotion) motion = &h;
    else if (WasPlanned(h)) region.push_back(&h);
    else latched.push_back(h.atom);
  }
  if (!motion || region.empty()) return d;
  if (std::any_of(d.hypotheses.begin(), d.hypotheses.end(), [](const Hypothesis& h) { return h.failed_queries > 0; })) {
    DecideOnFailedPlanning(d);
    return d;
  }
  const double motion_score = motion->log_likelihood + motion->log_prior;
  double best_task_score = -kInfinite;
  const Hypothesis* best = region.front();
  for (const Hypothesis* h : region) {
    if (h->log_likelihood + h->log_prior > best_task_score) {
      best_task_score = h->log_likelihood + h->log_prior;
      best = h;
    }
  }
  d.intended.clear();
  if (!std::isfinite(best_task_score) && !std::isfinite(motion_score)) {
    d.decision = "task";
    d.intended = d.task_predicates;
    d.margin = 0.0;
    d.reason = "Planning failed for every hypothesis, so the achieved task predicates stand.";
    return d;
  }
  for (const Hypothesis* h : region)
    if (h->log_likelihood + h->log_prior >= motion_score) d.intended.push_back(h->atom);
  d.intended = SortedUnique(SetUnion(SortedUnique(d.intended), SortedUnique(latched)));
  const bool task_wins = best_task_score >= motion_score;
  d.decision = task_wins ? "task" : "motion";
  d.margin = task_wins ? best_task_score - motion_score : motion_score - best_task_score;
  d.reason = std::string("With β = ") + MarginText(params.beta) + " and prior log-odds " +
             MarginText(params.task_log_odds) + ", the path of " + MarginText(d.observed_cost) +
             " m is better explained by " +
             (task_wins ? best->atom + " (log P = " + MarginText(best->log_likelihood) +
                              ") than by clearing the way (log P = " + MarginText(motion->log_likelihood) + ")."
                        : "clearing the way (log P = " + MarginText(motion->log_likelihood) + ") than by " +
                              best->atom + " (log P = " + MarginText(best->log_likelihood) + ").");
  return d;
}

}  // namespace

GoalScores ScoreMethod(const GoalMethod& method, const std::vector<const DemoCase*>& demos) {
  std::vector<GoalScores> scores;
  for (const DemoCase* demo : demos)
    scores.push_back(ScoreGoal(method.Run(*demo).goal, demo->info.goal, demo->info.blocking_object));
  return MeanScores(scores);
}

const std::vector<double>& OursBetaGrid() {
  static const std::vector<double> grid = {10.0, 1.0, 3.0, 30.0, 100.0};
  return grid;
}

const std::vector<double>& OursTaskLogOddsGrid() {
  static const std::vector<double> grid = {0.0, -2.0, -1.0, -0.5, 0.5, 1.0, 2.0};
  return grid;
}

const std::vector<double>& NoMotionThresholdGrid() {
  static const std::vector<double> grid = {-1.0, -kInfinite, -8.0, -4.0, -2.0, -0.5, -0.25, -0.1, 0.0};
  return grid;
}

std::string DgmStateKey(const DemoCase& demo, int segment_index, const std::string& atom) {
  const size_t i = static_cast<size_t>(segment_index);
  const std::string start = demo.start_region[i].empty() ? "none" : demo.start_region[i];
  const std::string end = demo.end_region[i].empty() ? "none" : demo.end_region[i];
  return ParseAtom(atom).name + "|" + start + "|" + end + "|" +
         (demo.blocking[i].blocked.empty() ? "free" : "blocking");
}

namespace {

/// The point of `grid` whose method (`make(point)`) scores best on
/// `training` by BetterForSelection, the first point winning ties (the
/// defaults come first), with its scores.
template <class Point, class Make>
std::pair<Point, GoalScores> BestOnTraining(const std::vector<Point>& grid,
                                            const std::vector<const DemoCase*>& training, const Make& make) {
  std::pair<Point, GoalScores> best{grid.front(), GoalScores()};
  bool first = true;
  for (const Point& point : grid) {
    const GoalScores s = ScoreMethod(make(point), training);
    if (first || BetterForSelection(s, best.second)) {
      best = {point, s};
      first = false;
    }
  }
  return best;
}

// ------------------------------------------------------------- final-state

class FinalStateMethod : public GoalMethod {
 public:
  std::string name() const override { return "final-state"; }
  MethodOutput Run(const DemoCase& demo) const override { return {demo.final_state, {}}; }
};

// --------------------------------------------------------- task-predicates

SegmentDecision PlainDecision(const DemoCase& demo, int index, std::vector<std::string> intended,
                              const std::string& reason) {
  const size_t i = static_cast<size_t>(index);
  SegmentDecision d;
  d.segment_index = index;
  d.task_predicates = demo.evidence.task_predicates[i];
  d.blocked = demo.blocking[i].blocked;
  d.unblocks = demo.blocking[i].unblocks;
  d.intended = SortedUnique(std::move(intended));
  d.decision = d.intended.empty() ? "none" : "task";
  d.margin = kInfinite;
  d.reason = reason;
  return d;
}

MethodOutput Pooled(const DemoCase& demo, std::vector<SegmentDecision> decisions) {
  MethodOutput out;
  out.goal = PoolDecisions(demo.evidence, decisions);
  out.decisions = std::move(decisions);
  return out;
}

class TaskPredicatesMethod : public GoalMethod {
 public:
  std::string name() const override { return "task-predicates"; }
  MethodOutput Run(const DemoCase& demo) const override {
    std::vector<SegmentDecision> decisions;
    for (int i = 0; i < static_cast<int>(demo.segments.size()); ++i)
      decisions.push_back(PlainDecision(demo, i, demo.evidence.task_predicates[static_cast<size_t>(i)],
                                        "Every task predicate a segment achieves is taken as intended."));
    return Pooled(demo, std::move(decisions));
  }
};

// --------------------------------------------------------------------- dgm

class DgmMethod : public GoalMethod {
 public:
  std::string name() const override { return "dgm"; }
  bool Trains() const override { return true; }
  bool RunsUntrained() const override { return false; }

  void Train(const std::vector<const DemoCase*>& training, uint64_t) override {
    counts_.clear();
    demos_ = 0;
    for (const DemoCase* demo : training) {
      if (!demo->info.has_goal) continue;
      ++demos_;
      for (int i = 0; i < static_cast<int>(demo->segments.size()); ++i) {
        for (const std::string& atom : demo->evidence.task_predicates[static_cast<size_t>(i)]) {
          auto& c = counts_[DgmStateKey(*demo, i, atom)];
          c.first += SetContains(demo->info.goal, atom) ? 1 : 0;
          c.second += 1;
        }
      }
    }
  }

  std::string ParametersJson() const override {
    json counts = json::object();
    for (const auto& [key, c] : counts_) counts[key] = {{"in_goal", c.first}, {"achieved", c.second}};
    return json{{"prior", "Laplace (add one to each outcome)"},
                {"include_above", 0.5},
                {"training_demos", demos_},
                {"counts", counts}}
        .dump();
  }

  void LoadParametersJson(const std::string& text) override {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.contains("counts") || !j["counts"].is_object())
      throw std::invalid_argument("dgm: stored parameters have no \"counts\" table");
    counts_.clear();
    for (const auto& [key, c] : j["counts"].items())
      counts_[key] = {c.at("in_goal").get<int>(), c.at("achieved").get<int>()};
    demos_ = j.value("training_demos", 0);
  }

  /// The Laplace-smoothed P(atom ∈ goal | state).
  double Probability(const std::string& key) const {
    const auto it = counts_.find(key);
    const int in_goal = it == counts_.end() ? 0 : it->second.first;
    const int achieved = it == counts_.end() ? 0 : it->second.second;
    return (in_goal + 1.0) / (achieved + 2.0);
  }

  MethodOutput Run(const DemoCase& demo) const override {
    std::vector<SegmentDecision> decisions;
    for (int i = 0; i < static_cast<int>(demo.segments.size()); ++i) {
      std::vector<std::string> intended;
      std::string reason;
      for (const std::string& atom : demo.evidence.task_predicates[static_cast<size_t>(i)]) {
        const std::string key = DgmStateKey(demo, i, atom);
        const double p = Probability(key);
        if (p > 0.5) intended.push_back(atom);
        reason += (reason.empty() ? "" : " ") + std::string("P(") + atom + " in goal | " + key + ") = " + MarginText(p) + ".";
      }
      decisions.push_back(PlainDecision(demo, i, intended, reason));
    }
    return Pooled(demo, std::move(decisions));
  }

 private:
  std::map<std::string, std::pair<int, int>> counts_;  ///< state → (in goal, achieved)
  int demos_ = 0;
};

// ---------------------------------------------------------- ours-no-motion

/// The methods of inverse planning (ours, ours-no-motion): they read the
/// planner costs of PlanCosts and choose their parameters on a grid.
class PlannedMethod : public GoalMethod {
 public:
  explicit PlannedMethod(const ReasoningParams& params) : params_(params) {}
  bool NeedsPlanning() const override { return true; }
  bool Trains() const override { return true; }

 protected:
  void RequirePlanned(const DemoCase& demo) const {
    if (!demo.planned)
      throw std::logic_error(name() + ": demo " + demo.info.id + " has no planner costs (PlanCosts)");
  }

  ReasoningParams params_;
};

class OursNoMotionMethod : public PlannedMethod {
 public:
  using PlannedMethod::PlannedMethod;
  std::string name() const override { return "ours-no-motion"; }

  void Train(const std::vector<const DemoCase*>& training, uint64_t) override {
    threshold_ = NoMotionThresholdGrid().front();
    trained_on_ = static_cast<int>(training.size());
    if (training.empty()) return;
    const auto best = BestOnTraining(NoMotionThresholdGrid(), training, [&](double threshold) {
      OursNoMotionMethod candidate(params_);
      candidate.threshold_ = threshold;
      return candidate;
    });
    threshold_ = best.first;
    training_success_ = best.second.success;
  }

  std::string ParametersJson() const override {
    json grid = json::array();
    for (double t : NoMotionThresholdGrid()) grid.push_back(std::isfinite(t) ? json(t) : json("-inf"));
    return json{{"beta", params_.beta},
                {"threshold", std::isfinite(threshold_) ? json(threshold_) : json("-inf")},
                {"grid", {{"threshold", grid}}},
                {"training_demos", trained_on_},
                {"training_success", training_success_}}
        .dump();
  }

  void LoadParametersJson(const std::string& text) override {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.contains("threshold"))
      throw std::invalid_argument("ours-no-motion: stored parameters have no threshold");
    threshold_ = j["threshold"].is_string() ? -kInfinite : j["threshold"].get<double>();
  }

  MethodOutput Run(const DemoCase& demo) const override {
    RequirePlanned(demo);
    const Domain& domain = *demo.domain;
    std::vector<SegmentDecision> decisions;
    for (int i = 0; i < static_cast<int>(demo.segments.size()); ++i) {
      const size_t s = static_cast<size_t>(i);
      SegmentDecision d = PlainDecision(demo, i, {}, "");
      d.observed_cost = demo.ours_decisions[s].observed_cost;
      std::vector<std::string> intended;
      std::string reason;
      for (const std::string& atom : d.task_predicates) {
        if (!IsRegionAtom(domain, atom)) {
          intended.push_back(atom);
          Hypothesis h;
          h.atom = atom;
          h.planner_status = "not planned (no spatial goal)";
          d.hypotheses.push_back(h);
          continue;
        }
        for (const Hypothesis& planned : demo.task_hypotheses[s]) {
          if (planned.atom != atom) continue;
          Hypothesis h = planned;
          h.log_prior = 0.0;
          h.log_likelihood = LogLikelihood(params_.beta, h.cost_from_start, d.observed_cost, h.cost_from_end);
          // Without evidence (planning failed) the achieved predicate stands.
          const bool failed = h.failed_queries > 0;
          const bool keep = failed || !std::isfinite(h.cost_from_start) || h.log_likelihood >= threshold_;
          if (keep) intended.push_back(atom);
          d.unreliable = d.unreliable || failed;
          reason += (reason.empty() ? "" : " ") +
                    (failed ? "Unreliable: the planner did not solve a query of " + atom + " (" + h.planner_status +
                                  "), so it stands."
                            : std::string("log P(ξ|") + atom + ") = " + MarginText(h.log_likelihood) +
                                  (keep ? " ≥ " : " < ") + "threshold " + MarginText(threshold_) + ".");
          d.hypotheses.push_back(std::move(h));
        }
      }
      d.intended = SortedUnique(intended);
      d.decision = d.intended.empty() ? "none" : "task";
      d.reason = reason.empty() ? "No region task predicate to weigh." : reason;
      d.margin = d.unreliable ? std::numeric_limits<double>::quiet_NaN() : 0.0;
      decisions.push_back(std::move(d));
    }
    return Pooled(demo, std::move(decisions));
  }

 private:
  double threshold_ = NoMotionThresholdGrid().front();
  int trained_on_ = 0;
  double training_success_ = 0.0;
};

// -------------------------------------------------------------------- ours

class OursMethod : public PlannedMethod {
 public:
  using PlannedMethod::PlannedMethod;
  std::string name() const override { return "ours"; }
  bool TrainsBeforeReasoning() const override { return false; }
  bool DecidesSegmentsIncrementally() const override { return true; }

  SegmentDecision DecideSegmentAt(const DemoEvidence& evidence, int index, uint64_t run_seed,
                                  const std::string& demo_id, int* planner_queries) const override {
    const MotionGeometry geometry = MotionGeometry::Default(params_.swept_hull_max_poses);
    SegmentDecision d = DecideSegment(evidence, index, params_, run_seed, demo_id, geometry, PlanOptimalPath);
    if (planner_queries) *planner_queries = CountQueries(d);
    return d;
  }

  std::vector<std::string> PoolGoal(const DemoEvidence& evidence,
                                    const std::vector<SegmentDecision>& decisions) const override {
    return PoolDecisions(evidence, decisions);
  }

  void Train(const std::vector<const DemoCase*>& training, uint64_t) override {
    trained_on_ = static_cast<int>(training.size());
    if (training.empty()) return;
    std::vector<std::pair<double, double>> grid;  // (β, task log-odds), β outermost
    for (double beta : OursBetaGrid())
      for (double log_odds : OursTaskLogOddsGrid()) grid.emplace_back(beta, log_odds);
    const auto best = BestOnTraining(grid, training, [&](const std::pair<double, double>& point) {
      OursMethod candidate(params_);
      candidate.params_.beta = point.first;
      candidate.params_.task_log_odds = point.second;
      return candidate;
    });
    params_.beta = best.first.first;
    params_.task_log_odds = best.first.second;
    training_success_ = best.second.success;
  }

  std::string ParametersJson() const override {
    return json{{"beta", params_.beta},
                {"task_log_odds", params_.task_log_odds},
                {"grid", {{"beta", OursBetaGrid()}, {"task_log_odds", OursTaskLogOddsGrid()}}},
                {"training_demos", trained_on_},
                {"training_success", training_success_}}
        .dump();
  }

  void LoadParametersJson(const std::string& text) override {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.contains("beta") || !j.contains("task_log_odds"))
      throw std::invalid_argument("ours: stored parameters have no beta and task_log_odds");
    params_.beta = j["beta"].get<double>();
    params_.task_log_odds = j["task_log_odds"].get<double>();
  }

  MethodOutput Run(const DemoCase& demo) const override {
    RequirePlanned(demo);
    std::vector<SegmentDecision> decisions;
    for (const SegmentDecision& planned : demo.ours_decisions) decisions.push_back(RedecideSegment(planned, params_));
    return Pooled(demo, std::move(decisions));
  }

  bool DecidesOnPrefixes() const override { return true; }

  /// Each decision at the chosen β and prior (RedecideSegment), then on the
  /// prefix (DecideAtFraction: a decision without a recognition stands),
  /// pooled as Run pools (over the demo's evidence).
  MethodOutput RunAtFraction(const DemoCase& demo, double fraction) const override {
    RequirePlanned(demo);
    std::vector<SegmentDecision> decisions;
    for (const SegmentDecision& planned : demo.ours_decisions)
      decisions.push_back(DecideAtFraction(RedecideSegment(planned, params_), fraction));
    return Pooled(demo, std::move(decisions));
  }

 private:
  int trained_on_ = 0;
  double training_success_ = 0.0;
};

}  // namespace

SegmentDecision GoalMethod::DecideSegmentAt(const DemoEvidence&, int, uint64_t, const std::string&, int*) const {
  throw std::logic_error(name() + " does not decide segments one by one");
}

std::vector<std::string> GoalMethod::PoolGoal(const DemoEvidence&, const std::vector<SegmentDecision>&) const {
  throw std::logic_error(name() + " does not pool segment decisions");
}

MethodOutput GoalMethod::RunAtFraction(const DemoCase&, double) const {
  throw std::logic_error(name() + " does not decide on prefixes of a demo");
}

std::unique_ptr<GoalMethod> MakeMethod(const std::string& name, const ReasoningParams& params) {
  if (name == "final-state") return std::make_unique<FinalStateMethod>();
  if (name == "task-predicates") return std::make_unique<TaskPredicatesMethod>();
  if (name == "dgm") return std::make_unique<DgmMethod>();
  if (name == "ours-no-motion") return std::make_unique<OursNoMotionMethod>(params);
  if (name == "ours") return std::make_unique<OursMethod>(params);
  if (name == "rnn") throw std::invalid_argument("MakeMethod: rnn is made by MakeRnnMethod (reasoning/rnn_baseline.h)");
  throw std::invalid_argument("unknown method \"" + name + "\"");
}

}  // namespace motive
