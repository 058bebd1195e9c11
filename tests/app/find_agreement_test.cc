// `find` (the filter language over segments, checked against the project
// file) and `agreement` (labels against decisions) on the reasoned kitchen
// project; the query language (app/find_query.h) and the agreement counts
// (reasoning/agreement.h) on their own.
#include "app/find_query.h"
#include "kitchen_project.h"
#include "reasoning/agreement.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

namespace motive {
namespace {

using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcess;

struct Row {
  std::string demo, object, decision;
  int index = 0, start = 0, end = 0;
  double margin = 0;
};

class FindTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("find");
    db_ = testing::KitchenProjectCopy(dir_);
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    const Domain domain = db->ReadDomain();
    for (const auto& demo : db->ReadAllDemos()) {
      const auto segments = db->ReadSegments(demo.id);
      const auto decisions = db->ReadDecisions(1, demo.id);
      for (size_t i = 0; i < segments.size(); ++i)
        rows_.push_back({demo.info.id, domain.FindObjectById(segments[i].obj_id)->name,
                         decisions.at(i).decision.decision, static_cast<int>(i), segments[i].start_frame,
                         segments[i].end_frame, decisions.at(i).decision.margin});
    }
    ASSERT_EQ(rows_.size(), 12u);
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  /// (demo, index) of what `find TERMS --json` lists.
  std::set<std::pair<std::string, int>> Found(const std::vector<std::string>& terms) {
    return testing::FoundSegments(db_, terms);
  }
  std::set<std::pair<std::string, int>> Expected(const std::function<bool(const Row&)>& keep) {
    std::set<std::pair<std::string, int>> expected;
    for (const auto& r : rows_)
      if (keep(r)) expected.insert({r.demo, r.index});
    return expected;
  }

  std::filesystem::path dir_;
  std::string db_;
  std::vector<Row> rows_;
};

TEST_F(FindTest, TermsAreCombinedWithAnd) {
  EXPECT_EQ(Found({}).size(), rows_.size());
  EXPECT_EQ(Found({"decision=motion"}), Expected([](const Row& r) { return r.decision == "motion"; }));
  EXPECT_EQ(Found({"decision=motion"}).size(), 1u);
  EXPECT_EQ(Found({"object=bowl", "start>=300"}),
            Expected([](const Row& r) { return r.object == "bowl" && r.start >= 300; }));
  EXPECT_EQ(Found({"object!=bowl", "margin<1"}),
            Expected([](const Row& r) { return r.object != "bowl" && r.margin < 1; }));
  EXPECT_EQ(Found({"margin>1"}), Expected([](const Row& r) { return r.margin > 1; }));
  EXPECT_EQ(Found({"length>100"}), Expected([](const Row& r) { return r.end - r.start + 1 > 100; }));
  EXPECT_EQ(Found({"end<=70", "demo=000001"}),
            Expected([](const Row& r) { return r.end <= 70 && r.demo == "000001"; }));
  EXPECT_EQ(Found({"object~box"}), Expected([](const Row& r) { return r.object.find("box") != std::string::npos; }));
  EXPECT_EQ(Found({"task~storage"}).size(), 3u) << "one storage segment per demo";
  EXPECT_EQ(Found({"origin=edited"}).size(), 0u);
  EXPECT_EQ(Found({"stale=0"}).size(), rows_.size());
  EXPECT_EQ(Found({"label=-"}).size(), rows_.size());
}

TEST_F(FindTest, EditsAndLabelsShowInTheResult) {
  ASSERT_EQ(Run({"segment", "nudge", "000002", "1", "--start", "-3"}).code, 0);
  ASSERT_EQ(Run({"label", "000002", "0", "unintended"}).code, 0);
  EXPECT_EQ(Found({"origin=edited"}), (std::set<std::pair<std::string, int>>{{"000002", 1}}));
  EXPECT_EQ(Found({"stale=1"}), (std::set<std::pair<std::string, int>>{{"000002", 0}, {"000002", 1}}));
  EXPECT_EQ(Found({"label=unintended", "decision=motion"}), (std::set<std::pair<std::string, int>>{{"000002", 0}}));
  const CommandResult text = Run({"find", "label=unintended"});
  ASSERT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("000002  0  cracker_box"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("unintended  stale"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("1 segment (decisions of run 1)"), std::string::npos) << text.out;
}

TEST_F(FindTest, BadTermsAreRefusedClearly) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"colour=red", "unknown key \"colour\" in \"colour=red\" (keys: demo, object,"},
      {"margin=>1", "unknown operator in \"margin=>1\""},
      {"object<bowl", "object is text; compare it with =, != or ~ (substring), not <"},
      {"margin~1", "margin is a number; compare it with = != < > <= >=, not ~"},
      {"start>early", "start is a number, not \"early\""},
      {"decision", "\"decision\" is not KEY OP VALUE"},
  };
  for (const auto& [term, message] : cases) {
    const CommandResult r = Run({"find", term});
    EXPECT_EQ(r.code, 2) << term << ": a usage error";
    EXPECT_NE(r.err.find("find: " + message), std::string::npos) << term << ": " << r.err;
  }
  EXPECT_EQ(Run({"find", "--run", "7"}).code, 1);
}

TEST_F(FindTest, AgreementCountsLabelsAgainstDecisionsAndListsDisagreements) {
  const CommandResult none = Run({"agreement"});
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_NE(none.out.find("no segment is labelled yet"), std::string::npos);
  // 000002/0 is judged "motion"; the others of demo 000001 "task".
  ASSERT_EQ(Run({"label", "000002", "0", "unintended"}).code, 0);          // agrees
  ASSERT_EQ(Run({"label", "000001", "0", "intended"}).code, 0);            // agrees
  ASSERT_EQ(Run({"label", "000001", "1", "unintended", "--note", "spilled"}).code, 0);  // disagrees
  ASSERT_EQ(Run({"label", "000001", "2", "unsure"}).code, 0);              // not compared
  const CommandResult r = Run({"agreement", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["labelled"], 4);
  EXPECT_EQ(j["compared"], 3);
  EXPECT_EQ(j["agreed"], 2);
  EXPECT_EQ(j["confusion"]["unintended"]["motion"], 1);
  EXPECT_EQ(j["confusion"]["unintended"]["task"], 1);
  EXPECT_EQ(j["confusion"]["intended"]["task"], 1);
  EXPECT_EQ(j["confusion"]["unsure"]["task"], 1);
  ASSERT_EQ(j["disagreements"].size(), 1u);
  EXPECT_EQ(j["disagreements"][0]["demo"], "000001");
  EXPECT_EQ(j["disagreements"][0]["segment"], 1);
  EXPECT_EQ(j["disagreements"][0]["note"], "spilled");
  const CommandResult text = Run({"agreement"});
  EXPECT_NE(text.out.find("agreement: 2 of 3 compared segments (66.7%)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("disagreements:"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("spilled"), std::string::npos) << text.out;
}

SegmentRow MakeRow() {
  SegmentRow row;
  row.demo = "000001";
  row.object = "cracker_box";
  row.start = 10;
  row.end = 19;
  row.origin = "automatic";
  row.decision = "motion";
  row.margin = 0.05;
  row.uncertain = 1.0;
  row.task_predicates = {"in_storage(cracker_box)"};
  return row;
}

TEST(FindQuery, ParsesTermsAndMatchesRows) {
  const SegmentRow row = MakeRow();
  const auto matches = [&row](const std::string& term) { return Matches(row, ParseFindTerm(term)); };
  EXPECT_TRUE(matches("decision=motion"));
  EXPECT_FALSE(matches("decision!=motion"));
  EXPECT_TRUE(matches("margin<0.1"));
  EXPECT_TRUE(matches("length=10"));
  EXPECT_TRUE(matches("uncertain=yes"));
  EXPECT_TRUE(matches("stale=no"));
  EXPECT_TRUE(matches("label=-")) << "no label reads as -";
  EXPECT_TRUE(matches("task~storage"));
  EXPECT_FALSE(matches("task=-"));
  EXPECT_TRUE(matches("task!=-")) << "it has a task predicate";
  EXPECT_TRUE(matches("task=in_storage(cracker_box)"));
  EXPECT_FALSE(matches("task!=in_storage(cracker_box)"));
  EXPECT_TRUE(matches("margin<inf"));
  SegmentRow undecided;
  EXPECT_FALSE(Matches(undecided, ParseFindTerm("margin<1"))) << "a missing number matches only !=";
  EXPECT_TRUE(Matches(undecided, ParseFindTerm("margin!=1")));
  // Found by fuzz_find_query: task!=- matched segments without task
  // predicates too, as task=- does.
  EXPECT_TRUE(Matches(undecided, ParseFindTerm("task=-")));
  EXPECT_FALSE(Matches(undecided, ParseFindTerm("task!=-")));
  EXPECT_FALSE(Matches(undecided, ParseFindTerm("task!=")));
  EXPECT_TRUE(Matches(undecided, ParseFindTerm("task!=in_storage(cracker_box)")));
  EXPECT_TRUE(MatchesAll(row, {ParseFindTerm("object~box"), ParseFindTerm("start>=10")}));
  EXPECT_FALSE(MatchesAll(row, {ParseFindTerm("object~box"), ParseFindTerm("start>10")}));
  EXPECT_THROW(ParseFindTerm("colour=red"), CommandError);
  EXPECT_THROW(ParseFindTerm("margin=>1"), CommandError);
  EXPECT_NE(FindKeyList().find("demo, object, decision"), std::string::npos);
}

TEST(Agreement, CountsJudgementsAgainstDecisions) {
  EXPECT_EQ(LabelAgrees("intended", "task"), true);
  EXPECT_EQ(LabelAgrees("intended", "motion"), false);
  EXPECT_EQ(LabelAgrees("unintended", "none"), true);
  EXPECT_EQ(LabelAgrees("unsure", "task"), std::nullopt);
  EXPECT_EQ(LabelAgrees("intended", "-"), std::nullopt);
  AgreementTally tally;
  EXPECT_FALSE(tally.Rate());
  EXPECT_EQ(tally.Add("-", "task"), std::nullopt) << "an unlabelled segment is not counted";
  EXPECT_EQ(tally.Add("intended", "task"), true);
  EXPECT_EQ(tally.Add("unintended", "task"), false);
  EXPECT_EQ(tally.Add("unsure", "motion"), std::nullopt);
  EXPECT_EQ(tally.labelled, 3);
  EXPECT_EQ(tally.compared, 2);
  EXPECT_EQ(tally.agreed, 1);
  EXPECT_EQ(tally.Count("unintended", "task"), 1);
  EXPECT_EQ(tally.Count("unintended", "none"), 0);
  ASSERT_TRUE(tally.Rate());
  EXPECT_DOUBLE_EQ(*tally.Rate(), 0.5);
}

}  // namespace
}  // namespace motive
