// CheckCommandLine (app/cli.h): a command line read as RunCommand reads it,
// running nothing: the codes RunCommand would give before running, its
// messages, and no file touched.
#include "app/cli.h"

#include "common/files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;

struct Checked {
  int code = -1;
  std::string out, err;
};

Checked Check(const std::vector<std::string>& args, CommandEnv env = {}) {
  std::ostringstream out, err;
  env.out = &out;
  env.err = &err;
  const int code = CheckCommandLine(args, env);
  return {code, out.str(), err.str()};
}

TEST(CheckCommandLine, AParsedLineIsZeroAndRunsNothing) {
  const fs::path dir = testing::MakeTempDir("check_line");
  const std::string db = (dir / "p.db").string();
  const std::string data = (dir / "kitchen").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"samples", "kitchen", "--out", data, "--no-video"},
        {"import", data, "--db", db, "--set", "filter_position_sigmas=8"},
        {"reason", "--db", db, "--set", "beta=10"},
        {"segment", "split", "000001", "2", "--at", "40", "--db", db},
        {"label", "000001", "2", "intended", "--note", "fine", "--db", db}}) {
    const Checked c = Check(args);
    EXPECT_EQ(c.code, 0) << args[0] << ": " << c.err;
    EXPECT_EQ(c.out + c.err, "") << args[0];
  }
  EXPECT_FALSE(fs::exists(data)) << "samples ran";
  EXPECT_FALSE(fs::exists(db)) << "a command opened the project file";
  fs::remove_all(dir);
}

TEST(CheckCommandLine, UsageErrorsAreTwoWithRunCommandsMessage) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"frobnicate"}, {"import"}, {"eval", "--splits", "many"}, {"eval", "--jobs", "0"},
        {"ls", "everything"}, {"info", "--json=perhaps"}, {"open", "000001"}, {}}) {
    const Checked c = Check(args);
    EXPECT_EQ(c.code, 2) << (args.empty() ? "(nothing)" : args[0]) << ": " << c.err;
    EXPECT_EQ(c.err.rfind("motive: ", 0), 0u) << c.err;
  }
}

TEST(CheckCommandLine, WhatTheShellsContextCannotFillIsAUsageError) {
  const Checked none = Check({"label", "intended"});
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(none.err,
            "motive: label: name the demo and segment (label DEMO SEG), or choose them with `open` and `seg` in the "
            "shell\nRun 'motive label --help' for usage.\n");
  CommandEnv shell;
  shell.current_demo = "000001";
  EXPECT_EQ(Check({"label", "intended"}, shell).code, 2) << "a demo, but no segment";
  shell.current_segment = 2;
  const Checked filled = Check({"label", "intended"}, shell);
  EXPECT_EQ(filled.code, 0) << filled.err;
  EXPECT_EQ(Check({"segment", "merge"}, shell).code, 0);
}

TEST(CheckCommandLine, HelpAndVersionAreZeroAndPrinted) {
  const Checked help = Check({"import", "--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("DATASET"), std::string::npos) << help.out;
  const Checked version = Check({"--version"});
  EXPECT_EQ(version.code, 0);
  EXPECT_FALSE(version.out.empty());
}

}  // namespace
}  // namespace motive
