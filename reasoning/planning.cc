#include "reasoning/planning.h"

#include "reasoning/collision.h"
#include "reasoning/numeric.h"
#include "reasoning/ompl_adapters.h"
#include "reasoning/planning_goal.h"
#include "reasoning/planning_scene.h"
#include "reasoning/polygon2.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

namespace motive {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

using planning::FromPositions;
using planning::GoalEndRefiner;
using planning::GoalProposer;
using planning::PathLength;
using planning::RegionGoal;
using planning::Scene;
using planning::SceneMotionValidator;
using planning::SceneValidityChecker;
using planning::SeededPathSimplifier;
using planning::SeededRealVectorSampler;
using planning::SeededRRTstar;
using planning::SilenceOmplInformation;
using planning::Space;
using planning::ToPositions;


// Independent streams of one query's seed: each random component (RRT*'s
// goal-bias coin, the uniform sampler, the goal sampler, the simplifier)
// gets its own, so none depends on how many numbers another consumed.
enum class Stream : uint64_t { kPlanner = 1, kStateSampler, kGoalSampler, kSimplifier, kGoalCheck };

uint64_t StreamSeed(uint64_t seed, Stream stream, uint64_t index = 0) {
  return SplitMix64(seed ^ SplitMix64(static_cast<uint64_t>(stream) * 0x100000001ULL + index));
}

void CheckQuery(const PlanningQuery& query, const PlannerOptions& options) {
  if (!query.moved_mesh || query.moved_mesh->empty()) {
    throw std::invalid_argument("PlanOptimalPath: the moved object (obj_id " + std::to_string(query.obj_id) +
                                ") has no mesh");
  }
  for (const PlacedMesh& obstacle : query.obstacles) {
    if (!obstacle.mesh) {
      throw std::invalid_argument("PlanOptimalPath: obstacle obj_id " + std::to_string(obstacle.obj_id) +
                                  " has no mesh");
    }
  }
  if (!(query.bounds_min.array() < query.bounds_max.array()).all()) {
    throw std::invalid_argument("PlanOptimalPath: the bounds are empty");
  }
  if (options.iterations < 1) throw std::invalid_argument("PlanOptimalPath: iterations must be >= 1");
  if (!(options.collision_resolution > 0.0)) {
    throw std::invalid_argument("PlanOptimalPath: collision_resolution must be > 0");
  }
  if (!query.planar && !(query.max_lift > 0.0)) {
    throw std::invalid_argument("PlanOptimalPath: 3-D planning needs max_lift > 0");
  }
  if (!query.X_WO_start.translation().allFinite()) {
    throw std::invalid_argument("PlanOptimalPath: the start pose is not finite");
  }
}

Path3 ToPath3(const std::vector<Eigen::Vector3d>& positions) { return Path3(positions.begin(), positions.end()); }

// Partial shortcuts tried per round: many cheap attempts pull the path
// taut around obstacle corners.
constexpr unsigned int kShortcutAttempts = 400;

// Plans with the obstacles not in `ignored`; `status_if_solved` replaces
// kExactSolution (to report kInvalidStart with a cost).
PlanResult Plan(const PlanningQuery& query, const PlannerOptions& options, const std::vector<bool>& ignored,
                bool exempt_start, PlanStatus status_if_solved) {
  Scene scene(query, options, ignored);
  if (exempt_start) scene.ExemptStartWithin(options.start_tolerance);

  Space space;
  space.dimension = query.planar ? 2 : 3;
  space.start_z = query.X_WO_start.translation().z();
  const Eigen::Vector3d start = query.X_WO_start.translation();
  space.low = Eigen::Vector3d(std::min(query.bounds_min.x(), start.x()),
                              std::min(query.bounds_min.y(), start.y()), space.start_z);
  space.high = Eigen::Vector3d(std::max(query.bounds_max.x(), start.x()),
                               std::max(query.bounds_max.y(), start.y()), space.start_z + query.max_lift);

  PlanResult result;
  {
    // Is there any valid goal position at all?
    GoalProposer proposer(scene, space);
    std::mt19937_64 generator(StreamSeed(options.seed, Stream::kGoalCheck));
    Eigen::Vector3d unused;
    if (!proposer.Sample(generator, 4000, &unused)) {
      result.status = PlanStatus::kInvalidGoal;
      result.path = {start};
      return result;
    }
  }

  auto state_space = std::make_shared<ob::RealVectorStateSpace>(space.dimension);
  ob::RealVectorBounds bounds(space.dimension);
  for (int i = 0; i < space.dimension; ++i) {
    bounds.setLow(i, space.low[i]);
    bounds.setHigh(i, space.high[i]);
  }
  state_space->setBounds(bounds);
  auto samplers_made = std::make_shared<uint64_t>(0);
  const uint64_t seed = options.seed;
  state_space->setStateSamplerAllocator([seed, samplers_made](const ob::StateSpace* s) {
    return std::make_shared<SeededRealVectorSampler>(s, StreamSeed(seed, Stream::kStateSampler, (*samplers_made)++));
  });

  auto si = std::make_shared<ob::SpaceInformation>(state_space);
  si->setStateValidityChecker(std::make_shared<SceneValidityChecker>(si, scene, space));
  si->setMotionValidator(std::make_shared<SceneMotionValidator>(si, scene, space));
  si->setup();

  auto goal = std::make_shared<RegionGoal>(si, scene, space, StreamSeed(options.seed, Stream::kGoalSampler));
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::State* start_state = si->allocState();
    space.FromPosition(start, start_state);
    problem->addStartState(start_state);
    si->freeState(start_state);
  }
  problem->setGoal(goal);
  problem->setOptimizationObjective(objective);

  auto planner = std::make_shared<SeededRRTstar>(si, StreamSeed(options.seed, Stream::kPlanner));
  planner->setGoalBias(options.goal_bias);
  if (options.range > 0.0) planner->setRange(options.range);
  planner->UseGridNeighbors(space.dimension, space.low, space.high);
  planner->setProblemDefinition(problem);
  planner->setup();

  int iterations_left = options.iterations;
  const ob::PlannerTerminationCondition after_iterations([&iterations_left] { return iterations_left-- <= 0; });
  const ob::PlannerStatus status = planner->solve(after_iterations);

  if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    result.status = PlanStatus::kNoSolution;
    result.path = {start};
    return result;
  }
  auto* solution = problem->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Eigen::Vector3d> positions = ToPositions(space, *solution);
  if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    result.status = PlanStatus::kApproximateSolution;
    result.cost = PathLength(space, positions) + scene.GoalDistance(positions.back());
    result.path = ToPath3(positions);
    return result;
  }

  if (options.simplify) {
    SeededPathSimplifier simplifier(si, goal, objective, StreamSeed(options.seed, Stream::kSimplifier));
    GoalEndRefiner refiner(scene, space);
    og::PathGeometric path = *solution;
    for (int round = 0; round < 2; ++round) {
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path, kShortcutAttempts, kShortcutAttempts / 4);
      positions = ToPositions(space, path);
      refiner.Refine(positions);
      path = FromPositions(si, space, positions);
    }
    simplifier.reduceVertices(path);
    positions = ToPositions(space, path);
    refiner.Refine(positions);
  }
  result.status = status_if_solved;
  result.cost = PathLength(space, positions);
  result.path = ToPath3(positions);
  return result;
}

}  // namespace

std::string ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kAlreadySatisfied: return "starts in the goal region";
    case PlanStatus::kExactSolution: return "reached the goal region";
    case PlanStatus::kApproximateSolution: return "approximate: nearest the goal region, not in it";
    case PlanStatus::kInvalidStart: return "reached the goal region ignoring the obstacles its start collides with";
    case PlanStatus::kNoSolution: return "no path found";
    case PlanStatus::kInvalidGoal: return "no free goal position found";
  }
  return "unknown";
}

bool PlanFailed(PlanStatus status) {
  return status == PlanStatus::kApproximateSolution || status == PlanStatus::kNoSolution ||
         status == PlanStatus::kInvalidGoal;
}

bool GoalSatisfied(const PlanningQuery& query, const Eigen::Isometry3d& X_WO) {
  if (query.goal.kind == GoalRegion::Kind::kInsidePolygons) {
    const Eigen::Vector2d xy = X_WO.translation().head<2>();
    for (const Polygon2& polygon : query.goal.polygons) {
      if (planar::Contains(polygon, xy)) return true;
    }
    return false;
  }
  bool has_hull = false;
  for (const ConvexHull3& hull : query.goal.hulls) has_hull = has_hull || !hull.empty();
  if (!has_hull) return true;
  if (!query.moved_mesh || query.moved_mesh->empty()) {
    throw std::invalid_argument("GoalSatisfied: the moved object has no mesh");
  }
  const std::shared_ptr<const MeshCollisionModel> moved = SharedMeshModel(*query.moved_mesh);
  for (const ConvexHull3& hull : query.goal.hulls) {
    if (!hull.empty() && SharedConvexModel(hull)->Intersects(*moved, X_WO)) return false;
  }
  return true;
}

PlanResult PlanOptimalPath(const PlanningQuery& query, const PlannerOptions& options) {
  CheckQuery(query, options);
  SilenceOmplInformation();
  const Eigen::Vector3d start = query.X_WO_start.translation();
  if (GoalSatisfied(query, query.X_WO_start)) {
    PlanResult result;
    result.status = PlanStatus::kAlreadySatisfied;
    result.cost = 0.0;
    result.path = {start};
    return result;
  }
  if (query.goal.kind == GoalRegion::Kind::kInsidePolygons && query.goal.polygons.empty()) {
    PlanResult result;
    result.status = PlanStatus::kInvalidGoal;
    result.path = {start};
    return result;
  }

  // Which obstacles does the start collide with, and can it get free within
  // the tolerance (objects resting against each other)?
  const std::vector<bool> none_ignored(query.obstacles.size(), false);
  std::vector<bool> colliding(query.obstacles.size(), false);
  bool start_collides = false;
  {
    const Scene scene(query, options, none_ignored);
    if (scene.Collides(start, /*full=*/true)) {
      start_collides = true;
      for (size_t i = 0; i < query.obstacles.size(); ++i) {
        std::vector<bool> only_this(query.obstacles.size(), true);
        only_this[i] = false;
        if (!query.obstacles[i].mesh->empty() && Scene(query, options, only_this).Collides(start, true)) {
          colliding[i] = true;
        }
      }
    }
    if (start_collides && options.start_tolerance > 0.0) {
      const int directions = 16;
      for (int k = 0; k < directions + 1 && start_collides; ++k) {
        const Eigen::Vector3d offset =
            k < directions ? Eigen::Vector3d(std::cos(2.0 * kPi * k / directions),
                                             std::sin(2.0 * kPi * k / directions), 0.0)
                           : Eigen::Vector3d::UnitZ();
        if (k == directions && query.planar) break;
        if (!scene.Collides(start + options.start_tolerance * offset)) {
          return Plan(query, options, none_ignored, /*exempt_start=*/true, PlanStatus::kExactSolution);
        }
      }
    }
  }
  if (start_collides) {
    return Plan(query, options, colliding, /*exempt_start=*/false, PlanStatus::kInvalidStart);
  }
  return Plan(query, options, none_ignored, /*exempt_start=*/false, PlanStatus::kExactSolution);
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

uint64_t QuerySeed(uint64_t run_seed, std::string_view demo_id, int segment_index, int hypothesis_index,
                   bool from_end) {
  uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a, 64 bit
  const auto mix_byte = [&hash](uint8_t byte) {
    hash ^= byte;
    hash *= 0x100000001b3ULL;
  };
  const auto mix_u64 = [&](uint64_t value) {
    for (int i = 0; i < 8; ++i) mix_byte(static_cast<uint8_t>(value >> (8 * i)));
  };
  mix_u64(run_seed);
  mix_u64(demo_id.size());
  for (char c : demo_id) mix_byte(static_cast<uint8_t>(c));
  mix_u64(static_cast<uint64_t>(static_cast<int64_t>(segment_index)));
  mix_u64(static_cast<uint64_t>(static_cast<int64_t>(hypothesis_index)));
  mix_byte(from_end ? 1 : 0);
  return SplitMix64(hash);
}

}  // namespace motive
