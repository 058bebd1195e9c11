// What a new user tripped over, through the commands: `reason` with a
// planner budget too small to solve its queries warns on standard error and
// marks the decisions resting on failed queries unreliable (`explain` says
// so instead of printing a certain margin, `find unreliable=1` lists them);
// `explain` prints the exact planar optimum beside each planner cost; the
// decisions CSV has one row per hypothesis, the second task hypothesis of a
// segment included.
#include "kitchen_project.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;
using testing::CommandResult;

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') field += '"', ++i;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

/// The rows of a CSV text as column name → value.
std::vector<std::map<std::string, std::string>> ParseCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = SplitCsvLine(line);
    EXPECT_EQ(fields.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

class PlannerFailureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("planner_failure");
    db_ = testing::KitchenProjectCopy(dir_);  // run 1: planner_iterations=300
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  /// Reasons again with a one-iteration planner (a new run); returns what it wrote.
  CommandResult ReasonStarved() {
    return Run({"reason", "--all", "--set", "planner_iterations=1", "--jobs", "2"});
  }
  /// (demo, index) → the segment object of `export decisions` for `run`.
  std::map<std::pair<std::string, int>, json> Exported(int64_t run) { return testing::ExportedSegments(db_, run); }

  std::filesystem::path dir_;
  std::string db_;
};

TEST_F(PlannerFailureTest, ReasonWarnsAndExplainSaysUnreliableInsteadOfCertain) {
  const CommandResult reason = ReasonStarved();
  ASSERT_EQ(reason.code, 0) << reason.err;
  const std::regex warning(
      "reason: warning: ([0-9]+) planner quer(y|ies) failed \\(the planner did not reach the goal region\\) in "
      "([0-9]+) segments? of ([0-9]+) demos?; their decisions are marked unreliable \\(motive find unreliable=1\\): "
      "raise planner_iterations \\(now 1\\), e\\.g\\. --set planner_iterations=1500, and reason again\n");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(reason.err, match, warning)) << reason.err;
  EXPECT_EQ(std::count(reason.err.begin(), reason.err.end(), '\n'), 1) << reason.err;  // one line
  const int failed_queries = std::stoi(match[1]), failed_segments = std::stoi(match[3]);

  // The counts are those of the stored decisions.
  const auto segments = Exported(2);
  int queries = 0;
  std::set<std::pair<std::string, int>> unreliable;
  for (const auto& [key, s] : segments) {
    int here = 0;
    for (const auto& h : s["hypotheses"]) here += h["planner_failed_queries"].get<int>();
    queries += here;
    EXPECT_EQ(s["unreliable"].get<bool>(), here > 0) << s.dump();
    if (s["unreliable"].get<bool>()) {
      unreliable.insert(key);
      EXPECT_TRUE(s["margin"].is_null()) << s.dump();  // not the ±∞ of a certain decision
      EXPECT_EQ(s["decision"], "task");
      EXPECT_EQ(s["intended"].get<std::set<std::string>>(), s["task_predicates"].get<std::set<std::string>>());
    }
  }
  EXPECT_EQ(queries, failed_queries);
  ASSERT_EQ(static_cast<int>(unreliable.size()), failed_segments);
  ASSERT_FALSE(unreliable.empty());

  // find lists exactly those; in run 1 (300 iterations) fewer or none.
  EXPECT_EQ(testing::FoundSegments(db_, {"unreliable=1"}), unreliable);
  EXPECT_EQ(testing::FoundSegments(db_, {"unreliable=yes", "--run", "2"}), unreliable);

  // explain, in words and as JSON.
  const auto& [demo, index] = *unreliable.begin();
  const CommandResult words = Run({"explain", demo, std::to_string(index)});
  ASSERT_EQ(words.code, 0) << words.err;
  EXPECT_NE(words.out.find("(no margin: it rests on a failed planner query).\n"), std::string::npos) << words.out;
  EXPECT_NE(words.out.find("\nUnreliable: the decision rests on a planner query that failed, not on evidence; raise "
                           "planner_iterations"),
            std::string::npos)
      << words.out;
  EXPECT_NE(words.out.find("the planner did not solve"), std::string::npos) << words.out;
  EXPECT_EQ(words.out.find("margin ∞"), std::string::npos) << words.out;
  EXPECT_EQ(words.out.find("posterior 1.000"), std::string::npos) << words.out;
  const CommandResult as_json = Run({"explain", demo, std::to_string(index), "--json"});
  ASSERT_EQ(as_json.code, 0) << as_json.err;
  const json j = json::parse(as_json.out);
  EXPECT_EQ(j["unreliable"], true);
  bool some_failed = false;
  for (const auto& h : j["hypotheses"]) {
    ASSERT_TRUE(h.contains("planner_status")) << h.dump();
    ASSERT_TRUE(h.contains("exact_cost_from_start")) << h.dump();
    some_failed = some_failed || h["planner_failed_queries"].get<int>() > 0;
  }
  EXPECT_TRUE(some_failed) << j.dump(2);

  // Reasoning again with the same parameters keeps every decision, and still warns.
  const CommandResult summary = Run({"reason", "--all", "--set", "planner_iterations=1", "--json"});
  ASSERT_EQ(summary.code, 0) << summary.err;
  const json report = json::parse(summary.out);
  EXPECT_EQ(report["reused_run"], true);
  EXPECT_EQ(report["planner_queries_failed"].get<int>(), failed_queries);  // the kept decisions count too
  EXPECT_EQ(report["unreliable_segments"].get<int>(), failed_segments);
  EXPECT_NE(summary.err.find("reason: warning: "), std::string::npos) << summary.err;
}

TEST_F(PlannerFailureTest, AllQueriesSolvedMeansNoWarningAndNothingUnreliable) {
  const auto segments = Exported(1);
  bool any_failed = false;
  for (const auto& [key, s] : segments)
    for (const auto& h : s["hypotheses"]) any_failed = any_failed || h["planner_failed_queries"].get<int>() > 0;
  if (any_failed) GTEST_SKIP() << "300 iterations left a query unsolved in this sample";
  EXPECT_TRUE(testing::FoundSegments(db_, {"unreliable=1"}).empty());
  EXPECT_EQ(testing::FoundSegments(db_, {"unreliable=0"}).size(), segments.size());
  const CommandResult again = testing::RunInProcess(testing::ReasonArgs(db_));  // the same run, every decision kept
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.err.find("warning"), std::string::npos) << again.err;
}

TEST_F(PlannerFailureTest, ExplainPrintsTheExactPlanarOptimumBesideEachPlannerCost) {
  // A planned hypothesis of run 1, its numbers from the export.
  std::pair<std::string, int> where;
  json planned;
  for (const auto& [key, s] : Exported(1))
    for (const auto& h : s["hypotheses"])
      if (planned.is_null() && h["exact_cost_from_start"].is_number() && h["cost_from_start"].is_number() &&
          h["exact_cost_from_start"].get<double>() > 0.01)
        where = key, planned = h;
  ASSERT_FALSE(planned.is_null()) << "no planned planar hypothesis in the sample";
  const double exact = planned["exact_cost_from_start"].get<double>(), rrt = planned["cost_from_start"].get<double>();
  EXPECT_LE(exact, rrt + 0.005);  // the planner's estimate from above (it may cut a corner by < 5 mm)
  const CommandResult words = Run({"explain", where.first, std::to_string(where.second), "--run", "1"});
  ASSERT_EQ(words.code, 0) << words.err;
  std::ostringstream expected;
  const double percent = 100.0 * (rrt - exact) / exact;
  expected << std::fixed;
  expected.precision(3);
  expected << " m (exact planar optimum " << exact << " m, planner " << (percent <= -0.05 ? "−" : "+");
  expected.precision(1);
  expected << std::abs(percent) << " %)";
  EXPECT_NE(words.out.find(expected.str()), std::string::npos) << expected.str() << "\n" << words.out;
  // explain --json carries it per hypothesis, as the export does.
  const json j = json::parse(Run({"explain", where.first, std::to_string(where.second), "--run", "1", "--json"}).out);
  bool found = false;
  for (const auto& h : j["hypotheses"]) found = found || h == planned;
  EXPECT_TRUE(found) << j.dump(2);
}

TEST_F(PlannerFailureTest, TheDecisionsCsvHasOneRowPerHypothesisTheSecondTaskHypothesisIncluded) {
  const auto segments = Exported(1);
  const CommandResult csv = Run({"export", "decisions", "--run", "1", "--format", "csv"});
  ASSERT_EQ(csv.code, 0) << csv.err;
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')),
            "run,method,demo,task,goal,index,start_frame,end_frame,object,origin,task_predicates,blocked,unblocks,"
            "observed_cost,decision,intended,margin,uncertain,unreliable,hypothesis,hypothesis_kind,hypothesis_atom,"
            "cost_from_start,exact_cost_from_start,cost_from_end,log_likelihood,log_prior,planner_status,"
            "planner_failed_queries,recognized_frame,recognized_fraction");
  const auto rows = ParseCsv(csv.out);
  std::map<std::pair<std::string, int>, std::vector<std::map<std::string, std::string>>> by_segment;
  for (const auto& row : rows) by_segment[{row.at("demo"), std::stoi(row.at("index"))}].push_back(row);
  ASSERT_EQ(by_segment.size(), segments.size());
  bool two_task_hypotheses = false;
  for (const auto& [key, s] : segments) {
    const auto& here = by_segment.at(key);
    ASSERT_EQ(here.size(), std::max<size_t>(1, s["hypotheses"].size())) << s.dump();
    int tasks = 0;
    for (size_t k = 0; k < s["hypotheses"].size(); ++k) {
      const json& h = s["hypotheses"][k];
      const auto& row = here[k];
      EXPECT_EQ(row.at("hypothesis"), std::to_string(k));
      EXPECT_EQ(row.at("hypothesis_kind"), h["kind"].get<std::string>());
      EXPECT_EQ(row.at("hypothesis_atom"), h["atom"].is_string() ? h["atom"].get<std::string>() : "");
      EXPECT_EQ(row.at("planner_status"), h["planner_status"].get<std::string>());
      EXPECT_EQ(row.at("exact_cost_from_start").empty(), h["exact_cost_from_start"].is_null());
      EXPECT_EQ(row.at("decision"), s["decision"].get<std::string>());  // the segment's fields in every row
      EXPECT_EQ(row.at("unreliable"), s["unreliable"].get<bool>() ? "true" : "false");
      tasks += h["kind"] == "task" ? 1 : 0;
    }
    two_task_hypotheses = two_task_hypotheses || tasks >= 2;
  }
  EXPECT_TRUE(two_task_hypotheses) << "the sample has no segment with two task hypotheses (on_stove and cooked)";
}

}  // namespace
}  // namespace motive
