// A small reasoned project for the annotation tests: three demos (three
// tasks; in the second the cracker box is moved out of the way) of the
// generated kitchen sample, imported and reasoned with a short planner
// budget. Built once per motive binary (common/run_motive.h CachedCommands:
// cached in the build tree under a file lock, since ctest runs each test in
// its own process) and copied into each test's folder.
#pragma once

#include "app/cli.h"
#include "common/mini_bundle.h"
#include "common/run_motive.h"
#include "store/database.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace motive::testing {

/// The parameters every test reasons with (fast, and the same configuration
/// so that re-running `reason` reuses the run).
inline const std::vector<std::string>& FastReasonArgs() {
  static const std::vector<std::string> args = {"--set", "planner_iterations=300", "--jobs", "2"};
  return args;
}

/// `reason --all` with the tests' configuration.
inline std::vector<std::string> ReasonArgs(const std::string& db) {
  std::vector<std::string> args = {"reason", "--all", "--db", db};
  args.insert(args.end(), FastReasonArgs().begin(), FastReasonArgs().end());
  return args;
}

/// The folder of the cached kitchen project: `kitchen/` (the generated
/// bundle, its domain.json included) and `kitchen.db` (imported and reasoned).
inline std::filesystem::path KitchenProjectCache() {
  namespace fs = std::filesystem;
  return CachedCommands("kitchen3", "the kitchen project", [](const fs::path& folder) {
    const std::string data = (folder / "kitchen").string(), db = (folder / "kitchen.db").string();
    return std::vector<std::vector<std::string>>{
        {"samples", "kitchen", "--out", data, "--no-video", "--demos-per-task", "1", "--max-demos", "3"},
        {"import", data, "--db", db},
        ReasonArgs(db)};
  });
}

/// A path to a fresh copy (in `dir`) of the reasoned three-demo kitchen project.
inline std::string KitchenProjectCopy(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path cache = KitchenProjectCache();
  const fs::path copy = dir / "kitchen.db";
  fs::copy_file(cache / "kitchen.db", copy, fs::copy_options::overwrite_existing);
  return copy.string();
}

/// (demo, segment index) of what `find TERMS --json --db DB` lists.
inline std::set<std::pair<std::string, int>> FoundSegments(const std::string& db,
                                                           const std::vector<std::string>& terms) {
  std::vector<std::string> args = {"find"};
  args.insert(args.end(), terms.begin(), terms.end());
  args.push_back("--json");
  const CommandResult r = RunInProcessOnDb(args, db);
  EXPECT_EQ(r.code, 0) << r.err;
  std::set<std::pair<std::string, int>> found;
  const nlohmann::json listed = nlohmann::json::parse(r.out);
  for (const auto& s : listed.at("segments"))
    found.emplace(s.at("demo").get<std::string>(), s.at("segment").get<int>());
  return found;
}

/// The 24-task sample (one demo a task), generated and imported once per
/// motive binary (CachedCommands) and copied into `dir`: the eval tests' project.
inline std::string TwentyFourTaskProject(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path cache = CachedCommands("kitchen24", "the 24-task project", [](const fs::path& folder) {
    const std::string data = (folder / "kitchen").string();
    return std::vector<std::vector<std::string>>{
        {"samples", "kitchen", "--out", data, "--no-video", "--demos-per-task", "1"},
        {"import", data, "--db", (folder / "kitchen.db").string()}};
  });
  const fs::path copy = dir / "kitchen.db";
  fs::copy_file(cache / "kitchen.db", copy, fs::copy_options::overwrite_existing);
  return copy.string();
}

/// (demo, segment index) → the segment object of `export decisions --db DB`,
/// for run `run` (0: each demo's default run).
inline std::map<std::pair<std::string, int>, nlohmann::json> ExportedSegments(const std::string& db, int64_t run = 0) {
  std::vector<std::string> args = {"export", "decisions"};
  if (run > 0) args.insert(args.end(), {"--run", std::to_string(run)});
  const CommandResult r = RunInProcessOnDb(args, db);
  EXPECT_EQ(r.code, 0) << r.err;
  std::map<std::pair<std::string, int>, nlohmann::json> segments;
  const nlohmann::json exported = nlohmann::json::parse(r.out);
  for (const auto& demo : exported.at("demos"))
    for (const auto& s : demo.at("segments"))
      segments[{demo.at("demo").get<std::string>(), s.at("index").get<int>()}] = s;
  return segments;
}

}  // namespace motive::testing
