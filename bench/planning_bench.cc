// RRT* optimal-cost estimates C*(x→g) against the exact planar reference
// (visibility graph), on random kitchen-like scenes: cost error percentiles
// and query rates of both, measured in the same run.
//   bench_planning [SCENES] [ITERATIONS]   (bench_planning --help says more)
#include "reasoning/geometry_fixtures.h"
#include "reasoning/hull.h"
#include "reasoning/planning.h"
#include "reasoning/visibility.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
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

void PrintHelp(const PlannerOptions& defaults) {
  std::printf(
      "Usage: bench_planning [SCENES] [ITERATIONS]\n\n"
      "Measures RRT*'s optimal-cost estimates against the exact planar reference (a visibility graph\n"
      "over the grown footprints) on random kitchen-like scenes, half of them region goals and half\n"
      "\"clear of a hull\" goals, the same scenes every run. Prints the cost error percentiles and the\n"
      "query rates of both, measured in the same run on one core.\n\n"
      "Arguments:\n"
      "  SCENES      the number of scenes (default: 100)\n"
      "  ITERATIONS  RRT* iterations a query (default: %d, the planner's)\n\n"
      "Options:\n"
      "  -h, --help  print this help and exit\n",
      defaults.iterations);
}

/// A usage error: the message and where the usage is told, exit code 2.
int UsageError(const std::string& message) {
  std::fprintf(stderr, "bench_planning: %s\nRun 'bench_planning --help' for usage.\n", message.c_str());
  return 2;
}

/// `text` as a whole number from 1 to 10^9; false when it is not one.
bool ParseCount(const char* text, int& value) {
  if (*text == '\0' || std::strspn(text, "0123456789") != std::strlen(text) || std::strlen(text) > 10) return false;
  const long long parsed = std::atoll(text);
  if (parsed < 1 || parsed > 1000000000) return false;
  value = static_cast<int>(parsed);
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  int scenes = 100;
  PlannerOptions options;
  int positionals = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "-h" || word == "--help") {
      PrintHelp(options);
      return 0;
    }
    if (word.size() > 1 && word[0] == '-') return UsageError("unknown option " + word);
    const char* name = positionals == 0 ? "SCENES" : "ITERATIONS";
    if (positionals >= 2)
      return UsageError("unexpected argument '" + word + "' (bench_planning [SCENES] [ITERATIONS])");
    int& value = positionals == 0 ? scenes : options.iterations;
    if (!ParseCount(argv[i], value))
      return UsageError(std::string(name) + " must be a whole number from 1 to 1000000000, not \"" + word + "\"");
    ++positionals;
  }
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
  if (errors.empty()) {
    std::printf("cost error vs exact: no query solved, nothing to compare\n");
  } else {
    std::printf("cost error vs exact: median %.3f %%, 95th percentile %.3f %%, max %.3f %%\n",
                Percentile(errors, 0.5), Percentile(errors, 0.95), Percentile(errors, 1.0));
  }
  if (rrt_queries > 0) std::printf("RRT*:  %.1f queries/s (one core)\n", rrt_queries / rrt_seconds);
  else std::printf("RRT*:  no queries (every scene was skipped)\n");
  std::printf("exact: %.1f queries/s (one core)\n", scenes / exact_seconds);
  if (rrt_queries > 0)
    std::printf("ratio: RRT* takes %.1f x the exact reference's time per query\n",
                (rrt_seconds / rrt_queries) / (exact_seconds / scenes));
  return 0;
}
