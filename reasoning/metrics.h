// The evaluation metrics of FORMATS.md ("Evaluation export") and the random
// splits of the tasks into training and test halves (DESIGN.md, "Evaluation
// protocol"): splits are of tasks, never of demonstrations.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace motive {

/// The scores of one predicted goal against the true one.
struct GoalScores {
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double f1_blk = 0.0;   ///< F1 over the atoms that name the blocking object
  double success = 0.0;  ///< 1 when the predicted goal equals the true goal
};

/// Precision, recall and F1 of `predicted` against `truth` (sorted atom sets);
/// an empty set scores 1.0 against an empty set and 0.0 against any other.
GoalScores ScoreGoal(const std::vector<std::string>& predicted, const std::vector<std::string>& truth,
                     const std::string& blocking_object);

/// F1 of two sorted atom sets (both empty: 1.0).
double F1Score(const std::vector<std::string>& predicted, const std::vector<std::string>& truth);

/// The atoms that name `object` as one of their arguments.
std::vector<std::string> AtomsNaming(const std::vector<std::string>& atoms, const std::string& object);

/// The mean of each score (all zero for no scores).
GoalScores MeanScores(const std::vector<GoalScores>& scores);
/// The sample standard deviation of each score (zero for fewer than two).
GoalScores StdScores(const std::vector<GoalScores>& scores);

/// Whether `a` is better than `b` for choosing parameters: higher success,
/// then higher F1_blk, then higher F1.
bool BetterForSelection(const GoalScores& a, const GoalScores& b);

/// One split of the tasks.
struct TaskSplit {
  std::vector<std::string> train_tasks;  ///< sorted
  std::vector<std::string> test_tasks;   ///< sorted
};

/// `count` random splits of the distinct `tasks`, each a seeded shuffle cut
/// into floor(n/2) training and the rest test tasks. Same seed, same splits;
/// throws std::invalid_argument for fewer than two tasks.
std::vector<TaskSplit> RandomTaskSplits(std::vector<std::string> tasks, int count, uint64_t seed);

}  // namespace motive
