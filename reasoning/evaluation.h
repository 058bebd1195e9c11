// The paper's evaluation protocol (DESIGN.md, "Evaluation protocol"): random
// splits of the tasks, each method trained or tuned on the training half and
// scored on the test half, scores averaged over the test demos of a split
// and then over the splits.
#pragma once

#include "reasoning/methods.h"
#include "reasoning/metrics.h"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace motive {

/// Makes a fresh instance of a method by name (one per split and method).
using MethodFactory = std::function<std::unique_ptr<GoalMethod>(const std::string& name)>;

struct EvaluationOptions {
  int splits = 10;
  uint64_t seed = 0;
  std::vector<std::string> methods;  ///< in output order
  int jobs = 1;                      ///< (split, method) pairs evaluated in parallel
};

struct MethodEvaluation {
  std::string method;
  GoalScores mean;
  GoalScores std;
  std::vector<GoalScores> per_split;
  std::vector<std::string> parameters_per_split;  ///< ParametersJson after training, per split
  /// Per task: the mean over every test demo of the task, over all splits
  /// that tested it.
  std::map<std::string, GoalScores> per_task;
};

struct EvaluationResult {
  int splits = 0;
  int train_tasks = 0;
  int test_tasks = 0;
  uint64_t seed = 0;
  int demos = 0;
  std::vector<TaskSplit> task_splits;
  std::vector<MethodEvaluation> methods;
};

/// Evaluates each method on `demos` (every one with a task and a ground-truth
/// goal; those that need it already planned). Throws std::invalid_argument
/// for fewer than two tasks or a demo without a task or goal.
EvaluationResult Evaluate(const std::vector<const DemoCase*>& demos, const EvaluationOptions& options,
                          const MethodFactory& make_method);

/// The seed of the training of split `split_index` (the RNN's initial weights).
uint64_t SplitSeed(uint64_t seed, int split_index);

}  // namespace motive
