#include "reasoning/reason_demo.h"

#include <stdexcept>

namespace motive {

DemoReasoning ReasonDemo(const Domain& domain, const DemoInfo& info, const DemoTracks& tracks,
                         const std::vector<Segment>& segments, const ReasoningParams& params,
                         uint64_t run_seed, const CostOracle& plan) {
  return ReasonDemo(domain, info, tracks, segments, params, run_seed, plan,
                    MotionGeometry::Default(params.swept_hull_max_poses));
}

DemoReasoning ReasonDemo(const Domain& domain, const DemoInfo& info, const DemoTracks& tracks,
                         const std::vector<Segment>& segments, const ReasoningParams& params,
                         uint64_t run_seed, const CostOracle& plan, const MotionGeometry& geometry) {
  const DemoEvidence evidence = PrepareDemo(domain, tracks, segments, params, geometry);
  DemoReasoning result;
  result.task_predicates = evidence.task_predicates;
  for (int i = 0; i < static_cast<int>(segments.size()); ++i)
    result.decisions.push_back(DecideSegment(evidence, i, params, run_seed, info.id, geometry, plan));
  result.goal = PoolDecisions(evidence, result.decisions);
  return result;
}

std::vector<std::string> PoolDecisions(const DemoEvidence& evidence,
                                       const std::vector<SegmentDecision>& decisions) {
  if (!evidence.domain || !evidence.segments)
    throw std::invalid_argument("PoolDecisions: evidence not prepared");
  std::vector<std::vector<std::string>> intended(evidence.segments->size());
  for (const SegmentDecision& d : decisions) {
    if (d.segment_index < 0 || d.segment_index >= static_cast<int>(intended.size()))
      throw std::out_of_range("PoolDecisions: decision for unknown segment " +
                              std::to_string(d.segment_index));
    intended[static_cast<size_t>(d.segment_index)] = d.intended;
  }
  return PoolGoal(*evidence.domain, *evidence.segments, intended, evidence.timeline);
}

}  // namespace motive
