// `motive merge`: the runs, decisions and goals of shards (copies of the
// project, each reasoned with `reason --all --shard K/N`) merged into the
// project (store/database.h MergeShards), in one transaction.
#include "app/cli.h"
#include "app/table.h"
#include "store/database.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace motive {
namespace {

struct MergeOptions {
  std::string db;
  std::vector<std::string> shards;
  bool json_output = false;
};

std::string RunList(const std::vector<int64_t>& runs) {
  std::string text;
  for (int64_t id : runs) text += (text.empty() ? "" : ", ") + std::to_string(id);
  return text.empty() ? "none" : text;
}

int RunMerge(const MergeOptions& options, CommandEnv& env) {
  auto db = Database::Open(options.db, Database::Mode::kReadWrite);
  MergeReport report;
  try {
    report = MergeShards(*db, options.shards);
  } catch (const MergeError& e) {
    throw CommandError(e.what());
  } catch (const StoreError& e) {
    ThrowWriteFailure(e, "merging " + Counted(static_cast<long long>(options.shards.size()), "shard") + " into " +
                             options.db,
                      "nothing was merged");
  }
  if (options.json_output) {
    PrintJson(env, {{"shards", report.shards},
                    {"runs", report.runs},
                    {"runs_created", report.runs_created},
                    {"runs_joined", report.runs_joined},
                    {"demo_results_copied", report.demo_results_copied},
                    {"demo_results_same", report.demo_results_same},
                    {"demo_results_kept", report.demo_results_kept},
                    {"decisions_copied", report.decisions_copied},
                    {"goals_copied", report.goals_copied},
                    {"segments_copied", report.segments_copied}});
    return 0;
  }
  *env.out << "merged " << Counted(report.shards, "shard") << " into " << options.db << ": run"
           << (report.runs.size() == 1 ? " " : "s ") << RunList(report.runs) << " (" << report.runs_created
           << " new); " << Counted(report.demo_results_copied, "demo's results", "demos' results") << " copied ("
           << Counted(report.decisions_copied, "decision") << ", " << Counted(report.goals_copied, "goal") << ", "
           << Counted(report.segments_copied, "segment") << "), " << report.demo_results_same << " already there";
  if (report.demo_results_kept > 0) *env.out << ", " << report.demo_results_kept << " stale ones left out";
  *env.out << "\n";
  return 0;
}

}  // namespace

void AddMergeCommands(std::vector<CommandSpec>& table) {
  table.push_back(DbCommand<MergeOptions>(
      "merge",
      "merge the runs, decisions and goals of shards (copies of the project reasoned with reason --all --shard K/N) "
      "into the project, in one transaction",
      {{"SHARD", ArgKind::kPath, false, {}, true}},
      [](CLI::App& sub, MergeOptions& o) {
        sub.add_option("SHARD", o.shards, "the shards' project files (copies of the project, of the same dataset)")
            ->required();
        sub.add_flag("--json", o.json_output, "print the summary as JSON");
      },
      RunMerge));
}

}  // namespace motive
