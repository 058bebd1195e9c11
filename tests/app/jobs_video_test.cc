// --jobs of `samples kitchen` and `export video --all`: the files are the
// same bytes with one job and with two, a failing demo fails the command
// with its one line and leaves no video, and --jobs is range-checked like
// reason's.
#include "common/run_motive.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::CommandResult;
using testing::RunExecutable;

// Every file under `root` by relative path, and its bytes.
std::map<std::string, std::string> AllFiles(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).string()] = testing::ReadFile(entry.path());
  return files;
}

void ExpectSameFiles(const fs::path& expected_root, const fs::path& root) {
  const auto expected = AllFiles(expected_root), got = AllFiles(root);
  EXPECT_EQ(got.size(), expected.size()) << root;
  for (const auto& [path, bytes] : expected) {
    ASSERT_EQ(got.count(path), 1u) << path << " missing in " << root;
    EXPECT_TRUE(got.at(path) == bytes) << path << " differs in " << root;
  }
}

size_t LineCountOf(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

class JobsVideo : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir("jobs_video"); }
  void TearDown() override { fs::remove_all(dir_); }
  // A three-demo sample with 64×48 video, imported (not reasoned: the
  // overlay then draws no decisions, but the rest of it).
  std::string MakeProject(int jobs) {
    const std::string data = (dir_ / ("kitchen" + std::to_string(jobs))).string();
    const std::string db = (dir_ / ("kitchen" + std::to_string(jobs) + ".db")).string();
    const CommandResult made =
        RunExecutable({"samples", "kitchen", "--out", data, "--max-demos", "3", "--demos-per-task", "1", "--width",
                       "64", "--height", "48", "--jobs", std::to_string(jobs)},
                      dir_);
    EXPECT_EQ(made.code, 0) << made.err;
    EXPECT_THAT(made.out, HasSubstr("3 demos"));
    const CommandResult imported = RunExecutable({"import", data, "--db", db}, dir_);
    EXPECT_EQ(imported.code, 0) << imported.err;
    return db;
  }
  fs::path dir_;
};

TEST_F(JobsVideo, OneJobAndTwoWriteTheSameBytes) {
  const std::string db = MakeProject(1);
  MakeProject(2);
  ExpectSameFiles(dir_ / "kitchen1", dir_ / "kitchen2");

  std::map<int, std::string> wrote;
  for (int jobs : {1, 2}) {
    const fs::path out = dir_ / ("videos" + std::to_string(jobs));
    const CommandResult r = RunExecutable(
        {"export", "video", "--all", "--out-dir", out.string(), "--db", db, "--jobs", std::to_string(jobs)}, dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    // One line per video, in the project's order, whatever order they were made in.
    ASSERT_EQ(LineCountOf(r.err), 3u) << r.err;
    EXPECT_LT(r.err.find("000001.mp4"), r.err.find("000002.mp4"));
    EXPECT_LT(r.err.find("000002.mp4"), r.err.find("000003.mp4"));
    wrote[jobs] = r.err;
  }
  EXPECT_EQ(AllFiles(dir_ / "videos1").size(), 3u);
  ExpectSameFiles(dir_ / "videos1", dir_ / "videos2");
}

TEST_F(JobsVideo, AFailingDemoLeavesNoVideo) {
  const std::string db = MakeProject(2);
  fs::remove(dir_ / "kitchen2" / "demos" / "000002" / "rgb.mp4");
  for (const std::string jobs : {"1", "2"}) {
    const fs::path out = dir_ / ("videos" + jobs);
    const CommandResult r =
        RunExecutable({"export", "video", "--all", "--out-dir", out.string(), "--db", db, "--jobs", jobs}, dir_);
    EXPECT_EQ(r.code, 1) << jobs << " jobs";
    EXPECT_EQ(LineCountOf(r.err), 1u) << r.err;
    EXPECT_THAT(r.err, HasSubstr("export video: video "));
    EXPECT_THAT(r.err, HasSubstr("of demo 000002 is missing"));
    // Neither demo 000001's nor 000003's video, whole as they were, nor any temporary.
    EXPECT_TRUE(AllFiles(out).empty()) << jobs << " jobs left " << AllFiles(out).begin()->first;
  }
}

TEST_F(JobsVideo, JobsIsCheckedLikeReasons) {
  for (const auto& command : std::vector<std::vector<std::string>>{
           {"samples", "kitchen", "--out", (dir_ / "k").string(), "--no-video"},
           {"export", "video", "--all", "--out-dir", (dir_ / "v").string(), "--db", (dir_ / "none.db").string()},
           {"reason", "--all", "--db", (dir_ / "none.db").string()}}) {
    std::vector<std::string> args = command;
    args.insert(args.end(), {"--jobs", "0"});
    const CommandResult r = testing::RunInProcess(args);
    EXPECT_EQ(r.code, 2) << command[0];
    EXPECT_THAT(r.err, HasSubstr("--jobs: must be from 1 to 256, not 0")) << command[0];
  }
  EXPECT_FALSE(fs::exists(dir_ / "k"));
  EXPECT_FALSE(fs::exists(dir_ / "v"));
}

}  // namespace
}  // namespace motive
