// The decisions export (FORMATS.md "motive.decisions/1") carries each
// decision's `uncertain` flag (and the sentence behind it) and `unreliable`,
// in JSON and in the CSV's columns (one row per hypothesis); decisions
// written before schema version 3 export as not uncertain.
#include "exporters/decisions_export.h"

#include "common/mini_bundle.h"
#include "common/one_box_domain.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <limits>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

class DecisionsExport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("decisions_export");
    db_ = Database::Open((dir_ / "p.db").string());
    const Domain domain = testing::OneBoxDomain();
    Transaction tx(*db_);
    db_->WriteDomain(domain, "{}", "sha");
    demo_id_ = db_->WriteDemo(testing::StoredDemoRecord("000001", 100));
    db_->ReplaceAutomaticSegments(demo_id_, {{0, 2, 10, 20}, {0, 2, 40, 50}});
    for (const auto& s : db_->ReadSegments(demo_id_)) ids_.push_back(s.id);
    run_.method = "ours";
    run_.program_version = "test";
    run_.status = "complete";
    run_.id = db_->WriteRun(run_);
    SegmentDecision d;
    d.decision = "motion";
    d.margin = 0.02;
    d.observed_cost = 0.3;
    d.uncertain = true;
    d.uncertainty = "3 of 16 resamplings of the measured noise flip it to task.";
    db_->WriteDecision(run_.id, ids_[0], 1, d, ids_);
    d.segment_index = 1;
    d.uncertain = false;
    d.uncertainty = "No resampling of the measured noise flips it.";
    db_->WriteDecision(run_.id, ids_[1], 1, d, ids_);
    db_->WriteGoal(run_.id, demo_id_, {});
    tx.Commit();
  }
  json Export() { return DecisionsJson(*db_, run_, db_->ReadAllDemos()); }

  std::filesystem::path dir_;
  std::unique_ptr<Database> db_;
  int64_t demo_id_ = 0;
  std::vector<int64_t> ids_;
  RunRecord run_;
};

TEST_F(DecisionsExport, JsonCarriesUncertainAndTheSentence) {
  const json out = Export();
  const json& segments = out["demos"][0]["segments"];
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0]["uncertain"], true);
  EXPECT_EQ(segments[0]["uncertainty"], "3 of 16 resamplings of the measured noise flip it to task.");
  EXPECT_EQ(segments[1]["uncertain"], false);
}

TEST_F(DecisionsExport, CsvCarriesUncertainInItsColumn) {
  std::istringstream csv(DecisionsCsv(Export()));
  std::string header, first, second;
  std::getline(csv, header);
  std::getline(csv, first);
  std::getline(csv, second);
  const auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ',')) out.push_back(field);
    if (!line.empty() && line.back() == ',') out.push_back("");
    return out;
  };
  const auto names = fields(header);
  const size_t column = std::find(names.begin(), names.end(), "uncertain") - names.begin();
  ASSERT_LT(column, names.size()) << header;
  // Segments without hypotheses: one row each, the hypothesis fields empty.
  ASSERT_EQ(fields(first).size(), names.size()) << first;
  ASSERT_EQ(fields(second).size(), names.size()) << second;
  EXPECT_EQ(fields(first)[column], "true");
  EXPECT_EQ(fields(second)[column], "false");
  EXPECT_EQ(fields(first).back(), "");
}

TEST_F(DecisionsExport, CsvHasOneRowPerHypothesisAndTheUnreliableColumn) {
  {
    Transaction tx(*db_);
    SegmentDecision d;
    d.decision = "task";
    d.margin = std::numeric_limits<double>::quiet_NaN();
    d.observed_cost = 0.3;
    d.task_predicates = {"cooked(tomato_soup_can)", "on_stove(bowl)"};
    d.intended = d.task_predicates;
    d.unreliable = true;
    Hypothesis stove;
    stove.atom = "on_stove(bowl)";
    stove.cost_from_start = 0.42;
    stove.exact_cost_from_start = 0.4;
    stove.cost_from_end = 0.0;
    stove.log_likelihood = -1.2;
    stove.planner_status = "from start: reached the goal region; from end: starts in the goal region";
    Hypothesis cooked;
    cooked.atom = "cooked(tomato_soup_can)";
    cooked.planner_status = "not planned (no spatial goal)";
    Hypothesis motion;
    motion.kind = HypothesisKind::kMotion;
    motion.cost_from_start = std::numeric_limits<double>::infinity();
    motion.cost_from_end = 0.0;
    motion.planner_status = "from start: no path found; from end: starts in the goal region";
    motion.failed_queries = 1;
    d.hypotheses = {stove, cooked, motion};
    db_->WriteDecision(run_.id, ids_[0], 1, d, ids_);
    tx.Commit();
  }
  const std::string csv = DecisionsCsv(Export());
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_NE(header.find(",margin,uncertain,unreliable,hypothesis,hypothesis_kind,hypothesis_atom,cost_from_start,"
                        "exact_cost_from_start,cost_from_end,log_likelihood,log_prior,planner_status,"
                        "planner_failed_queries"),
            std::string::npos)
      << header;
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u) << csv;  // three hypotheses of segment 0, segment 1 without any
  const std::string segment = "1,ours,000001,,,0,10,20,cracker_box,automatic,cooked(tomato_soup_can);on_stove(bowl),"
                              ",,0.3,task,cooked(tomato_soup_can);on_stove(bowl),,false,true,";
  EXPECT_EQ(rows[0], segment + "0,task,on_stove(bowl),0.42,0.4,0,-1.2,0,"
                               "from start: reached the goal region; from end: starts in the goal region,0,,");
  EXPECT_EQ(rows[1], segment + "1,task,cooked(tomato_soup_can),,,,,0,not planned (no spatial goal),0,,");
  EXPECT_EQ(rows[2],
            segment + "2,motion,,,,0,,0,from start: no path found; from end: starts in the goal region,1,,");
  EXPECT_EQ(std::count(rows[3].begin(), rows[3].end(), ','), std::count(header.begin(), header.end(), ','));
}

TEST_F(DecisionsExport, ADemoWithoutSegmentsHasAsManyFieldsAsTheHeader) {
  {
    Transaction tx(*db_);
    DemoRecord other;
    other.info.id = "000002";
    other.info.fps = 30;
    other.info.num_frames = 10;
    other.source_sha256 = "def";
    other.pose_source = "gt";
    db_->WriteGoal(run_.id, db_->WriteDemo(other), {"in_storage(cracker_box)"});
    tx.Commit();
  }
  std::istringstream csv(DecisionsCsv(Export()));
  std::string header, line, last;
  std::getline(csv, header);
  while (std::getline(csv, line)) last = line;
  EXPECT_NE(last.find("000002"), std::string::npos) << last;
  EXPECT_EQ(std::count(last.begin(), last.end(), ','), std::count(header.begin(), header.end(), ','));
}

TEST_F(DecisionsExport, DecisionsWrittenBeforeVersionThreeExportAsNotUncertain) {
  ASSERT_EQ(sqlite3_exec(db_->handle(), "UPDATE decisions SET uncertain = NULL, evidence = json_remove(json_remove("
                                        "evidence, '$.uncertain'), '$.uncertainty')",
                         nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(db_->handle());
  const json out = Export();
  for (const auto& s : out["demos"][0]["segments"]) {
    EXPECT_EQ(s["uncertain"], false);
    EXPECT_EQ(s["uncertainty"], "");
  }
}

TEST_F(DecisionsExport, TheRecognitionIsStoredWholeAndExportedAsFormatsSays) {
  SegmentDecision d;
  d.decision = "motion";
  d.margin = 1.5;
  d.observed_cost = 0.2;
  d.task_predicates = {"in_storage(cracker_box)"};
  Hypothesis task;
  task.atom = "in_storage(cracker_box)";
  task.cost_from_start = 0.3;
  task.cost_from_end = 0.0;
  task.log_likelihood = -1.0;
  task.log_prior = std::log(0.5);
  task.planner_status = "from start: reached the goal region; from end: starts in the goal region";
  Hypothesis motion = task;
  motion.kind = HypothesisKind::kMotion;
  motion.atom.clear();
  motion.cost_from_start = 0.1;
  motion.log_likelihood = -1.0 + 1.5;
  d.hypotheses = {task, motion};
  Recognition r;
  r.start_frame = 10;
  r.end_frame = 20;
  r.frames = {10, 15, 20};
  r.observed_cost = {0.0, 0.1, 0.2};
  r.cost_source = "exact planar optimum";
  r.planner_queries = 2;
  r.exact_searches = 2;
  for (int h = 0; h < 2; ++h) {
    RecognitionCurve c;
    c.hypothesis = h;
    c.kind = d.hypotheses[static_cast<size_t>(h)].kind;
    c.atom = d.hypotheses[static_cast<size_t>(h)].atom;
    c.cost_from_start = d.hypotheses[static_cast<size_t>(h)].cost_from_start;
    c.cost_to_go = {c.cost_from_start, h == 0 ? std::numeric_limits<double>::infinity() : 0.05, 0.0};
    c.log_likelihood = {0.0, h == 0 ? -std::numeric_limits<double>::infinity() : -0.5, h == 0 ? -1.0 : 0.5};
    c.posterior = {0.5, h == 0 ? 0.0 : 1.0, h == 0 ? 0.18 : 0.82};
    r.curves.push_back(c);
  }
  r.recognized_frame = 15;
  r.recognized_fraction = 0.5;
  d.recognition = r;
  {
    Transaction tx(*db_);
    db_->WriteDecision(run_.id, ids_[0], 1, d, ids_);
    tx.Commit();
  }
  // Read back whole: costs, scores, the frame and fraction.
  const auto stored = db_->ReadDecisions(run_.id, demo_id_);
  ASSERT_TRUE(stored[0].decision.recognition.has_value());
  const Recognition& back = *stored[0].decision.recognition;
  EXPECT_EQ(back.frames, r.frames);
  EXPECT_EQ(back.start_frame, 10);
  EXPECT_EQ(back.end_frame, 20);
  EXPECT_EQ(back.observed_cost, r.observed_cost);
  EXPECT_EQ(back.cost_source, r.cost_source);
  ASSERT_EQ(back.curves.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.curves[i].cost_to_go, r.curves[i].cost_to_go);
    EXPECT_EQ(back.curves[i].log_likelihood, r.curves[i].log_likelihood);
    EXPECT_EQ(back.curves[i].posterior, r.curves[i].posterior);
    EXPECT_EQ(back.curves[i].kind, r.curves[i].kind);
  }
  EXPECT_EQ(back.recognized_frame, 15);
  EXPECT_EQ(back.recognized_fraction, 0.5);
  EXPECT_FALSE(stored[1].decision.recognition.has_value());

  // FORMATS.md: frames, posterior per kind, recognized_frame and _fraction.
  const json j = Export();
  const json& recognition = j["demos"][0]["segments"][0]["recognition"];
  EXPECT_EQ(recognition["frames"], json({10, 15, 20}));
  EXPECT_EQ(recognition["posterior"]["task"], json({0.5, 0.0, 0.18}));
  EXPECT_EQ(recognition["posterior"]["motion"], json({0.5, 1.0, 0.82}));
  EXPECT_EQ(recognition["recognized_frame"], 15);
  EXPECT_EQ(recognition["recognized_fraction"], 0.5);
  EXPECT_TRUE(recognition["hypotheses"][0]["cost_to_go"][1].is_null());  // no path: null, never ∞
  EXPECT_TRUE(j["demos"][0]["segments"][1]["recognition"].is_null());
  const std::string csv = DecisionsCsv(j);
  EXPECT_NE(csv.find(",recognized_frame,recognized_fraction\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",0,15,0.5\n"), std::string::npos) << csv;
}

}  // namespace
}  // namespace motive
