// Shared set-up of the reliability tests: a small generated kitchen sample,
// the command runners of common/run_motive.h, the child-process harness, and
// the exported decisions of a run without the fields that differ between
// equal runs (run id, revisions).
#pragma once

#include "app/cli.h"
#include "common/mini_bundle.h"
#include "common/run_motive.h"
#include "reliability/child_process.h"
#include "samples/kitchen.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace motive::testing {

/// The 4-demo sample without video (one demo of each of the first tasks).
inline void WriteSmallKitchen(const std::filesystem::path& out_dir, int max_demos = 4) {
  KitchenOptions options;
  options.out_dir = out_dir.string();
  options.demos_per_task = 1;
  options.max_demos = max_demos;
  options.no_video = true;
  GenerateKitchen(options);
}

/// `export decisions --format json` of the run with `seed`, without the run
/// id (which depends on the order runs were started in).
inline nlohmann::json ExportDecisions(const std::string& db, const std::string& run_id, const std::string& file) {
  const auto r = RunInProcess({"export", "decisions", "--db", db, "--run", run_id, "--format", "json", "-o", file,
                               "--force"});
  EXPECT_EQ(r.code, 0) << r.err;
  nlohmann::json decisions = nlohmann::json::parse(ReadFile(file));
  // Run ids depend on which of two concurrent commands began its run first:
  // the export's run, each demo's and the runs list's ids are left out.
  decisions["run"].erase("id");
  for (auto& demo : decisions["demos"]) demo.erase("run");
  if (decisions.contains("runs"))
    for (auto& run : decisions["runs"]) run.erase("id");
  return decisions;
}

/// Whether the long modes were asked for (MOTIVE_LONG_TESTS=1).
inline bool LongTests() {
  const char* value = std::getenv("MOTIVE_LONG_TESTS");
  return value != nullptr && std::string(value) == "1";
}

}  // namespace motive::testing
