// A test fixture with a fresh mini bundle (common/mini_bundle.h) to import:
// dir_ a temporary folder named after the test's tag, bundle_ the bundle in
// it, db_ the project file path (not created), and Import(extra) running
// `import BUNDLE --db DB EXTRA...` in this process.
#pragma once

#include "common/files.h"
#include "common/mini_bundle.h"
#include "common/run_motive.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace motive::testing {

class MiniImportTest : public ::testing::Test {
 protected:
  explicit MiniImportTest(std::string tag) : tag_(std::move(tag)) {}
  void SetUp() override {
    dir_ = MakeTempDir(tag_);
    bundle_ = dir_ / "bundle";
    db_ = (dir_ / "motive.db").string();
    WriteMiniBundle(bundle_);
  }
  CommandResult Import(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"import", bundle_.string(), "--db", db_};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunInProcess(args);
  }
  std::filesystem::path dir_, bundle_;
  std::string db_;

 private:
  std::string tag_;
};

}  // namespace motive::testing
