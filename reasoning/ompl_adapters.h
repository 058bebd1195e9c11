// The OMPL side of one planning query (planning.h): the scene, search space
// and goal geometry (planning_scene.h, planning_goal.h) as OMPL's validity
// checker, motion validator and sampleable goal region; OMPL's samplers,
// RRT* and path simplifier seeded per query; conversions between OMPL paths
// and positions. Internal to PlanOptimalPath: namespace motive::planning.
#pragma once

#include "reasoning/grid_neighbors.h"
#include "reasoning/planning_goal.h"
#include "reasoning/planning_scene.h"

#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace motive::planning {

namespace og = ompl::geometric;

/// ompl::RNG keeps a 32-bit Mersenne Twister; its seed type is uint_fast32_t.
std::uint_fast32_t OmplSeed(uint64_t seed);

/// Sets OMPL's log level to errors only, once for the process.
void SilenceOmplInformation();

/// OMPL's uniform sampler of a real vector space, seeded per query.
class SeededRealVectorSampler : public ob::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ob::StateSpace* space, uint64_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(OmplSeed(seed));
  }
};

/// RRT* and the simplifier keep their RNG as a protected member seeded from
/// OMPL's process-wide seed generator; reseeding it here makes each query
/// reproducible on its own.
class SeededRRTstar : public og::RRTstar {
 public:
  SeededRRTstar(const ob::SpaceInformationPtr& si, uint64_t seed) : RRTstar(si) {
    rng_.setLocalSeed(OmplSeed(seed));
  }

  /// Before setup(): keeps the tree in a GridNeighbors over the space's
  /// bounds instead of OMPL's default GNAT (same neighbours, faster).
  void UseGridNeighbors(int dimension, const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
    nn_ = std::make_shared<GridNeighbors<Motion*>>(dimension, low, high, [](Motion* const& motion) {
      return static_cast<const double*>(motion->state->as<ob::RealVectorStateSpace::StateType>()->values);
    });
  }
};

class SeededPathSimplifier : public og::PathSimplifier {
 public:
  SeededPathSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal,
                       const ob::OptimizationObjectivePtr& objective, uint64_t seed)
      : PathSimplifier(si, goal, objective) {
    rng_.setLocalSeed(OmplSeed(seed));
  }
};

class RegionGoal : public ob::GoalSampleableRegion {
 public:
  RegionGoal(const ob::SpaceInformationPtr& si, const Scene& scene, const Space& space, uint64_t seed)
      : GoalSampleableRegion(si),
        scene_(scene),
        space_(space),
        proposer_(scene, space),
        hints_(proposer_.Hints()),
        generator_(seed) {
    setThreshold(0.0);
  }

  bool isSatisfied(const ob::State* state) const override {
    return scene_.Satisfies(space_.ToPosition(state));
  }
  bool isSatisfied(const ob::State* state, double* distance) const override;
  double distanceGoal(const ob::State* state) const override {
    return scene_.GoalDistance(space_.ToPosition(state));
  }

  void sampleGoal(ob::State* state) const override;

  /// RRT* draws goal samples only until this many goal states are in its tree;
  /// a small bound keeps the tree from filling with goal states (and
  /// InformedRRT*/BIT*, which would try to draw them all, from hanging).
  unsigned int maxSampleCount() const override {
    return proposer_.empty() ? 0u : static_cast<unsigned int>(64 + hints_.size());
  }

 private:
  static constexpr int kAttempts = 200;
  const Scene& scene_;
  const Space& space_;
  GoalProposer proposer_;
  std::vector<Eigen::Vector3d> hints_;
  mutable size_t hints_used_ = 0;
  mutable std::mt19937_64 generator_;
};

class SceneValidityChecker : public ob::StateValidityChecker {
 public:
  SceneValidityChecker(const ob::SpaceInformationPtr& si, const Scene& scene, const Space& space)
      : StateValidityChecker(si), scene_(scene), space_(space) {}
  bool isValid(const ob::State* state) const override {
    const Eigen::Vector3d p = space_.ToPosition(state);
    return space_.Contains(p) && scene_.Valid(p);
  }

 private:
  const Scene& scene_;
  const Space& space_;
};

class SceneMotionValidator : public ob::MotionValidator {
 public:
  SceneMotionValidator(const ob::SpaceInformationPtr& si, const Scene& scene, const Space& space)
      : MotionValidator(si), scene_(scene), space_(space) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override;

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override;

 private:
  const Scene& scene_;
  const Space& space_;
};

/// The positions of `path`'s states.
std::vector<Eigen::Vector3d> ToPositions(const Space& space, const og::PathGeometric& path);

/// A path of `si` through `positions`.
og::PathGeometric FromPositions(const ob::SpaceInformationPtr& si, const Space& space,
                                const std::vector<Eigen::Vector3d>& positions);

}  // namespace motive::planning
