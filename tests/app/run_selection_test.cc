// Which run the commands that read decisions and goals show: for each demo,
// the newest complete run that covers it (reasoning one demo with other
// settings leaves the other demos on their run), --run overriding; `ls runs`
// with the demos each run covers and its parameters; the exports naming the
// run of each demo; and every command an error message suggests, followed.
#include "app/pipeline.h"
#include "app/shell.h"
#include "kitchen_project.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::RunInProcess;

/// The command a message suggests (the first one between backticks), as words without "motive".
std::vector<std::string> Suggested(const std::string& message) {
  const size_t open = message.find('`');
  const size_t close = open == std::string::npos ? open : message.find('`', open + 1);
  if (close == std::string::npos) {
    ADD_FAILURE() << "no suggested command in: " << message;
    return {};
  }
  std::vector<std::string> words = SplitCommandLine(message.substr(open + 1, close - open - 1));
  EXPECT_FALSE(words.empty());
  EXPECT_EQ(words.at(0), "motive") << message;
  words.erase(words.begin());
  return words;
}

/// Runs what `message` suggests; it must succeed.
void Follow(const std::string& message) {
  const std::vector<std::string> words = Suggested(message);
  ASSERT_FALSE(words.empty());
  const CommandResult r = RunInProcess(words);
  ASSERT_EQ(r.code, 0) << "following: " << message << "\n" << r.err;
}

/// The run each demo entry of an export names.
std::map<std::string, int64_t> RunOfEachDemo(const json& exported) {
  std::map<std::string, int64_t> runs;
  for (const auto& d : exported.at("demos")) runs[d.at("demo").get<std::string>()] = d.at("run").get<int64_t>();
  return runs;
}

/// The (demo, run) pairs of a CSV export's rows (columns run, method, demo first).
std::set<std::pair<std::string, std::string>> CsvDemoRuns(const std::string& csv) {
  std::set<std::pair<std::string, std::string>> pairs;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  EXPECT_EQ(line.rfind("run,method,demo,", 0), 0u) << line;
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    pairs.emplace(line.substr(b + 1, c - b - 1), line.substr(0, a));
  }
  return pairs;
}

class RunSelection : public ::testing::Test {
 protected:
  void SetUp() override {
    // A folder with a space: the suggested commands quote the project file.
    dir_ = testing::MakeTempDir("runs") / "a project";
    fs::create_directories(dir_);
    db_ = testing::KitchenProjectCopy(dir_);
  }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), db_); }
  /// `reason` with the tests' planner settings and `extra`.
  CommandResult Reason(std::vector<std::string> extra) {
    return Run(testing::Cat(testing::Cat({"reason"}, extra), testing::FastReasonArgs()));
  }
  /// The --db option as the messages write it.
  std::string DbOption() const { return " --db '" + db_ + "'"; }
  json Json(std::vector<std::string> args) {
    args.push_back("--json");
    const CommandResult r = Run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? json::parse(r.out) : json();
  }

  fs::path dir_;
  std::string db_;
};

TEST_F(RunSelection, ReasoningOneDemoWithOtherSettingsLeavesTheOtherDemosOnTheirRun) {
  // The issue's case: run 1 covers every demo; a second configuration on one demo.
  const CommandResult reasoned = Reason({"--demo", "000002", "--seed", "5"});
  ASSERT_EQ(reasoned.code, 0) << reasoned.err;
  ASSERT_NE(reasoned.out.find("run 2 (ours, seed 5)"), std::string::npos) << reasoned.out;

  CommandResult r = Run({"explain", "000001", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Run 1 (ours, seed 1, planner_iterations=300)."), std::string::npos) << r.out;
  r = Run({"explain", "000002", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Run 2 (ours, seed 5, planner_iterations=300)."), std::string::npos) << r.out;
  EXPECT_EQ(Json({"explain", "000003", "1"})["run"], 1);

  r = Run({"goal", "000001"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(", run 1 (ours, seed 1, planner_iterations=300)"), std::string::npos) << r.out;
  EXPECT_EQ(Json({"goal", "000002"})["run"], 2);

  // find and agreement read each demo's own run.
  const json found = Json({"find"});
  EXPECT_EQ(found["run"], 2) << "the newest run the rows read";
  EXPECT_EQ(found["runs"], json({1, 2}));
  ASSERT_EQ(found["segments"].size(), 12u);
  for (const auto& s : found["segments"])
    EXPECT_EQ(s["run"], s["demo"] == "000002" ? 2 : 1) << s.dump();
  r = Run({"find", "demo=000002"});
  EXPECT_NE(r.out.find("(decisions of run 2)"), std::string::npos) << r.out;
  r = Run({"find"});
  EXPECT_NE(r.out.find("(decisions of run 1 (000001, 000003) and run 2 (000002))"), std::string::npos) << r.out;
  ASSERT_EQ(Run({"label", "000002", "0", "unintended"}).code, 0);
  r = Run({"agreement"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("labels against the decisions of run 1 (ours, seed 1, planner_iterations=300: 000001, "
                       "000003) and run 2 (ours, seed 5, planner_iterations=300: 000002)"),
            std::string::npos)
      << r.out;
  const json agreement = Json({"agreement"});
  EXPECT_EQ(agreement["run"], 2);
  EXPECT_EQ(agreement["runs"], json({1, 2}));
  EXPECT_EQ(agreement["compared"], 1);

  // The default configuration continues run 1, as before.
  r = Reason({"--demo", "000001"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("run 1 (ours, seed 1)"), std::string::npos) << r.out;
  EXPECT_EQ(Json({"explain", "000001", "0"})["run"], 1);
}

TEST_F(RunSelection, RunOverridesTheChoiceForEveryDemo) {
  ASSERT_EQ(Reason({"--demo", "000002", "--seed", "5"}).code, 0);
  CommandResult r = Run({"explain", "000002", "0", "--run", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Run 1 (ours, seed 1"), std::string::npos) << r.out;
  EXPECT_EQ(Json({"goal", "000002", "--run", "1"})["run"], 1);
  const json found = Json({"find", "--run", "1"});
  EXPECT_EQ(found["run"], 1);
  for (const auto& s : found["segments"]) EXPECT_EQ(s["run"], 1);
  r = Run({"export", "decisions", "--run", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json exported = json::parse(r.out);
  EXPECT_EQ(exported["run"]["id"], 1);
  EXPECT_EQ(RunOfEachDemo(exported), (std::map<std::string, int64_t>{{"000001", 1}, {"000002", 1}, {"000003", 1}}));

  // Run 2 has nothing of demo 000001; the suggestion continues run 2 there.
  r = Run({"explain", "000001", "0", "--run", "2"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("explain: run 2 (ours, seed 5, planner_iterations=300) has no decision for segment 0 of demo "
                       "000001 (run `motive reason --demo 000001 --seed 5 --set planner_iterations=300" +
                       DbOption() + "`)"),
            std::string::npos)
      << r.err;
  Follow(r.err);
  EXPECT_EQ(Database::Open(db_, Database::Mode::kReadOnly)->ReadRuns().size(), 2u) << "run 2 was continued";
  r = Run({"explain", "000001", "0", "--run", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Run 2 (ours, seed 5"), std::string::npos) << r.out;
  // Run 2 now covers 000001 too and is the newer one.
  EXPECT_EQ(Json({"explain", "000001", "0"})["run"], 2);
}

TEST_F(RunSelection, ExportsNameTheRunOfEachDemo) {
  ASSERT_EQ(Reason({"--demo", "000002", "--seed", "5"}).code, 0);
  const std::map<std::string, int64_t> expected = {{"000001", 1}, {"000002", 2}, {"000003", 1}};
  CommandResult r = Run({"export", "decisions"});
  ASSERT_EQ(r.code, 0) << r.err;
  json exported = json::parse(r.out);
  EXPECT_EQ(exported["format"], "motive.decisions/1");
  EXPECT_EQ(exported["run"]["id"], 2) << "the newest run used";
  ASSERT_EQ(exported["runs"].size(), 2u);
  EXPECT_EQ(exported["runs"][0]["id"], 1);
  EXPECT_EQ(exported["runs"][1]["seed"], 5);
  EXPECT_EQ(exported["runs"][1]["params"]["planner_iterations"], 300);
  EXPECT_EQ(RunOfEachDemo(exported), expected);
  std::vector<std::string> order;
  for (const auto& d : exported["demos"]) order.push_back(d["demo"]);
  EXPECT_EQ(order, (std::vector<std::string>{"000001", "000002", "000003"}));

  r = Run({"export", "decisions", "--format", "csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CsvDemoRuns(r.out),
            (std::set<std::pair<std::string, std::string>>{{"000001", "1"}, {"000002", "2"}, {"000003", "1"}}));
  r = Run({"export", "goals"});
  ASSERT_EQ(r.code, 0) << r.err;
  exported = json::parse(r.out);
  EXPECT_EQ(exported["format"], "motive.goals/1");
  EXPECT_EQ(exported["run"]["id"], 2);
  EXPECT_EQ(RunOfEachDemo(exported), expected);
  r = Run({"export", "goals", "--format", "csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CsvDemoRuns(r.out),
            (std::set<std::pair<std::string, std::string>>{{"000001", "1"}, {"000002", "2"}, {"000003", "1"}}));
  r = Run({"export", "decisions", "--demo", "000002"});
  ASSERT_EQ(r.code, 0) << r.err;
  exported = json::parse(r.out);
  EXPECT_EQ(exported["run"]["id"], 2);
  EXPECT_EQ(RunOfEachDemo(exported), (std::map<std::string, int64_t>{{"000002", 2}}));

  r = Run({"export", "decisions", "-o", (dir_ / "decisions.json").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(3 demos, from runs 1, 2)"), std::string::npos) << r.err;
  const std::string other_kitchen = (testing::KitchenProjectCache() / "kitchen" / "domain.json").string();
  r = Run({"export", "pddl", "000002", "--env", other_kitchen, "-o", (dir_ / "pddl").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(demo 000002, run 2, "), std::string::npos) << r.err;
  EXPECT_NE(testing::ReadFile(dir_ / "pddl" / "problem.pddl").find("run 2"), std::string::npos);
}

TEST_F(RunSelection, PicturesDrawTheDecisionsOfEachDemosRun) {
  ASSERT_EQ(Reason({"--demo", "000002", "--seed", "5"}).code, 0);
  const auto render = [this](const std::string& demo, std::vector<std::string> extra) {
    const CommandResult r = Run(testing::Cat(
        {"render", demo, "--frame", "40", "--force", "-o", (dir_ / (demo + ".png")).string()}, extra));
    EXPECT_EQ(r.code, 0) << r.err;
    return r.err;
  };
  EXPECT_NE(render("000001", {}).find("(demo 000001, frame 40, run 1)"), std::string::npos);
  EXPECT_NE(render("000002", {}).find("(demo 000002, frame 40, run 2)"), std::string::npos);
  EXPECT_NE(render("000002", {"--run", "1"}).find("(demo 000002, frame 40, run 1)"), std::string::npos);
  const CommandResult r = Run({"explain", "000002", "0", "--png", (dir_ / "explain.png").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(", run 2)"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "explain.png"));
}

TEST_F(RunSelection, LsRunsShowsTheDemosEachRunCoversAndItsParameters) {
  ASSERT_EQ(Reason({"--demo", "000002", "--seed", "5", "--set", "beta=5"}).code, 0);
  CommandResult r = Run({"ls", "runs"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("demos"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3: 000001–000003  planner_iterations=300"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1: 000002         beta=5, planner_iterations=300"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run 2 parameters: {"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"beta\":5.0"), std::string::npos) << "the whole parameters\n" << r.out;
  EXPECT_NE(r.out.find("\"track_filter\":"), std::string::npos) << r.out;

  const json runs = Json({"ls", "runs"});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0]["id"], 1);
  EXPECT_EQ(runs[0]["demo_count"], 3);
  EXPECT_EQ(runs[0]["demos"], json({"000001", "000002", "000003"}));
  EXPECT_EQ(runs[1]["demos"], json({"000002"}));
  EXPECT_EQ(runs[1]["seed"], 5);
  EXPECT_EQ(runs[1]["status"], "complete");
  EXPECT_EQ(runs[1]["params"]["beta"], 5);
  EXPECT_EQ(runs[1]["params"]["planner_iterations"], 300);
  EXPECT_TRUE(runs[1]["params"].contains("track_filter"));
}

TEST_F(RunSelection, TheShellsReasonWithASessionParameterLeavesTheOtherDemosAlone) {
  const CommandResult r = testing::RunExecutable({"shell", "--db", db_},
                                                 "open 000002\nset beta 5\nreason --set planner_iterations=300 "
                                                 "--jobs 2\nexplain 000001 0\nseg 0\nexplain\nopen 000001\nseg 0\n",
                                                 dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("run 2 (ours, seed 1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Demo 000001, segment 0:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Run 1 (ours, seed 1, planner_iterations=300)."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Run 2 (ours, seed 1, beta=5, planner_iterations=300)."), std::string::npos) << r.out;
  // `seg` says whose decision it shows.
  EXPECT_NE(r.out.find("demo 000002 segment 0: "), std::string::npos) << r.out;
  const size_t second = r.out.find("demo 000002 segment 0: ");
  EXPECT_NE(r.out.find(", run 2)", second), std::string::npos) << r.out;
  const size_t first = r.out.find("demo 000001 segment 0: ");
  ASSERT_NE(first, std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", run 1)", first), std::string::npos) << r.out;

  // In the shell a suggestion names no --db, and `motive ...` runs as typed.
  const CommandResult refused = testing::RunExecutable({"shell", "--db", db_}, "explain 000001 0 --run 2\n", dir_);
  EXPECT_EQ(refused.code, 1);
  const std::string suggestion = "motive reason --demo 000001 --set beta=5 --set planner_iterations=300";
  ASSERT_NE(refused.err.find("(run `" + suggestion + "`)"), std::string::npos) << refused.err;
  const CommandResult followed =
      testing::RunExecutable({"shell", "--db", db_}, suggestion + "\nexplain 000001 0 --run 2\n", dir_);
  ASSERT_EQ(followed.code, 0) << followed.err;
  EXPECT_NE(followed.out.find("Run 2 (ours, seed 1, beta=5"), std::string::npos) << followed.out;
}

TEST_F(RunSelection, WhatTheMessagesSuggestWorksWhenFollowed) {
  // No such run.
  CommandResult r = Run({"explain", "000001", "0", "--run", "99"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no run 99 in " + db_ + " (`motive ls runs" + DbOption() + "` lists them)"),
            std::string::npos)
      << r.err;
  const std::vector<std::string> ls = Suggested(r.err);
  const CommandResult listed = RunInProcess(ls);
  ASSERT_EQ(listed.code, 0) << listed.err;
  EXPECT_NE(listed.out.find("run 1 parameters:"), std::string::npos) << listed.out;

  // A stale decision and a stale goal: the suggestion recomputes them in their run.
  ASSERT_EQ(Run({"segment", "nudge", "000002", "1", "--start", "-3"}).code, 0);
  const std::string recompute =
      "run `motive reason --demo 000002 --set planner_iterations=300" + DbOption() + "`";
  r = Run({"explain", "000002", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("STALE: the segments changed since (" + recompute + ")"), std::string::npos) << r.out;
  const std::string kitchen = (testing::KitchenProjectCache() / "kitchen" / "domain.json").string();
  const std::vector<std::string> pddl = {"export", "pddl", "000002", "--env", kitchen, "-o",
                                         (dir_ / "pddl").string(), "--force"};
  r = Run(pddl);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("is stale: segments were edited since (to update it: " + recompute + ")"), std::string::npos)
      << r.err;
  Follow(r.err);
  r = Run({"explain", "000002", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("STALE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Run 1 ("), std::string::npos) << r.out;
  r = Run(pddl);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("stale"), std::string::npos) << r.err;

  // A segment newer than the run's decisions.
  const Segment first = Database::Open(db_, Database::Mode::kReadOnly)->ReadSegments(
      Database::Open(db_, Database::Mode::kReadOnly)->ReadDemo("000001")->id)[0];
  ASSERT_EQ(Run({"segment", "split", "000001", "0", "--at", std::to_string((first.start_frame + first.end_frame) / 2)})
                .code,
            0);
  r = Run({"explain", "000001", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("explain: run 1 (ours, seed 1, planner_iterations=300) has no decision for segment 1 of demo "
                       "000001 (run `motive reason --demo 000001 --set planner_iterations=300" +
                       DbOption() + "`)"),
            std::string::npos)
      << r.err;
  Follow(r.err);
  r = Run({"explain", "000001", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Run 1 ("), std::string::npos) << r.out;

  // A reasoned demo whose segments were all deleted.
  const size_t third = [this] {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    return db->ReadSegments(db->ReadDemo("000003")->id).size();
  }();
  for (size_t i = 0; i < third; ++i) ASSERT_EQ(Run({"segment", "delete", "000003", "0"}).code, 0);
  r = Run({"explain", "000003", "0"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("explain: demo 000003 has no segments; run 1 reasoned about it (`motive segment add --help" +
                       DbOption() + "` says how to add one by hand)"),
            std::string::npos)
      << r.err;
  const CommandResult help = RunInProcess(Suggested(r.err));
  EXPECT_EQ(help.code, 0) << help.err;
  EXPECT_NE(help.out.find("--object"), std::string::npos) << help.out;

  // --run naming a run of a method that does not continue its runs: the suggestion makes a new run.
  r = Reason({"--demo", "000001", "--method", "task-predicates"});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_NE(r.out.find("run 2 (task-predicates"), std::string::npos) << r.out;
  r = Run({"explain", "000002", "0", "--run", "2"});
  EXPECT_EQ(r.code, 1);
  const std::string new_run = "`motive reason --demo 000002 --method task-predicates --set planner_iterations=300" +
                              DbOption() + "` computes it in a new run; leave out --run to see that one";
  EXPECT_NE(r.err.find("has no decision for segment 0 of demo 000002 (" + new_run + ")"), std::string::npos) << r.err;
  const CommandResult goal = Run({"goal", "000002", "--run", "2"});
  EXPECT_EQ(goal.code, 1);
  EXPECT_NE(goal.err.find("goal: run 2 (task-predicates, seed 1, planner_iterations=300) has no goal for demo 000002 (" +
                          new_run + ")"),
            std::string::npos)
      << goal.err;
  Follow(r.err);
  r = Run({"explain", "000002", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Run 3 (task-predicates, seed 1"), std::string::npos) << r.out;
  EXPECT_EQ(Json({"goal", "000002"})["run"], 3);
}

/// A project whose demos runs cover only in part.
class UncoveredDemos : public RunSelection {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("runs_uncovered") / "a project";
    fs::create_directories(dir_);
    db_ = (dir_ / "kitchen.db").string();
    const CommandResult imported = Run({"import", (testing::KitchenProjectCache() / "kitchen").string()});
    ASSERT_EQ(imported.code, 0) << imported.err;
  }
};

TEST_F(UncoveredDemos, TheSuggestedReasonCoversTheDemo) {
  ASSERT_EQ(Reason({"--demo", "000001"}).code, 0);
  // Not segmented yet: reasoning segments it, with run 1's configuration.
  CommandResult r = Run({"explain", "000002", "0"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("explain: demo 000002 has no segments yet (run `motive reason --demo 000002 --set "
                       "planner_iterations=300" +
                       DbOption() + "`, run 1's configuration)"),
            std::string::npos)
      << r.err;
  Follow(r.err);
  r = Run({"explain", "000002", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Run 1 (ours, seed 1, planner_iterations=300)."), std::string::npos) << r.out;

  // Segmented but not reasoned: every reader says so and how to reason it.
  ASSERT_EQ(Run({"segment", "--demo", "000003"}).code, 0);
  const std::string reason =
      "(run `motive reason --demo 000003 --set planner_iterations=300" + DbOption() + "`, run 1's configuration)";
  const CommandResult explain = Run({"explain", "000003", "0"});
  EXPECT_EQ(explain.code, 1);
  EXPECT_NE(explain.err.find("explain: no complete run has decisions for demo 000003 " + reason), std::string::npos)
      << explain.err;
  r = Run({"goal", "000003"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("goal: no complete run has a goal for demo 000003 " + reason), std::string::npos) << r.err;
  r = Run({"export", "goals", "--demo", "000003"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("export goals: no complete run has a goal for demo 000003 " + reason), std::string::npos)
      << r.err;
  r = Run({"export", "decisions", "--demo", "000003"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("export decisions: no complete run covers demo 000003 " + reason), std::string::npos) << r.err;
  // What reads every demo shows the rest.
  r = Run({"find"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(decisions of run 1 (000001, 000002); none for 000003)"), std::string::npos) << r.out;
  const json exported = json::parse(Run({"export", "decisions"}).out);
  EXPECT_EQ(RunOfEachDemo(exported), (std::map<std::string, int64_t>{{"000001", 1}, {"000002", 1}}));
  Follow(explain.err);
  EXPECT_EQ(Json({"explain", "000003", "0"})["run"], 1);
  EXPECT_EQ(Json({"goal", "000003"})["run"], 1);
  r = Run({"export", "decisions", "--demo", "000003"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(RunOfEachDemo(json::parse(r.out)), (std::map<std::string, int64_t>{{"000003", 1}}));
}

TEST_F(UncoveredDemos, WithoutARunWithDecisionsTheSuggestionReasonsEveryDemo) {
  // A run of goals only (final-state decides no segment).
  ASSERT_EQ(Reason({"--all", "--method", "final-state"}).code, 0);
  EXPECT_EQ(Json({"goal", "000001"})["run"], 1);
  const std::string all = "(run `motive reason --all" + DbOption() + "`)";
  CommandResult r = Run({"agreement"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("agreement: no complete run has decisions in " + db_ + " yet " + all), std::string::npos)
      << r.err;
  r = Run({"explain", "000001", "0"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("explain: no complete run has decisions for demo 000001 (run `motive reason --demo 000001" +
                       DbOption() + "`)"),
            std::string::npos)
      << r.err;
  r = Run({"agreement"});
  Follow(r.err);
  r = Run({"agreement"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("labels against the decisions of run 2 (ours, seed 1)"), std::string::npos) << r.out;
  EXPECT_EQ(Json({"explain", "000001", "0"})["run"], 2);
}

TEST_F(UncoveredDemos, WithoutAnyRunTheExportsSayHowToMakeOne) {
  CommandResult r = Run({"export", "decisions"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("export decisions: no complete run covers any demo of " + db_ + " (run `motive reason --all" +
                       DbOption() + "`)"),
            std::string::npos)
      << r.err;
  r = Run({"export", "goals"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("export goals: no complete run has a goal for any demo of " + db_), std::string::npos) << r.err;
  r = Run({"goal", "000001"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("goal: no complete run has a goal for demo 000001 (run `motive reason --demo 000001" +
                       DbOption() + "`)"),
            std::string::npos)
      << r.err;
  Follow(r.err);
  r = Run({"goal", "000001"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(", run 1 (ours, seed 1)"), std::string::npos) << r.out;
  r = Run({"export", "goals"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(RunOfEachDemo(json::parse(r.out)), (std::map<std::string, int64_t>{{"000001", 1}}));
  r = Run({"export", "decisions"});
  Follow(Run({"export", "decisions", "--demo", "000002"}).err);
  r = Run({"export", "decisions"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(RunOfEachDemo(json::parse(r.out)), (std::map<std::string, int64_t>{{"000001", 1}, {"000002", 1}}));
}

TEST(RunTexts, DemoListsAreCompactAndSuggestedCommandsReproduceTheRun) {
  EXPECT_EQ(CompactDemoList({}), "none");
  EXPECT_EQ(CompactDemoList({"000001", "000002", "000003", "000007", "000009", "000010", "kitchen_a"}),
            "000001–000003, 000007, 000009, 000010, kitchen_a");
  EXPECT_EQ(CompactDemoList({"9", "10", "0010", "0011", "0012"}), "9, 10, 0010–0012") << "one width per range";

  RunRecord run;
  run.method = "dgm";
  run.seed = 3;
  run.params_json = R"({"beta": 5.0, "planner_iterations": 2000.5, "train_tasks": ["a/b", "c"], "learned": {}})";
  EXPECT_EQ(ReasonCommandFor(&run, "000001", " --db 'my file.db'"),
            "motive reason --demo 000001 --method dgm --seed 3 --set beta=5 --train-tasks a/b,c --db 'my file.db'")
      << "a value reason would refuse (not whole) is left out";
  EXPECT_EQ(RunConfigText(run), "dgm, seed 3, beta=5, trained on a/b,c");
  run.params_json = R"({"beta": 0.1})";
  EXPECT_EQ(ReasonCommandFor(&run, "", ""), "motive reason --all --method dgm --seed 3 --set beta=0.1");
  EXPECT_EQ(ReasonCommandFor(nullptr, "it's", ""), "motive reason --demo 'it'\\''s'");
  EXPECT_EQ(SplitCommandLine(ReasonCommandFor(nullptr, "it's", "")).back(), "it's");
}

}  // namespace
}  // namespace motive
