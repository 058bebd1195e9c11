// RRT* optimal-cost estimates C*(x→g) against the exact planar reference
// (visibility graph), on random kitchen-like scenes: cost error percentiles
// and query rates of both, measured in the same run.
//   bench_planning [SCENES=100] [ITERATIONS=default]
#include "reasoning/geometry_fixtures.h"
#include "reasoning/hull.h"
#include "reasoning/planning.h"
#include "reasoning/visibility.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace motive;

namespace {
double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double index = p * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(index);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (index - static_cast<double>(lo)) * (v[hi] - v[lo]);
}
}  // namespace

int main(int argc, char** argv) {
  const int scenes = argc > 1 ? std::atoi(argv[1]) : 100;
  PlannerOptions options;
  if (argc > 2) options.iterations = std::atoi(argv[2]);
  std::mt19937_64 generator(20201);
  std::vector<double> errors;
  double rrt_seconds = 0, exact_seconds = 0;
  int rrt_queries = 0, unreachable = 0, failures = 0;
  for (int i = 0; i < scenes; ++i) {
    auto owned = testing::RandomPlanarScene(generator);
    PlanningQuery& query = owned->query;
    if (i % 2 == 1) {
      // A motion-predicate goal: get clear of the hull of a later sweep that
      // passes through the start (a 0.16 x 0.5 m corridor, 0.25 m high).
      const Eigen::Vector3d c = query.X_WO_start.translation();
      std::vector<Eigen::Vector3d> corners;
      for (double dx : {-0.08, 0.08})
        for (double dy : {-0.25, 0.25})
          for (double z : {0.0, 0.25}) corners.emplace_back(c.x() + dx, c.y() + dy, z);
      query.goal.kind = GoalRegion::Kind::kClearOfHulls;
      query.goal.polygons.clear();
      query.goal.hulls = {ConvexHullOfPoints(corners)};
    }
    const auto t0 = std::chrono::steady_clock::now();
    const ExactPlanarPath exact = ExactShortestPath(query);
    const auto t1 = std::chrono::steady_clock::now();
    exact_seconds += std::chrono::duration<double>(t1 - t0).count();
    if (!exact.reachable || exact.length < 1e-6) {
      ++unreachable;
      continue;
    }
    options.seed = QuerySeed(1, "bench", i, 0, false);
    const auto t2 = std::chrono::steady_clock::now();
    const PlanResult result = PlanOptimalPath(query, options);
    const auto t3 = std::chrono::steady_clock::now();
    rrt_seconds += std::chrono::duration<double>(t3 - t2).count();
    ++rrt_queries;
    if (!result.solved()) {
      ++failures;
      continue;
    }
    errors.push_back(100.0 * (result.cost - exact.length) / exact.length);
  }
  std::printf("scenes: %d (%d skipped: unreachable or already in the goal), RRT* iterations %d\n", scenes,
              unreachable, options.iterations);
  std::printf("RRT* failures: %d of %d queries\n", failures, rrt_queries);
  std::printf("cost error vs exact: median %.3f %%, 95th percentile %.3f %%, max %.3f %%\n", Percentile(errors, 0.5),
              Percentile(errors, 0.95), Percentile(errors, 1.0));
  std::printf("RRT*:  %.1f queries/s (one core)\n", rrt_queries / rrt_seconds);
  std::printf("exact: %.1f queries/s (one core)\n", (scenes) / exact_seconds);
  std::printf("ratio: RRT* takes %.1f x the exact reference's time per query\n",
              (rrt_seconds / rrt_queries) / (exact_seconds / scenes));
  return 0;
}
