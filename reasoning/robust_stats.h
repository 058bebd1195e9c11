// Robust statistics shared by track filtering, noise estimation,
// segmentation and rest poses: medians, quantiles, MAD scale.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace motive {

/// MAD × this is the standard deviation of a normal distribution.
inline constexpr double kMadToSigma = 1.4826;

/// The median (the mean of the two middle values for an even count); 0 for none.
double Median(std::vector<double> values);
/// The q-quantile, linearly interpolated between order statistics; 0 for none.
double Quantile(std::vector<double> values, double q);
/// Median() without the copy: `values` is left reordered. The same value, bit for bit, as Median(values) had.
double MedianInPlace(std::vector<double>& values);
/// Quantile() without the copy: `values` is left sorted.
double QuantileInPlace(std::vector<double>& values, double q);
/// The per-axis median of `points`.
Eigen::Vector3d MedianPosition(const std::vector<Eigen::Vector3d>& points);
/// MedianPosition() with `scratch` for the values (no allocation once it is large enough).
Eigen::Vector3d MedianPosition(const std::vector<Eigen::Vector3d>& points, std::vector<double>& scratch);
/// The lowest world z of the box `bounds` (model frame) at X_WO: never
/// higher than the mesh itself, and eight points instead of every vertex.
double LowestPointZ(const Eigen::AlignedBox3d& bounds, const Eigen::Isometry3d& X_WO);

}  // namespace motive
