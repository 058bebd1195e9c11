#include "reasoning/evaluation.h"

#include "reasoning/atoms.h"
#include "reasoning/parallel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motive {

uint64_t SplitSeed(uint64_t seed, int split_index) {
  // splitmix64 of the pair, so that neighbouring splits get unrelated seeds.
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(split_index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

EvaluationResult Evaluate(const std::vector<const DemoCase*>& demos, const EvaluationOptions& options,
                          const MethodFactory& make_method) {
  std::vector<std::string> tasks;
  for (const DemoCase* demo : demos) {
    if (demo->info.task.empty() || !demo->info.has_goal)
      throw std::invalid_argument("Evaluate: demo " + demo->info.id + " has no task or no ground-truth goal");
    tasks.push_back(demo->info.task);
  }
  EvaluationResult result;
  result.task_splits = RandomTaskSplits(tasks, options.splits, options.seed);
  result.splits = options.splits;
  result.train_tasks = static_cast<int>(result.task_splits.front().train_tasks.size());
  result.test_tasks = static_cast<int>(result.task_splits.front().test_tasks.size());
  result.seed = options.seed;
  result.demos = static_cast<int>(demos.size());
  for (const PrefixDemos& prefix : options.prefixes) result.prefix_fractions.push_back(prefix.fraction);

  for (size_t k = 0; k < options.prefixes.size(); ++k) {
    const double f = options.prefixes[k].fraction;
    if (!(f > 0.0 && f <= 1.0) || (k > 0 && !(f > options.prefixes[k - 1].fraction)))
      throw std::invalid_argument("Evaluate: the prefix fractions must increase in (0, 1]");
  }
  // Which methods run on the cut demos: those that do not decide on prefixes themselves.
  std::vector<bool> cut_demos(options.methods.size(), false);
  if (!options.prefixes.empty()) {
    for (size_t m = 0; m < options.methods.size(); ++m) {
      cut_demos[m] = !make_method(options.methods[m])->DecidesOnPrefixes();
      if (!cut_demos[m]) continue;
      for (const PrefixDemos& prefix : options.prefixes)
        if (prefix.demos.size() != demos.size())
          throw std::invalid_argument("Evaluate: " + options.methods[m] + " needs the demos cut at prefix " +
                                      std::to_string(prefix.fraction));
    }
  }
  std::map<const DemoCase*, size_t> index_of;
  for (size_t i = 0; i < demos.size(); ++i) index_of[demos[i]] = i;

  struct Job {
    int split = 0;
    size_t method = 0;
    GoalScores scores;
    std::string parameters;
    std::vector<std::pair<std::string, GoalScores>> per_demo;  ///< task, scores
    std::vector<GoalScores> prefix_scores;                     ///< per prefix
    std::vector<double> recognized_fractions;
    int unrecognized = 0;
  };
  std::vector<Job> jobs;
  for (size_t m = 0; m < options.methods.size(); ++m)
    for (int s = 0; s < options.splits; ++s) jobs.push_back({s, m, {}, {}, {}, {}, {}, 0});
  // The slow jobs (learning) first, so that the others fill in beside them.
  std::stable_sort(jobs.begin(), jobs.end(), [&](const Job& a, const Job& b) {
    return (options.methods[a.method] == "rnn") > (options.methods[b.method] == "rnn");
  });

  ParallelFor(jobs.size(), options.jobs, [&](size_t j) {
    Job& job = jobs[j];
    const TaskSplit& split = result.task_splits[static_cast<size_t>(job.split)];
    std::vector<const DemoCase*> train, test;
    for (const DemoCase* demo : demos)
      (SetContains(split.train_tasks, demo->info.task) ? train : test).push_back(demo);
    std::unique_ptr<GoalMethod> method = make_method(options.methods[job.method]);
    if (method->Trains()) method->Train(train, SplitSeed(options.seed, job.split));
    job.parameters = method->ParametersJson();
    std::vector<GoalScores> scores;
    for (const DemoCase* demo : test) {
      scores.push_back(ScoreGoal(method->Run(*demo).goal, demo->info.goal, demo->info.blocking_object));
      job.per_demo.emplace_back(demo->info.task, scores.back());
    }
    job.scores = MeanScores(scores);
    for (size_t k = 0; k < options.prefixes.size(); ++k) {
      const PrefixDemos& prefix = options.prefixes[k];
      std::vector<GoalScores> prefix_scores;
      for (const DemoCase* demo : test) {
        MethodOutput out = cut_demos[job.method] ? method->Run(*prefix.demos[index_of.at(demo)])
                                                 : method->RunAtFraction(*demo, prefix.fraction);
        prefix_scores.push_back(ScoreGoal(out.goal, demo->info.goal, demo->info.blocking_object));
        // How soon each decision was recognized does not depend on the prefix: counted once.
        if (k > 0 || cut_demos[job.method]) continue;
        for (const SegmentDecision& d : out.decisions) {
          if (!d.recognition) continue;
          if (d.recognition->recognized_fraction)
            job.recognized_fractions.push_back(*d.recognition->recognized_fraction);
          else
            ++job.unrecognized;
        }
      }
      job.prefix_scores.push_back(MeanScores(prefix_scores));
    }
  });

  for (size_t m = 0; m < options.methods.size(); ++m) {
    MethodEvaluation evaluation;
    evaluation.method = options.methods[m];
    evaluation.per_split.resize(static_cast<size_t>(options.splits));
    evaluation.parameters_per_split.resize(static_cast<size_t>(options.splits));
    std::map<std::string, std::vector<GoalScores>> by_task;
    for (const Job& job : jobs) {
      if (job.method != m) continue;
      evaluation.per_split[static_cast<size_t>(job.split)] = job.scores;
      evaluation.parameters_per_split[static_cast<size_t>(job.split)] = job.parameters;
    }
    // Per-task scores in split order, so that they do not depend on threads.
    for (int s = 0; s < options.splits; ++s)
      for (const Job& job : jobs)
        if (job.method == m && job.split == s)
          for (const auto& [task, scores] : job.per_demo) by_task[task].push_back(scores);
    for (const auto& [task, scores] : by_task) evaluation.per_task[task] = MeanScores(scores);
    evaluation.decides_on_prefixes = !options.prefixes.empty() && !cut_demos[m];
    for (size_t k = 0; k < options.prefixes.size(); ++k) {
      PrefixScores prefix;
      prefix.fraction = options.prefixes[k].fraction;
      prefix.per_split.resize(static_cast<size_t>(options.splits));
      for (const Job& job : jobs)
        if (job.method == m) prefix.per_split[static_cast<size_t>(job.split)] = job.prefix_scores[k];
      prefix.mean = MeanScores(prefix.per_split);
      prefix.std = StdScores(prefix.per_split);
      evaluation.prefixes.push_back(std::move(prefix));
    }
    for (const Job& job : jobs) {
      if (job.method != m) continue;
      evaluation.recognized_fractions.insert(evaluation.recognized_fractions.end(), job.recognized_fractions.begin(),
                                             job.recognized_fractions.end());
      evaluation.unrecognized_segments += job.unrecognized;
    }
    std::sort(evaluation.recognized_fractions.begin(), evaluation.recognized_fractions.end());
    evaluation.mean = MeanScores(evaluation.per_split);
    evaluation.std = StdScores(evaluation.per_split);
    result.methods.push_back(std::move(evaluation));
  }
  return result;
}

std::optional<double> MedianOf(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

DemoTracks PrefixTracks(const DemoTracks& tracks, const std::vector<Segment>& segments, double fraction) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  DemoTracks cut = tracks;
  // Each object's segments in the order they start, so that a cut reads what earlier cuts left.
  std::vector<const Segment*> ordered;
  for (const Segment& segment : segments) ordered.push_back(&segment);
  std::stable_sort(ordered.begin(), ordered.end(), [](const Segment* a, const Segment* b) {
    return a->obj_id != b->obj_id ? a->obj_id < b->obj_id : a->start_frame < b->start_frame;
  });
  for (size_t i = 0; i < ordered.size(); ++i) {
    const Segment& segment = *ordered[i];
    ObjectTrack* track = cut.Find(segment.obj_id);
    if (track == nullptr || track->samples.empty()) continue;
    const int c = segment.start_frame + static_cast<int>(std::lround(f * (segment.end_frame - segment.start_frame)));
    if (c >= segment.end_frame) continue;  // the whole motion seen: nothing to hide
    int until = static_cast<int>(track->samples.size());  // exclusive
    for (size_t j = i + 1; j < ordered.size(); ++j) {
      if (ordered[j]->obj_id != segment.obj_id) break;
      if (ordered[j]->start_frame > segment.start_frame) {
        until = std::min(until, ordered[j]->start_frame);
        break;
      }
    }
    if (until <= c + 1) continue;
    PoseSample held;  // missing unless a pose is known at or before c
    for (int k = std::min(c, static_cast<int>(track->samples.size()) - 1); k >= 0; --k) {
      if (track->samples[static_cast<size_t>(k)].known()) {
        held = track->samples[static_cast<size_t>(k)];
        break;
      }
    }
    for (int k = std::max(c + 1, 0); k < until; ++k) track->samples[static_cast<size_t>(k)] = held;
    track->rejected.erase(std::remove_if(track->rejected.begin(), track->rejected.end(),
                                         [&](const RejectedPose& r) { return r.frame > c && r.frame < until; }),
                          track->rejected.end());
  }
  return cut;
}

std::unique_ptr<DemoCase> PrefixCase(const DemoCase& demo, double fraction, const ReasoningParams& params,
                                     bool plan, uint64_t run_seed, const MotionGeometry& geometry,
                                     const CostOracle& oracle) {
  ReasoningParams cut_params = params;
  cut_params.recognition_stride = 0;
  auto cut = PrepareCase(*demo.domain, demo.info, PrefixTracks(demo.tracks, demo.segments, fraction), demo.segments,
                         cut_params, geometry);
  if (plan) PlanCosts(*cut, cut_params, run_seed, geometry, oracle);
  return cut;
}

}  // namespace motive
