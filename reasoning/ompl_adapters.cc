#include "reasoning/ompl_adapters.h"

#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace motive::planning {

std::uint_fast32_t OmplSeed(uint64_t seed) {
  return static_cast<std::uint_fast32_t>(seed & 0xffffffffULL);
}

void SilenceOmplInformation() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

bool RegionGoal::isSatisfied(const ob::State* state, double* distance) const {
  const Eigen::Vector3d p = space_.ToPosition(state);
  const bool satisfied = scene_.Satisfies(p);
  if (distance) *distance = satisfied ? 0.0 : scene_.OutsideGoalDistance(p);
  return satisfied;
}

void RegionGoal::sampleGoal(ob::State* state) const {
  if (hints_used_ < hints_.size()) {
    space_.FromPosition(hints_[hints_used_++], state);
    return;
  }
  Eigen::Vector3d p;
  // When rejection fails, the last proposal is still a fine state to
  // extend toward: RRT* checks it like any other sample.
  if (!proposer_.Sample(generator_, kAttempts, &p)) p = proposer_.Propose(generator_);
  space_.FromPosition(p, state);
}

bool SceneMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const Eigen::Vector3d b = space_.ToPosition(s2);
  const bool valid = space_.Contains(b) && scene_.MotionValid(space_.ToPosition(s1), b);
  valid ? ++valid_ : ++invalid_;
  return valid;
}

bool SceneMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                       std::pair<ob::State*, double>& last_valid) const {
  const Eigen::Vector3d a = space_.ToPosition(s1);
  const Eigen::Vector3d b = space_.ToPosition(s2);
  if (space_.Contains(b) && scene_.MotionValid(a, b)) {
    ++valid_;
    return true;
  }
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / scene_.resolution())));
  double last_valid_fraction = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double fraction = static_cast<double>(i) / steps;
    if (!scene_.Valid(a + (b - a) * fraction)) break;
    last_valid_fraction = fraction;
  }
  if (last_valid.first) space_.FromPosition(a + (b - a) * last_valid_fraction, last_valid.first);
  last_valid.second = last_valid_fraction;
  ++invalid_;
  return false;
}

std::vector<Eigen::Vector3d> ToPositions(const Space& space, const og::PathGeometric& path) {
  std::vector<Eigen::Vector3d> positions;
  for (size_t i = 0; i < path.getStateCount(); ++i) positions.push_back(space.ToPosition(path.getState(i)));
  return positions;
}

og::PathGeometric FromPositions(const ob::SpaceInformationPtr& si, const Space& space,
                                const std::vector<Eigen::Vector3d>& positions) {
  og::PathGeometric path(si);
  ob::State* state = si->allocState();
  for (const auto& p : positions) {
    space.FromPosition(p, state);
    path.append(state);
  }
  si->freeState(state);
  return path;
}

}  // namespace motive::planning
