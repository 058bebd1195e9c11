#include "reasoning/metrics.h"

#include "reasoning/atoms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

namespace motive {

namespace {

double Ratio(size_t numerator, size_t denominator, bool other_empty) {
  if (denominator == 0) return other_empty ? 1.0 : 0.0;
  return static_cast<double>(numerator) / static_cast<double>(denominator);
}

}  // namespace

std::vector<std::string> AtomsNaming(const std::vector<std::string>& atoms, const std::string& object) {
  std::vector<std::string> naming;
  if (object.empty()) return naming;
  for (const std::string& atom : atoms)
    if (AtomInvolves(atom, object)) naming.push_back(atom);
  return naming;
}

double F1Score(const std::vector<std::string>& predicted, const std::vector<std::string>& truth) {
  if (predicted.empty() && truth.empty()) return 1.0;
  const size_t hits = SetIntersection(predicted, truth).size();
  const double precision = Ratio(hits, predicted.size(), truth.empty());
  const double recall = Ratio(hits, truth.size(), predicted.empty());
  return precision + recall > 0 ? 2.0 * precision * recall / (precision + recall) : 0.0;
}

GoalScores ScoreGoal(const std::vector<std::string>& predicted, const std::vector<std::string>& truth,
                     const std::string& blocking_object) {
  const std::vector<std::string> p = SortedUnique(predicted);
  const std::vector<std::string> t = SortedUnique(truth);
  GoalScores scores;
  const size_t hits = SetIntersection(p, t).size();
  scores.precision = Ratio(hits, p.size(), t.empty());
  scores.recall = Ratio(hits, t.size(), p.empty());
  scores.f1 = F1Score(p, t);
  scores.f1_blk = F1Score(AtomsNaming(p, blocking_object), AtomsNaming(t, blocking_object));
  scores.success = p == t ? 1.0 : 0.0;
  return scores;
}

namespace {

using ScoreArray = std::array<double, 5>;

ScoreArray ToArray(const GoalScores& s) { return {s.precision, s.recall, s.f1, s.f1_blk, s.success}; }
GoalScores FromArray(const ScoreArray& a) { return {a[0], a[1], a[2], a[3], a[4]}; }

}  // namespace

GoalScores MeanScores(const std::vector<GoalScores>& scores) {
  ScoreArray sum{};
  if (scores.empty()) return FromArray(sum);
  for (const auto& s : scores) {
    const ScoreArray a = ToArray(s);
    for (size_t k = 0; k < a.size(); ++k) sum[k] += a[k];
  }
  for (double& v : sum) v /= static_cast<double>(scores.size());
  return FromArray(sum);
}

GoalScores StdScores(const std::vector<GoalScores>& scores) {
  ScoreArray sum{};
  if (scores.size() < 2) return FromArray(sum);
  const ScoreArray mean = ToArray(MeanScores(scores));
  for (const auto& s : scores) {
    const ScoreArray a = ToArray(s);
    for (size_t k = 0; k < a.size(); ++k) sum[k] += (a[k] - mean[k]) * (a[k] - mean[k]);
  }
  for (double& v : sum) v = std::sqrt(v / static_cast<double>(scores.size() - 1));
  return FromArray(sum);
}

bool BetterForSelection(const GoalScores& a, const GoalScores& b) {
  constexpr double kTie = 1e-12;
  if (std::abs(a.success - b.success) > kTie) return a.success > b.success;
  if (std::abs(a.f1_blk - b.f1_blk) > kTie) return a.f1_blk > b.f1_blk;
  return a.f1 > b.f1 + kTie;
}

std::vector<TaskSplit> RandomTaskSplits(std::vector<std::string> tasks, int count, uint64_t seed) {
  tasks = SortedUnique(std::move(tasks));
  if (tasks.size() < 2)
    throw std::invalid_argument("RandomTaskSplits: need at least two tasks, got " + std::to_string(tasks.size()));
  if (count < 1) throw std::invalid_argument("RandomTaskSplits: need at least one split");
  std::mt19937_64 generator(seed);
  std::vector<TaskSplit> splits;
  const size_t train = tasks.size() / 2;
  for (int k = 0; k < count; ++k) {
    std::vector<std::string> order = tasks;
    // Fisher-Yates with our own index draws: std::shuffle's use of the
    // generator differs between standard libraries.
    for (size_t i = order.size() - 1; i > 0; --i) {
      const size_t j = static_cast<size_t>(generator() % (i + 1));
      std::swap(order[i], order[j]);
    }
    TaskSplit split;
    split.train_tasks.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(train));
    split.test_tasks.assign(order.begin() + static_cast<std::ptrdiff_t>(train), order.end());
    std::sort(split.train_tasks.begin(), split.train_tasks.end());
    std::sort(split.test_tasks.begin(), split.test_tasks.end());
    splits.push_back(std::move(split));
  }
  return splits;
}

}  // namespace motive
