// The checked-in copy of the sample (samples/kitchen-mini: 4 demos of 4
// tasks with 320×240 video) imports as it is, video metadata included, and
// its ground truth matches its tasks.
#include "app/cli.h"
#include "common/mini_bundle.h"
#include "common/run_motive.h"
#include "store/database.h"

#include <gtest/gtest.h>

#include <sstream>

namespace motive {
namespace {

namespace fs = std::filesystem;

TEST(MiniSample, ImportsWithVideosAndGoalsMatchingTheTasks) {
  const fs::path bundle = fs::path(MOTIVE_SOURCE_DIR) / "samples" / "kitchen-mini";
  ASSERT_TRUE(fs::exists(bundle / "domain.json")) << bundle;
  const fs::path dir = testing::MakeTempDir("mini_sample");
  const std::string db = (dir / "mini.db").string();
  const auto imported = testing::RunInProcess({"import", bundle.string(), "--db", db, "--poses", "csv"});
  ASSERT_EQ(imported.code, 0) << imported.out + imported.err;
  auto store = Database::Open(db, Database::Mode::kReadOnly);
  const auto demos = store->ReadAllDemos();
  ASSERT_EQ(demos.size(), 4u);
  for (const auto& demo : demos) {
    const auto video = store->ReadVideo(demo.id);
    ASSERT_TRUE(video.has_value()) << demo.info.id;
    EXPECT_EQ(video->frame_count, demo.info.num_frames);
    EXPECT_EQ(video->width, 320);
    EXPECT_EQ(video->height, 240);
    // task F/step/B/storage|none ↔ goal {in(F,bowl), cooked(F), in_workspace(bowl)} (+ in_storage(B)).
    std::vector<std::string> parts;
    std::stringstream task(demo.info.task);
    for (std::string p; std::getline(task, p, '/');) parts.push_back(p);
    ASSERT_EQ(parts.size(), 4u) << demo.info.task;
    std::vector<std::string> expected = {"cooked(" + parts[0] + ")", "in(" + parts[0] + ",bowl)",
                                         "in_workspace(bowl)"};
    if (parts[3] == "storage") expected.push_back("in_storage(" + parts[2] + ")");
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(demo.info.goal, expected) << demo.info.id;
    EXPECT_EQ(demo.info.blocking_object, parts[2]);
    const PoseCounts counts = store->CountPoses(demo.id);
    EXPECT_GT(counts.MissingFraction(), 0.0);  // the tracker output has dropouts
    EXPECT_LT(counts.MissingFraction(), 0.05);
  }
}

}  // namespace
}  // namespace motive
