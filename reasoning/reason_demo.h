// The whole method on one demo: predicates, motion-predicate bookkeeping,
// inverse planning of every segment (paper Eq. 2) and pooling into a goal.
#pragma once

#include "reasoning/inverse_planning.h"
#include "reasoning/pooling.h"

#include <cstdint>
#include <string>
#include <vector>

namespace motive {

struct DemoReasoning {
  std::vector<std::vector<std::string>> task_predicates;  ///< per segment
  std::vector<SegmentDecision> decisions;                 ///< per segment, in order
  std::vector<std::string> goal;                          ///< sorted
};

/// Decides every segment and pools the goal. Deterministic for a given
/// `run_seed`: each planner query is seeded by QuerySeed(run_seed, demo id,
/// segment, hypothesis, from_end).
DemoReasoning ReasonDemo(const Domain& domain, const DemoInfo& info, const DemoTracks& tracks,
                         const std::vector<Segment>& segments, const ReasoningParams& params,
                         uint64_t run_seed, const CostOracle& plan = PlanOptimalPath);

/// The same with injected geometry (swept hulls, intersection tests).
DemoReasoning ReasonDemo(const Domain& domain, const DemoInfo& info, const DemoTracks& tracks,
                         const std::vector<Segment>& segments, const ReasoningParams& params,
                         uint64_t run_seed, const CostOracle& plan, const MotionGeometry& geometry);

/// The goal pooled from decisions already made (e.g. after one segment was recomputed).
std::vector<std::string> PoolDecisions(const DemoEvidence& evidence,
                                       const std::vector<SegmentDecision>& decisions);

}  // namespace motive
