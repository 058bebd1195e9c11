// An exact nearest-neighbour structure for RRT*'s tree in a 2-D or 3-D
// real vector space (OMPL's NearestNeighbors interface), a uniform grid of
// buckets over the search space: RRT* asks for the k nearest of its ~1 500
// states at every iteration, and OMPL's default (GNAT) spent a fifth of
// `reason`'s time answering. Internal to PlanOptimalPath: namespace
// motive::planning.
//
// Same answers as GNAT: the k nearest by the structure's distance function
// (OMPL's, called for the final candidates, so the distances are its bits),
// in increasing distance. The grid's own coordinates only choose the
// candidates, with a slack far above their rounding. Only exact distance
// ties could be answered otherwise: GNAT breaks them by where in its nodes
// it keeps the points (and at the k-th place by its random visiting order),
// this structure by pointer.
#pragma once

#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

namespace motive::planning {

/// T is a pointer type; `coordinates(t)` gives the point's `dimension`
/// coordinates (the state's values).
template <typename T>
class GridNeighbors : public ompl::NearestNeighbors<T> {
 public:
  using Coordinates = std::function<const double*(const T&)>;

  /// Buckets over [low, high] (points outside go to the nearest edge bucket,
  /// still answered exactly).
  GridNeighbors(int dimension, const Eigen::Vector3d& low, const Eigen::Vector3d& high, Coordinates coordinates)
      : dimension_(dimension), low_(low), high_(high), coordinates_(std::move(coordinates)) {
    Rebuild(kInitialBuckets);
  }

  bool reportsSortedResults() const override { return true; }

  void clear() override {
    all_.clear();
    Rebuild(kInitialBuckets);
  }

  void add(const T& data) override {
    Entry entry;
    const double* values = coordinates_(data);
    for (int i = 0; i < dimension_; ++i) entry.x[i] = values[i];
    entry.data = data;
    all_.push_back(data);
    if (all_.size() > kPointsPerBucket * buckets_.size() && buckets_.size() < kMaxBuckets) {
      Rebuild(2 * all_.size() / kPointsPerBucket);
    } else {
      buckets_[BucketOf(entry.x)].push_back(entry);
    }
  }

  bool remove(const T& data) override {
    const auto it = std::find(all_.begin(), all_.end(), data);
    if (it == all_.end()) return false;
    all_.erase(it);
    for (auto& bucket : buckets_) {
      for (auto e = bucket.begin(); e != bucket.end(); ++e) {
        if (e->data == data) {
          bucket.erase(e);
          return true;
        }
      }
    }
    return true;
  }

  T nearest(const T& data) const override {
    std::vector<T> one;
    nearestK(data, 1, one);
    if (one.empty()) throw ompl::Exception("No elements found in nearest neighbors data structure");
    return one.front();
  }

  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    nbh.clear();
    if (k == 0 || all_.empty()) return;
    const Point q = PointOf(data);
    // Ring by ring of buckets around q's, until no bucket further out can
    // hold a point within the k-th grid distance (plus the slack). RRT*'s k
    // is large (about 36 log n, a fifth of the tree): select, don't heap.
    examined_.clear();
    const std::array<int, 3> center = CellOf(q);
    double kth = kInfinity;
    for (int ring = 0;; ++ring) {
      ForRing(center, ring, [&](const std::vector<Entry>& bucket) {
        for (const Entry& e : bucket) examined_.emplace_back(GridDistance(q, e.x), e.data);
      });
      if (examined_.size() >= k) {
        distances_.resize(examined_.size());
        for (std::size_t i = 0; i < examined_.size(); ++i) distances_[i] = examined_[i].first;
        std::nth_element(distances_.begin(), distances_.begin() + static_cast<std::ptrdiff_t>(k - 1),
                         distances_.end());
        kth = distances_[k - 1];
      }
      if (OutsideRings(q, center, ring) > kth + kSlack || ring > MaxRing()) break;
    }
    // Every point within the k-th grid distance plus the slack was examined:
    // OMPL's distances of those pick the answer.
    candidates_.clear();
    for (const auto& entry : examined_) {
      if (entry.first <= kth + kSlack) candidates_.emplace_back(this->distFun_(data, entry.second), entry.second);
    }
    const std::size_t n = std::min(k, candidates_.size());
    if (n < candidates_.size()) {
      std::nth_element(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(n), candidates_.end());
    }
    std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(n));
    nbh.resize(n);
    for (std::size_t i = 0; i < n; ++i) nbh[i] = candidates_[i].second;
  }

  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    nbh.clear();
    if (all_.empty()) return;
    const Point q = PointOf(data);
    const std::array<int, 3> center = CellOf(q);
    Collect(q, center, radius + kSlack, data);
    std::sort(candidates_.begin(), candidates_.end());
    for (const auto& [d, t] : candidates_) {
      if (d <= radius) nbh.push_back(t);
    }
  }

  std::size_t size() const override { return all_.size(); }

  void list(std::vector<T>& data) const override { data = all_; }

 private:
  using Point = std::array<double, 3>;
  struct Entry {
    Point x{0.0, 0.0, 0.0};
    T data{};
  };

  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  /// Metres (of order one): far above the rounding of the grid's distances
  /// against OMPL's, far below any gap that matters.
  static constexpr double kSlack = 1e-9;
  static constexpr std::size_t kInitialBuckets = 64;
  static constexpr std::size_t kPointsPerBucket = 4;
  static constexpr std::size_t kMaxBuckets = 1 << 16;

  Point PointOf(const T& data) const {
    Point p{0.0, 0.0, 0.0};
    const double* values = coordinates_(data);
    for (int i = 0; i < dimension_; ++i) p[i] = values[i];
    return p;
  }

  double GridDistance(const Point& a, const Point& b) const {
    double sum = 0.0;
    for (int i = 0; i < dimension_; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(sum);
  }

  std::array<int, 3> CellOf(const Point& p) const {
    std::array<int, 3> cell{0, 0, 0};
    for (int i = 0; i < dimension_; ++i) {
      const double u = std::floor((p[i] - low_[i]) / size_[i]);
      cell[i] = u < 0.0 ? 0 : (u >= counts_[i] ? counts_[i] - 1 : static_cast<int>(u));
    }
    return cell;
  }

  std::size_t BucketOf(const Point& p) const {
    const std::array<int, 3> c = CellOf(p);
    return static_cast<std::size_t>((c[2] * counts_[1] + c[1]) * counts_[0] + c[0]);
  }

  int MaxRing() const { return *std::max_element(counts_.begin(), counts_.begin() + dimension_); }

  /// Calls `visit` with each bucket at Chebyshev distance `ring` from `center`.
  template <class Visit>
  void ForRing(const std::array<int, 3>& center, int ring, Visit&& visit) const {
    std::array<int, 3> lo{0, 0, 0};
    std::array<int, 3> hi{0, 0, 0};
    for (int i = 0; i < dimension_; ++i) {
      lo[i] = center[i] - ring;
      hi[i] = center[i] + ring;
    }
    for (int z = std::max(lo[2], 0); z <= std::min(hi[2], counts_[2] - 1); ++z) {
      for (int y = std::max(lo[1], 0); y <= std::min(hi[1], counts_[1] - 1); ++y) {
        const bool y_or_z_on_ring = (dimension_ == 3 && (z == lo[2] || z == hi[2])) || y == lo[1] || y == hi[1];
        const int step = y_or_z_on_ring ? 1 : std::max(1, hi[0] - lo[0]);
        for (int x = lo[0]; x <= hi[0]; x += step) {
          if (x < 0 || x >= counts_[0]) continue;
          visit(buckets_[static_cast<std::size_t>((z * counts_[1] + y) * counts_[0] + x)]);
        }
      }
    }
  }

  /// A lower bound on the distance from q to any point in a bucket outside
  /// the rings 0..ring around `center` (infinite when there is none).
  double OutsideRings(const Point& q, const std::array<int, 3>& center, int ring) const {
    double bound = kInfinity;
    for (int i = 0; i < dimension_; ++i) {
      if (center[i] - ring > 0) bound = std::min(bound, q[i] - (low_[i] + (center[i] - ring) * size_[i]));
      if (center[i] + ring + 1 < counts_[i]) {
        bound = std::min(bound, low_[i] + (center[i] + ring + 1) * size_[i] - q[i]);
      }
    }
    return std::max(0.0, bound);
  }

  /// candidates_: (OMPL's distance, point) of every point within grid
  /// distance `radius` of q.
  void Collect(const Point& q, const std::array<int, 3>& center, double radius, const T& data) const {
    candidates_.clear();
    for (int ring = 0;; ++ring) {
      ForRing(center, ring, [&](const std::vector<Entry>& bucket) {
        for (const Entry& e : bucket) {
          if (GridDistance(q, e.x) <= radius) candidates_.emplace_back(this->distFun_(data, e.data), e.data);
        }
      });
      if (OutsideRings(q, center, ring) > radius || ring > MaxRing()) break;
    }
  }

  void Rebuild(std::size_t buckets) {
    double volume = 1.0;
    for (int i = 0; i < dimension_; ++i) volume *= std::max(high_[i] - low_[i], 1e-12);
    const double side = std::pow(volume / static_cast<double>(std::max<std::size_t>(buckets, 1)), 1.0 / dimension_);
    counts_ = {1, 1, 1};
    size_ = {1.0, 1.0, 1.0};
    for (int i = 0; i < dimension_; ++i) {
      const double extent = std::max(high_[i] - low_[i], 1e-12);
      counts_[i] = std::max(1, std::min(1024, static_cast<int>(std::ceil(extent / side))));
      size_[i] = extent / counts_[i];
    }
    buckets_.assign(static_cast<std::size_t>(counts_[0]) * counts_[1] * counts_[2], {});
    for (const T& t : all_) {
      Entry entry;
      entry.x = PointOf(t);
      entry.data = t;
      buckets_[BucketOf(entry.x)].push_back(entry);
    }
  }

  int dimension_;
  Eigen::Vector3d low_;
  Eigen::Vector3d high_;
  Coordinates coordinates_;
  std::array<int, 3> counts_{1, 1, 1};
  std::array<double, 3> size_{1.0, 1.0, 1.0};
  std::vector<std::vector<Entry>> buckets_;
  std::vector<T> all_;  ///< in insertion order (list())
  mutable std::vector<double> distances_;
  mutable std::vector<std::pair<double, T>> examined_;
  mutable std::vector<std::pair<double, T>> candidates_;
};

}  // namespace motive::planning
