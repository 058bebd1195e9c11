// A full disk and a project file nobody may write: every command that meets
// one ends with one line a person acts on, and leaves the project as it was
// (common/sqlite_query.h ProjectContent: every row of every table) and no
// file of its own behind.
//
// A full disk is the process's file-size limit (prlimit, SIGXFSZ ignored,
// so that a write past it fails with EFBIG as a full disk fails with
// ENOSPC): it needs no mount and no privilege, and it limits every file the
// command writes, the project's WAL included. The limit is in KiB and above
// 32, the size of the shared-memory file F-shm that every SQLite connection
// to a WAL file needs.
//
// Permissions are checked as the user "nobody" when the tests run as root
// (root may write any file), through util-linux's setpriv.
#include "app/kitchen_project.h"
#include "common/files.h"
#include "common/run_motive.h"
#include "common/sqlite_query.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;

/// The shell words that run a command under a file-size limit of `kib` KiB
/// (util-linux's prlimit, in bytes: the shell's ulimit counts in blocks of
/// a size that depends on the shell).
std::string FileSizeLimit(int kib) {
  const std::string bytes = std::to_string(kib * 1024);
  return "trap '' XFSZ; prlimit --fsize=" + bytes + ":" + bytes + " ";
}

/// The files of `dir`, by name, without the runner's own stdout/stderr.
std::vector<std::string> FileNamesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != "stdout.txt" && name != "stderr.txt") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// Exactly one line on standard error.
void ExpectOneLine(const CommandResult& r) {
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

class WriteFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("write_failure");
    db_ = testing::KitchenProjectCopy(dir_);
    // The dataset the cached project was imported from.
    const fs::path cache = testing::CachedCommands("kitchen3", "the kitchen project", [](const fs::path&) {
      return std::vector<std::vector<std::string>>{};
    });
    dataset_ = cache / "kitchen";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_, dataset_;
  std::string db_;
};

TEST_F(WriteFailure, AnImportIntoANewFileOnAFullDiskSaysSoAndLeavesNoFile) {
  const fs::path target = dir_ / "new";
  fs::create_directories(target);
  const std::string db = (target / "new.db").string();
  const CommandResult r =
      testing::RunExecutableWithPrefix(FileSizeLimit(200), {"import", dataset_.string(), "--db", db}, target);
  EXPECT_EQ(r.code, 1) << r.out;
  ExpectOneLine(r);
  EXPECT_NE(r.err.find("disk full while importing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(db), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the file-size limit was reached"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing was imported, and the new project file was removed"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("INSERT"), std::string::npos) << "no SQL in the message: " << r.err;
  EXPECT_TRUE(FileNamesIn(target).empty()) << "left behind: " << ::testing::PrintToString(FileNamesIn(target));
}

TEST_F(WriteFailure, AnImportIntoAProjectOnAFullDiskChangesNothing) {
  // A project of the first demo; the import of the other two meets the limit
  // in the WAL (the project file itself is not written until a checkpoint).
  const fs::path one = dir_ / "one";
  fs::copy(dataset_, one, fs::copy_options::recursive);
  std::vector<std::string> later;
  for (const auto& entry : fs::directory_iterator(one / "demos")) later.push_back(entry.path().filename().string());
  std::sort(later.begin(), later.end());
  ASSERT_GE(later.size(), 2u);
  for (size_t i = 1; i < later.size(); ++i) fs::remove_all(one / "demos" / later[i]);
  const std::string db = (dir_ / "grow.db").string();
  ASSERT_EQ(testing::RunInProcess({"import", one.string(), "--db", db}).code, 0);
  const std::string before = testing::ProjectContent(db);

  const CommandResult r = testing::RunExecutableWithPrefix(
      FileSizeLimit(static_cast<int>(fs::file_size(db) / 1024) + 8), {"import", dataset_.string(), "--db", db}, dir_);
  EXPECT_EQ(r.code, 1) << r.out;
  ExpectOneLine(r);
  EXPECT_NE(r.err.find("disk full while importing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" into " + db + " (the file-size limit was reached)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing was imported"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("removed"), std::string::npos) << "the project existed: " << r.err;
  ASSERT_TRUE(fs::exists(db));
  EXPECT_EQ(testing::ProjectContent(db), before) << "the failed import changed the project";
  // With room again, the same import completes.
  EXPECT_EQ(testing::RunInProcess({"import", dataset_.string(), "--db", db}).code, 0);
}

TEST_F(WriteFailure, AReasonOnAFullDiskWritesNothing) {
  const std::string before = testing::ProjectContent(db_);
  // Another seed: a new run, whose decisions and goals need pages.
  std::vector<std::string> args = testing::ReasonArgs(db_);
  args.insert(args.end(), {"--seed", "7"});
  const CommandResult r = testing::RunExecutableWithPrefix(FileSizeLimit(40), args, dir_);
  EXPECT_EQ(r.code, 1) << r.out;
  ExpectOneLine(r);
  EXPECT_NE(r.err.find("disk full while writing the ours run's decisions and goals into " + db_), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("nothing was written"), std::string::npos) << r.err;
  EXPECT_EQ(testing::ProjectContent(db_), before);
}

TEST_F(WriteFailure, AnEditOnAFullDiskIsNotMadeAndTheEarlierOnesStay) {
  // Each edit adds a few pages to the WAL, which a checkpoint cannot empty
  // into the project file past the limit: edits succeed until one does not.
  std::string before = testing::ProjectContent(db_);
  CommandResult failed;
  int made = 0;
  for (int end = 40; end < 70; ++end) {
    failed = testing::RunExecutableWithPrefix(
        FileSizeLimit(40), {"segment", "set", "000001", "0", "--end", std::to_string(end), "--db", db_}, dir_);
    if (failed.code != 0) break;
    ++made;
    before = testing::ProjectContent(db_);
  }
  ASSERT_EQ(failed.code, 1) << "30 edits fit under the limit: " << failed.out;
  ExpectOneLine(failed);
  EXPECT_NE(failed.err.find("disk full while segment set on demo 000001 in " + db_), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("the edit was not made"), std::string::npos) << failed.err;
  EXPECT_EQ(testing::ProjectContent(db_), before) << "the failed edit changed the project";
  // The edits made before it are all in the history.
  const CommandResult history = testing::RunInProcessOnDb({"history", "--json"}, db_);
  ASSERT_EQ(history.code, 0) << history.err;
  EXPECT_EQ(nlohmann::json::parse(history.out).size(), static_cast<size_t>(made)) << history.out;
  EXPECT_GE(made, 1) << "the limit left no room for any edit";
}

TEST_F(WriteFailure, ExportsOnAFullDiskLeaveNoFile) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  const std::vector<std::pair<std::vector<std::string>, std::string>> exports = {
      {{"explain", "000001", "0", "--png", (out / "explain.png").string()}, (out / "explain.png").string()},
      {{"render", "000001", "--frame", "10", "-o", (out / "frame.png").string()}, (out / "frame.png").string()},
      {{"export", "video", "000001", "-o", (out / "demo.mp4").string()}, (out / "demo.mp4").string()},
      {{"export", "bop", "--all", "-o", (out / "bop").string()}, (out / "bop").string()},
  };
  for (const auto& [args, path] : exports) {
    std::vector<std::string> with_db = args;
    with_db.insert(with_db.end(), {"--db", db_});
    const CommandResult r = testing::RunExecutableWithPrefix(FileSizeLimit(40), with_db, dir_);
    EXPECT_EQ(r.code, 1) << args.at(0) << ": " << r.out;
    ExpectOneLine(r);
    EXPECT_NE(r.err.find("disk full while writing " + path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("nothing was written"), std::string::npos) << r.err;
    EXPECT_TRUE(FileNamesIn(out).empty()) << args.at(0) << " left " << ::testing::PrintToString(FileNamesIn(out));
  }
}

// ---------------------------------------------------------------------------
// Read-only project files and folders.

/// The shell words that run a command as a user without the right to write
/// the test's files: "nobody" through setpriv when the tests run as root,
/// the test's own user otherwise. "" when that cannot be done here.
std::string Unprivileged() {
  if (::geteuid() != 0) return " ";
  const std::string prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  const std::string probe = prefix + "test -x " + testing::ShellQuote(MOTIVE_EXE) + " 2>/dev/null";
  return std::system(probe.c_str()) == 0 ? prefix : "";
}

class ReadOnlyProject : public WriteFailure {
 protected:
  void SetUp() override {
    WriteFailure::SetUp();
    prefix_ = Unprivileged();
    if (prefix_.empty()) GTEST_SKIP() << "cannot run motive as an unprivileged user here (setpriv, or the binary's folder)";
    // Everyone may read the project and its folder; the folder of the runs'
    // stdout/stderr is the test's own.
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
    project_ = dir_ / "project";
    fs::create_directories(project_);
    db_ = (project_ / "kitchen.db").string();
    fs::copy_file(dir_ / "kitchen.db", db_);
    logs_ = dir_ / "logs";
    fs::create_directories(logs_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(project_, fs::perms::owner_all, fs::perm_options::add, ignored);
    WriteFailure::TearDown();
  }
  CommandResult Run(std::vector<std::string> args) {
    args.insert(args.end(), {"--db", db_});
    return testing::RunExecutableWithPrefix(prefix_, args, logs_);
  }
  /// Makes the project file read-only to the unprivileged user.
  void ReadOnlyFile() { fs::permissions(db_, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read); }
  /// Makes the folder read-only to everyone but root, and the file the
  /// unprivileged user's own (so that it may write the file, not the folder).
  void ReadOnlyFolder() {
    if (::geteuid() == 0) {
      ASSERT_EQ(::chown(db_.c_str(), 65534, 65534), 0);
    }
    fs::permissions(project_, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                  fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  }

  std::string prefix_;
  fs::path project_, logs_;
};

TEST_F(ReadOnlyProject, WritingCommandsRefuseAReadOnlyFileBeforeAnyWork) {
  ReadOnlyFile();
  const std::string before = testing::ProjectContent(db_);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"reason", "--all", "--seed", "9"},
           {"segment", "set", "000001", "0", "--end", "40"},
           {"label", "000001", "0", "unintended"},
           {"import", dataset_.string(), "--replace"}}) {
    const CommandResult r = Run(args);
    EXPECT_EQ(r.code, 1) << args.at(0) << ": " << r.out << r.err;
    ExpectOneLine(r);
    EXPECT_NE(r.err.find(db_ + ": the project file is read-only"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("this command writes to it"), std::string::npos) << r.err;
  }
  EXPECT_EQ(testing::ProjectContent(db_), before);
  // Reading is fine.
  EXPECT_EQ(Run({"ls", "demos"}).code, 0);
  EXPECT_EQ(Run({"goal", "000001"}).code, 0);
}

TEST_F(ReadOnlyProject, AFolderNobodyMayWriteIsRefusedToWritersAndReadAsItIs) {
  ReadOnlyFolder();
  const CommandResult r = Run({"segment", "set", "000001", "0", "--end", "40"});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  ExpectOneLine(r);
  EXPECT_NE(r.err.find("folder " + project_.string() + " is not writable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("kitchen.db-wal"), std::string::npos) << r.err;
  // Readers need no journal of their own there.
  const CommandResult info = Run({"info"});
  EXPECT_EQ(info.code, 0) << info.err;
  const CommandResult goal = Run({"goal", "000001", "--json"});
  EXPECT_EQ(goal.code, 0) << goal.err;
  EXPECT_EQ(FileNamesIn(project_), std::vector<std::string>{"kitchen.db"});
}

TEST_F(ReadOnlyProject, ANewProjectInAFolderNobodyMayWriteIsRefused) {
  ReadOnlyFolder();
  const std::string db = (project_ / "new.db").string();
  const CommandResult r = testing::RunExecutableWithPrefix(prefix_, {"import", dataset_.string(), "--db", db}, logs_);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  ExpectOneLine(r);
  EXPECT_NE(r.err.find(db + ": cannot create the project file: folder " + project_.string() + " is not writable"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(FileNamesIn(project_), std::vector<std::string>{"kitchen.db"});
}

}  // namespace
}  // namespace motive
