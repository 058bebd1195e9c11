// A decision's uncertainty (whether the demo's measured tracking noise could
// flip it) through the commands: `explain` prints its sentence, `explain
// --json` and `export decisions` carry `uncertain`, `find uncertain=1|0`
// selects by it, and decisions written before schema version 3 (uncertain
// NULL) read as not uncertain.
#include "kitchen_project.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <set>
#include <sstream>

namespace motive {
namespace {

using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcess;

class UncertaintyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("uncertainty");
    db_ = testing::KitchenProjectCopy(dir_);
    auto db = Database::Open(db_, Database::Mode::kReadWrite);
    const auto run = db->ReadLatestRun();
    ASSERT_TRUE(run.has_value());
    run_ = run->id;
    // Decide which decisions are uncertain: the first segment of each demo.
    // The last segment of the first demo is left as version 2 wrote it.
    Transaction tx(*db);
    for (const auto& demo : db->ReadAllDemos()) {
      const auto segments = db->ReadSegments(demo.id);
      std::vector<int64_t> ids;
      for (const auto& s : segments) ids.push_back(s.id);
      for (auto& stored : db->ReadDecisions(run_, demo.id)) {
        SegmentDecision d = stored.decision;
        d.uncertain = d.segment_index == 0;
        d.uncertainty = d.uncertain ? "Under the measured noise (4.0 mm) the margin could change sign."
                                    : "The measured noise (1.0 mm) cannot flip it.";
        db->WriteDecision(run_, stored.segment_id, stored.segment_revision, d, ids);
        if (d.uncertain) uncertain_.insert({demo.info.id, d.segment_index});
        else certain_.insert({demo.info.id, d.segment_index});
      }
      if (old_demo_.empty() && segments.size() > 1) {
        old_demo_ = demo.info.id;
        old_index_ = static_cast<int>(segments.size()) - 1;
        const std::string sql = "UPDATE decisions SET uncertain = NULL, evidence = json_remove(json_remove(evidence, "
                                "'$.uncertain'), '$.uncertainty') WHERE segment_id = " +
                                std::to_string(segments.back().id);
        ASSERT_EQ(sqlite3_exec(db->handle(), sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
            << sqlite3_errmsg(db->handle());
      }
    }
    tx.Commit();
    ASSERT_FALSE(uncertain_.empty());
    ASSERT_FALSE(certain_.empty());
    ASSERT_FALSE(old_demo_.empty());
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  std::set<std::pair<std::string, int>> Found(const std::vector<std::string>& terms) {
    return testing::FoundSegments(db_, terms);
  }

  std::filesystem::path dir_;
  std::string db_;
  int64_t run_ = 0;
  std::set<std::pair<std::string, int>> uncertain_, certain_;
  std::string old_demo_;
  int old_index_ = -1;
};

TEST_F(UncertaintyTest, FindSelectsSegmentsByUncertainAndReadsOldRowsAsCertain) {
  EXPECT_EQ(Found({"uncertain=1"}), uncertain_);
  EXPECT_EQ(Found({"uncertain=yes"}), uncertain_);
  EXPECT_EQ(Found({"uncertain=0"}), certain_);  // the old row among them
  EXPECT_EQ(Found({"uncertain!=1"}), certain_);
  EXPECT_TRUE(certain_.count({old_demo_, old_index_}));
  auto first_demo = Found({"uncertain=1", "demo=" + old_demo_});
  EXPECT_EQ(first_demo, (std::set<std::pair<std::string, int>>{{old_demo_, 0}}));
  const CommandResult text = Run({"find", "uncertain=1"});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("uncertain"), std::string::npos) << text.out;
  const CommandResult bad = Run({"find", "uncertain~1"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("uncertain is a number"), std::string::npos) << bad.err;
  const CommandResult help = Run({"find", "--help"});
  EXPECT_NE(help.out.find("uncertain"), std::string::npos) << help.out;
}

TEST_F(UncertaintyTest, ExplainPrintsTheSentenceOnItsOwnLineAndJsonCarriesUncertain) {
  const auto& [demo, index] = *uncertain_.begin();
  const CommandResult text = Run({"explain", demo, std::to_string(index)});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("\nUncertain: Under the measured noise (4.0 mm) the margin could change sign.\n"),
            std::string::npos)
      << text.out;
  const CommandResult as_json = Run({"explain", demo, std::to_string(index), "--json"});
  ASSERT_EQ(as_json.code, 0) << as_json.err;
  EXPECT_EQ(json::parse(as_json.out)["uncertain"], true);

  const auto& [certain_demo, certain_index] = *certain_.begin();
  if (certain_demo != old_demo_ || certain_index != old_index_) {
    const CommandResult calm = Run({"explain", certain_demo, std::to_string(certain_index)});
    EXPECT_NE(calm.out.find("\nCertain: The measured noise (1.0 mm) cannot flip it.\n"), std::string::npos) << calm.out;
  }
  const CommandResult old = Run({"explain", old_demo_, std::to_string(old_index_)});
  ASSERT_EQ(old.code, 0) << old.err;
  EXPECT_NE(old.out.find("\nUncertainty: not estimated for this decision.\n"), std::string::npos) << old.out;
  const CommandResult old_json = Run({"explain", old_demo_, std::to_string(old_index_), "--json"});
  EXPECT_EQ(json::parse(old_json.out)["uncertain"], false);
}

TEST_F(UncertaintyTest, TheDecisionsExportCarriesUncertainInJsonAndCsv) {
  const std::string json_file = (dir_ / "d.json").string(), csv_file = (dir_ / "d.csv").string();
  ASSERT_EQ(Run({"export", "decisions", "--format", "json", "-o", json_file}).code, 0);
  ASSERT_EQ(Run({"export", "decisions", "--format", "csv", "-o", csv_file}).code, 0);
  std::set<std::pair<std::string, int>> from_json;
  const json exported = json::parse(testing::ReadFile(json_file));
  for (const auto& demo : exported["demos"])
    for (const auto& s : demo["segments"]) {
      ASSERT_TRUE(s.at("uncertain").is_boolean()) << s.dump();
      if (s["uncertain"].get<bool>()) from_json.emplace(demo["demo"].get<std::string>(), s["index"].get<int>());
    }
  EXPECT_EQ(from_json, uncertain_);
  // The CSV has one row per hypothesis; `uncertain` is a column of the segment's fields, before
  // `unreliable` and the hypothesis's fields.
  const std::string csv = testing::ReadFile(csv_file);
  const auto fields = [](const std::string& text) {  // RFC 4180: quoted fields may hold commas
    std::vector<std::string> out(1);
    bool quoted = false;
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '"' && quoted && i + 1 < text.size() && text[i + 1] == '"') out.back() += '"', ++i;
      else if (text[i] == '"') quoted = !quoted;
      else if (text[i] == ',' && !quoted) out.emplace_back();
      else out.back() += text[i];
    }
    return out;
  };
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = fields(line);
  const size_t column = std::find(header.begin(), header.end(), "uncertain") - header.begin();
  ASSERT_LT(column + 1, header.size()) << line;
  EXPECT_EQ(header[column + 1], "unreliable");
  std::set<std::pair<std::string, int>> from_csv;
  while (std::getline(lines, line)) {
    const std::vector<std::string> row = fields(line);
    ASSERT_EQ(row.size(), header.size()) << line;
    if (row[column] == "true") from_csv.emplace(row[2], std::stoi(row[5]));
  }
  EXPECT_EQ(from_csv, uncertain_);
}

}  // namespace
}  // namespace motive
