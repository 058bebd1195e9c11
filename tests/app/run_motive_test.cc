// The tests' own command runners (common/run_motive.h): in this process and
// through the built binary they give the same exit codes, words reach the
// binary as they are (quotes, spaces, $), standard input is fed or is
// /dev/null, each runner leaves only its documented files in its folder, and
// CachedCommands runs its steps once and reports a failed one.
#include "common/run_motive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunExecutable;
using testing::RunInProcess;

std::vector<std::string> FileNames(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RunMotive, InProcessAndExecutableGiveTheSameExitCodes) {
  const fs::path dir = testing::MakeTempDir("run_motive");
  const std::string db = (dir / "it's a \"project\" $HOME.db").string();
  const std::vector<std::pair<std::vector<std::string>, int>> cases = {
      {{"--version"}, 0}, {{"info", "--db", db}, 1}, {{"frobnicate"}, 2}};
  for (const auto& [args, code] : cases) {
    const CommandResult in = RunInProcess(args);
    const CommandResult exe = RunExecutable(args, dir);
    EXPECT_EQ(in.code, code) << args[0] << ": " << in.err;
    EXPECT_EQ(exe.code, code) << args[0] << ": " << exe.err;
  }
  // The path reached the binary as one word, quotes and $ included.
  const CommandResult missing = RunExecutable({"info", "--db", db}, dir);
  EXPECT_NE(missing.err.find(db), std::string::npos) << missing.err;
  EXPECT_NE(RunInProcess({"info", "--db", db}).err.find(db), std::string::npos);
  EXPECT_FALSE(fs::exists(db));
  fs::remove_all(dir);
}

TEST(RunMotive, ExecutableReadsTheGivenInputOrNothing) {
  const fs::path dir = testing::MakeTempDir("run_motive_stdin");
  const std::string db = (dir / "p.db").string();
  // Without input (/dev/null) the shell has no script to run; only the two
  // output files are left.
  const CommandResult quiet = RunExecutable({"shell", "--db", db}, dir);
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(FileNames(dir), (std::vector<std::string>{"stderr.txt", "stdout.txt"}));
  // With input the shell reads it as a script, from stdin.txt.
  const CommandResult script = RunExecutable({"shell", "--db", db}, "frobnicate\n", dir);
  EXPECT_EQ(script.code, 1);
  EXPECT_NE(script.err.find("line 1: "), std::string::npos) << script.err;
  EXPECT_EQ(FileNames(dir), (std::vector<std::string>{"stderr.txt", "stdin.txt", "stdout.txt"}));
  EXPECT_EQ(testing::ReadFile(dir / "stdin.txt"), "frobnicate\n");
  fs::remove_all(dir);
}

TEST(RunMotive, CatAppendsTheSecondList) {
  EXPECT_EQ(testing::Cat({"reason", "--all"}, {"--jobs", "2"}),
            (std::vector<std::string>{"reason", "--all", "--jobs", "2"}));
  EXPECT_EQ(testing::Cat({}, {}), std::vector<std::string>{});
}

TEST(RunMotive, CachedCommandsRunTheirStepsOnceAndReportAFailedOne) {
  int calls = 0;
  const auto steps = [&calls](const fs::path&) {
    ++calls;
    return std::vector<std::vector<std::string>>{{"--version"}};
  };
  const fs::path cache = testing::CachedCommands("run_motive_probe", "the probe", steps);
  EXPECT_TRUE(fs::exists(cache / "done"));
  if (calls == 1) {
    EXPECT_FALSE(testing::ReadFile(cache / "stdout.txt").empty()) << "the version was printed";
  }
  const int before = calls;
  EXPECT_EQ(testing::CachedCommands("run_motive_probe", "the probe", steps), cache);
  EXPECT_EQ(calls, before) << "the steps ran again";

  try {
    testing::CachedCommands("run_motive_probe_failing", "the failing probe",
                            [](const fs::path&) { return std::vector<std::vector<std::string>>{{"frobnicate"}}; });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("preparing the failing probe failed (frobnicate): "), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace motive
