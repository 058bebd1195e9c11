// The text tables people read: every column has a header, every cell starts
// where its header does, and counts agree with their nouns.
#include "app/table.h"
#include "common/files.h"
#include "kitchen_project.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

using testing::CommandResult;

using testing::SplitLines;

/// Display column of each byte offset's character (UTF-8: count code points).
size_t ColumnOf(const std::string& line, size_t byte) {
  size_t column = 0;
  for (size_t i = 0; i < byte && i < line.size(); ++i) column += (static_cast<unsigned char>(line[i]) & 0xC0) != 0x80;
  return column;
}

/// The display columns where the dash runs of a table's rule line start.
std::vector<size_t> RuleColumns(const std::string& rule) {
  std::vector<size_t> starts;
  for (size_t i = 0; i < rule.size(); ++i)
    if (rule[i] == '-' && (i == 0 || rule[i - 1] == ' ')) starts.push_back(i);
  return starts;
}

/// Checks the table whose header line is `lines[h]`: one rule run per header
/// word (no column without a header), each header word starting at its run.
void ExpectHeaderedColumns(const std::vector<std::string>& lines, size_t h) {
  ASSERT_LT(h + 1, lines.size());
  const std::string& header = lines[h];
  const std::string& rule = lines[h + 1];
  const std::vector<size_t> runs = RuleColumns(rule);
  ASSERT_FALSE(runs.empty()) << rule;
  EXPECT_EQ(rule.back(), '-') << "the rule ends in a column without dashes: '" << rule << "'";
  for (size_t run : runs) {
    const size_t at = run;  // the rule is ASCII: byte = column
    size_t byte = 0;
    while (byte < header.size() && ColumnOf(header, byte) < at) ++byte;
    ASSERT_LT(byte, header.size()) << "column at " << at << " has no header: '" << header << "'";
    EXPECT_NE(header[byte], ' ') << "column at " << at << " has no header: '" << header << "'";
    if (byte > 0) {
      EXPECT_EQ(header[byte - 1], ' ') << "header misaligned at " << at << ": '" << header << "'";
    }
  }
}

TEST(Counted, SaysOneThingAndManyThings) {
  EXPECT_EQ(Counted(1, "task"), "1 task");
  EXPECT_EQ(Counted(0, "task"), "0 tasks");
  EXPECT_EQ(Counted(24, "task"), "24 tasks");
  EXPECT_EQ(Counted(2, "match", "matches"), "2 matches");
}

TEST(Table, EveryColumnHasAHeaderAndCellsStartUnderIt) {
  Table table({"demo", "label", "note"});
  table.AddRow({"000002", "unintended", ""});
  table.AddRow({"000003", "intended", "looks right — moved twice"});
  std::ostringstream out;
  table.Print(out);
  const auto lines = SplitLines(out.str());
  ASSERT_EQ(lines.size(), 4u);
  ExpectHeaderedColumns(lines, 0);
  EXPECT_EQ(ColumnOf(lines[3], lines[3].find("looks")), ColumnOf(lines[0], lines[0].find("note")));
}

class TablesOnTheKitchen : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("tables");
    db_ = testing::KitchenProjectCopy(dir_);
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  std::filesystem::path dir_;
  std::string db_;
};

TEST_F(TablesOnTheKitchen, FindNamesItsFlagsColumn) {
  ASSERT_EQ(Run({"segment", "nudge", "000001", "0", "--start", "+1"}).code, 0);
  const CommandResult r = Run({"find", "stale=1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = SplitLines(r.out);
  ASSERT_GE(lines.size(), 3u) << r.out;
  EXPECT_NE(lines[0].find("flags"), std::string::npos) << lines[0];
  ExpectHeaderedColumns(lines, 0);
  EXPECT_EQ(ColumnOf(lines[2], lines[2].find("stale")), ColumnOf(lines[0], lines[0].find("flags"))) << r.out;
}

TEST_F(TablesOnTheKitchen, AgreementDisagreementsAlignLabelAndNote) {
  // A label that disagrees with the decision, with a note, and one without.
  const CommandResult decisions = Run({"find", "--json"});
  ASSERT_EQ(decisions.code, 0) << decisions.err;
  int labelled = 0;
  const nlohmann::json listed = nlohmann::json::parse(decisions.out);
  for (const auto& s : listed.at("segments")) {
    const std::string decision = s.at("decision").is_string() ? s.at("decision").get<std::string>() : "";
    if (decision != "task" && decision != "motion") continue;
    const std::string wrong = decision == "task" ? "unintended" : "intended";
    std::vector<std::string> args = {"label", s.at("demo").get<std::string>(), std::to_string(s.at("segment").get<int>()),
                                     wrong};
    if (labelled == 0) args.insert(args.end(), {"--note", "moved twice"});
    ASSERT_EQ(Run(args).code, 0);
    if (++labelled == 2) break;
  }
  ASSERT_EQ(labelled, 2) << decisions.out.substr(0, 2000);
  const CommandResult r = Run({"agreement"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = SplitLines(r.out);
  size_t header = lines.size();
  for (size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind("demo", 0) == 0) header = i;
  ASSERT_LT(header, lines.size()) << r.out;
  ExpectHeaderedColumns(lines, header);
  bool found_note = false;
  for (size_t i = header + 2; i < lines.size(); ++i)
    if (const size_t at = lines[i].find("moved twice"); at != std::string::npos) {
      found_note = true;
      EXPECT_EQ(ColumnOf(lines[i], at), ColumnOf(lines[header], lines[header].find("note"))) << r.out;
    }
  EXPECT_TRUE(found_note) << r.out;
}

TEST_F(TablesOnTheKitchen, InfoCountsTasksInTheRightNumber) {
  const CommandResult r = Run({"info"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("demos    3 (3 tasks, "), std::string::npos) << r.out;
  // A project of one task says "1 task", not "1 tasks".
  const std::string data = (dir_ / "one").string(), one = (dir_ / "one.db").string();
  ASSERT_EQ(testing::RunInProcess({"samples", "kitchen", "--out", data, "--no-video", "--demos-per-task", "1",
                                   "--max-demos", "1"})
                .code,
            0);
  ASSERT_EQ(testing::RunInProcess({"import", data, "--db", one}).code, 0);
  const CommandResult single = testing::RunInProcess({"info", "--db", one});
  ASSERT_EQ(single.code, 0) << single.err;
  EXPECT_NE(single.out.find("demos    1 (1 task, "), std::string::npos) << single.out;
  EXPECT_EQ(single.out.find("1 tasks"), std::string::npos) << single.out;
}

}  // namespace
}  // namespace motive
