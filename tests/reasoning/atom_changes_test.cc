// The atoms of a demo as changes (reasoning/atom_changes.h): on hand-built
// timelines and tracks, the changes are in frame order, start with what holds
// at frame 0, replay to the timeline at every frame, and come from the same
// timeline the decisions read (PrepareDemo) and the overlays draw.
#include "reasoning/atom_changes.h"

#include "reasoning/atoms.h"
#include "reasoning/inverse_planning.h"
#include "reasoning/overlay_evidence.h"
#include "tests/reasoning/scene_builders.h"

#include <gtest/gtest.h>

namespace motive {
namespace {

using test::PoseAt;

/// Every frame of `timeline` equals the replay of its changes up to it.
void ExpectReplayEqualsTimeline(const PredicateTimeline& timeline) {
  const std::vector<AtomChange> changes = AtomChanges(timeline);
  for (int frame = 0; frame < timeline.num_frames(); ++frame)
    ASSERT_EQ(AtomsAfterChanges(changes, frame), timeline.At(frame)) << "frame " << frame;
}

TEST(AtomChangesTest, ChangesOfAHandBuiltTimelineInFrameAndAtomOrder) {
  PredicateTimeline timeline;
  timeline.atoms = {{"a(x)", "c(x)"}, {"b(x)", "c(x)"}, {"b(x)", "c(x)"}, {}, {"a(x)"}};
  const std::vector<AtomChange> expected = {
      {0, "a(x)", true},  {0, "c(x)", true},  // what holds at frame 0
      {1, "a(x)", false}, {1, "b(x)", true},  // one frame, atom order
      {3, "b(x)", false}, {3, "c(x)", false},  // frame 2 changes nothing
      {4, "a(x)", true}};
  EXPECT_EQ(AtomChanges(timeline), expected);
  ExpectReplayEqualsTimeline(timeline);
  EXPECT_TRUE(AtomsAfterChanges(expected, -1).empty());
  EXPECT_EQ(AtomsAfterChanges(expected, 99), std::vector<std::string>{"a(x)"});
}

TEST(AtomChangesTest, AnEmptyTimelineHasNoChangesAndAQuietOneOnlyFrameZero) {
  EXPECT_TRUE(AtomChanges(PredicateTimeline{}).empty());
  PredicateTimeline quiet;
  quiet.atoms.assign(50, {"in_storage(bowl)"});
  EXPECT_EQ(AtomChanges(quiet), (std::vector<AtomChange>{{0, "in_storage(bowl)", true}}));
  PredicateTimeline nothing;
  nothing.atoms.assign(50, {});
  EXPECT_TRUE(AtomChanges(nothing).empty());
}

TEST(AtomChangesTest, ACarriedBoxLeavesItsRegionAtTheSegmentStartAndEntersTheNextAfterItsEnd) {
  const Domain domain = test::KitchenDomain();
  const int n = 120;
  const ObjectTrack box = test::CarryTrack(test::kCrackerBox, n, PoseAt(0.5, 0.2), PoseAt(0.5, 0.7), 30, 80);
  const std::vector<Segment> segments = {test::MakeSegment(test::kCrackerBox, 30, 80)};
  const PredicateTimeline timeline = DemoAtomTimeline(domain, test::Tracks(n, {box}), segments);
  ASSERT_EQ(timeline.num_frames(), n);
  const std::vector<AtomChange> expected = {{0, "in_workspace(cracker_box)", true},
                                            {30, "in_workspace(cracker_box)", false},
                                            {81, "in_storage(cracker_box)", true}};
  EXPECT_EQ(AtomChanges(timeline), expected);
  ExpectReplayEqualsTimeline(timeline);
  // The segment's task predicate is what became true after its end.
  EXPECT_EQ(SegmentTaskPredicates(domain, segments, timeline, 0),
            std::vector<std::string>{"in_storage(cracker_box)"});
}

TEST(AtomChangesTest, PourAndCookBecomeTrueOnceAndStayTrue) {
  const Domain domain = test::KitchenDomain();
  const test::CookingScene scene = test::Cooking(90);
  const PredicateTimeline timeline = DemoAtomTimeline(domain, scene.tracks, scene.segments);
  const std::vector<AtomChange> changes = AtomChanges(timeline);
  for (size_t i = 1; i < changes.size(); ++i) EXPECT_LE(changes[i - 1].frame, changes[i].frame);
  for (const char* latched : {"in(tomato_soup_can,bowl)", "cooked(tomato_soup_can)"}) {
    int count = 0;
    for (const AtomChange& c : changes) {
      if (c.atom != latched) continue;
      ++count;
      EXPECT_TRUE(c.value) << latched << " became false at frame " << c.frame;
      EXPECT_FALSE(SetContains(timeline.At(c.frame - 1), latched));
    }
    EXPECT_EQ(count, 1) << latched;
  }
  ExpectReplayEqualsTimeline(timeline);
}

TEST(AtomChangesTest, TheTimelineIsTheOneTheDecisionsAndTheOverlaysRead) {
  const Domain domain = test::KitchenDomain();
  for (uint64_t seed : {1, 2, 3}) {
    for (const test::FigureOneScene& scene : {test::FigureOneTask(0.004, seed), test::FigureOneMotion(0.004, seed)}) {
      const PredicateTimeline timeline = DemoAtomTimeline(domain, scene.tracks, scene.segments);
      const DemoEvidence evidence =
          PrepareDemo(domain, scene.tracks, scene.segments, ReasoningParams(), test::AxisAlignedGeometry());
      EXPECT_EQ(timeline.atoms, evidence.timeline.atoms) << "seed " << seed;
      const OverlayEvidence overlay = ComputeOverlayEvidence(domain, scene.tracks, scene.segments, {});
      EXPECT_EQ(timeline.atoms, overlay.timeline.atoms) << "seed " << seed;
      ExpectReplayEqualsTimeline(timeline);
    }
  }
}

}  // namespace
}  // namespace motive
