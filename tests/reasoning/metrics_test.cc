// The metrics of FORMATS.md on hand-computed cases, and the task splits.
#include "reasoning/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace motive {
namespace {

using Atoms = std::vector<std::string>;

TEST(MetricsTest, HandComputedPrecisionRecallF1) {
  const Atoms truth = {"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)", "in_storage(cracker_box)",
                       "in_workspace(bowl)"};
  const Atoms predicted = {"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)", "in_workspace(bowl)",
                           "on_stove(bowl)", "in_storage(sugar_box)"};
  const GoalScores s = ScoreGoal(predicted, truth, "cracker_box");
  EXPECT_DOUBLE_EQ(s.precision, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.recall, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.f1, 2 * 0.6 * 0.75 / (0.6 + 0.75));
  EXPECT_DOUBLE_EQ(s.f1_blk, 0.0);  // the one cracker_box atom was missed
  EXPECT_DOUBLE_EQ(s.success, 0.0);
}

TEST(MetricsTest, ExactMatchIsSuccessWhateverTheOrder) {
  const GoalScores s = ScoreGoal({"in_workspace(bowl)", "cooked(tomato_soup_can)"},
                                 {"cooked(tomato_soup_can)", "in_workspace(bowl)"}, "cracker_box");
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.f1, 1.0);
  EXPECT_DOUBLE_EQ(s.f1_blk, 1.0);  // no atom names the blocker on either side: both empty
  EXPECT_DOUBLE_EQ(s.success, 1.0);
}

TEST(MetricsTest, EmptyGoals) {
  const GoalScores both = ScoreGoal({}, {}, "cracker_box");
  EXPECT_DOUBLE_EQ(both.precision, 1.0);
  EXPECT_DOUBLE_EQ(both.recall, 1.0);
  EXPECT_DOUBLE_EQ(both.f1, 1.0);
  EXPECT_DOUBLE_EQ(both.success, 1.0);
  const GoalScores nothing_predicted = ScoreGoal({}, {"in_workspace(bowl)"}, "cracker_box");
  EXPECT_DOUBLE_EQ(nothing_predicted.precision, 0.0);
  EXPECT_DOUBLE_EQ(nothing_predicted.recall, 0.0);
  EXPECT_DOUBLE_EQ(nothing_predicted.f1, 0.0);
  EXPECT_DOUBLE_EQ(nothing_predicted.success, 0.0);
  const GoalScores nothing_true = ScoreGoal({"in_workspace(bowl)"}, {}, "cracker_box");
  EXPECT_DOUBLE_EQ(nothing_true.precision, 0.0);
  EXPECT_DOUBLE_EQ(nothing_true.recall, 0.0);
  EXPECT_DOUBLE_EQ(nothing_true.f1, 0.0);
}

TEST(MetricsTest, BlockingObjectRestriction) {
  // The blocker was only moved out of the way: a method that keeps its
  // storage atom loses F1_blk entirely but little F1.
  const Atoms truth = {"cooked(potted_meat_can)", "in(potted_meat_can,bowl)", "in_workspace(bowl)"};
  const Atoms kept = {"cooked(potted_meat_can)", "in(potted_meat_can,bowl)", "in_storage(mustard_bottle)",
                      "in_workspace(bowl)"};
  const GoalScores s = ScoreGoal(kept, truth, "mustard_bottle");
  EXPECT_DOUBLE_EQ(s.f1_blk, 0.0);
  EXPECT_NEAR(s.f1, 2 * 0.75 * 1.0 / 1.75, 1e-12);
  // Atoms of other objects do not count towards F1_blk, and an argument
  // must name the object exactly (sugar_box is not "box").
  const GoalScores right = ScoreGoal({"in_storage(sugar_box)", "in_workspace(bowl)"},
                                     {"in_storage(sugar_box)", "on_stove(bowl)"}, "sugar_box");
  EXPECT_DOUBLE_EQ(right.f1_blk, 1.0);
  EXPECT_DOUBLE_EQ(right.f1, 0.5);
  EXPECT_EQ(AtomsNaming({"in_storage(sugar_box)", "in(box,bowl)", "in_workspace(bowl)"}, "box"),
            (Atoms{"in(box,bowl)"}));
  // Half of the blocker's atoms recovered.
  const GoalScores half = ScoreGoal({"in_storage(sugar_box)"}, {"in_storage(sugar_box)", "on_stove(sugar_box)"},
                                    "sugar_box");
  EXPECT_NEAR(half.f1_blk, 2 * 1.0 * 0.5 / 1.5, 1e-12);
}

TEST(MetricsTest, MeanAndSampleStandardDeviation) {
  GoalScores a, b;
  a.success = 1.0;
  a.f1 = 0.5;
  b.success = 0.0;
  b.f1 = 0.5;
  const GoalScores mean = MeanScores({a, b});
  const GoalScores std = StdScores({a, b});
  EXPECT_DOUBLE_EQ(mean.success, 0.5);
  EXPECT_DOUBLE_EQ(mean.f1, 0.5);
  EXPECT_NEAR(std.success, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(std.f1, 0.0);
  EXPECT_DOUBLE_EQ(StdScores({a}).success, 0.0);
}

TEST(MetricsTest, SelectionPrefersSuccessThenF1BlkThenF1) {
  GoalScores a, b;
  a.success = 0.5;
  b.success = 0.4;
  b.f1_blk = 1.0;
  EXPECT_TRUE(BetterForSelection(a, b));
  b.success = 0.5;
  EXPECT_FALSE(BetterForSelection(a, b));
  EXPECT_TRUE(BetterForSelection(b, a));
  a.f1_blk = 1.0;
  a.f1 = 0.9;
  b.f1 = 0.8;
  EXPECT_TRUE(BetterForSelection(a, b));
  EXPECT_FALSE(BetterForSelection(a, a));
}

std::vector<std::string> TwentyFourTasks() {
  std::vector<std::string> tasks;
  for (int i = 0; i < 24; ++i) tasks.push_back("task" + std::to_string(100 + i));
  return tasks;
}

TEST(MetricsTest, SplitsCutTheTasksInHalves) {
  const auto splits = RandomTaskSplits(TwentyFourTasks(), 10, 0);
  ASSERT_EQ(splits.size(), 10u);
  std::set<std::vector<std::string>> distinct;
  for (const TaskSplit& s : splits) {
    EXPECT_EQ(s.train_tasks.size(), 12u);
    EXPECT_EQ(s.test_tasks.size(), 12u);
    std::set<std::string> all(s.train_tasks.begin(), s.train_tasks.end());
    for (const auto& t : s.test_tasks) EXPECT_TRUE(all.insert(t).second) << t << " is in both halves";
    EXPECT_EQ(all.size(), 24u);
    distinct.insert(s.train_tasks);
  }
  EXPECT_GT(distinct.size(), 5u);
}

TEST(MetricsTest, SplitsAreSeededAndIgnoreRepeatsAndOrder) {
  std::vector<std::string> tasks = TwentyFourTasks();
  // One entry per demo (4 per task), shuffled: the splits are of the tasks.
  std::vector<std::string> per_demo;
  for (int k = 0; k < 4; ++k)
    for (auto it = tasks.rbegin(); it != tasks.rend(); ++it) per_demo.push_back(*it);
  const auto a = RandomTaskSplits(tasks, 3, 7);
  const auto b = RandomTaskSplits(per_demo, 3, 7);
  const auto c = RandomTaskSplits(tasks, 3, 8);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].train_tasks, b[i].train_tasks);
    EXPECT_EQ(a[i].test_tasks, b[i].test_tasks);
  }
  EXPECT_NE(a[0].train_tasks, c[0].train_tasks);
  EXPECT_THROW(RandomTaskSplits({"only"}, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace motive
