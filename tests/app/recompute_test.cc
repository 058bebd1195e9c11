// Incremental recompute after an edit: only the decisions that depend on the
// changed segment become stale, the next `reason` with the same
// configuration recomputes exactly those in the same run, every untouched
// decision keeps its values, and the result equals reasoning about the
// edited demo from scratch.
#include "app/pipeline.h"
#include "kitchen_project.h"
#include "reasoning/reason_demo.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace motive {
namespace {

using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcess;

/// The stored values of a decision that a recompute would change.
std::string Values(const StoredDecision& d) {
  std::ostringstream s;
  s.precision(17);
  const SegmentDecision& x = d.decision;
  s << x.decision << "|" << x.margin << "|" << x.observed_cost << "|" << x.reason << "|";
  for (const auto& a : x.task_predicates) s << a << ",";
  for (int b : x.blocked) s << "b" << b;
  for (int u : x.unblocks) s << "u" << u;
  for (const auto& h : x.hypotheses)
    s << "|" << h.atom << ":" << h.cost_from_start << ":" << h.cost_from_end << ":" << h.log_likelihood << ":"
      << h.planner_status << ":" << h.path_from_start.size();
  return s.str();
}

bool SameNumber(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

class RecomputeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("recompute");
    db_ = testing::KitchenProjectCopy(dir_);
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  json Reason() {
    std::vector<std::string> args = testing::ReasonArgs(db_);
    args.push_back("--json");
    const CommandResult r = RunInProcess(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  }
  /// segment id → values of every decision of the run, per demo.
  std::map<std::string, std::map<int64_t, StoredDecision>> Decisions(int64_t run) {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    std::map<std::string, std::map<int64_t, StoredDecision>> all;
    for (const auto& demo : db->ReadAllDemos())
      for (auto& d : db->ReadDecisions(run, demo.id)) all[demo.info.id][d.segment_id] = d;
    return all;
  }
  /// Every segment's decision and the goal of `demo`, computed from scratch
  /// on its current segments with the run's configuration.
  DemoReasoning FromScratch(const std::string& demo_name) {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    const auto demo = db->ReadDemo(demo_name);
    MethodConfig config = MethodConfig::Defaults("ours");
    config.Apply({"planner_iterations=300"});
    return ReasonDemo(db->ReadDomain(), demo->info, db->ReadTracks(demo->id), db->ReadSegments(demo->id),
                      config.Reasoning(), config.seed);
  }

  std::filesystem::path dir_;
  std::string db_;
};

TEST_F(RecomputeTest, AnEditRecomputesOnlyItsDependentsAndKeepsEveryOtherDecision) {
  const auto before = Decisions(1);
  // Demo 000002: segment 0 (the cracker box, judged "out of the way") blocks
  // segment 1. Moving the start of segment 1 changes its swept hull, the goal
  // of segment 0's motion hypothesis.
  std::vector<Segment> segments;
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    segments = db->ReadSegments(db->ReadDemo("000002")->id);
  }
  ASSERT_EQ(before.at("000002").at(segments[0].id).decision.decision, "motion");
  ASSERT_EQ(before.at("000002").at(segments[0].id).decision.blocked, (std::vector<int>{1}));
  const CommandResult edit = Run({"segment", "nudge", "000002", "1", "--start", "-30"});
  ASSERT_EQ(edit.code, 0) << edit.err;
  EXPECT_NE(edit.out.find("stale: segments 0, 1 and the goal of demo 000002"), std::string::npos) << edit.out;

  std::set<int64_t> stale;
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    for (const auto& demo : db->ReadAllDemos()) {
      for (const auto& d : db->ReadDecisions(1, demo.id))
        if (d.stale) stale.insert(d.segment_id);
      EXPECT_EQ(db->ReadGoal(1, demo.id)->stale, demo.info.id == "000002") << demo.info.id;
    }
  }
  EXPECT_EQ(stale, (std::set<int64_t>{segments[0].id, segments[1].id}));

  const json report = Reason();
  EXPECT_EQ(report["run"], 1);
  EXPECT_EQ(report["reused_run"], true);
  EXPECT_EQ(report["demos_recomputed"], 1);
  EXPECT_EQ(report["segments_recomputed"], 2);
  EXPECT_EQ(report["segments_kept"], 10);

  const auto after = Decisions(1);
  for (const auto& [demo, decisions] : before)
    for (const auto& [id, d] : decisions) {
      const StoredDecision& now = after.at(demo).at(id);
      EXPECT_FALSE(now.stale);
      if (!stale.count(id)) {
        EXPECT_EQ(Values(now), Values(d)) << "demo " << demo << " segment id " << id;
      }
    }
  // The edited segment was recomputed for its new revision.
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    const auto moved = db->ReadSegmentById(segments[1].id);
    EXPECT_EQ(after.at("000002").at(segments[1].id).segment_revision, moved->revision);
    EXPECT_EQ(after.at("000002").at(segments[1].id).segment_revision, segments[1].revision + 1);
  }
  // Nothing that should have changed was kept: the incremental result is
  // what reasoning from scratch gives.
  const DemoReasoning scratch = FromScratch("000002");
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto demo = db->ReadDemo("000002");
  const auto stored = db->ReadDecisions(1, demo->id);
  ASSERT_EQ(stored.size(), scratch.decisions.size());
  for (size_t i = 0; i < stored.size(); ++i) {
    const SegmentDecision& a = stored[i].decision;
    const SegmentDecision& b = scratch.decisions[i];
    EXPECT_EQ(a.decision, b.decision) << "segment " << i;
    EXPECT_TRUE(SameNumber(a.margin, b.margin)) << "segment " << i << ": " << a.margin << " vs " << b.margin;
    EXPECT_TRUE(SameNumber(a.observed_cost, b.observed_cost)) << "segment " << i;
    EXPECT_EQ(a.task_predicates, b.task_predicates) << "segment " << i;
    EXPECT_EQ(a.blocked, b.blocked) << "segment " << i;
    EXPECT_EQ(a.unblocks, b.unblocks) << "segment " << i;
  }
  EXPECT_EQ(db->ReadGoal(1, demo->id)->atoms, scratch.goal);
}

TEST_F(RecomputeTest, UndoThenReasonGivesBackTheOriginalDecisions) {
  const auto before = Decisions(1);
  ASSERT_EQ(Run({"segment", "nudge", "000002", "0", "--end", "+5"}).code, 0);
  json report = Reason();
  EXPECT_EQ(report["segments_recomputed"], 1) << "nothing refers to the first segment";
  ASSERT_EQ(Run({"undo"}).code, 0);
  report = Reason();
  EXPECT_EQ(report["segments_recomputed"], 1);
  const auto after = Decisions(1);
  for (const auto& [demo, decisions] : before)
    for (const auto& [id, d] : decisions) EXPECT_EQ(Values(after.at(demo).at(id)), Values(d)) << demo << " " << id;
}

TEST_F(RecomputeTest, LabelsChangeNoDecision) {
  ASSERT_EQ(Run({"label", "000002", "0", "unintended"}).code, 0);
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  for (const auto& demo : db->ReadAllDemos()) {
    EXPECT_FALSE(db->ReadGoal(1, demo.id)->stale);
    for (const auto& d : db->ReadDecisions(1, demo.id)) EXPECT_FALSE(d.stale);
  }
  db.reset();
  const json report = Reason();
  EXPECT_EQ(report["demos_recomputed"], 0);
  EXPECT_EQ(report["segments_recomputed"], 0);
}

TEST_F(RecomputeTest, DeletingABlockedSegmentMakesItsBlockerStale) {
  std::vector<Segment> segments;
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    segments = db->ReadSegments(db->ReadDemo("000002")->id);
  }
  const CommandResult r = Run({"segment", "delete", "000002", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const auto decisions = db->ReadDecisions(1, db->ReadDemo("000002")->id);
  ASSERT_EQ(decisions.size(), 3u);
  // The blocker is stale; so is any segment whose evidence read the deleted
  // one: without its segment the can rests throughout, one robust pose, so
  // it poured nothing and the bowl's segment cooked nothing.
  int stale = 0;
  for (const auto& d : decisions) {
    // The bowl's move onto the stove, which cooked what the can poured.
    EXPECT_EQ(d.stale, d.segment_id == segments[0].id || d.segment_id == segments[2].id) << d.segment_id;
    stale += d.stale ? 1 : 0;
  }
  db.reset();
  const json report = Reason();
  EXPECT_EQ(report["segments_recomputed"], stale);
  // Nothing is left for the cracker box to clear the way for.
  auto reread = Database::Open(db_, Database::Mode::kReadOnly);
  const auto now = reread->ReadDecisions(1, reread->ReadDemo("000002")->id);
  EXPECT_TRUE(now[0].decision.blocked.empty());
  EXPECT_EQ(now[0].decision.decision, "task");
}

}  // namespace
}  // namespace motive
