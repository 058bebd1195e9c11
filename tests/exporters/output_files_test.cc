// OutputFiles: export files are written all together or not at all, and a
// full disk is said as such. The full disk is this process's file-size
// limit, set in a forked child (SIGXFSZ ignored, so that a write past the
// limit fails with EFBIG as a write to a full disk fails with ENOSPC).
#include "exporters/output_files.h"

#include "common/files.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;

/// Runs `write` in a child under a file-size limit of `bytes`; returns the
/// message it threw ("" when it did not throw).
std::string UnderFileSizeLimit(size_t bytes, const std::function<void()>& write) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error("pipe");
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipe_fds[0]);
    std::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit limit = {bytes, bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    std::string message;
    try {
      write();
    } catch (const std::exception& e) {
      message = e.what();
      if (message.empty()) message = "(empty message)";
    }
    ssize_t ignored = ::write(pipe_fds[1], message.data(), message.size());
    (void)ignored;
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, static_cast<size_t>(n));
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child did not end normally";
  return message;
}

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(entry.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

class OutputFilesTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir("output_files"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OutputFilesTest, WritesEveryFileAndNothingElse) {
  OutputFiles(false, true).Add((dir_ / "a" / "b" / "one.json").string(), "{}\n").Add((dir_ / "two.csv").string(), "x\n").Write();
  EXPECT_EQ(testing::ReadFile(dir_ / "a" / "b" / "one.json"), "{}\n");
  EXPECT_EQ(testing::ReadFile(dir_ / "two.csv"), "x\n");
  EXPECT_EQ(Names(dir_), (std::vector<std::string>{"a", "a/b", "a/b/one.json", "two.csv"}));
}

TEST_F(OutputFilesTest, AFullDiskLeavesNoFileNoTemporaryAndNoNewFolder) {
  const std::string small = (dir_ / "new" / "small.txt").string();
  const std::string large = (dir_ / "new" / "deeper" / "large.json").string();
  const std::string message = UnderFileSizeLimit(4096, [&] {
    OutputFiles(false, true).Add(small, "fits\n").Add(large, std::string(64 * 1024, 'x')).Write();
  });
  EXPECT_EQ(message, "disk full while writing " + large + " (the file-size limit was reached): nothing was written");
  EXPECT_TRUE(Names(dir_).empty()) << ::testing::PrintToString(Names(dir_));
}

TEST_F(OutputFilesTest, AFullDiskLeavesAnExistingFileAsItWas) {
  const std::string path = (dir_ / "decisions.json").string();
  testing::WriteFile(path, "the old export\n");
  const std::string message =
      UnderFileSizeLimit(4096, [&] { WriteOutputFile(path, std::string(64 * 1024, 'y'), /*force=*/true); });
  EXPECT_NE(message.find("disk full while writing " + path), std::string::npos) << message;
  EXPECT_EQ(testing::ReadFile(path), "the old export\n");
  EXPECT_EQ(Names(dir_), std::vector<std::string>{"decisions.json"});
}

TEST_F(OutputFilesTest, AnExistingFileIsRefusedWithoutForceBeforeAnythingIsWritten) {
  const std::string first = (dir_ / "domain.pddl").string(), second = (dir_ / "problem.pddl").string();
  testing::WriteFile(second, "mine\n");
  OutputFiles files(false);
  files.Add(first, "(define)\n");
  try {
    files.Add(second, "(define)\n");
    FAIL() << "an existing file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), second + ": exists; use --force to overwrite it");
  }
  EXPECT_EQ(Names(dir_), std::vector<std::string>{"problem.pddl"});
}

TEST_F(OutputFilesTest, AMissingFolderIsNamedUnlessFoldersAreMade) {
  const std::string path = (dir_ / "nowhere" / "goals.csv").string();
  try {
    WriteOutputFile(path, "x\n", false);
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": folder " + (dir_ / "nowhere").string() + " does not exist");
  }
}

}  // namespace
}  // namespace motive
