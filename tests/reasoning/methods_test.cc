// The methods behind one interface on a tiny hand-made dataset (the paper's
// Figure 1 both ways, with exact costs and exact box geometry): each gives
// the goal its definition implies.
#include "reasoning/methods.h"

#include "reasoning/atoms.h"
#include "reasoning/evaluation.h"
#include "reasoning/reason_demo.h"
#include "tests/reasoning/figure_one_cases.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

#include <mutex>
#include <set>

namespace motive {
namespace {

using Atoms = std::vector<std::string>;
using test::FigureOneCase;
using test::kMotionGoal;
using test::kTaskGoal;
using test::Kitchen;
using test::Pointers;

TEST(MethodsTest, NamesInThePapersOrder) {
  EXPECT_EQ(MethodNames(), (std::vector<std::string>{"final-state", "task-predicates", "rnn", "dgm",
                                                     "ours-no-motion", "ours"}));
  EXPECT_TRUE(IsMethodName("dgm"));
  EXPECT_FALSE(IsMethodName("oracle"));
  EXPECT_THROW(MakeMethod("oracle", ReasoningParams()), std::invalid_argument);
}

TEST(MethodsTest, PreparedCaseHasRegionsAndBlocking) {
  const auto demo = FigureOneCase(true, 1, "a");
  ASSERT_EQ(demo->segments.size(), 2u);
  EXPECT_EQ(demo->start_region[0], "");         // (0.40, 0.52): between workspace and storage
  EXPECT_EQ(demo->end_region[0], "storage");    // (0.40, 0.60)
  EXPECT_EQ(demo->end_region[1], "stove_left");
  EXPECT_EQ(demo->blocking[0].blocked, std::vector<int>{1});
  EXPECT_EQ(demo->blocking[0].unblocks, std::vector<int>{1});
  EXPECT_TRUE(demo->blocking[1].blocked.empty());
  EXPECT_EQ(DgmStateKey(*demo, 0, "in_storage(cracker_box)"), "in_storage|none|storage|blocking");
  EXPECT_EQ(DgmStateKey(*demo, 1, "on_stove(bowl)"), "on_stove|none|stove_left|free");
}

TEST(MethodsTest, FinalStateIsEveryAtomOfTheLastFrame) {
  const auto demo = FigureOneCase(true, 1, "a");
  const auto method = MakeMethod("final-state", ReasoningParams());
  const MethodOutput out = method->Run(*demo);
  EXPECT_EQ(out.goal, kTaskGoal);  // the box rests in storage at the end, whyever it went there
  EXPECT_TRUE(out.decisions.empty());
  EXPECT_FALSE(method->Trains());
}

TEST(MethodsTest, TaskPredicatesKeepsEveryAchievedPredicate) {
  const auto method = MakeMethod("task-predicates", ReasoningParams());
  for (bool clearing : {true, false}) {
    const auto demo = FigureOneCase(clearing, 2, "a");
    const MethodOutput out = method->Run(*demo);
    EXPECT_EQ(out.goal, kTaskGoal);
    ASSERT_EQ(out.decisions.size(), 2u);
    EXPECT_EQ(out.decisions[0].intended, Atoms{"in_storage(cracker_box)"});
    EXPECT_EQ(out.decisions[0].unblocks, std::vector<int>{1});
  }
}

TEST(MethodsTest, TaskPredicatesPoolsAwayPreconditions) {
  const test::CookingScene scene = test::Cooking(90);
  DemoInfo info;
  info.id = "cook";
  auto demo = PrepareCase(Kitchen(), info, scene.tracks, scene.segments, ReasoningParams(), test::AxisAlignedGeometry());
  const MethodOutput out = MakeMethod("task-predicates", ReasoningParams())->Run(*demo);
  // on_stove(bowl) is a precondition of cooked(tomato_soup_can), and is undone anyway.
  EXPECT_EQ(out.goal, (Atoms{"cooked(tomato_soup_can)", "in(tomato_soup_can,bowl)", "in_workspace(bowl)"}));
}

TEST(MethodsTest, OursIsReasonDemoWhenNotTuned) {
  for (bool clearing : {true, false}) {
    const auto demo = FigureOneCase(clearing, 3, "000001");
    const DemoReasoning reference = ReasonDemo(Kitchen(), demo->info, demo->tracks, demo->segments, ReasoningParams(), 1,
                                               test::ExactCostOracle{}, test::AxisAlignedGeometry());
    const MethodOutput out = MakeMethod("ours", ReasoningParams())->Run(*demo);
    EXPECT_EQ(out.goal, reference.goal);
    EXPECT_EQ(out.goal, clearing ? kMotionGoal : kTaskGoal);
    ASSERT_EQ(out.decisions.size(), reference.decisions.size());
    for (size_t i = 0; i < out.decisions.size(); ++i) {
      EXPECT_EQ(out.decisions[i].decision, reference.decisions[i].decision);
      EXPECT_EQ(out.decisions[i].intended, reference.decisions[i].intended);
      EXPECT_DOUBLE_EQ(out.decisions[i].margin, reference.decisions[i].margin);
    }
  }
}

TEST(MethodsTest, RedecidingFromCachedCostsEqualsDecidingAgain) {
  const auto demo = FigureOneCase(true, 4, "000001");
  for (double beta : {0.5, 3.0, 10.0, 40.0}) {
    for (double log_odds : {-1.0, 0.0, 0.3, 2.0}) {
      ReasoningParams params;
      params.beta = beta;
      params.task_log_odds = log_odds;
      const SegmentDecision fresh = DecideSegment(demo->evidence, 0, params, 1, demo->info.id,
                                                  test::AxisAlignedGeometry(), test::ExactCostOracle{});
      const SegmentDecision again = RedecideSegment(demo->ours_decisions[0], params);
      EXPECT_EQ(again.decision, fresh.decision) << beta << " " << log_odds;
      EXPECT_EQ(again.intended, fresh.intended);
      EXPECT_NEAR(again.margin, fresh.margin, 1e-12);
      ASSERT_EQ(again.hypotheses.size(), fresh.hypotheses.size());
      for (size_t h = 0; h < again.hypotheses.size(); ++h) {
        EXPECT_NEAR(again.hypotheses[h].log_likelihood, fresh.hypotheses[h].log_likelihood, 1e-12);
        EXPECT_DOUBLE_EQ(again.hypotheses[h].log_prior, fresh.hypotheses[h].log_prior);
      }
    }
  }
}

TEST(MethodsTest, OursChoosesAPriorThatFitsItsTrainingDemos) {
  // Trained only on demos where the box went to storage on purpose, even a
  // cheap detour into storage is best read as intended: the chosen prior or
  // β must turn the clearing demo's decision to "task".
  std::vector<std::unique_ptr<DemoCase>> training;
  for (uint64_t seed : {5u, 6u}) training.push_back(FigureOneCase(true, seed, "t" + std::to_string(seed)));
  for (auto& c : training) c->info.goal = kTaskGoal;
  auto method = MakeMethod("ours", ReasoningParams());
  EXPECT_TRUE(method->Trains());
  method->Train(Pointers(training), 1);
  EXPECT_EQ(method->Run(*FigureOneCase(true, 7, "x")).goal, kTaskGoal);
  EXPECT_NE(method->ParametersJson().find("\"grid\""), std::string::npos);
  // Restored from its JSON, it decides the same.
  auto restored = MakeMethod("ours", ReasoningParams());
  restored->LoadParametersJson(method->ParametersJson());
  EXPECT_EQ(restored->Run(*FigureOneCase(true, 7, "x")).goal, kTaskGoal);
}

TEST(MethodsTest, OursNoMotionThresholdsTheTaskLikelihood) {
  const auto clearing = FigureOneCase(true, 8, "a");
  const auto storing = FigureOneCase(false, 8, "b");
  auto method = MakeMethod("ours-no-motion", ReasoningParams());
  // Every task predicate passes an infinitely low threshold: task-predicates' goal.
  method->LoadParametersJson(R"({"threshold": "-inf"})");
  EXPECT_EQ(method->Run(*clearing).goal, kTaskGoal);
  // The box's storage predicate: log P(ξ|ḡ) = β (C*(s→g) − C(ξ)) ≈ 10 (0.03 − 0.08) when it
  // clears the way, ≈ 10 (0.15 − 0.30) when it is carried deep into storage.
  const MethodOutput out = method->Run(*storing);
  ASSERT_EQ(out.decisions.size(), 2u);
  ASSERT_EQ(out.decisions[0].hypotheses.size(), 1u);
  const double clearing_ll = method->Run(*clearing).decisions[0].hypotheses[0].log_likelihood;
  const double storing_ll = out.decisions[0].hypotheses[0].log_likelihood;
  EXPECT_NEAR(clearing_ll, -0.5, 0.25);
  EXPECT_NEAR(storing_ll, -1.5, 0.4);
  // Without the motion predicate, the shorter (clearing) motion looks more
  // intended than the deliberate one: a threshold between them gets both wrong.
  const double between = 0.5 * (clearing_ll + storing_ll);
  method->LoadParametersJson("{\"threshold\": " + std::to_string(between) + "}");
  EXPECT_TRUE(SetContains(method->Run(*clearing).goal, "in_storage(cracker_box)"));
  EXPECT_FALSE(SetContains(method->Run(*storing).goal, "in_storage(cracker_box)"));
  // Trained on the storing demo alone it picks a threshold that keeps the box.
  method->Train({storing.get()}, 1);
  EXPECT_EQ(method->Run(*storing).goal, kTaskGoal);
}

TEST(MethodsTest, DgmLearnsFromTheStateOfTheAchievingSegment) {
  std::vector<std::unique_ptr<DemoCase>> clearing_demos;
  for (uint64_t seed : {9u, 10u}) clearing_demos.push_back(FigureOneCase(true, seed, "c" + std::to_string(seed)));
  auto dgm = MakeMethod("dgm", ReasoningParams());
  ASSERT_TRUE(dgm->Trains());
  dgm->Train(Pointers(clearing_demos), 1);
  // P(in_storage ∈ goal | none → storage, blocking) = (0 + 1) / (2 + 2); P(on_stove | ...) = 3/4.
  const auto test_demo = FigureOneCase(true, 11, "x");
  const MethodOutput out = dgm->Run(*test_demo);
  EXPECT_EQ(out.goal, kMotionGoal);
  ASSERT_EQ(out.decisions.size(), 2u);
  EXPECT_EQ(out.decisions[0].decision, "none");
  EXPECT_NE(out.decisions[0].reason.find("0.250"), std::string::npos) << out.decisions[0].reason;

  // The same state labelled the other way round.
  for (auto& c : clearing_demos) c->info.goal = kTaskGoal;
  dgm->Train(Pointers(clearing_demos), 1);
  EXPECT_EQ(dgm->Run(*test_demo).goal, kTaskGoal);
  // A state never seen stays at the prior's one half, which is not above it.
  auto untrained = MakeMethod("dgm", ReasoningParams());
  untrained->LoadParametersJson(R"({"counts": {}})");
  EXPECT_TRUE(untrained->Run(*test_demo).goal.empty());
  // Round trip of what it learned.
  auto restored = MakeMethod("dgm", ReasoningParams());
  restored->LoadParametersJson(dgm->ParametersJson());
  EXPECT_EQ(restored->Run(*test_demo).goal, kTaskGoal);
  EXPECT_THROW(restored->LoadParametersJson("{}"), std::invalid_argument);
}

TEST(MethodsTest, PlanningMethodsRefuseUnplannedDemos) {
  const test::FigureOneScene scene = test::FigureOneMotion();
  DemoInfo info;
  info.id = "u";
  auto demo = PrepareCase(Kitchen(), info, scene.tracks, scene.segments, ReasoningParams(), test::AxisAlignedGeometry());
  EXPECT_THROW(MakeMethod("ours", ReasoningParams())->Run(*demo), std::logic_error);
  EXPECT_THROW(MakeMethod("ours-no-motion", ReasoningParams())->Run(*demo), std::logic_error);
}

/// A method that records which tasks it was trained on and tested on.
struct Recorder {
  std::mutex mutex;
  std::vector<std::pair<std::set<std::string>, std::set<std::string>>> calls;  // train tasks, test tasks
};

class RecordingMethod : public GoalMethod {
 public:
  explicit RecordingMethod(Recorder* recorder) : recorder_(recorder) {}
  ~RecordingMethod() override {
    std::lock_guard<std::mutex> lock(recorder_->mutex);
    recorder_->calls.push_back({train_, test_});
  }
  std::string name() const override { return "recording"; }
  bool Trains() const override { return true; }
  void Train(const std::vector<const DemoCase*>& training, uint64_t) override {
    for (const DemoCase* d : training) train_.insert(d->info.task);
  }
  MethodOutput Run(const DemoCase& demo) const override {
    test_.insert(demo.info.task);
    return {demo.info.goal, {}};
  }

 private:
  Recorder* recorder_;
  std::set<std::string> train_;
  mutable std::set<std::string> test_;
};

TEST(MethodsTest, EvaluationSplitsByTaskNeverByDemo) {
  std::vector<std::unique_ptr<DemoCase>> cases;
  for (int task = 0; task < 6; ++task)
    for (int k = 0; k < 3; ++k)
      cases.push_back(FigureOneCase(task % 2 == 0, static_cast<uint64_t>(12 + k),
                                    std::to_string(task) + "-" + std::to_string(k), "task" + std::to_string(task)));
  Recorder recorder;
  EvaluationOptions options;
  options.splits = 5;
  options.methods = {"recording", "ours"};
  options.jobs = 3;
  const EvaluationResult result = Evaluate(Pointers(cases), options, [&](const std::string& name) -> std::unique_ptr<GoalMethod> {
    if (name == "recording") return std::make_unique<RecordingMethod>(&recorder);
    return MakeMethod(name, ReasoningParams());
  });
  ASSERT_EQ(recorder.calls.size(), 5u);
  for (const auto& [train, test] : recorder.calls) {
    EXPECT_EQ(train.size(), 3u);
    EXPECT_EQ(test.size(), 3u);
    for (const auto& t : test) EXPECT_EQ(train.count(t), 0u) << t << " both trained on and tested";
  }
  EXPECT_EQ(result.train_tasks, 3);
  EXPECT_EQ(result.test_tasks, 3);
  ASSERT_EQ(result.methods.size(), 2u);
  EXPECT_DOUBLE_EQ(result.methods[0].mean.success, 1.0);  // it returned the true goals
  EXPECT_EQ(result.methods[0].per_split.size(), 5u);
  // The same seed gives the same numbers, whatever the threads.
  options.jobs = 1;
  options.methods = {"ours"};
  const EvaluationResult again = Evaluate(Pointers(cases), options, [](const std::string& name) {
    return MakeMethod(name, ReasoningParams());
  });
  for (int s = 0; s < 5; ++s)
    EXPECT_DOUBLE_EQ(again.methods[0].per_split[static_cast<size_t>(s)].success,
                     result.methods[1].per_split[static_cast<size_t>(s)].success);
}

}  // namespace
}  // namespace motive
