#include "reasoning/evaluation.h"

#include "reasoning/atoms.h"
#include "reasoning/parallel.h"

#include <algorithm>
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

  struct Job {
    int split = 0;
    size_t method = 0;
    GoalScores scores;
    std::string parameters;
    std::vector<std::pair<std::string, GoalScores>> per_demo;  ///< task, scores
  };
  std::vector<Job> jobs;
  for (size_t m = 0; m < options.methods.size(); ++m)
    for (int s = 0; s < options.splits; ++s) jobs.push_back({s, m, {}, {}, {}});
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
    evaluation.mean = MeanScores(evaluation.per_split);
    evaluation.std = StdScores(evaluation.per_split);
    result.methods.push_back(std::move(evaluation));
  }
  return result;
}

}  // namespace motive
