#include "reasoning/robust_stats.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace motive {

double Median(std::vector<double> values) { return MedianInPlace(values); }

double MedianInPlace(std::vector<double>& values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  double m = values[mid];
  if (values.size() % 2 == 0) {
    const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
    m = 0.5 * (m + lower);
  }
  return m;
}

double Quantile(std::vector<double> values, double q) { return QuantileInPlace(values, q); }

double QuantileInPlace(std::vector<double>& values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(values.size() - 1, below + 1);
  const double t = position - static_cast<double>(below);
  return (1.0 - t) * values[below] + t * values[above];
}

Eigen::Vector3d MedianPosition(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> values;
  values.reserve(points.size());
  return MedianPosition(points, values);
}

Eigen::Vector3d MedianPosition(const std::vector<Eigen::Vector3d>& points, std::vector<double>& values) {
  Eigen::Vector3d m;
  for (int axis = 0; axis < 3; ++axis) {
    values.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) values[i] = points[i](axis);
    m(axis) = MedianInPlace(values);
  }
  return m;
}

double LowestPointZ(const Eigen::AlignedBox3d& bounds, const Eigen::Isometry3d& X_WO) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner)
    lowest = std::min(lowest, (X_WO * bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner))).z());
  return lowest;
}

}  // namespace motive
