#include "reasoning/track_filter.h"

#include "reasoning/robust_stats.h"
#include "reasoning/symmetry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace motive {

namespace {

/// Every parameter of TrackFilterParams, declared once.
const ParamTable<TrackFilterParams>& TrackFilterParamsTable() {
  static const ParamTable<TrackFilterParams> table = [] {
    ParamTable<TrackFilterParams> t;
    t.Add("filter_enabled", &TrackFilterParams::enabled, 0, 1,
          "1: reject gross outliers before interpolation (symmetries always apply)");
    t.Add("filter_fit_half_window", &TrackFilterParams::fit_half_window, 2, 60,
          "observed frames each side of the robust local fit that judges an observation");
    t.Add("filter_outlier_sigmas", &TrackFilterParams::outlier_sigmas, 1.0, 1000.0,
          "residual, in measured noise sigmas, beyond which an observation is a gross error");
    t.Add("filter_outlier_min_distance", &TrackFilterParams::outlier_min_distance, 0.0, 10.0,
          "m: a position residual below this is never a gross error");
    t.Add("filter_outlier_min_rotation", &TrackFilterParams::outlier_min_rotation, 0.0, M_PI,
          "rad: a rotation residual below this is never a gross error");
    t.Add("filter_max_speed", &TrackFilterParams::max_speed, 0.01, 1000.0,
          "m/s: an observation that needs a faster move to and from its neighbours is a gross error");
    t.Add("filter_below_table", &TrackFilterParams::below_table, 0.0, 100.0,
          "m: an object whose lowest point is this far under the table is a gross error");
    t.Add("filter_off_table", &TrackFilterParams::off_table, 0.0, 1000.0,
          "m: an object this far outside the table's edges is a gross error");
    t.Add("filter_max_height", &TrackFilterParams::max_height, 0.01, 1000.0,
          "m: an object this far above the table is a gross error");
    return t;
  }();
  return table;
}

}  // namespace

ParamSet TrackFilterParams::ToParamSet() const { return TrackFilterParamsTable().ToParamSet(*this); }

TrackFilterParams TrackFilterParams::FromParamSet(const ParamSet& p) { return TrackFilterParamsTable().FromParamSet(p); }

void TrackFilterParams::Set(std::string_view name, double value) { TrackFilterParamsTable().Set(*this, name, value); }

namespace {

// Median of the norm of a k-dimensional standard normal vector: a rotation
// residual has 3 degrees of freedom, 2 for an object with a continuous
// symmetry (the twist is unknown).
constexpr double kChi3Median = 1.5382;
constexpr double kChi2Median = 1.1774;

bool IsObserved(const PoseSample& s) { return s.status == PoseStatus::kObserved; }

/// The normalised quaternion coefficients of `R`, as RobustMeanRotation
/// averages them: computed once a frame, not once for every fit the frame is in.
Eigen::Vector4d UnitQuaternionCoeffs(const Eigen::Matrix3d& R) { return Eigen::Quaterniond(R).normalized().coeffs(); }

/// Per frame of `track`: UnitQuaternionCoeffs of its observed rotations (zero elsewhere).
std::vector<Eigen::Vector4d> ObservedCoeffs(const ObjectTrack& track) {
  std::vector<Eigen::Vector4d> coeffs(track.samples.size(), Eigen::Vector4d::Zero());
  // The last observed rotation and its coefficients: at rest, the same bits come again.
  bool has_previous = false;
  Eigen::Matrix3d previous;
  Eigen::Vector4d previous_coeffs;
  for (size_t i = 0; i < track.samples.size(); ++i) {
    if (!IsObserved(track.samples[i])) continue;
    const Eigen::Matrix3d R = track.samples[i].X_WO.linear();
    if (!has_previous || std::memcmp(previous.data(), R.data(), sizeof(double) * 9) != 0) {
      previous = R;
      previous_coeffs = UnitQuaternionCoeffs(R);
      has_previous = true;
    }
    coeffs[i] = previous_coeffs;
  }
  return coeffs;
}

/// Appends SymmetricRotationAngle(symmetries, R_from, R) for every R of `rotations` to `angles`. A rotation
/// the same, bit for bit, as the one before it (an object at rest in ground truth) has the angle before it:
/// the function is pure, so this is the value it would compute, found without computing it.
void AppendAngles(const ObjectSymmetries& symmetries, const Eigen::Matrix3d& R_from,
                  const std::vector<Eigen::Matrix3d>& rotations, std::vector<double>& angles) {
  for (size_t i = 0; i < rotations.size(); ++i) {
    if (i > 0 && std::memcmp(rotations[i].data(), rotations[i - 1].data(), sizeof(double) * 9) == 0) {
      angles.push_back(angles.back());
      continue;
    }
    angles.push_back(SymmetricRotationAngle(symmetries, R_from, rotations[i]));
  }
}

/// Buffers the many small robust fits of a track reuse (they ran into the
/// allocator more than into the arithmetic).
struct FitScratch {
  std::vector<Eigen::Vector4d> q;
  std::vector<double> values, angles, sorted;
};

// A robust centre of `rotations` (modulo the symmetries) in time linear in
// their number: the normalised per-component median of their quaternions
// (`coeffs`, UnitQuaternionCoeffs of each; signs aligned to the first), then
// the mean of the quaternions within three median angles of it. Tracks are
// canonicalized first, so members of one symmetry class do not average apart.
Eigen::Matrix3d RobustMeanRotation(const ObjectSymmetries& symmetries, const std::vector<Eigen::Matrix3d>& rotations,
                                   const std::vector<Eigen::Vector4d>& coeffs, FitScratch& scratch) {
  std::vector<Eigen::Vector4d>& q = scratch.q;
  q.clear();
  for (const Eigen::Vector4d& unit : coeffs) {
    Eigen::Vector4d c = unit;
    if (!q.empty() && c.dot(q.front()) < 0) c = -c;
    q.push_back(c);
  }
  Eigen::Vector4d median;
  std::vector<double>& values = scratch.values;
  for (int k = 0; k < 4; ++k) {
    values.resize(q.size());
    for (size_t i = 0; i < q.size(); ++i) values[i] = q[i](k);
    median(k) = MedianInPlace(values);
  }
  if (median.norm() < 1e-9) return rotations.front();
  const Eigen::Matrix3d R_median = Eigen::Quaterniond(median.normalized()).toRotationMatrix();
  std::vector<double>& angles = scratch.angles;
  angles.clear();
  AppendAngles(symmetries, R_median, rotations, angles);
  scratch.sorted.assign(angles.begin(), angles.end());
  const double keep = 3.0 * MedianInPlace(scratch.sorted) + 1e-9;
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (size_t i = 0; i < q.size(); ++i)
    if (angles[i] <= keep) sum += q[i];
  if (sum.norm() < 1e-9) return R_median;
  return Eigen::Quaterniond(sum.normalized()).toRotationMatrix();
}

double RotationMedianFactor(const ObjectSymmetries& symmetries) {
  return symmetries.continuous.empty() ? kChi3Median : kChi2Median;
}

// Theil-Sen line through (t_j, p_j) evaluated at t = 0, per axis: robust to
// up to about 29 % of the points being gross errors.
Eigen::Vector3d TheilSenAtZero(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p,
                               Eigen::Vector3d* slope_out, FitScratch& scratch) {
  Eigen::Vector3d value, slope;
  std::vector<double>& slopes = scratch.values;
  std::vector<double>& intercepts = scratch.sorted;
  const size_t n = t.size();
  for (int axis = 0; axis < 3; ++axis) {
    // Written in place rather than pushed (the pushes cost more than the arithmetic).
    slopes.resize(n * (n - 1) / 2);
    size_t count = 0;
    for (size_t j = 0; j < n; ++j)
      for (size_t k = j + 1; k < n; ++k)
        if (t[k] != t[j]) slopes[count++] = (p[k](axis) - p[j](axis)) / (t[k] - t[j]);
    slopes.resize(count);
    slope(axis) = MedianInPlace(slopes);
    intercepts.resize(n);
    for (size_t j = 0; j < n; ++j) intercepts[j] = p[j](axis) - slope(axis) * t[j];
    value(axis) = MedianInPlace(intercepts);
  }
  if (slope_out) *slope_out = slope;
  return value;
}

std::string Metres(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f m", value);
  return buffer;
}

std::string Degrees(double radians) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.0f°", radians * 180.0 / M_PI);
  return buffer;
}

}  // namespace

TrackNoise EstimateTrackNoise(const ObjectTrack& track, double fps, const ObjectSymmetries& symmetries) {
  if (!(fps > 0.0)) throw std::invalid_argument("EstimateTrackNoise: fps must be positive");
  const int n = static_cast<int>(track.samples.size());
  TrackNoise noise;
  noise.at_rest.assign(static_cast<size_t>(n), false);
  // Windows of about a second, a third of a window apart.
  const int width = std::max(9, static_cast<int>(std::lround(fps)));
  const int stride = std::max(1, width / 3);
  // Half the observations a window would hold at the track's own density
  // (an estimator run on every Nth frame observes a fraction of them).
  int observed = 0;
  for (const PoseSample& s : track.samples) observed += IsObserved(s) ? 1 : 0;
  const double density = n > 0 ? static_cast<double>(observed) / n : 0.0;
  const int min_count = std::max(5, static_cast<int>(std::lround(0.5 * width * density)));
  struct Window {
    int first = 0, last = 0;
    double spread = 0.0;           // robust per-axis sigma about the window's median
    double reach = 0.0;            // 95th percentile of the distances from the median
    double rotation_spread = 0.0;  // median angle from the robust mean rotation
    double rotation_reach = 0.0;   // 95th percentile of those angles
  };
  std::vector<Window> windows;
  const std::vector<Eigen::Vector4d> observed_coeffs = ObservedCoeffs(track);
  FitScratch scratch;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> rotations;
  std::vector<Eigen::Vector4d> coeffs;
  std::vector<double> residuals, distances, angles, sorted;
  for (int first = 0; first < n; first += stride) {
    const int last = std::min(n - 1, first + width - 1);
    points.clear();
    rotations.clear();
    coeffs.clear();
    for (int f = first; f <= last; ++f)
      if (IsObserved(track.samples[static_cast<size_t>(f)])) {
        points.push_back(track.samples[static_cast<size_t>(f)].X_WO.translation());
        rotations.push_back(track.samples[static_cast<size_t>(f)].X_WO.linear());
        coeffs.push_back(observed_coeffs[static_cast<size_t>(f)]);
      }
    if (static_cast<int>(points.size()) >= min_count) {
      const Eigen::Vector3d centre = MedianPosition(points, residuals);
      residuals.clear();
      distances.clear();
      for (const auto& p : points) {
        for (int axis = 0; axis < 3; ++axis) residuals.push_back(std::abs(p(axis) - centre(axis)));
        distances.push_back((p - centre).norm());
      }
      const Eigen::Matrix3d R_centre = RobustMeanRotation(symmetries, rotations, coeffs, scratch);
      angles.clear();
      AppendAngles(symmetries, R_centre, rotations, angles);
      const double spread = kMadToSigma * MedianInPlace(residuals);
      const double reach = QuantileInPlace(distances, 0.95);
      sorted.assign(angles.begin(), angles.end());
      const double rotation_spread = MedianInPlace(sorted);
      windows.push_back({first, last, spread, reach, rotation_spread, QuantileInPlace(angles, 0.95)});
    }
    if (last == n - 1) break;
  }
  if (windows.empty()) return noise;

  // Rest windows: the quietest fifth of the windows sets the noise level;
  // a window rests when nearly all of it (95 %) lies within what that noise
  // spreads over (the 95th percentile of a 3-D normal's norm is 2.8 σ; 4.5 σ
  // leaves room for the spread of the level itself), in position and in
  // rotation. A window with part of a motion in it reaches far beyond,
  // however robust its median. The floors keep exact poses (zero spread)
  // measurable.
  std::vector<double> spreads, rotation_spreads;
  for (const auto& w : windows) {
    spreads.push_back(w.spread);
    rotation_spreads.push_back(w.rotation_spread);
  }
  const double limit = 4.5 * std::max(Quantile(spreads, 0.2), 1e-4);
  // A median angle is about 1.5 σ (1.2 σ for a symmetric object); its 95th
  // percentile about 2.8 σ: the same 4.5 σ is 3 median angles.
  const double rotation_limit = 3.0 * std::max(Quantile(rotation_spreads, 0.2), 1e-3);
  std::vector<double> position_residuals, rotation_residuals;
  std::vector<bool> observed_at_rest(static_cast<size_t>(n), false);
  for (const auto& w : windows) {
    if (w.reach > limit || w.rotation_reach > rotation_limit) continue;
    points.clear();
    rotations.clear();
    coeffs.clear();
    for (int f = w.first; f <= w.last; ++f) {
      // Every frame of a rest window rests, observed or not (an estimator
      // run on every Nth frame leaves the others to interpolation).
      noise.at_rest[static_cast<size_t>(f)] = true;
      const PoseSample& s = track.samples[static_cast<size_t>(f)];
      if (!IsObserved(s)) continue;
      points.push_back(s.X_WO.translation());
      rotations.push_back(s.X_WO.linear());
      coeffs.push_back(observed_coeffs[static_cast<size_t>(f)]);
      observed_at_rest[static_cast<size_t>(f)] = true;
    }
    const Eigen::Vector3d centre = MedianPosition(points, residuals);
    for (const auto& p : points)
      for (int axis = 0; axis < 3; ++axis) position_residuals.push_back(std::abs(p(axis) - centre(axis)));
    const Eigen::Matrix3d R_centre = RobustMeanRotation(symmetries, rotations, coeffs, scratch);
    AppendAngles(symmetries, R_centre, rotations, rotation_residuals);
  }
  for (bool rest : observed_at_rest) noise.rest_frames += rest ? 1 : 0;
  if (noise.rest_frames < min_count) return noise;
  noise.position_sigma = kMadToSigma * Median(position_residuals);
  noise.rotation_sigma = Median(rotation_residuals) / RotationMedianFactor(symmetries);
  noise.measured = true;
  return noise;
}

std::vector<TrackFilterSummary> FilterTracks(const Domain& domain, DemoTracks& tracks,
                                             const TrackFilterParams& params) {
  if (params.fit_half_window < 2) throw std::invalid_argument("FilterTracks: fit_half_window must be at least 2");
  std::vector<TrackFilterSummary> summaries;
  for (ObjectTrack& track : tracks.tracks) {
    TrackFilterSummary summary;
    summary.obj_id = track.obj_id;
    const ObjectModel* model = domain.FindObjectById(track.obj_id);
    const ObjectSymmetries symmetries = model ? model->symmetries : ObjectSymmetries{};
    const std::vector<PoseSample> reported = track.samples;
    summary.canonicalized = CanonicalizeTrack(symmetries, track);
    if (!params.enabled || !(tracks.fps > 0.0)) {
      if (tracks.fps > 0.0) summary.noise = EstimateTrackNoise(track, tracks.fps, symmetries);
      summaries.push_back(std::move(summary));
      continue;
    }
    const int n = static_cast<int>(track.samples.size());
    const TrackNoise first_noise = EstimateTrackNoise(track, tracks.fps, symmetries);
    const double sigma_p = std::max(first_noise.position_sigma, 5e-4);
    const double sigma_r = std::max(first_noise.rotation_sigma, 0.2 * M_PI / 180.0);
    std::vector<std::string> reasons(static_cast<size_t>(n));
    // Takes what a test found into `reasons`; whether it found anything.
    const auto adopt = [&](const std::vector<std::string>& found) {
      bool any = false;
      for (size_t i = 0; i < found.size(); ++i)
        if (!found[i].empty()) {
          reasons[i] = found[i];
          any = true;
        }
      return any;
    };
    const auto usable = [&](int f) {
      return IsObserved(track.samples[static_cast<size_t>(f)]) && reasons[static_cast<size_t>(f)].empty();
    };

    // Physically impossible poses.
    const bool has_mesh = model && !model->mesh.empty();
    const Eigen::AlignedBox3d bounds = has_mesh ? model->mesh.Bounds() : Eigen::AlignedBox3d();
    for (int f = 0; f < n; ++f) {
      if (!usable(f)) continue;
      const Eigen::Isometry3d& X = track.samples[static_cast<size_t>(f)].X_WO;
      const Eigen::Vector3d p = X.translation();
      const double below = has_mesh ? -LowestPointZ(bounds, X) : -p.z();
      const double off_x = std::max(domain.table_min.x() - p.x(), p.x() - domain.table_max.x());
      const double off_y = std::max(domain.table_min.y() - p.y(), p.y() - domain.table_max.y());
      const bool has_table = (domain.table_max - domain.table_min).minCoeff() > 0.0;
      if (below > params.below_table + 4.0 * sigma_p) {
        reasons[static_cast<size_t>(f)] = "its lowest point " + Metres(below) + " under the table";
      } else if (has_table && std::max(off_x, off_y) > params.off_table) {
        reasons[static_cast<size_t>(f)] = Metres(std::max(off_x, off_y)) + " outside the table's edges";
      } else if (p.z() > params.max_height) {
        reasons[static_cast<size_t>(f)] = Metres(p.z()) + " above the table";
      }
    }

    // Consistency with the neighbouring observations: a robust line through
    // up to fit_half_window observations each side (within 3× as many
    // frames), and the robust mean of their rotations. Two passes, each judging
    // every frame against what the previous passes kept.
    const int h = params.fit_half_window;
    const double rotation_factor = RotationMedianFactor(symmetries);
    // The samples do not change until every test has run: their quaternions are taken once.
    const std::vector<Eigen::Vector4d> observed_coeffs = ObservedCoeffs(track);
    FitScratch scratch;
    std::vector<double> t, neighbour_residuals, neighbour_angles;
    std::vector<Eigen::Vector3d> p;
    std::vector<Eigen::Matrix3d> R;
    std::vector<Eigen::Vector4d> coeffs;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::string> found(static_cast<size_t>(n));
      for (int f = 0; f < n; ++f) {
        if (!usable(f)) continue;
        t.clear();
        p.clear();
        R.clear();
        coeffs.clear();
        const auto take = [&](int g) {
          t.push_back(g - f);
          p.push_back(track.samples[static_cast<size_t>(g)].X_WO.translation());
          R.push_back(track.samples[static_cast<size_t>(g)].X_WO.linear());
          coeffs.push_back(observed_coeffs[static_cast<size_t>(g)]);
        };
        int taken = 0;
        for (int g = f - 1; g >= std::max(0, f - 3 * h) && taken < h; --g)
          if (usable(g)) {
            take(g);
            ++taken;
          }
        taken = 0;
        for (int g = f + 1; g <= std::min(n - 1, f + 3 * h) && taken < h; ++g)
          if (usable(g)) {
            take(g);
            ++taken;
          }
        if (t.size() < 4) continue;
        Eigen::Vector3d slope;
        const Eigen::Vector3d predicted = TheilSenAtZero(t, p, &slope, scratch);
        neighbour_residuals.clear();
        for (size_t j = 0; j < t.size(); ++j) neighbour_residuals.push_back((p[j] - predicted - slope * t[j]).norm());
        const double local_sigma = MedianInPlace(neighbour_residuals) / kChi3Median;
        const double residual = (track.samples[static_cast<size_t>(f)].X_WO.translation() - predicted).norm();
        const double threshold =
            std::max(params.outlier_min_distance, params.outlier_sigmas * std::max(sigma_p, local_sigma));
        if (residual > threshold) {
          found[static_cast<size_t>(f)] = Metres(residual) + " from the robust fit of its neighbours (allowed " +
                                          Metres(threshold) + ")";
          continue;
        }
        const Eigen::Matrix3d R_centre = RobustMeanRotation(symmetries, R, coeffs, scratch);
        neighbour_angles.clear();
        AppendAngles(symmetries, R_centre, R, neighbour_angles);
        const double local_rotation_sigma = MedianInPlace(neighbour_angles) / rotation_factor;
        const double angle =
            SymmetricRotationAngle(symmetries, R_centre, track.samples[static_cast<size_t>(f)].X_WO.linear());
        const double rotation_threshold = std::max(params.outlier_min_rotation,
                                                   params.outlier_sigmas * std::max(sigma_r, local_rotation_sigma));
        if (angle > rotation_threshold) {
          found[static_cast<size_t>(f)] = "turned " + Degrees(angle) + " from its neighbours (allowed " +
                                          Degrees(rotation_threshold) + ")";
        }
      }
      if (!adopt(found)) break;
    }

    // Consistency with a rest: where the object rests over the half second
    // before an observation and over the half second after it, at one place
    // (each side's robust spread is the noise's and their medians agree),
    // that place is where the object is, and an observation far from it is
    // a gross error however many frames the error lasts (up to nearly half of
    // each side: the median's breakdown), which a local line cannot tell. A
    // motion that starts or ends next to the observation leaves one side
    // moving or the sides apart, and is not judged here.
    // Passes until nothing more is found (a long error's middle goes first,
    // its ends once the middle no longer outvotes the rest), at most 4.
    for (int pass = 0; pass < 4; ++pass) {
      const int reach = std::max(h, static_cast<int>(std::lround(0.5 * tracks.fps)));
      std::vector<std::string> found(static_cast<size_t>(n));
      std::vector<Eigen::Vector3d> before, after, both;
      std::vector<double> residuals;
      const auto robust_spread = [&](const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre) {
        residuals.resize(3 * points.size());
        for (size_t i = 0; i < points.size(); ++i)
          for (int axis = 0; axis < 3; ++axis) residuals[3 * i + axis] = std::abs(points[i](axis) - centre(axis));
        return kMadToSigma * MedianInPlace(residuals);
      };
      for (int f = 0; f < n; ++f) {
        if (!usable(f)) continue;
        before.clear();
        after.clear();
        for (int g = std::max(0, f - reach); g < f; ++g)
          if (usable(g)) before.push_back(track.samples[static_cast<size_t>(g)].X_WO.translation());
        for (int g = f + 1; g <= std::min(n - 1, f + reach); ++g)
          if (usable(g)) after.push_back(track.samples[static_cast<size_t>(g)].X_WO.translation());
        if (2 * static_cast<int>(before.size()) < reach || 2 * static_cast<int>(after.size()) < reach) continue;
        const Eigen::Vector3d centre_before = MedianPosition(before, residuals);
        const Eigen::Vector3d centre_after = MedianPosition(after, residuals);
        if (robust_spread(before, centre_before) > 2.0 * sigma_p || robust_spread(after, centre_after) > 2.0 * sigma_p)
          continue;  // a side moves
        if ((centre_before - centre_after).norm() > std::max(0.5 * params.outlier_min_distance, 3.0 * sigma_p))
          continue;  // the object moved from one place to another
        both = before;
        both.insert(both.end(), after.begin(), after.end());
        const Eigen::Vector3d centre = MedianPosition(both, residuals);
        const double residual = (track.samples[static_cast<size_t>(f)].X_WO.translation() - centre).norm();
        const double threshold = std::max(params.outlier_min_distance, params.outlier_sigmas * sigma_p);
        if (residual > threshold)
          found[static_cast<size_t>(f)] =
              Metres(residual) + " from where it rests before and after (allowed " + Metres(threshold) + ")";
      }
      if (!adopt(found)) break;
    }

    // Plausible speed: an observation that needs a faster move than a hand
    // makes both to reach it and to leave it is a spike (catches what the
    // fit cannot judge: sparse observations, track ends).
    {
      std::vector<std::string> found(static_cast<size_t>(n));
      int previous = -1;
      for (int f = 0; f < n; ++f) {
        if (!usable(f)) continue;
        int next = -1;
        for (int g = f + 1; g < n; ++g)
          if (usable(g)) {
            next = g;
            break;
          }
        const Eigen::Vector3d p_f = track.samples[static_cast<size_t>(f)].X_WO.translation();
        const auto too_fast = [&](int g) {
          const double dt = std::abs(g - f) / tracks.fps;
          const double distance = (track.samples[static_cast<size_t>(g)].X_WO.translation() - p_f).norm();
          return distance > params.max_speed * dt + params.outlier_sigmas * sigma_p * std::sqrt(2.0);
        };
        // Only between two neighbours: at a track end the fit judges.
        if (previous >= 0 && next >= 0 && too_fast(previous) && too_fast(next)) {
          const double dt = (f - previous) / tracks.fps;
          const double speed = (track.samples[static_cast<size_t>(previous)].X_WO.translation() - p_f).norm() / dt;
          char buffer[96];
          std::snprintf(buffer, sizeof buffer, "a move of %.1f m/s to and from its neighbours (allowed %.1f)", speed,
                        params.max_speed);
          found[static_cast<size_t>(f)] = buffer;
        } else {
          previous = f;
        }
      }
      adopt(found);
    }

    for (int f = 0; f < n; ++f) {
      const size_t i = static_cast<size_t>(f);
      if (reasons[i].empty()) continue;
      RejectedPose rejected;
      rejected.frame = f;
      rejected.X_WO = reported[i].X_WO;
      rejected.score = reported[i].score;
      rejected.reason = reasons[i];
      track.rejected.push_back(std::move(rejected));
      track.samples[i] = PoseSample{};
      ++summary.rejected;
    }
    std::sort(track.rejected.begin(), track.rejected.end(),
              [](const RejectedPose& a, const RejectedPose& b) { return a.frame < b.frame; });
    // With nothing rejected the samples are the ones first_noise measured: the same noise, not measured again.
    summary.noise = summary.rejected == 0 ? first_noise : EstimateTrackNoise(track, tracks.fps, symmetries);
    summaries.push_back(std::move(summary));
  }
  return summaries;
}

}  // namespace motive
