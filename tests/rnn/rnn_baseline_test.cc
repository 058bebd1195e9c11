// The rnn baseline: its features, determinism for a seed, and that it fits
// a trivially learnable toy set (where the box ends up decides the goal).
#include "reasoning/rnn_baseline.h"

#include "reasoning/atoms.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using Atoms = std::vector<std::string>;

const Domain& Kitchen() {
  static const Domain domain = test::KitchenDomain();
  return domain;
}

/// The box carried from the middle of the table into storage or into the workspace.
DemoTracks ToyDemo(bool to_storage, uint64_t seed) {
  const double y_end = to_storage ? 0.68 : 0.15;
  ObjectTrack box = test::CarryTrack(test::kCrackerBox, 120, test::PoseAt(0.5, 0.45), test::PoseAt(0.55, y_end), 20, 80);
  ObjectTrack bowl = test::TrackFromKeyframes(test::kBowl, 120, {{0, test::PoseAt(0.2, 0.2)}});
  test::AddNoise(box, 0.004, 0.01, seed);
  test::AddNoise(bowl, 0.004, 0.01, seed + 100);
  test::Drop(bowl, 30, 45);
  return test::Tracks(120, {box, bowl});
}

Atoms ToyGoal(bool to_storage) {
  return {to_storage ? "in_storage(cracker_box)" : "in_workspace(cracker_box)"};
}

struct ToySet {
  std::vector<DemoTracks> tracks;
  std::vector<Atoms> goals;
  std::vector<const DemoTracks*> Pointers() const {
    std::vector<const DemoTracks*> p;
    for (const auto& t : tracks) p.push_back(&t);
    return p;
  }
};

ToySet Toy(int per_class, uint64_t seed) {
  ToySet set;
  for (int k = 0; k < per_class; ++k)
    for (bool storage : {true, false}) {
      set.tracks.push_back(ToyDemo(storage, seed + static_cast<uint64_t>(2 * k + (storage ? 1 : 0))));
      set.goals.push_back(ToyGoal(storage));
    }
  return set;
}

RnnParams Small() {
  RnnParams p;
  p.hidden_size = 32;
  p.epochs = 300;
  p.frames_per_second = 5.0;
  return p;
}

TEST(RnnBaselineTest, FeaturesAreSubsampledPosesWithObservedFlags) {
  const DemoTracks tracks = ToyDemo(true, 1);
  const auto rows = RnnFeatures(Kitchen(), tracks, 5.0);
  ASSERT_EQ(rows.size(), 20u);  // 120 frames at 30 fps, every 6th
  ASSERT_EQ(rows[0].size(), Kitchen().objects.size() * kRnnFeaturesPerObject);
  // Objects in obj_id order: cracker box (2), sugar box (3), soup can (4), bowl (13).
  EXPECT_EQ(rows[0][9], 1.0f);              // box observed
  EXPECT_EQ(rows[0][10 + 9], 0.0f);         // sugar box has no track
  EXPECT_EQ(rows[6][30 + 9], 0.0f);         // bowl dropped out at frame 36
  EXPECT_EQ(rows[4][30 + 9], 1.0f);         // and seen at frame 24
  EXPECT_NEAR(rows[0][30 + 0], 0.2 - 0.6, 0.02);  // relative to the table centre
  EXPECT_NEAR(rows[0][3], 1.0, 0.05);       // upright: first rotation column ≈ x
}

TEST(RnnBaselineTest, FitsAToySetAndGeneralises) {
  const ToySet train = Toy(4, 10);
  RnnGoalModel model(Kitchen(), Small());
  EXPECT_FALSE(model.trained());
  const double loss = model.Train(train.Pointers(), train.goals, 3);
  EXPECT_LT(loss, 0.1);
  for (size_t i = 0; i < train.tracks.size(); ++i) EXPECT_EQ(model.PredictGoal(train.tracks[i]), train.goals[i]);
  const ToySet test = Toy(2, 500);
  for (size_t i = 0; i < test.tracks.size(); ++i) EXPECT_EQ(model.PredictGoal(test.tracks[i]), test.goals[i]);
  EXPECT_EQ(model.vocabulary(), AtomVocabulary(Kitchen()));
}

TEST(RnnBaselineTest, SameSeedSameModel) {
  const ToySet train = Toy(2, 20);
  RnnParams params = Small();
  params.epochs = 30;
  RnnGoalModel a(Kitchen(), params), b(Kitchen(), params), c(Kitchen(), params);
  const double loss_a = a.Train(train.Pointers(), train.goals, 7);
  const double loss_b = b.Train(train.Pointers(), train.goals, 7);
  const double loss_c = c.Train(train.Pointers(), train.goals, 8);
  EXPECT_EQ(loss_a, loss_b);
  EXPECT_NE(loss_a, loss_c);
  const auto pa = a.Probabilities(train.tracks[0]);
  EXPECT_EQ(pa, b.Probabilities(train.tracks[0]));
  EXPECT_NE(pa, c.Probabilities(train.tracks[0]));
  // Its JSON restores the same network.
  RnnGoalModel restored(Kitchen(), params);
  restored.FromJson(a.ToJson());
  EXPECT_EQ(restored.Probabilities(train.tracks[0]), pa);
}

TEST(RnnBaselineTest, RefusesNothingToTrainOnAndForeignModels) {
  RnnGoalModel model(Kitchen(), Small());
  EXPECT_THROW(model.Train({}, {}, 1), std::invalid_argument);
  Domain other = Kitchen();
  other.objects.pop_back();
  RnnGoalModel smaller(other, Small());
  EXPECT_THROW(smaller.FromJson(model.ToJson()), std::invalid_argument);
}

TEST(RnnBaselineTest, MethodTrainsOnTheTrainingDemos) {
  const ToySet train = Toy(3, 40);
  std::vector<std::unique_ptr<DemoCase>> cases;
  for (size_t i = 0; i < train.tracks.size(); ++i) {
    DemoInfo info;
    info.id = std::to_string(i);
    info.goal = train.goals[i];
    info.has_goal = true;
    cases.push_back(PrepareCase(Kitchen(), info, train.tracks[i], {}, ReasoningParams(), test::AxisAlignedGeometry()));
  }
  std::vector<const DemoCase*> pointers;
  for (const auto& c : cases) pointers.push_back(c.get());
  const RnnParams params;  // the defaults motive uses
  auto method = MakeRnnMethod(params);
  EXPECT_EQ(method->name(), "rnn");
  method->Train(pointers, 1);
  for (const auto& c : cases) EXPECT_EQ(method->Run(*c).goal, c->info.goal);
  // Restored from the run record's JSON.
  auto restored = MakeRnnMethod(params);
  restored->LoadParametersJson(method->ParametersJson());
  EXPECT_EQ(restored->Run(*cases[0]).goal, cases[0]->info.goal);
}

}  // namespace
}  // namespace motive
