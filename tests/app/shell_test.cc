// motive shell driven through standard-input scripts (the built binary with
// a pipe, as a user's `motive shell --db F < cmds.txt`): context commands,
// what it prints, exit status, errors that do not stop the script, session
// parameters, and what lands in the project file. Also the line splitter,
// the completion candidates the interactive shell offers, and the one command
// table the shell's verbs, help, completion and context defaults read.
#include "app/shell.h"
#include "kitchen_project.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <set>
#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;

class ShellTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("shell");
    db_ = testing::KitchenProjectCopy(dir_);
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    demos_ = db->ReadAllDemos();
    ASSERT_GE(demos_.size(), 2u);
    segments_ = db->ReadSegments(demos_[0].id);
    ASSERT_GE(segments_.size(), 3u);
    domain_ = db->ReadDomain();
  }
  CommandResult Script(const std::string& text) {
    return testing::RunExecutable({"shell", "--db", db_}, text, dir_);
  }
  std::string Demo() const { return demos_[0].info.id; }
  std::string Name(int obj_id) const { return domain_.FindObjectById(obj_id)->name; }

  fs::path dir_;
  std::string db_;
  std::vector<DemoRecord> demos_;
  std::vector<Segment> segments_;
  Domain domain_;
};

TEST_F(ShellTest, ContextCommandsLetCommandsLeaveOutTheDemoAndSegment) {
  const Segment s = segments_[1];
  const CommandResult r = Script("# a comment\n\nopen " + Demo() + "\nseg 1\nexplain\nsegment nudge --end -1\n" +
                                 "label unintended --note \"moved out of the way\"\nwhere\nquit\nls demos\n");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("motive>"), std::string::npos) << "no prompts when reading a script";
  EXPECT_NE(r.out.find("demo " + Demo()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("demo " + Demo() + " segment 1: " + Name(s.obj_id)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Demo " + Demo() + ", segment 1:"), std::string::npos) << "explain used the context\n" << r.out;
  EXPECT_NE(r.out.find("segment  1\n"), std::string::npos) << r.out;
  // `quit` ended the script: ls did not run.
  EXPECT_EQ(r.out.find("missing %"), std::string::npos) << r.out;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  EXPECT_EQ(db->ReadSegmentById(s.id)->end_frame, s.end_frame - 1);
  const auto label = db->ReadLabel(s.id);
  ASSERT_TRUE(label);
  EXPECT_EQ(label->judgement, "unintended");
  EXPECT_EQ(label->note, "moved out of the way");
  EXPECT_EQ(db->ReadEdits().size(), 2u);
}

TEST_F(ShellTest, AnErrorIsReportedWithItsLineAndTheScriptGoesOn) {
  const CommandResult r = Script("open " + Demo() + "\nseg 99\nfrobnicate\nsegment set --start 5 --end 2\n"
                                 "label 0 intended\nopen 'unterminated\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("line 2: error: seg: demo " + Demo() + " has " + std::to_string(segments_.size()) + " segments"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("line 3: motive: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 4: motive: segment set: name the segment"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 6: error: unterminated ' quote"), std::string::npos) << r.err;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  EXPECT_EQ(db->ReadLabel(segments_[0].id)->judgement, "intended") << "line 5 ran after the errors";
  EXPECT_EQ(db->ReadEdits().size(), 1u);
}

TEST_F(ShellTest, EditsSurviveClosingTheShell) {
  ASSERT_EQ(Script("segment nudge " + Demo() + " 0 --end -2\nlabel " + Demo() + " 2 unsure\n").code, 0);
  const CommandResult second = Script("history\nundo\nundo\nundo\n");
  EXPECT_EQ(second.code, 1) << "the third undo has nothing left";
  EXPECT_NE(second.out.find("segment.nudge"), std::string::npos) << second.out;
  EXPECT_NE(second.out.find("undid edit 2 (label)"), std::string::npos) << second.out;
  EXPECT_NE(second.out.find("undid edit 1 (segment.nudge)"), std::string::npos) << second.out;
  EXPECT_NE(second.err.find("line 4: error: undo: nothing to undo"), std::string::npos) << second.err;
  auto db = Database::Open(db_, Database::Mode::kReadOnly);
  EXPECT_EQ(db->ReadSegmentById(segments_[0].id)->end_frame, segments_[0].end_frame);
  EXPECT_FALSE(db->ReadLabel(segments_[2].id));
}

TEST_F(ShellTest, SessionParametersArePassedToReason) {
  // The project was reasoned with planner_iterations=300; the same value set
  // in the session reuses that run (nothing to compute).
  const CommandResult r = Script("set planner_iterations 300\nshow params\nreason --all --jobs 2 --json\n"
                                 "set beta -4\nset no_such_param 1\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("planner_iterations = 300"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("300 *"), std::string::npos) << r.out;
  const size_t key = r.out.find("\"reused_run\"");
  ASSERT_NE(key, std::string::npos) << r.out;
  const size_t brace = r.out.rfind('{', key);
  const json report = json::parse(r.out.substr(brace, r.out.find('}', brace) - brace + 1));
  EXPECT_EQ(report["run"], 1);
  EXPECT_EQ(report["reused_run"], true);
  EXPECT_EQ(report["segments_recomputed"], 0);
  EXPECT_NE(r.err.find("line 4: error: --set beta=-4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 5: error: --set no_such_param=1"), std::string::npos) << r.err;
}

TEST_F(ShellTest, FindThenNextStepsThroughTheResult) {
  const std::string object = Name(segments_[0].obj_id);
  int expected = 0;
  {
    auto db = Database::Open(db_, Database::Mode::kReadOnly);
    for (const auto& demo : demos_)
      for (const auto& s : db->ReadSegments(demo.id)) expected += s.obj_id == segments_[0].obj_id ? 1 : 0;
  }
  std::string script = "find object=" + object + "\n";
  for (int i = 0; i <= expected; ++i) script += "next\n";
  script += "where\n";
  const CommandResult r = Script(script);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(expected) + " segment"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[1/" + std::to_string(expected) + "] demo " + Demo() + " segment 0: " + object), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("[" + std::to_string(expected) + "/" + std::to_string(expected) + "]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("end of the find result"), std::string::npos) << r.out;
  const CommandResult none = Script("next\n");
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("no find result yet"), std::string::npos) << none.err;
}

TEST_F(ShellTest, ShellInsideTheShellIsRefused) {
  const CommandResult r = Script("shell\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("already in the shell"), std::string::npos) << r.err;
}

TEST(SplitCommandLine, QuotesEscapesAndComments) {
  EXPECT_EQ(SplitCommandLine("  label 000001 3   intended "),
            (std::vector<std::string>{"label", "000001", "3", "intended"}));
  EXPECT_EQ(SplitCommandLine("label --note \"a \\\"big\\\" push\" x"),
            (std::vector<std::string>{"label", "--note", "a \"big\" push", "x"}));
  EXPECT_EQ(SplitCommandLine("find 'task~in_storage(cracker box)' # the rest"),
            (std::vector<std::string>{"find", "task~in_storage(cracker box)"}));
  EXPECT_EQ(SplitCommandLine("a\\ b c#d ''"), (std::vector<std::string>{"a b", "c#d", ""}));
  EXPECT_TRUE(SplitCommandLine("# only a comment").empty());
  EXPECT_THROW(SplitCommandLine("open \"000001"), CommandError);
  // Shell syntax is not special: nothing is run.
  EXPECT_EQ(SplitCommandLine("ls; rm -rf x | y"), (std::vector<std::string>{"ls;", "rm", "-rf", "x", "|", "y"}));
}

bool Has(const std::vector<std::string>& v, const std::string& item) {
  return std::find(v.begin(), v.end(), item) != v.end();
}

TEST_F(ShellTest, CompletionOffersCommandsOptionsDemosSegmentsAndParameters) {
  CommandEnv env;
  EXPECT_EQ(CompleteLine("expl", db_, env), (std::vector<std::string>{"explain"}));
  const auto se = CompleteLine("se", db_, env);
  EXPECT_TRUE(Has(se, "segment") && Has(se, "seg") && Has(se, "set")) << se.size();
  EXPECT_EQ(CompleteLine("segment nu", db_, env), (std::vector<std::string>{"nudge"}));
  const auto nudge_options = CompleteLine("segment nudge --e", db_, env);
  EXPECT_TRUE(Has(nudge_options, "--end")) << nudge_options.size();
  const auto reason_options = CompleteLine("reason --se", db_, env);
  EXPECT_TRUE(Has(reason_options, "--seed") && Has(reason_options, "--set"));
  EXPECT_EQ(CompleteLine("reason --set planner_it", db_, env), (std::vector<std::string>{"planner_iterations="}));
  EXPECT_EQ(CompleteLine("set planner_it", db_, env), (std::vector<std::string>{"planner_iterations"}));
  const auto demos = CompleteLine("open ", db_, env);
  EXPECT_EQ(demos.size(), demos_.size());
  EXPECT_TRUE(Has(demos, Demo()));
  const auto indices = CompleteLine("explain " + Demo() + " ", db_, env);
  EXPECT_EQ(indices.size(), segments_.size());
  EXPECT_TRUE(Has(indices, "0"));
  env.current_demo = Demo();
  EXPECT_EQ(CompleteLine("seg ", db_, env).size(), segments_.size());
  const auto judgements = CompleteLine("label " + Demo() + " 1 un", db_, env);
  EXPECT_EQ(judgements, (std::vector<std::string>{"unintended", "unsure"}));
  const std::string object = Name(segments_[0].obj_id);
  EXPECT_TRUE(Has(CompleteLine("find object=" + object.substr(0, 3), db_, env), "object=" + object));
  EXPECT_TRUE(Has(CompleteLine("segment add --object " + object.substr(0, 3), db_, env), object));
  EXPECT_TRUE(CompleteLine("frobnicate --x", db_, env).empty());
}

TEST_F(ShellTest, HelpListsTheCommandsAndTheShellVerbsFromTheTable) {
  const CommandResult r = Script("help\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const size_t shell = r.out.find("in the shell:");
  ASSERT_NE(shell, std::string::npos) << r.out;
  EXPECT_LT(r.out.find("label "), shell) << r.out;
  for (const char* row : {"open DEMO", "seg N", "frame N", "context | where", "set NAME VALUE", "show params", "next",
                          "help [COMMAND]", "quit | exit"})
    EXPECT_NE(r.out.find(row, shell), std::string::npos) << row << "\n" << r.out;
  EXPECT_EQ(r.out.find("\nshell "), std::string::npos) << r.out;
}

TEST(CommandTable, EachNameIsDeclaredOnceAndShellVerbsStayInTheShell) {
  std::set<std::string> names;
  for (const auto& spec : CommandTable()) {
    EXPECT_TRUE(names.insert(spec.name).second) << spec.name;
    for (const auto& alias : spec.aliases) EXPECT_TRUE(names.insert(alias).second) << alias;
    EXPECT_EQ(spec.shell_only, static_cast<bool>(spec.shell_run)) << spec.name;
    EXPECT_EQ(!spec.shell_only, static_cast<bool>(spec.setup)) << spec.name;
  }
  for (const char* verb :
       {"open", "seg", "frame", "context", "where", "set", "unset", "show", "next", "help", "quit", "exit"}) {
    const CommandSpec* spec = FindCommand(verb);
    ASSERT_TRUE(spec) << verb;
    EXPECT_TRUE(spec->shell_only) << verb;
  }
  CommandEnv env;
  std::ostringstream out, err;
  env.out = &out;
  env.err = &err;
  EXPECT_EQ(RunCommand({"open", "000001"}, env), 2) << "not a command of the command line";
  EXPECT_EQ(FindCommand("label")->args.size(), 3u);
  EXPECT_EQ(FindCommand("segment")->verb_args.at("nudge").size(), 2u);
}

TEST(CommandTable, ContextDefaultsFillTheLeadingPositionals) {
  using Words = std::vector<std::string>;
  CommandEnv env;
  env.current_demo = "000001";
  env.current_segment = 2;
  EXPECT_EQ(WithContextDefaults({"label", "unintended", "--note", "x"}, env),
            (Words{"label", "000001", "2", "unintended", "--note", "x"}));
  EXPECT_EQ(WithContextDefaults({"label", "1", "intended"}, env), (Words{"label", "000001", "1", "intended"}));
  EXPECT_EQ(WithContextDefaults({"label", "000002", "1", "intended"}, env),
            (Words{"label", "000002", "1", "intended"}));
  EXPECT_EQ(WithContextDefaults({"segment", "--db", "f", "nudge", "--end", "-1"}, env),
            (Words{"segment", "--db", "f", "nudge", "000001", "2", "--end", "-1"}));
  EXPECT_EQ(WithContextDefaults({"segment", "add", "--object", "bowl"}, env),
            (Words{"segment", "add", "000001", "--object", "bowl"}));
  EXPECT_EQ(WithContextDefaults({"segment", "--all"}, env), (Words{"segment", "--all"}));
  EXPECT_EQ(WithContextDefaults({"history"}, env), (Words{"history"})) << "history's DEMO is a filter";
  const auto message = [&env](const Words& words) {
    try {
      WithContextDefaults(words, env);
    } catch (const CommandError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  env.current_segment = -1;
  EXPECT_EQ(message({"segment", "merge"}),
            "segment merge: name the segment (segment merge DEMO SEG), or choose one with `seg N` in the shell");
  EXPECT_EQ(message({"segment", "merge", "1"}), "no error");
  env.current_demo.clear();
  EXPECT_EQ(message({"label", "intended"}),
            "label: name the demo and segment (label DEMO SEG), or choose them with `open` and `seg` in the shell");
  EXPECT_EQ(message({"segment", "add", "--object", "bowl"}),
            "segment add: name the demo (segment add DEMO), or `open` one in the shell");
}

TEST_F(ShellTest, CompletionFollowsTheDeclaredArgumentKinds) {
  CommandEnv env;
  EXPECT_EQ(CompleteLine("show ", db_, env), (std::vector<std::string>{"params", "context"}));
  EXPECT_EQ(CompleteLine("ls ", db_, env), (std::vector<std::string>{"demos", "runs", "segments"}));
  EXPECT_EQ(CompleteLine("ls segments ", db_, env).size(), demos_.size());
  EXPECT_TRUE(Has(CompleteLine("help la", db_, env), "label"));
  EXPECT_TRUE(CompleteLine("import ", db_, env).empty()) << "a path: readline completes file names";
  EXPECT_EQ(CompleteLine("find decision=mo", db_, env), (std::vector<std::string>{"decision=motion"}));
  EXPECT_TRUE(Has(CompleteLine("find decision=motion ", db_, env), "margin=")) << "find takes any number of terms";
  EXPECT_TRUE(Has(CompleteLine("w", db_, env), "where")) << "aliases complete too";
  env.current_demo = Demo();
  const auto label = CompleteLine("label ", db_, env);
  EXPECT_TRUE(Has(label, Demo()) && Has(label, "0") && Has(label, "intended")) << label.size();
  EXPECT_EQ(CompleteLine("label 1 ", db_, env), (std::vector<std::string>{"intended", "unintended", "unsure"}));
  EXPECT_EQ(CompleteLine("segment --db " + db_ + " merge " + Demo() + " ", db_, env).size(), segments_.size());
}

}  // namespace
}  // namespace motive
