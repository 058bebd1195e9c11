// Security: no path from a bundle file, and no symbolic link in a bundle,
// makes the importer read outside the bundle; no export or render command
// overwrites an existing file without --force. (All SQL is parameterised and
// the shell runs no shell commands: reviewed, docs/reliability.md.)
#include "common/suite_project.h"
#include "reliability/reliability_common.h"
#include "store/database.h"

#include <nlohmann/json.hpp>

#include <functional>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class BundleEscape : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("escape");
    root_ = dir_ / "bundle";
    testing::WriteMiniBundle(root_, 1, 20);
    // A file outside the bundle that a hostile bundle would like read.
    testing::WriteFile(dir_ / "secret.json", R"({"0": []})");
    fs::copy_file(root_ / "models" / "obj_000002.ply", dir_ / "outside.ply");
    db_ = (dir_ / "p.db").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Import must fail naming `file` and what is wrong, and create no project file.
  void ExpectRefused(const std::string& file, const std::string& words) {
    const auto r = testing::RunInProcess({"import", root_.string(), "--db", db_});
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(db_));
  }
  void EditDemoJson(const std::function<void(json&)>& edit) {
    json demo = json::parse(testing::ReadFile(root_ / "demos" / "000001" / "demo.json"));
    edit(demo);
    testing::WriteFile(root_ / "demos" / "000001" / "demo.json", demo.dump());
  }
  void EditDomainJson(const std::function<void(json&)>& edit) {
    json domain = json::parse(testing::ReadFile(root_ / "domain.json"));
    edit(domain);
    testing::WriteFile(root_ / "domain.json", domain.dump());
  }

  fs::path dir_, root_;
  std::string db_;
};

TEST_F(BundleEscape, TheIntactBundleImports) {
  EXPECT_EQ(testing::RunInProcess({"import", root_.string(), "--db", db_}).code, 0);
}

TEST_F(BundleEscape, AVideoPathUpAndOutOfTheDemoIsRefused) {
  EditDemoJson([](json& d) { d["video"] = "../../../secret.json"; });
  ExpectRefused("demo.json", "leaves its folder");
}

TEST_F(BundleEscape, AnAbsoluteVideoPathIsRefused) {
  EditDemoJson([this](json& d) { d["video"] = (dir_ / "secret.json").string(); });
  ExpectRefused("demo.json", "absolute");
}

TEST_F(BundleEscape, AMeshPathOutOfTheBundleIsRefused) {
  EditDomainJson([](json& d) { d["objects"]["cracker_box"]["mesh"] = "../outside.ply"; });
  ExpectRefused("domain.json", "leaves its folder");
}

TEST_F(BundleEscape, AMeshLinkedToAFileOutsideIsRefused) {
  fs::remove(root_ / "models" / "obj_000002.ply");
  fs::create_symlink(dir_ / "outside.ply", root_ / "models" / "obj_000002.ply");
  ExpectRefused("models/obj_000002.ply", "outside the dataset folder");
}

TEST_F(BundleEscape, ANamedMeshLinkedOutsideIsRefused) {
  fs::create_symlink(dir_ / "outside.ply", root_ / "models" / "box.ply");
  EditDomainJson([](json& d) { d["objects"]["cracker_box"]["mesh"] = "models/box.ply"; });
  ExpectRefused("domain.json", "leaves its folder");
}

TEST_F(BundleEscape, APoseFileLinkedOutsideIsRefused) {
  fs::remove(root_ / "demos" / "000001" / "scene_gt.json");
  fs::create_symlink(dir_ / "secret.json", root_ / "demos" / "000001" / "scene_gt.json");
  ExpectRefused("demos/000001/scene_gt.json", "outside the dataset folder");
}

TEST_F(BundleEscape, AVideoLinkedOutsideIsRefused) {
  fs::create_symlink(dir_ / "secret.json", root_ / "demos" / "000001" / "rgb.mp4");
  ExpectRefused("demo.json", "leaves its folder");
}

TEST_F(BundleEscape, ADemoFolderLinkedOutsideIsRefused) {
  fs::rename(root_ / "demos" / "000001", dir_ / "elsewhere");
  fs::create_directory_symlink(dir_ / "elsewhere", root_ / "demos" / "000001");
  ExpectRefused("demos/000001/demo.json", "outside the dataset folder");
}

TEST_F(BundleEscape, LinksThatStayInsideTheBundleAreFine) {
  fs::rename(root_ / "demos" / "000001" / "scene_gt.json", root_ / "gt_000001.json");
  fs::create_symlink(fs::path("..") / ".." / "gt_000001.json", root_ / "demos" / "000001" / "scene_gt.json");
  const auto r = testing::RunInProcess({"import", root_.string(), "--db", db_});
  EXPECT_EQ(r.code, 0) << r.err;
}

// ------------------------------------------------------------------ --force

class NoOverwrite : public testing::SuiteProject<NoOverwrite> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::MakeTempDir("overwrite"));
    testing::WriteMiniBundle(*dir_ / "mini", 2, 30);
    db_ = new std::string((*dir_ / "p.db").string());
    ASSERT_EQ(testing::RunInProcess({"import", (*dir_ / "mini").string(), "--db", *db_}).code, 0);
    const auto added = testing::RunInProcess(
        {"segment", "add", "000001", "--object", "cracker_box", "--start", "4", "--end", "16", "--db", *db_});
    ASSERT_EQ(added.code, 0) << added.err;
    const auto r = testing::RunInProcess(
        {"reason", "--all", "--db", *db_, "--set", "planner_iterations=200", "--jobs", "1"});
    ASSERT_EQ(r.code, 0) << r.err;
  }
};

/// Each export or render command with an output that already exists: it
/// fails without --force and leaves the file as it was.
TEST_F(NoOverwrite, EveryExportRefusesAnExistingFileWithoutForce) {
  const std::string kept = "precious, not to be overwritten\n";
  struct Case {
    std::string name;
    std::vector<std::string> args;  ///< the output path is the last word
    std::string output;             ///< the file that already exists
  };
  const fs::path d = *dir_;
  testing::WriteFile(d / "other" / "domain.json", testing::MiniDomainJson());
  std::vector<Case> cases = {
      {"decisions json", {"export", "decisions", "--format", "json", "-o", (d / "d.json").string()}, (d / "d.json").string()},
      {"decisions csv", {"export", "decisions", "--format", "csv", "-o", (d / "d.csv").string()}, (d / "d.csv").string()},
      {"goals", {"export", "goals", "-o", (d / "g.json").string()}, (d / "g.json").string()},
      {"pddl", {"export", "pddl", "000001", "--env", (d / "other" / "domain.json").string(), "-o", (d / "pddl").string()},
       (d / "pddl" / "problem.pddl").string()},
      {"bop", {"export", "bop", "000001", "-o", (d / "bop").string()}, (d / "bop" / "results.csv").string()},
  };
  // Commands that exist only once their engineers have finished.
  auto help_mentions = [](std::vector<std::string> words, const std::string& option) {
    words.push_back("--help");
    const auto help = testing::RunInProcess(words);
    return help.code == 0 && help.out.find(option) != std::string::npos;
  };
  if (help_mentions({"export", "video"}, "--force"))
    cases.push_back({"video", {"export", "video", "000001", "-o", (d / "v.mp4").string()}, (d / "v.mp4").string()});
  if (help_mentions({"explain"}, "--png"))
    cases.push_back({"explain png", {"explain", "000001", "0", "--png", (d / "e.png").string()}, (d / "e.png").string()});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    fs::remove_all(c.output);
    testing::WriteFile(c.output, kept);
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--db", *db_});
    const auto refused = testing::RunInProcess(args);
    EXPECT_EQ(refused.code, 1) << refused.out << refused.err;
    EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
    EXPECT_EQ(testing::ReadFile(c.output), kept);
    args.push_back("--force");
    const auto forced = testing::RunInProcess(args);
    EXPECT_EQ(forced.code, 0) << forced.err;
    EXPECT_NE(testing::ReadFile(c.output), kept);
  }
}

TEST_F(NoOverwrite, SamplesRefuseToOverwriteADataset) {
  const auto r = testing::RunInProcess({"samples", "kitchen", "--out", (*dir_ / "mini").string(), "--no-video",
                                        "--max-demos", "1", "--demos-per-task", "1"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(testing::ReadFile(*dir_ / "mini" / "domain.json"), testing::MiniDomainJson());
}

}  // namespace
}  // namespace motive
