// `motive atoms DEMO [--frame N] [--json]` and `motive export atoms`: on the
// reasoned kitchen project, the changes of the atoms' truth in frame order
// starting with what holds at frame 0, --frame agreeing with the replay of
// the changes, agreement with the task predicates the decisions report,
// FORMATS.md's JSON shape, the CSV export and its refusals, the messages of
// bad requests, and the shell.
#include "app/shell.h"
#include "common/files.h"
#include "common/mini_import_fixture.h"
#include "kitchen_project.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcessOnDb;

/// One parsed change.
struct Change {
  int frame;
  std::string atom;
  bool value;
  bool operator==(const Change& o) const { return frame == o.frame && atom == o.atom && value == o.value; }
};

/// The fields of one CSV line (RFC 4180 quoting).
std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

using testing::SplitLines;

class AtomsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("atoms");
    db_ = testing::KitchenProjectCopy(dir_);
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    demos_ = db->ReadAllDemos();
    ASSERT_GE(demos_.size(), 2u);
  }

  CommandResult Run(const std::vector<std::string>& args) { return RunInProcessOnDb(args, db_); }

  json Json(const std::vector<std::string>& args) {
    const CommandResult r = Run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? json::parse(r.out) : json();
  }

  std::vector<Change> Changes(const std::string& demo) {
    std::vector<Change> changes;
    const json listed = Json({"atoms", demo, "--json"});
    for (const json& c : listed.at("changes"))
      changes.push_back({c.at("frame").get<int>(), c.at("atom").get<std::string>(), c.at("value").get<bool>()});
    return changes;
  }

  std::vector<std::string> AtomsAt(const std::string& demo, int frame) {
    return Json({"atoms", demo, "--frame", std::to_string(frame), "--json"}).at("atoms").get<std::vector<std::string>>();
  }

  static std::vector<std::string> Replay(const std::vector<Change>& changes, int frame) {
    std::set<std::string> atoms;
    for (const Change& c : changes) {
      if (c.frame > frame) break;
      if (c.value)
        atoms.insert(c.atom);
      else
        atoms.erase(c.atom);
    }
    return {atoms.begin(), atoms.end()};
  }

  fs::path dir_;
  std::string db_;
  std::vector<DemoRecord> demos_;
};

TEST_F(AtomsTest, TheJsonIsFormatsShapeWithChangesInFrameOrderStartingAtFrameZero) {
  for (const DemoRecord& demo : demos_) {
    const json j = Json({"atoms", demo.info.id, "--json"});
    ASSERT_TRUE(j.is_object());
    EXPECT_EQ(j.size(), 2u) << j.dump();
    EXPECT_EQ(j.at("demo"), demo.info.id);
    const json& changes = j.at("changes");
    ASSERT_TRUE(changes.is_array());
    ASSERT_FALSE(changes.empty()) << demo.info.id;
    int previous = 0;
    std::set<std::string> true_now;
    for (const json& c : changes) {
      ASSERT_EQ(c.size(), 3u) << c.dump();
      ASSERT_TRUE(c.at("frame").is_number_integer()) << c.dump();
      ASSERT_TRUE(c.at("atom").is_string()) << c.dump();
      ASSERT_TRUE(c.at("value").is_boolean()) << c.dump();
      const int frame = c.at("frame").get<int>();
      EXPECT_GE(frame, previous) << "changes in frame order";
      EXPECT_LT(frame, demo.info.num_frames);
      previous = frame;
      const std::string atom = c.at("atom").get<std::string>();
      // A change changes: an atom becomes true only when false, false only when true.
      if (c.at("value").get<bool>()) {
        EXPECT_TRUE(true_now.insert(atom).second) << atom << " at " << frame;
      } else {
        EXPECT_EQ(true_now.erase(atom), 1u) << atom << " at " << frame;
      }
      if (frame == 0) {
        EXPECT_TRUE(c.at("value").get<bool>()) << "at frame 0 atoms only become true";
      }
    }
    // What holds at frame 0 is listed at frame 0.
    std::vector<std::string> at_zero;
    for (const json& c : changes)
      if (c.at("frame") == 0) at_zero.push_back(c.at("atom"));
    EXPECT_EQ(at_zero, AtomsAt(demo.info.id, 0));
  }
}

TEST_F(AtomsTest, FrameJsonIsDemoFrameAndSortedAtoms) {
  const DemoRecord& demo = demos_[0];
  const int frame = demo.info.num_frames / 2;
  const json j = Json({"atoms", demo.info.id, "--frame", std::to_string(frame), "--json"});
  EXPECT_EQ(j.size(), 3u) << j.dump();
  EXPECT_EQ(j.at("demo"), demo.info.id);
  EXPECT_EQ(j.at("frame"), frame);
  const auto atoms = j.at("atoms").get<std::vector<std::string>>();
  EXPECT_TRUE(std::is_sorted(atoms.begin(), atoms.end()));
  EXPECT_EQ(std::set<std::string>(atoms.begin(), atoms.end()).size(), atoms.size());
}

TEST_F(AtomsTest, AtomsAtAFrameAreTheChangesReplayedUpToIt) {
  std::mt19937 random(7);
  for (const DemoRecord& demo : demos_) {
    const std::vector<Change> changes = Changes(demo.info.id);
    const int last = demo.info.num_frames - 1;
    std::set<int> frames = {0, last};
    for (const Change& c : changes) {
      frames.insert(c.frame);
      if (c.frame > 0) frames.insert(c.frame - 1);
    }
    for (int i = 0; i < 8; ++i) frames.insert(std::uniform_int_distribution<int>(0, last)(random));
    for (int frame : frames) EXPECT_EQ(AtomsAt(demo.info.id, frame), Replay(changes, frame)) << demo.info.id << " frame " << frame;
  }
}

TEST_F(AtomsTest, TheTaskPredicatesOfEachDecisionBecomeTrueOverItsSegment) {
  const json decisions = Json({"export", "decisions", "--format", "json"});
  int checked = 0;
  for (const json& d : decisions.at("demos")) {
    const std::string demo = d.at("demo");
    const std::vector<Change> changes = Changes(demo);
    const auto record = std::find_if(demos_.begin(), demos_.end(), [&](const DemoRecord& r) { return r.info.id == demo; });
    ASSERT_NE(record, demos_.end());
    const int last = record->info.num_frames - 1;
    for (const json& s : d.at("segments")) {
      const int start = s.at("start_frame"), end = s.at("end_frame");
      const std::vector<std::string> before = Replay(changes, std::max(0, start - 1));
      const std::vector<std::string> after = Replay(changes, std::min(last, end + 1));
      for (const std::string atom : s.at("task_predicates")) {
        SCOPED_TRACE(demo + " segment " + std::to_string(s.at("index").get<int>()) + " " + atom);
        EXPECT_FALSE(std::count(before.begin(), before.end(), atom)) << "false just before the segment";
        if (atom.rfind("in(", 0) == 0 || atom.rfind("cooked(", 0) == 0) {
          // Latched: becomes true (once) during or after the segment, and stays.
          const auto became = std::find_if(changes.begin(), changes.end(),
                                           [&](const Change& c) { return c.atom == atom && c.value; });
          ASSERT_NE(became, changes.end());
          EXPECT_GE(became->frame, start);
          const std::vector<std::string> at_last = Replay(changes, last);
          EXPECT_TRUE(std::count(at_last.begin(), at_last.end(), atom)) << "true at the last frame";
        } else {
          EXPECT_TRUE(std::count(after.begin(), after.end(), atom)) << "true just after the segment's end frame";
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 3) << "the decisions report task predicates";
}

TEST_F(AtomsTest, TheTextTableListsTheSameChangesGroupedByFrame) {
  const std::string demo = demos_[0].info.id;
  const std::vector<Change> changes = Changes(demo);
  const CommandResult r = Run({"atoms", demo});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = SplitLines(r.out);
  ASSERT_EQ(lines.size(), changes.size() + 3) << r.out;  // summary, header, rule, one line per change
  EXPECT_EQ(lines[0], "demo " + demo + " (frames 0–" + std::to_string(demos_[0].info.num_frames - 1) + "): " +
                          std::to_string(changes.size()) + " changes of an atom's truth");
  EXPECT_EQ(lines[1].rfind("frame  atom", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find("became"), std::string::npos);
  for (size_t i = 0; i < changes.size(); ++i) {
    std::istringstream row(lines[i + 3]);
    std::vector<std::string> words;
    for (std::string w; row >> w;) words.push_back(w);
    const bool first_of_frame = i == 0 || changes[i - 1].frame != changes[i].frame;
    const std::vector<std::string> expected =
        first_of_frame ? std::vector<std::string>{std::to_string(changes[i].frame), changes[i].atom,
                                                  changes[i].value ? "true" : "false"}
                       : std::vector<std::string>{changes[i].atom, changes[i].value ? "true" : "false"};
    EXPECT_EQ(words, expected) << lines[i + 3];
  }
  const CommandResult at = Run({"atoms", demo, "--frame", "0"});
  ASSERT_EQ(at.code, 0) << at.err;
  const std::vector<std::string> at_lines = SplitLines(at.out);
  const std::vector<std::string> atoms = AtomsAt(demo, 0);
  ASSERT_EQ(at_lines.size(), atoms.size() + 1) << at.out;
  EXPECT_EQ(at_lines[0].rfind("demo " + demo + ", frame 0 (0.00 s): " + std::to_string(atoms.size()) + " atoms true", 0),
            0u)
      << at_lines[0];
  for (size_t i = 0; i < atoms.size(); ++i) EXPECT_EQ(at_lines[i + 1], "  " + atoms[i]);
}

TEST_F(AtomsTest, TheCsvExportHasItsHeaderAndRoundTripsAgainstTheJson) {
  const std::string csv_path = (dir_ / "atoms.csv").string();
  const CommandResult r = Run({"export", "atoms", "--all", "-o", csv_path});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = SplitLines(testing::ReadFile(csv_path));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "demo,frame,atom,value");
  std::map<std::string, std::vector<Change>> from_csv;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = CsvFields(lines[i]);
    ASSERT_EQ(f.size(), 4u) << lines[i];
    ASSERT_TRUE(f[3] == "1" || f[3] == "0") << lines[i];
    from_csv[f[0]].push_back({std::stoi(f[1]), f[2], f[3] == "1"});
  }
  EXPECT_EQ(from_csv.size(), demos_.size());
  size_t rows = 0;
  for (const DemoRecord& demo : demos_) {
    EXPECT_EQ(from_csv[demo.info.id], Changes(demo.info.id)) << demo.info.id;
    rows += from_csv[demo.info.id].size();
  }
  EXPECT_EQ(r.err, "wrote " + csv_path + " (" + std::to_string(demos_.size()) + " demos, " + std::to_string(rows) +
                       " changes)\n");
  bool quoted_pair = false;
  for (const auto& line : lines) quoted_pair = quoted_pair || line.find(",\"in(") != std::string::npos;
  EXPECT_TRUE(quoted_pair) << "an in(X,C) atom, quoted for its comma";

  // One demo, on standard output without -o.
  const CommandResult one = Run({"export", "atoms", demos_[1].info.id});
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(one.out.rfind("demo,frame,atom,value\n", 0), 0u);
  EXPECT_EQ(SplitLines(one.out).size(), Changes(demos_[1].info.id).size() + 1);
}

TEST_F(AtomsTest, TheCsvExportRefusesToOverwriteWithoutForceAndNeverWritesTheProjectFile) {
  const std::string csv_path = (dir_ / "atoms.csv").string();
  testing::WriteFile(csv_path, "keep me\n");
  const CommandResult refused = Run({"export", "atoms", demos_[0].info.id, "-o", csv_path});
  EXPECT_EQ(refused.code, 1);
  EXPECT_EQ(refused.err, "error: export atoms: " + csv_path + ": exists; use --force to overwrite it\n");
  EXPECT_EQ(testing::ReadFile(csv_path), "keep me\n");
  const CommandResult forced = Run({"export", "atoms", demos_[0].info.id, "-o", csv_path, "--force"});
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(SplitLines(testing::ReadFile(csv_path)).at(0), "demo,frame,atom,value");

  const std::string before = testing::ReadFile(db_);
  const CommandResult project = Run({"export", "atoms", "--all", "-o", db_, "--force"});
  EXPECT_EQ(project.code, 1);
  EXPECT_EQ(project.err, "error: export atoms: " + db_ + " is the project file (--db " + db_ +
                             "); write the output to another file\n");
  EXPECT_EQ(testing::ReadFile(db_), before);

  const CommandResult both = Run({"export", "atoms", demos_[0].info.id, "--all"});
  EXPECT_EQ(both.code, 2) << both.err;
  const CommandResult neither = Run({"export", "atoms"});
  EXPECT_EQ(neither.code, 2);
  EXPECT_EQ(neither.err.rfind("motive: export atoms: name a demo or --all (export atoms DEMO|--all -o FILE.csv)\n", 0), 0u)
      << neither.err;
}

TEST_F(AtomsTest, BadRequestsSayWhatIsWrong) {
  const DemoRecord& demo = demos_[0];
  const int n = demo.info.num_frames;
  const CommandResult beyond = Run({"atoms", demo.info.id, "--frame", std::to_string(n)});
  EXPECT_EQ(beyond.code, 1);
  EXPECT_EQ(beyond.out, "");
  EXPECT_EQ(beyond.err, "error: atoms: frame " + std::to_string(n) + " is outside demo " + demo.info.id +
                            " (frames 0–" + std::to_string(n - 1) + ")\n");
  const CommandResult negative = Run({"atoms", demo.info.id, "--frame", "-1"});
  EXPECT_EQ(negative.code, 2);
  EXPECT_NE(negative.err.find("--frame: must be 0 or more, not -1"), std::string::npos) << negative.err;
  EXPECT_EQ(Run({"atoms", demo.info.id, "--frame", "x"}).code, 2);

  const CommandResult unknown = Run({"atoms", "nosuch"});
  EXPECT_EQ(unknown.code, 1);
  EXPECT_EQ(unknown.err, "error: atoms: no demo \"nosuch\" in " + db_ + "\n");
  const CommandResult unknown_export = Run({"export", "atoms", "nosuch"});
  EXPECT_EQ(unknown_export.code, 1);
  EXPECT_EQ(unknown_export.err, "error: export atoms: no demo \"nosuch\" in " + db_ + "\n");
  const CommandResult none = Run({"atoms"});
  EXPECT_EQ(none.code, 2);  // a usage error
  EXPECT_EQ(none.err, "motive: atoms: name the demo (atoms DEMO), or `open` one in the shell\n"
                      "Run 'motive atoms --help' for usage.\n");
}

TEST_F(AtomsTest, TheShellRunsItOnTheCurrentDemoAndCompletesIt) {
  const std::string demo = demos_[0].info.id;
  const std::string csv_path = (dir_ / "shell.csv").string();
  std::istringstream script("open " + demo + "\natoms --frame 0 --json\nexport atoms -o " + csv_path + "\n");
  std::ostringstream out, err;
  CommandEnv env;
  env.out = &out;
  env.err = &err;
  ASSERT_EQ(RunShellScript(script, db_, env), 0) << err.str();
  const std::string text = out.str();
  ASSERT_NE(text.find('{'), std::string::npos) << text;
  EXPECT_EQ(json::parse(text.substr(text.find('{'))), Json({"atoms", demo, "--frame", "0", "--json"}));
  const CommandResult cli = Run({"export", "atoms", demo});
  EXPECT_EQ(testing::ReadFile(csv_path), cli.out);

  CommandEnv fresh;
  std::vector<std::string> ids;
  for (const auto& d : demos_) ids.push_back(d.info.id);
  std::vector<std::string> offered = CompleteLine("atoms ", db_, fresh);
  std::sort(offered.begin(), offered.end());
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(offered, ids);
  EXPECT_EQ(CompleteLine("atoms " + demo + " --fr", db_, fresh), std::vector<std::string>{"--frame"});
  EXPECT_EQ(CompleteLine("export ato", db_, fresh), std::vector<std::string>{"atoms"});
  offered = CompleteLine("export atoms ", db_, fresh);
  for (const auto& id : ids) EXPECT_NE(std::find(offered.begin(), offered.end(), id), offered.end()) << id;
}

class AtomsUnsegmentedTest : public testing::MiniImportTest {
 protected:
  AtomsUnsegmentedTest() : MiniImportTest("atoms_unsegmented") {}
};

TEST_F(AtomsUnsegmentedTest, ADemoWithoutSegmentsIsReadAsRestingThroughoutWithAWarning) {
  ASSERT_EQ(Import().code, 0);
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const std::string demo = db->ReadAllDemos().at(0).info.id;
  const CommandResult r = testing::RunInProcessOnDb({"atoms", demo, "--json"}, db_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "warning: demo " + demo + " has no segments (run `motive segment --demo " + demo +
                       "`): every object is read as resting throughout\n");
  // The box's one robust pose over the whole demo lies in storage, where it spends most frames.
  const json listed = json::parse(r.out);
  EXPECT_EQ(listed.at("changes"), json::parse(R"json([
      {"frame": 0, "atom": "in_storage(cracker_box)", "value": true},
      {"frame": 0, "atom": "in_workspace(bowl)", "value": true},
      {"frame": 0, "atom": "in_workspace(tomato_soup_can)", "value": true}])json"));
}

TEST_F(AtomsUnsegmentedTest, WhatRestsInARegionAtFrameZeroIsListedThereAndTheSlideChangesItsAtoms) {
  ASSERT_EQ(Import().code, 0);
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  const DemoRecord demo = db->ReadAllDemos().at(0);
  // The box slides over frames 5..15 (too short for segmentation to find: marked by hand).
  const CommandResult added = testing::RunInProcessOnDb(
      {"segment", "add", demo.info.id, "--object", "cracker_box", "--start", "5", "--end", "15"}, db_);
  ASSERT_EQ(added.code, 0) << added.err;
  const std::vector<Segment> segments = db->ReadSegments(demo.id);
  ASSERT_EQ(segments.size(), 1u) << "the box's slide";
  const CommandResult r = testing::RunInProcessOnDb({"atoms", demo.info.id, "--json"}, db_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json expected = {{"demo", demo.info.id},
                         {"changes",
                          {{{"frame", 0}, {"atom", "in_workspace(bowl)"}, {"value", true}},
                           {{"frame", 0}, {"atom", "in_workspace(cracker_box)"}, {"value", true}},
                           {{"frame", 0}, {"atom", "in_workspace(tomato_soup_can)"}, {"value", true}},
                           {{"frame", segments[0].start_frame}, {"atom", "in_workspace(cracker_box)"}, {"value", false}},
                           {{"frame", segments[0].end_frame + 1}, {"atom", "in_storage(cracker_box)"}, {"value", true}}}}};
  EXPECT_EQ(json::parse(r.out), expected);
  // The demo id and frame first, as FORMATS.md writes them.
  EXPECT_EQ(r.out.rfind("{\n  \"demo\": \"" + demo.info.id + "\",\n  \"changes\": [\n    {\n      \"frame\": 0,", 0), 0u)
      << r.out;
}

}  // namespace
}  // namespace motive
