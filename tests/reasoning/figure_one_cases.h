// The paper's Figure 1 as prepared and planned demos (DemoCase) with their
// true goals, for the tests of the methods and of their evaluation.
#pragma once

#include "reasoning/methods.h"
#include "tests/reasoning/scene_builders.h"

#include <memory>
#include <string>
#include <vector>

namespace motive::test {

/// The true goals: the box only cleared out of the way, or put away.
inline const std::vector<std::string> kMotionGoal = {"on_stove(bowl)"};
inline const std::vector<std::string> kTaskGoal = {"in_storage(cracker_box)", "on_stove(bowl)"};

inline const Domain& Kitchen() {
  static const Domain domain = KitchenDomain();
  return domain;
}

/// Figure 1 with the box moved out of the way (`clearing`) or put away, as a
/// prepared and planned demo (exact costs) with its true goal; the task is
/// "clear" or "store" unless given.
inline std::unique_ptr<DemoCase> FigureOneCase(bool clearing, uint64_t noise_seed, const std::string& id,
                                               const std::string& task = "") {
  const FigureOneScene scene = clearing ? FigureOneMotion(0.003, noise_seed) : FigureOneTask(0.003, noise_seed);
  DemoInfo info;
  info.id = id;
  info.task = task.empty() ? (clearing ? "clear" : "store") : task;
  info.goal = clearing ? kMotionGoal : kTaskGoal;
  info.has_goal = true;
  info.blocking_object = "cracker_box";
  const MotionGeometry geometry = AxisAlignedGeometry();
  auto demo = PrepareCase(Kitchen(), info, scene.tracks, scene.segments, ReasoningParams(), geometry);
  PlanCosts(*demo, ReasoningParams(), 1, geometry, ExactCostOracle{});
  return demo;
}

inline std::vector<const DemoCase*> Pointers(const std::vector<std::unique_ptr<DemoCase>>& cases) {
  std::vector<const DemoCase*> out;
  for (const auto& c : cases) out.push_back(c.get());
  return out;
}

}  // namespace motive::test
