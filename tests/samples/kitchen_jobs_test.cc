// GenerateKitchen with several jobs: the same bytes as one job (every file,
// videos included, whichever thread and EGL context made a demo), the
// progress counted once per demo, and no half-made demo left by a failure.
#include "samples/kitchen.h"

#include "common/files.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;

// Every file under `root` by relative path, and its bytes.
std::map<std::string, std::string> AllFiles(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) files[fs::relative(entry.path(), root).string()] = testing::ReadFile(entry.path());
  return files;
}

// The hidden entries of demos/ (a demo being made).
std::vector<std::string> HiddenDemos(const fs::path& root) {
  std::vector<std::string> hidden;
  for (const auto& entry : fs::directory_iterator(root / "demos"))
    if (entry.path().filename().string().front() == '.') hidden.push_back(entry.path().filename().string());
  return hidden;
}

KitchenOptions SmallVideoRun(const fs::path& out, int demos, int jobs) {
  KitchenOptions options;
  options.out_dir = out.string();
  options.max_demos = demos;
  options.demos_per_task = 1;  // demos of different tasks
  options.width = 96;
  options.height = 72;
  options.jobs = jobs;
  return options;
}

TEST(KitchenJobs, SeveralJobsWriteTheBytesOfOne) {
  const fs::path dir = testing::MakeTempDir("kitchen_jobs");
  const KitchenSummary one = GenerateKitchen(SmallVideoRun(dir / "one", 4, 1));
  // Three jobs: more contexts than llvmpipe displays (two), so two share one.
  for (int jobs : {2, 3}) {
    const fs::path out = dir / ("jobs" + std::to_string(jobs));
    const KitchenSummary several = GenerateKitchen(SmallVideoRun(out, 4, jobs));
    EXPECT_EQ(several.demos, one.demos);
    EXPECT_EQ(several.frames, one.frames);
    EXPECT_EQ(several.video_codec, one.video_codec);
    const auto expected = AllFiles(dir / "one"), got = AllFiles(out);
    ASSERT_EQ(got.size(), expected.size()) << jobs << " jobs";
    EXPECT_EQ(got.count("demos/000004/rgb.mp4"), 1u);
    for (const auto& [path, bytes] : expected) {
      ASSERT_EQ(got.count(path), 1u) << path;
      EXPECT_TRUE(got.at(path) == bytes) << path << " differs with " << jobs << " jobs";
    }
    EXPECT_TRUE(HiddenDemos(out).empty());
  }
  fs::remove_all(dir);
}

TEST(KitchenJobs, ProgressCountsEachDemoOnce) {
  const fs::path dir = testing::MakeTempDir("kitchen_jobs_progress");
  KitchenOptions options = SmallVideoRun(dir, 5, 2);
  options.no_video = true;
  std::vector<int> done;
  std::set<std::string> ids;
  GenerateKitchen(options, [&](int d, int total, const std::string& id) {
    EXPECT_EQ(total, 5);
    done.push_back(d);
    ids.insert(id);
  });
  EXPECT_EQ(done, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(ids, (std::set<std::string>{"000001", "000002", "000003", "000004", "000005"}));
  fs::remove_all(dir);
}

TEST(KitchenJobs, RefusesNoJobs) {
  KitchenOptions options = SmallVideoRun(testing::MakeTempDir("kitchen_jobs_zero"), 1, 0);
  try {
    GenerateKitchen(options);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "kitchen: jobs must be at least 1");
  }
  fs::remove_all(options.out_dir);
}

// A soft file-size limit for this process, lifted again on destruction;
// writes past it fail with EFBIG instead of a signal.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved_;
    limited.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limited);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_handler_);
  }

 private:
  rlimit saved_{};
  void (*previous_handler_)(int) = SIG_DFL;
};

// A failing demo fails the whole run with its error, naming the demo's
// folder; no half-made demo is left, and a demo of an earlier run stays
// until its replacement is whole.
TEST(KitchenJobs, AFailureLeavesNoHalfMadeDemo) {
  const fs::path dir = testing::MakeTempDir("kitchen_jobs_failure");
  KitchenOptions before = SmallVideoRun(dir, 3, 2);
  before.no_video = true;
  GenerateKitchen(before);
  const std::string old_demo = testing::ReadFile(dir / "demos" / "000001" / "demo.json");
  ASSERT_EQ(old_demo.find("rgb.mp4"), std::string::npos);

  // poses.csv and scene_gt.json are several hundred kB, the top-level files a few.
  std::string message;
  {
    const FileSizeLimit limit(100 * 1024);
    try {
      GenerateKitchen(SmallVideoRun(dir, 3, 2));
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
  }
  ASSERT_FALSE(message.empty()) << "no error";
  EXPECT_NE(message.find((dir / "demos" / "000001").string() + "/"), std::string::npos) << message;
  EXPECT_EQ(message.find(".partial"), std::string::npos) << message;
  EXPECT_TRUE(HiddenDemos(dir).empty());
  EXPECT_EQ(testing::ReadFile(dir / "demos" / "000001" / "demo.json"), old_demo);
  EXPECT_FALSE(fs::exists(dir / "demos" / "000001" / "rgb.mp4"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motive
