// `motive eval --prefix` in reasoning: demos cut at a fraction of each
// segment (PrefixTracks, PrefixCase), ours deciding on the prefix posterior
// (RunAtFraction), and Evaluate scoring every method per prefix, on the
// paper's Figure 1 both ways with exact costs and exact box geometry.
#include "reasoning/evaluation.h"

#include "reasoning/atoms.h"
#include "reasoning/methods.h"
#include "tests/reasoning/figure_one_cases.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using Atoms = std::vector<std::string>;
using test::FigureOneCase;
using test::kMotionGoal;
using test::kTaskGoal;
using test::Kitchen;
using test::Pointers;

std::unique_ptr<DemoCase> Cut(const DemoCase& demo, double fraction) {
  return PrefixCase(demo, fraction, ReasoningParams(), true, 1, test::AxisAlignedGeometry(), test::ExactCostOracle{});
}

void ExpectSameSample(const PoseSample& a, const PoseSample& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.score, b.score) << what;
  EXPECT_TRUE(a.X_WO.matrix() == b.X_WO.matrix()) << what;
}

TEST(EvalPrefixTest, TheWholePrefixIsTheDemo) {
  const test::FigureOneScene scene = test::FigureOneTask(0.003, 1);
  const DemoTracks cut = PrefixTracks(scene.tracks, scene.segments, 1.0);
  ASSERT_EQ(cut.tracks.size(), scene.tracks.tracks.size());
  EXPECT_EQ(cut.num_frames, scene.tracks.num_frames);
  for (size_t t = 0; t < cut.tracks.size(); ++t)
    for (size_t f = 0; f < cut.tracks[t].samples.size(); ++f)
      ExpectSameSample(cut.tracks[t].samples[f], scene.tracks.tracks[t].samples[f], "frame " + std::to_string(f));
}

TEST(EvalPrefixTest, ACutObjectIsSeenToStopAtTheCutUntilItsNextSegment) {
  // Box: [30, 80] and a second move [120, 150]; cut at 0.3: 30 + 15 = 45 and 120 + 9 = 129.
  const int n = 200;
  ObjectTrack box = test::TrackFromKeyframes(test::kCrackerBox, n,
                                             {{30, test::PoseAt(0.40, 0.40)},
                                              {80, test::PoseAt(0.40, 0.70)},
                                              {120, test::PoseAt(0.40, 0.70)},
                                              {150, test::PoseAt(0.70, 0.70)}});
  test::Drop(box, 44, 45);  // no pose at the cut: the last one before it is held
  box.rejected.push_back({60, test::PoseAt(1.0, 1.0), 0.9, "far"});
  box.rejected.push_back({10, test::PoseAt(1.0, 1.0), 0.9, "far"});
  const ObjectTrack bowl =
      test::CarryTrack(test::kBowl, n, test::PoseAt(0.60, 0.48), test::PoseAt(0.12, 0.48), 160, 190);
  const DemoTracks tracks = test::Tracks(n, {box, bowl});
  const std::vector<Segment> segments = {test::MakeSegment(test::kCrackerBox, 120, 150),
                                         test::MakeSegment(test::kCrackerBox, 30, 80),
                                         test::MakeSegment(test::kBowl, 160, 190)};
  const DemoTracks cut = PrefixTracks(tracks, segments, 0.3);
  const ObjectTrack& b = *cut.Find(test::kCrackerBox);
  for (int f = 0; f <= 43; ++f)
    ExpectSameSample(b.samples[f], box.samples[f], "before the cut, frame " + std::to_string(f));
  EXPECT_FALSE(b.samples[44].known());  // missing up to the cut, as seen
  EXPECT_FALSE(b.samples[45].known());
  for (int f = 46; f < 120; ++f) ExpectSameSample(b.samples[f], box.samples[43], "held, frame " + std::to_string(f));
  // The next segment is seen again from its start, up to its own cut.
  for (int f = 120; f <= 129; ++f) ExpectSameSample(b.samples[f], box.samples[f], "frame " + std::to_string(f));
  for (int f = 130; f < n; ++f) ExpectSameSample(b.samples[f], box.samples[129], "held, frame " + std::to_string(f));
  // What the watcher did not see is gone, rejected observations included.
  ASSERT_EQ(b.rejected.size(), 1u);
  EXPECT_EQ(b.rejected[0].frame, 10);
  const ObjectTrack& w = *cut.Find(test::kBowl);
  for (int f = 0; f <= 169; ++f) ExpectSameSample(w.samples[f], bowl.samples[f], "bowl frame " + std::to_string(f));
  for (int f = 170; f < n; ++f)
    ExpectSameSample(w.samples[f], bowl.samples[169], "bowl held, frame " + std::to_string(f));
  // The box carried deep into storage is, at 0.3 of its move, not there yet.
  EXPECT_LT(b.samples[100].X_WO.translation().y(), 0.55);
}

TEST(EvalPrefixTest, ACutDemoAchievesOnlyWhatWasSeen) {
  const auto demo = FigureOneCase(false, 2, "a", "store");
  const auto cut = Cut(*demo, 0.25);
  EXPECT_TRUE(cut->planned);
  EXPECT_EQ(cut->segments.size(), demo->segments.size());
  // Not yet in storage, not yet on the stove.
  EXPECT_FALSE(SetContains(cut->evidence.task_predicates[0], "in_storage(cracker_box)"));
  EXPECT_FALSE(SetContains(cut->final_state, "on_stove(bowl)"));
  EXPECT_TRUE(SetContains(demo->evidence.task_predicates[0], "in_storage(cracker_box)"));
  const MethodOutput out = MakeMethod("task-predicates", ReasoningParams())->Run(*cut);
  EXPECT_FALSE(SetContains(out.goal, "in_storage(cracker_box)"));
  // The methods that read a cut demo read no recognition: none is made.
  for (const SegmentDecision& d : cut->ours_decisions) EXPECT_FALSE(d.recognition.has_value());
}

TEST(EvalPrefixTest, OursDecidesOnThePrefixPosterior) {
  // The box steps out of the bowl's way to the nearest clear place, which
  // lies in storage: until it crosses the storage edge both explanations
  // fit equally and a slight prior for the task leads; at the end only
  // clearing the way explains the move.
  ReasoningParams params;
  params.task_log_odds = 0.05;
  const auto demo = FigureOneCase(true, 1, "000001", "clear");
  const auto ours = MakeMethod("ours", params);
  ASSERT_TRUE(ours->DecidesOnPrefixes());
  const MethodOutput full = ours->Run(*demo);
  ASSERT_EQ(full.goal, kMotionGoal);
  ASSERT_TRUE(full.decisions[0].recognition.has_value());
  const MethodOutput early = ours->RunAtFraction(*demo, 0.2);
  EXPECT_EQ(early.goal, kTaskGoal) << "at 0.2 of the move the box is still read as put away";
  EXPECT_EQ(early.decisions[0].decision, "task");
  // The bowl's move is an easy case (no recognition): it stands as it is.
  EXPECT_FALSE(early.decisions[1].recognition.has_value());
  EXPECT_EQ(early.decisions[1].intended, full.decisions[1].intended);
  // The whole prefix is the decision.
  const MethodOutput whole = ours->RunAtFraction(*demo, 1.0);
  EXPECT_EQ(whole.goal, full.goal);
  for (size_t i = 0; i < whole.decisions.size(); ++i) {
    EXPECT_EQ(whole.decisions[i].decision, full.decisions[i].decision);
    EXPECT_EQ(whole.decisions[i].intended, full.decisions[i].intended);
  }
  // It decides as soon as it is recognized, and keeps to it.
  const double recognized = *full.decisions[0].recognition->recognized_fraction;
  EXPECT_GT(recognized, 0.2);
  EXPECT_LT(recognized, 1.0);
  EXPECT_EQ(ours->RunAtFraction(*demo, std::min(1.0, recognized + 0.02)).goal, kMotionGoal);
  // Every other method is run on a cut demo.
  EXPECT_FALSE(MakeMethod("dgm", params)->DecidesOnPrefixes());
  EXPECT_THROW(MakeMethod("dgm", params)->RunAtFraction(*demo, 0.5), std::logic_error);
}

/// Four tasks (two of each kind), two demos each.
std::vector<std::unique_ptr<DemoCase>> Demos() {
  std::vector<std::unique_ptr<DemoCase>> cases;
  for (int task = 0; task < 4; ++task)
    for (int k = 0; k < 2; ++k)
      cases.push_back(FigureOneCase(task % 2 == 0, static_cast<uint64_t>(20 + 2 * task + k),
                                    std::to_string(task) + "-" + std::to_string(k), "task" + std::to_string(task)));
  return cases;
}

const std::vector<std::string> kMethods = {"final-state", "task-predicates", "dgm", "ours-no-motion", "ours"};

EvaluationResult EvaluateWithPrefixes(const std::vector<std::unique_ptr<DemoCase>>& demos,
                                      const std::vector<std::vector<std::unique_ptr<DemoCase>>>& cut,
                                      const std::vector<double>& fractions, int jobs) {
  EvaluationOptions options;
  options.splits = 3;
  options.seed = 7;
  options.methods = kMethods;
  options.jobs = jobs;
  for (size_t k = 0; k < fractions.size(); ++k) options.prefixes.push_back({fractions[k], Pointers(cut[k])});
  return Evaluate(Pointers(demos), options,
                  [](const std::string& name) { return MakeMethod(name, ReasoningParams()); });
}

void ExpectSameScores(const GoalScores& a, const GoalScores& b, const std::string& what) {
  EXPECT_DOUBLE_EQ(a.precision, b.precision) << what;
  EXPECT_DOUBLE_EQ(a.recall, b.recall) << what;
  EXPECT_DOUBLE_EQ(a.f1, b.f1) << what;
  EXPECT_DOUBLE_EQ(a.f1_blk, b.f1_blk) << what;
  EXPECT_DOUBLE_EQ(a.success, b.success) << what;
}

TEST(EvalPrefixTest, EveryMethodScoresAtTheWholePrefixAsWithoutPrefixesAndDeterministically) {
  const auto demos = Demos();
  const std::vector<double> fractions = {0.2, 1.0};
  // Both cut by PrefixCase, 1.0 included (the command passes the demos themselves there).
  std::vector<std::vector<std::unique_ptr<DemoCase>>> cut(fractions.size());
  for (size_t k = 0; k < fractions.size(); ++k)
    for (const auto& d : demos) cut[k].push_back(Cut(*d, fractions[k]));
  const EvaluationResult result = EvaluateWithPrefixes(demos, cut, fractions, 3);
  EXPECT_EQ(result.prefix_fractions, fractions);
  ASSERT_EQ(result.methods.size(), kMethods.size());
  for (const MethodEvaluation& m : result.methods) {
    ASSERT_EQ(m.prefixes.size(), 2u) << m.method;
    EXPECT_EQ(m.prefixes[1].fraction, 1.0);
    ASSERT_EQ(m.prefixes[1].per_split.size(), 3u);
    for (size_t s = 0; s < 3; ++s)
      ExpectSameScores(m.prefixes[1].per_split[s], m.per_split[s], m.method + " split " + std::to_string(s));
    ExpectSameScores(m.prefixes[1].mean, m.mean, m.method);
    EXPECT_EQ(m.decides_on_prefixes, m.method == "ours") << m.method;
  }
  // A fifth of the way, the put-away box is not yet in storage for the
  // baselines, and the cleared box is still read as put away by ours.
  const MethodEvaluation& task_predicates = result.methods[1];
  const MethodEvaluation& ours = result.methods[4];
  ASSERT_EQ(ours.method, "ours");
  EXPECT_DOUBLE_EQ(ours.mean.success, 1.0);
  EXPECT_LT(ours.prefixes[0].mean.success, ours.mean.success);
  EXPECT_LT(task_predicates.prefixes[0].mean.recall, task_predicates.mean.recall);
  // Ours' blocker decisions each have a recognition: 4 test demos × 3 splits.
  EXPECT_EQ(ours.recognized_fractions.size() + static_cast<size_t>(ours.unrecognized_segments), 12u);
  EXPECT_TRUE(std::is_sorted(ours.recognized_fractions.begin(), ours.recognized_fractions.end()));
  EXPECT_TRUE(task_predicates.recognized_fractions.empty());

  // The same seed, one thread: the same numbers.
  const EvaluationResult again = EvaluateWithPrefixes(demos, cut, fractions, 1);
  for (size_t i = 0; i < kMethods.size(); ++i) {
    for (size_t k = 0; k < fractions.size(); ++k)
      for (size_t s = 0; s < 3; ++s)
        ExpectSameScores(again.methods[i].prefixes[k].per_split[s], result.methods[i].prefixes[k].per_split[s],
                         kMethods[i]);
    EXPECT_EQ(again.methods[i].recognized_fractions, result.methods[i].recognized_fractions);
  }
}

TEST(EvalPrefixTest, EvaluateRefusesBadPrefixes) {
  const auto demos = Demos();
  const auto make = [](const std::string& name) { return MakeMethod(name, ReasoningParams()); };
  EvaluationOptions options;
  options.splits = 1;
  options.methods = {"ours"};
  // Ours needs no cut demos.
  options.prefixes = {{0.5, {}}, {1.0, {}}};
  EXPECT_EQ(Evaluate(Pointers(demos), options, make).methods[0].prefixes.size(), 2u);
  options.prefixes = {{0.5, {}}, {0.5, {}}};
  EXPECT_THROW(Evaluate(Pointers(demos), options, make), std::invalid_argument);
  options.prefixes = {{0.0, {}}};
  EXPECT_THROW(Evaluate(Pointers(demos), options, make), std::invalid_argument);
  options.prefixes = {{1.5, {}}};
  EXPECT_THROW(Evaluate(Pointers(demos), options, make), std::invalid_argument);
  // A method that runs on cut demos without them.
  options.methods = {"dgm"};
  options.prefixes = {{0.5, {}}};
  try {
    Evaluate(Pointers(demos), options, make);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dgm needs the demos cut at prefix"), std::string::npos) << e.what();
  }
}

TEST(EvalPrefixTest, MedianOfSortedValues) {
  EXPECT_FALSE(MedianOf({}).has_value());
  EXPECT_DOUBLE_EQ(*MedianOf({0.3}), 0.3);
  EXPECT_DOUBLE_EQ(*MedianOf({0.1, 0.3}), 0.2);
  EXPECT_DOUBLE_EQ(*MedianOf({0.1, 0.2, 0.9}), 0.2);
}

}  // namespace
}  // namespace motive
