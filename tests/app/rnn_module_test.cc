// The rnn baseline lives in libmotive_rnn.so, which the motive executable
// loads only when the rnn method is used: through the built binary, the
// method works from the module beside it, and without the module the rnn
// commands fail with one line naming it (the project untouched) while every
// other command still works.
#include "app/rnn_module.h"
#include "kitchen_project.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunExecutable;

/// Sets an environment variable (inherited by RunExecutable's child) for the
/// guard's lifetime and restores the former value.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

size_t LinesIn(const std::string& text) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

class RnnModuleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("rnn_module");
    db_ = testing::KitchenProjectCopy(dir_);
  }
  std::vector<std::string> Args(std::vector<std::string> args) const {
    args.insert(args.end(), {"--db", db_});
    args.insert(args.end(), testing::FastReasonArgs().begin(), testing::FastReasonArgs().end());
    return args;
  }
  size_t RunCount() const { return Database::Open(db_)->ReadRuns().size(); }

  fs::path dir_;
  std::string db_;
};

TEST_F(RnnModuleTest, TheExecutableTrainsAndRunsTheRnnFromTheModuleBesideIt) {
  ASSERT_TRUE(fs::exists(fs::path(MOTIVE_EXE).parent_path() / "libmotive_rnn.so"));
  std::optional<ScopedEnv> unset;
  if (std::getenv(kRnnModuleEnv)) unset.emplace(kRnnModuleEnv, "");  // empty: the default location
  const size_t runs_before = RunCount();
  const CommandResult r = RunExecutable(Args({"reason", "--demo", "000001", "--method", "rnn", "--json"}), "", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("rnn: trained on 3 demos"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  const auto run = Database::Open(db_)->ReadRun(report["run"].get<int64_t>());
  ASSERT_TRUE(run.has_value());
  EXPECT_EQ(run->method, "rnn");
  EXPECT_EQ(run->status, "complete");
  EXPECT_EQ(RunCount(), runs_before + 1);
}

TEST_F(RnnModuleTest, WithoutTheModuleReasonFailsWithOneLineNamingItAndLeavesTheProjectAlone) {
  const std::string missing = (dir_ / "no-such-dir" / "libmotive_rnn.so").string();
  const ScopedEnv env(kRnnModuleEnv, missing);
  const std::string before = testing::ReadFile(db_);
  const size_t runs_before = RunCount();

  const CommandResult r = RunExecutable(Args({"reason", "--all", "--method", "rnn"}), "", dir_);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(LinesIn(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("error: rnn: cannot load the LibTorch module " + missing + ": ", 0), 0u) << r.err;
  // dlerror()'s reason follows the path.
  EXPECT_NE(r.err.find("No such file or directory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(kRnnModuleEnv), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(RunCount(), runs_before);
  EXPECT_TRUE(testing::ReadFile(db_) == before) << "the project file changed";
}

TEST_F(RnnModuleTest, WithoutTheModuleEvalFailsAndEveryOtherCommandWorks) {
  const std::string missing = (dir_ / "libmotive_rnn.so").string();
  const ScopedEnv env(kRnnModuleEnv, missing);
  const std::string before = testing::ReadFile(db_);

  // eval's default --methods all includes the rnn.
  const CommandResult eval = RunExecutable(Args({"eval", "--splits", "1"}), "", dir_);
  EXPECT_EQ(eval.code, 1) << eval.err;
  EXPECT_NE(eval.err.find("error: rnn: cannot load the LibTorch module " + missing + ": "), std::string::npos)
      << eval.err;
  EXPECT_TRUE(testing::ReadFile(db_) == before) << "eval changed the project file";

  const CommandResult without_rnn =
      RunExecutable(Args({"eval", "--splits", "1", "--methods", "final-state,ours"}), "", dir_);
  EXPECT_EQ(without_rnn.code, 0) << without_rnn.err;
  EXPECT_NE(without_rnn.out.find("Ours"), std::string::npos) << without_rnn.out;

  const CommandResult baseline = RunExecutable(Args({"reason", "--all", "--method", "final-state"}), "", dir_);
  EXPECT_EQ(baseline.code, 0) << baseline.err;
  const CommandResult info = RunExecutable({"info", "--db", db_}, "", dir_);
  EXPECT_EQ(info.code, 0) << info.err;
}

}  // namespace
}  // namespace motive
