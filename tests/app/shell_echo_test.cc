// `motive shell --echo` reading a script: each command after its prompt,
// then its output, as a session on a terminal reads (the README's
// transcripts are made so).
#include "app/shell.h"
#include "kitchen_project.h"

#include <gtest/gtest.h>

#include <sstream>

namespace motive {
namespace {

TEST(ShellEcho, EachCommandFollowsThePromptOfItsContext) {
  const auto dir = testing::MakeTempDir("shell_echo");
  const std::string db = testing::KitchenProjectCopy(dir);
  std::istringstream script("# a comment, not echoed\n\nopen 000001\nseg 0\nwhere\n");
  std::ostringstream out, err;
  CommandEnv env;
  env.out = &out;
  env.err = &err;
  ASSERT_EQ(RunShellScript(script, db, env, /*echo=*/true), 0) << err.str();
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("motive> open 000001\n", 0), 0u) << text;
  EXPECT_NE(text.find("\nmotive 000001> seg 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nmotive 000001:0> where\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("comment"), std::string::npos) << text;
  // Without --echo only the output.
  std::istringstream again("open 000001\n");
  std::ostringstream plain;
  env.out = &plain;
  ASSERT_EQ(RunShellScript(again, db, env), 0);
  EXPECT_EQ(plain.str().find("motive>"), std::string::npos) << plain.str();
}

TEST(ShellEcho, TheFlagIsInTheShellsHelp) {
  const testing::CommandResult r = testing::RunInProcess({"shell", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--echo"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace motive
