#include "reasoning/grid_neighbors.h"

#include <iostream>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace motive::planning {
namespace {

struct Point {
  double x[3] = {0.0, 0.0, 0.0};
};

double Distance(int dimension, const Point* a, const Point* b) {
  // OMPL's RealVectorStateSpace::distance, term by term.
  double sum = 0.0;
  for (int i = 0; i < dimension; ++i) {
    const double diff = a->x[i] - b->x[i];
    sum += diff * diff;
  }
  return std::sqrt(sum);
}

GridNeighbors<Point*> MakeGrid(int dimension, const Eigen::Vector3d& low, const Eigen::Vector3d& high) {
  GridNeighbors<Point*> grid(dimension, low, high, [](Point* const& p) { return static_cast<const double*>(p->x); });
  grid.setDistanceFunction([dimension](Point* const& a, Point* const& b) { return Distance(dimension, a, b); });
  return grid;
}

// The k nearest by (distance, pointer), by sorting all.
std::vector<Point*> BruteForceK(int dimension, const std::vector<Point*>& all, const Point* q, size_t k) {
  std::vector<std::pair<double, Point*>> sorted;
  for (Point* p : all) sorted.emplace_back(Distance(dimension, q, p), p);
  std::sort(sorted.begin(), sorted.end());
  std::vector<Point*> result;
  for (size_t i = 0; i < std::min(k, sorted.size()); ++i) result.push_back(sorted[i].second);
  return result;
}

// RRT*'s use, in 2-D and 3-D: points added one by one (the structure
// rebuilds its buckets as it grows), every query answered as OMPL's GNAT
// answers it; some queries and points lie outside the bounds.
TEST(GridNeighbors, AnswersAsGnatWhilePointsAreAdded) {
  for (int dimension : {2, 3}) {
    SCOPED_TRACE("dimension " + std::to_string(dimension));
    const Eigen::Vector3d low(-0.4, 0.1, 0.8);
    const Eigen::Vector3d high(0.9, 0.6, 1.05);
    std::mt19937_64 generator(7 + dimension);
    std::uniform_real_distribution<double> unit(-0.05, 1.05);
    const auto random_point = [&] {
      auto p = std::make_unique<Point>();
      for (int i = 0; i < dimension; ++i) p->x[i] = low[i] + unit(generator) * (high[i] - low[i]);
      return p;
    };
    GridNeighbors<Point*> grid = MakeGrid(dimension, low, high);
    ompl::NearestNeighborsGNATNoThreadSafety<Point*> gnat;
    gnat.setDistanceFunction([dimension](Point* const& a, Point* const& b) { return Distance(dimension, a, b); });
    std::vector<std::unique_ptr<Point>> points;
    std::vector<Point*> got;
    std::vector<Point*> expected;
    for (int n = 0; n < 2500; ++n) {
      points.push_back(random_point());
      grid.add(points.back().get());
      gnat.add(points.back().get());
      ASSERT_EQ(grid.size(), gnat.size());
      const std::unique_ptr<Point> q = random_point();
      const size_t k = static_cast<size_t>(std::ceil(4.1 * std::log(n + 2.0)));
      grid.nearestK(q.get(), k, got);
      gnat.nearestK(q.get(), k, expected);
      ASSERT_EQ(got, expected) << "after " << n + 1 << " points, k " << k;
      ASSERT_EQ(grid.nearest(q.get()), gnat.nearest(q.get()));
      if (n % 50 == 0) {
        grid.nearestR(q.get(), 0.07, got);
        gnat.nearestR(q.get(), 0.07, expected);
        ASSERT_EQ(got, expected) << "radius, after " << n + 1 << " points";
      }
    }
    std::vector<Point*> listed;
    grid.list(listed);
    ASSERT_EQ(listed.size(), points.size());
    for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(listed[i], points[i].get());
  }
}

// Ties (the same point many times, points on a lattice at equal distances):
// the k smallest by (distance, pointer), in that order.
TEST(GridNeighbors, BreaksDistanceTiesByPointer) {
  const Eigen::Vector3d low(0.0, 0.0, 0.0);
  const Eigen::Vector3d high(1.0, 1.0, 1.0);
  GridNeighbors<Point*> grid = MakeGrid(2, low, high);
  std::vector<std::unique_ptr<Point>> points;
  std::vector<Point*> all;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      for (int copy = 0; copy < 2; ++copy) {
        auto p = std::make_unique<Point>();
        p->x[0] = 0.05 * i;
        p->x[1] = 0.05 * j;
        all.push_back(p.get());
        grid.add(p.get());
        points.push_back(std::move(p));
      }
    }
  }
  Point q;
  q.x[0] = 0.5;
  q.x[1] = 0.5;
  std::vector<Point*> got;
  for (size_t k : {1, 2, 5, 9, 10, 30, 800, 1000}) {
    grid.nearestK(&q, k, got);
    EXPECT_EQ(got, BruteForceK(2, all, &q, k)) << "k " << k;
  }
  // Removing a point removes it from the answers.
  Point* const nearest = grid.nearest(&q);
  EXPECT_TRUE(grid.remove(nearest));
  EXPECT_FALSE(grid.remove(nearest));
  all.erase(std::find(all.begin(), all.end(), nearest));
  grid.nearestK(&q, 9, got);
  EXPECT_EQ(got, BruteForceK(2, all, &q, 9));
  grid.clear();
  EXPECT_EQ(grid.size(), 0u);
  grid.nearestK(&q, 3, got);
  EXPECT_TRUE(got.empty());
}

}  // namespace
}  // namespace motive::planning
