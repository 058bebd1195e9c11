// The glue between the store and the pure reasoning: segmentation of demos
// that have none, and runs of a method that recompute only what is missing
// or out of date. Demos are reasoned in parallel; all writes happen on the
// calling thread, in the caller's transaction.
#pragma once

#include "app/progress.h"
#include "reasoning/inverse_planning.h"
#include "reasoning/params.h"
#include "reasoning/segmentation.h"
#include "store/database.h"

#include <cstdint>
#include <string>
#include <vector>

namespace motive {

/// A method with all its parameters and its seed: what identifies a run.
struct MethodConfig {
  std::string method = "ours";
  ParamSet params;  ///< reasoning and segmentation parameters (segmentation prefixed "seg_")
  uint64_t seed = 1;

  /// The defaults of `method`.
  static MethodConfig Defaults(const std::string& method);
  /// Applies "name=value" assignments; throws CommandError naming the bad one.
  void Apply(const std::vector<std::string>& assignments);
  std::string ParamsJson() const;
  ReasoningParams Reasoning() const;
  SegmentationParams Segmentation() const;
};

/// Writes automatic segments for each demo (all of them, or only those
/// without segments); segments a person edited are kept, and automatic ones
/// that would overlap them (same object) are dropped. Returns the number of
/// segments written.
int SegmentDemos(Database& db, const Domain& domain, const std::vector<DemoRecord>& demos,
                 const SegmentationParams& params, bool only_unsegmented);

struct ReasonReport {
  int64_t run_id = 0;
  bool reused_run = false;
  int demos = 0;
  int demos_recomputed = 0;
  int segments_recomputed = 0;
  int segments_kept = 0;
  int planner_queries = 0;
  int segments_written_by_segmentation = 0;
};

/// Runs `config` over `demos`: reuses the complete run with the same method,
/// parameters and seed when there is one (recomputing only decisions whose
/// segment changed, that are stale, or missing), else starts a new run.
/// Opens and commits its own transaction.
ReasonReport RunMethod(Database& db, const std::vector<DemoRecord>& demos, const MethodConfig& config, int jobs,
                       bool progress);

/// The demos a command names: `demo` alone, or all of them.
std::vector<DemoRecord> SelectDemos(Database& db, const std::string& demo, bool all, const std::string& command);

/// The run a command names (`run_id` > 0), else the newest complete run.
RunRecord SelectRun(Database& db, int64_t run_id, const std::string& command);

}  // namespace motive
