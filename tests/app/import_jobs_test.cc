// motive import --jobs: demos are read, checked and filtered in parallel, and
// the project file is the same whatever the number of jobs; a failing import
// reports the first bad demo in id order, as one read at a time did, and
// leaves the project as it was.
#include "common/mini_import_fixture.h"
#include "common/sqlite_query.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;

/// ProjectContent without the moments it was written (created_at, imported_at).
std::string ContentWithoutTimes(const std::string& db) {
  static const std::regex kTime("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z");
  return std::regex_replace(testing::ProjectContent(db), kTime, "TIME");
}

class ImportJobsTest : public testing::MiniImportTest {
 protected:
  ImportJobsTest() : MiniImportTest("import_jobs") {}
  void SetUp() override {
    MiniImportTest::SetUp();
    fs::remove_all(bundle_);
    testing::WriteMiniBundle(bundle_, kDemos, 40);
  }
  /// Demo `id`'s scene_gt.json with `from` replaced by `to` (the first one).
  void Damage(const std::string& id, const std::string& from, const std::string& to) {
    const fs::path path = bundle_ / "demos" / id / "scene_gt.json";
    std::string text = testing::ReadFile(path);
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    testing::WriteFile(path, text);
  }
  static constexpr int kDemos = 12;
};

TEST_F(ImportJobsTest, TheProjectIsTheSameWhateverTheJobs) {
  for (const std::string poses : {"gt", "csv"}) {
    SCOPED_TRACE(poses);
    std::string first_content, first_out;
    for (const std::string jobs : {"1", "3", "8"}) {
      const std::string db = (dir_ / ("jobs" + jobs + poses + ".db")).string();
      const CommandResult r =
          testing::RunInProcess({"import", bundle_.string(), "--db", db, "--poses", poses, "--jobs", jobs});
      ASSERT_EQ(r.code, 0) << r.err;
      std::string out = r.out;
      out.replace(out.find(db), db.size(), "DB");
      const std::string content = ContentWithoutTimes(db);
      EXPECT_NE(content.find("000012"), std::string::npos);
      if (first_content.empty()) {
        first_content = content;
        first_out = out;
        continue;
      }
      EXPECT_EQ(content, first_content) << "--jobs " << jobs << " wrote another project than --jobs 1";
      EXPECT_EQ(out, first_out);
    }
  }
}

TEST_F(ImportJobsTest, TheFirstBadDemoInIdOrderIsReportedAndNothingChanges) {
  // Two bad demos: the later one fails sooner (at its first frame), the earlier one at its last.
  Damage("000004", "\"39\":", "\"40\":");
  Damage("000010", "\"obj_id\":2", "\"obj_id\":99");
  // A project that has a demo already, and no project at all: neither changes.
  const std::string db = (dir_ / "existing.db").string();
  const fs::path one = dir_ / "one";
  testing::WriteMiniBundle(one, 1, 40);
  ASSERT_EQ(testing::RunInProcess({"import", one.string(), "--db", db}).code, 0);
  const std::string before = ContentWithoutTimes(db);
  for (const std::string jobs : {"1", "2", "8"}) {
    SCOPED_TRACE("--jobs " + jobs);
    const CommandResult r = testing::RunInProcess({"import", bundle_.string(), "--db", db, "--jobs", jobs});
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, "error: " + bundle_.string() +
                         "/demos/000004/scene_gt.json: frame \"40\" is outside 0..39 (num_frames 40 in "
                         "demo.json)\n");
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(ContentWithoutTimes(db), before);
    const std::string fresh = (dir_ / ("fresh" + jobs + ".db")).string();
    EXPECT_EQ(testing::RunInProcess({"import", bundle_.string(), "--db", fresh, "--jobs", jobs}).err, r.err);
    EXPECT_FALSE(fs::exists(fresh));
  }
}

TEST_F(ImportJobsTest, JobsOutsideOneTo256IsAUsageError) {
  for (const std::string jobs : {"0", "257", "two"}) {
    const CommandResult r = Import({"--jobs", jobs});
    EXPECT_EQ(r.code, 2) << jobs;
    EXPECT_NE(r.err.find("--jobs"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db_));
  }
}

}  // namespace
}  // namespace motive
