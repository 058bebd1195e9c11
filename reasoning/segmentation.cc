#include "reasoning/segmentation.h"

#include "reasoning/robust_stats.h"
#include "reasoning/symmetry.h"
#include "reasoning/tracks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace motive {

namespace {

/// Every parameter of SegmentationParams, declared once.
const ParamTable<SegmentationParams>& SegmentationParamsTable() {
  static const ParamTable<SegmentationParams> table = [] {
    ParamTable<SegmentationParams> t;
    t.Add("seg_smoothing_half_window", &SegmentationParams::smoothing_half_window, 0, 60,
          "frames each side of the local linear fit that smooths positions");
    t.Add("seg_speed_enter", &SegmentationParams::speed_enter, 0.0, 10.0,
          "m/s above which an object starts moving");
    t.Add("seg_speed_leave", &SegmentationParams::speed_leave, 0.0, 10.0,
          "m/s below which a moving object is still");
    t.Add("seg_displacement_enter", &SegmentationParams::displacement_enter, 0.0, 10.0,
          "m from the rest position that starts a segment");
    t.Add("seg_rotation_enter", &SegmentationParams::rotation_enter, 0.0, M_PI,
          "rad from the rest orientation that starts a segment");
    t.Add("seg_angular_speed_enter", &SegmentationParams::angular_speed_enter, 0.0, 100.0,
          "rad/s above which an object starts moving");
    t.Add("seg_angular_speed_leave", &SegmentationParams::angular_speed_leave, 0.0, 100.0,
          "rad/s below which a moving object is still");
    t.Add("seg_rest_frames", &SegmentationParams::rest_frames, 1, 1000,
          "still frames that end a segment");
    t.Add("seg_merge_gap_frames", &SegmentationParams::merge_gap_frames, 0, 1000,
          "segments of one object at most this many frames apart are merged");
    t.Add("seg_min_segment_frames", &SegmentationParams::min_segment_frames, 1, 10000,
          "segments shorter than this are dropped");
    t.Add("seg_require_support", &SegmentationParams::require_support, 0, 1,
          "1: an object rests only when lying on the table");
    t.Add("seg_support_tolerance", &SegmentationParams::support_tolerance, 0.0, 1.0,
          "m above the table that still counts as lying on it");
    t.Add("seg_adapt_to_noise", &SegmentationParams::adapt_to_noise, 0, 1,
          "1: raise every threshold to what the track's noise, measured at rest, produces there");
    t.Add("seg_noise_margin", &SegmentationParams::noise_margin, 1.0, 100.0,
          "leave thresholds at least this times the 99th percentile of their signal at rest");
    t.Add("seg_noise_speed_target", &SegmentationParams::noise_speed_target, 1e-4, 10.0,
          "m/s: smoothing widens until white noise moves the speed less than this");
    t.Add("seg_max_smoothing_half_window", &SegmentationParams::max_smoothing_half_window, 0, 120,
          "the widest smoothing half window noise may ask for");
    t.Add("seg_min_displacement", &SegmentationParams::min_displacement, 0.0, 10.0,
          "m: a segment moves its object at least this far from its start, or turns it past the rotation threshold");
    return t;
  }();
  return table;
}

}  // namespace

ParamSet SegmentationParams::ToParamSet() const { return SegmentationParamsTable().ToParamSet(*this); }

SegmentationParams SegmentationParams::FromParamSet(const ParamSet& p) { return SegmentationParamsTable().FromParamSet(p); }

void SegmentationParams::Set(std::string_view name, double value) { SegmentationParamsTable().Set(*this, name, value); }

namespace {

// Per-frame motion signals of one track.
struct MotionSignals {
  SmoothedTrack smoothed;
  std::vector<bool> known;
  std::vector<double> speed;          // m/s, smoothed
  std::vector<double> angular_speed;  // rad/s, modulo the symmetries
  std::vector<bool> supported;
};

MotionSignals ComputeSignals(const ObjectTrack& track, double fps, const TriangleMesh* mesh, bool require_support,
                             int half_window, double support_tolerance, const ObjectSymmetries& symmetries) {
  const int n = static_cast<int>(track.samples.size());
  MotionSignals signals;
  signals.smoothed = SmoothTrack(track, fps, half_window);
  const SmoothedTrack& smoothed = signals.smoothed;
  signals.known.assign(static_cast<size_t>(n), false);
  signals.speed.assign(static_cast<size_t>(n), 0.0);
  signals.angular_speed.assign(static_cast<size_t>(n), 0.0);
  signals.supported.assign(static_cast<size_t>(n), true);
  const bool check_support = require_support && mesh && !mesh->empty();
  const Eigen::AlignedBox3d bounds = check_support ? mesh->Bounds() : Eigen::AlignedBox3d();
  const int h = std::max(1, half_window);
  for (int frame = 0; frame < n; ++frame) {
    const PoseSample& sample = track.samples[static_cast<size_t>(frame)];
    if (!sample.known()) continue;
    const size_t f = static_cast<size_t>(frame);
    signals.known[f] = true;
    if (smoothed.velocity_known[f]) signals.speed[f] = smoothed.velocity[f].norm();
    // Angular speed over the widest known pair within ±h frames: a short
    // baseline would turn orientation noise into speed.
    int before = frame, after = frame;
    for (int tau = std::max(0, frame - h); tau < frame; ++tau)
      if (track.samples[static_cast<size_t>(tau)].known()) { before = tau; break; }
    for (int tau = std::min(n - 1, frame + h); tau > frame; --tau)
      if (track.samples[static_cast<size_t>(tau)].known()) { after = tau; break; }
    if (after > before) {
      signals.angular_speed[f] =
          SymmetricRotationAngle(symmetries, track.samples[static_cast<size_t>(before)].X_WO.rotation(),
                                 track.samples[static_cast<size_t>(after)].X_WO.rotation()) *
          fps / (after - before);
    }
    if (check_support) {
      // On the smoothed position: one noisy frame does not lift an object.
      Eigen::Isometry3d X = sample.X_WO;
      if (smoothed.known[f]) X.translation() = smoothed.position[f];
      signals.supported[f] = LowestPointZ(bounds, X) <= support_tolerance;
    }
  }
  return signals;
}

EffectiveThresholds Unadapted(const SegmentationParams& params) {
  EffectiveThresholds t;
  t.smoothing_half_window = params.smoothing_half_window;
  t.speed_enter = params.speed_enter;
  t.speed_leave = params.speed_leave;
  t.angular_speed_enter = params.angular_speed_enter;
  t.angular_speed_leave = params.angular_speed_leave;
  t.displacement_enter = params.displacement_enter;
  t.rotation_enter = params.rotation_enter;
  t.support_tolerance = params.support_tolerance;
  t.min_displacement = params.min_displacement;
  return t;
}

}  // namespace

EffectiveThresholds SegmentationThresholds(const ObjectTrack& track, double fps, const TriangleMesh* mesh,
                                           const SegmentationParams& params, const ObjectSymmetries& symmetries) {
  EffectiveThresholds t = Unadapted(params);
  if (!params.adapt_to_noise || !(fps > 0.0)) return t;
  t.noise = EstimateTrackNoise(track, fps, symmetries);
  if (!t.noise.measured) return t;
  const double sigma = t.noise.position_sigma;
  // Widen the smoothing until white noise of this sigma moves the fitted
  // speed (per axis) less than the target: sigma·sqrt(12 / (N (N² − 1)))·fps.
  int h = params.smoothing_half_window;
  const auto speed_noise = [&](int half) {
    const double N = 2.0 * half + 1.0;
    return sigma * std::sqrt(12.0 / (N * (N * N - 1.0))) * fps;
  };
  while (h < params.max_smoothing_half_window && h > 0 && speed_noise(h) > params.noise_speed_target) ++h;
  t.smoothing_half_window = h;

  // What the noise does to each signal while the object rests.
  const double size = mesh && !mesh->empty() ? 0.5 * mesh->Bounds().sizes().norm() : 0.0;
  const double N = 2.0 * std::max(h, 1) + 1.0;
  t.support_tolerance =
      params.support_tolerance + 3.0 * sigma / std::sqrt(N) + 3.0 * t.noise.rotation_sigma * size;
  const MotionSignals signals =
      ComputeSignals(track, fps, mesh, false, h, t.support_tolerance, symmetries);
  const int n = static_cast<int>(track.samples.size());
  // Frames whose signals see only rest: the rest windows shrunk by the
  // smoothing's reach, so that no motion leaks into the noise's statistics.
  std::vector<bool> quiet(static_cast<size_t>(n), false);
  {
    const int reach = std::max(h, 1) + 1;
    int last_moving = -1000000;
    std::vector<int> since(static_cast<size_t>(n)), until(static_cast<size_t>(n));
    for (int f = 0; f < n; ++f) {
      if (!t.noise.at_rest[static_cast<size_t>(f)]) last_moving = f;
      since[static_cast<size_t>(f)] = f - last_moving;
    }
    int next_moving = 1000000;
    for (int f = n - 1; f >= 0; --f) {
      if (!t.noise.at_rest[static_cast<size_t>(f)]) next_moving = f;
      until[static_cast<size_t>(f)] = next_moving - f;
    }
    for (int f = 0; f < n; ++f)
      quiet[static_cast<size_t>(f)] = since[static_cast<size_t>(f)] > reach && until[static_cast<size_t>(f)] > reach;
  }
  const int lag = std::max(params.rest_frames, static_cast<int>(std::lround(0.5 * fps)));
  std::vector<double> speeds, angular_speeds, displacements, rotations;
  for (int f = 0; f < n; ++f) {
    const size_t i = static_cast<size_t>(f);
    if (!quiet[i] || !signals.known[i]) continue;
    if (signals.smoothed.velocity_known[i]) speeds.push_back(signals.speed[i]);
    angular_speeds.push_back(signals.angular_speed[i]);
    const int g = f + lag;
    if (g >= n) continue;
    bool rest_between = true;
    for (int k = f; k <= g && rest_between; ++k) rest_between = quiet[static_cast<size_t>(k)];
    if (!rest_between || !signals.known[static_cast<size_t>(g)]) continue;
    if (signals.smoothed.known[i] && signals.smoothed.known[static_cast<size_t>(g)])
      displacements.push_back((signals.smoothed.position[i] - signals.smoothed.position[static_cast<size_t>(g)]).norm());
    rotations.push_back(SymmetricRotationAngle(symmetries, track.samples[i].X_WO.linear(),
                                               track.samples[static_cast<size_t>(g)].X_WO.linear()));
  }
  constexpr size_t kMinSamples = 20;
  const double m = params.noise_margin;
  // The 99th percentile, read as 1.2 × the 95th (their ratio for the norm of
  // a normal vector) so that a stray frame of motion or an outlier the
  // filter kept does not set it.
  const auto high = [](const std::vector<double>& values) { return 1.2 * Quantile(values, 0.95); };
  if (speeds.size() >= kMinSamples) {
    const double ratio = params.speed_leave > 0.0 ? params.speed_enter / params.speed_leave : 2.0;
    t.speed_leave = std::max(params.speed_leave, m * high(speeds));
    t.speed_enter = std::max(params.speed_enter, ratio * t.speed_leave);
  }
  if (angular_speeds.size() >= kMinSamples) {
    const double ratio =
        params.angular_speed_leave > 0.0 ? params.angular_speed_enter / params.angular_speed_leave : 2.0;
    t.angular_speed_leave = std::max(params.angular_speed_leave, m * high(angular_speeds));
    t.angular_speed_enter = std::max(params.angular_speed_enter, ratio * t.angular_speed_leave);
  }
  if (displacements.size() >= kMinSamples) {
    const double q = high(displacements);
    t.displacement_enter = std::max(params.displacement_enter, 1.5 * m * q);
    t.min_displacement = std::max(params.min_displacement, m * q);
  }
  if (rotations.size() >= kMinSamples)
    t.rotation_enter = std::max(params.rotation_enter, 1.5 * m * high(rotations));
  return t;
}

std::vector<Segment> SegmentTrack(const ObjectTrack& track, double fps, const TriangleMesh* mesh,
                                  const SegmentationParams& params, const ObjectSymmetries& symmetries) {
  if (!(params.speed_leave <= params.speed_enter) ||
      !(params.angular_speed_leave <= params.angular_speed_enter)) {
    throw std::invalid_argument("SegmentTrack: leave thresholds must not exceed enter thresholds");
  }
  if (!(fps > 0.0)) throw std::invalid_argument("SmoothTrack: fps must be positive");
  const int n = static_cast<int>(track.samples.size());
  const EffectiveThresholds th = SegmentationThresholds(track, fps, mesh, params, symmetries);
  const MotionSignals signals = ComputeSignals(track, fps, mesh, params.require_support, th.smoothing_half_window,
                                               th.support_tolerance, symmetries);
  const SmoothedTrack& smoothed = signals.smoothed;
  const auto rotation_between = [&](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return SymmetricRotationAngle(symmetries, a, b);
  };
  // Where the noise estimate found a rest (a second of poses within the
  // noise of their median), the object is still whatever its speed signal
  // says: the fitted speed is noisiest where its window is one-sided, at the
  // ends of a track and of dropouts.
  const auto in_rest_window = [&](int frame) {
    return !th.noise.at_rest.empty() && th.noise.at_rest[static_cast<size_t>(frame)];
  };
  // The median of the observed positions within the smoothing window.
  const auto LocalMedian = [&](int frame) {
    std::vector<Eigen::Vector3d> around;
    for (int g = std::max(0, frame - th.smoothing_half_window); g <= std::min(n - 1, frame + th.smoothing_half_window); ++g)
      if (track.samples[static_cast<size_t>(g)].status == PoseStatus::kObserved)
        around.push_back(track.samples[static_cast<size_t>(g)].X_WO.translation());
    return around.empty() ? smoothed.position[static_cast<size_t>(frame)] : MedianPosition(around);
  };
  const auto is_still = [&](int frame) {
    const size_t f = static_cast<size_t>(frame);
    return signals.supported[f] && ((signals.speed[f] < th.speed_leave &&
                                     signals.angular_speed[f] < th.angular_speed_leave) ||
                                    in_rest_window(frame));
  };

  std::vector<Segment> raw;
  bool moving = false;
  bool has_rest = false;
  Eigen::Vector3d rest_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rest_rotation = Eigen::Matrix3d::Identity();
  int start = 0;
  int still_count = 0;
  int first_still_frame = -1;
  int previous_end = -1;
  int last_known = -1;
  const auto set_rest = [&](int frame) {
    rest_position = smoothed.position[static_cast<size_t>(frame)];
    rest_rotation = track.samples[static_cast<size_t>(frame)].X_WO.rotation();
    has_rest = true;
  };

  for (int frame = 0; frame < n; ++frame) {
    const size_t f = static_cast<size_t>(frame);
    if (!signals.known[f]) continue;  // a dropout changes nothing
    last_known = frame;
    if (!moving) {
      if (!has_rest) {
        // A track may begin mid-motion; only a still, supported pose is a rest pose.
        if (is_still(frame)) set_rest(frame);
        continue;
      }
      // Inside a rest window only a rest elsewhere starts a motion (an object
      // that reappears moved after a dropout), judged on the median of the
      // observations around, not on the speed fit, which is noisiest there.
      const bool starts =
          in_rest_window(frame)
              ? (LocalMedian(frame) - rest_position).norm() > th.displacement_enter
              : signals.speed[f] > th.speed_enter || signals.angular_speed[f] > th.angular_speed_enter ||
                    (smoothed.position[f] - rest_position).norm() > th.displacement_enter ||
                    rotation_between(rest_rotation, track.samples[f].X_WO.rotation()) > th.rotation_enter;
      if (!starts) continue;
      // The enter test fires late; the motion began at the last still frame
      // before it (the rest pose s), found by walking back over the rise.
      start = frame;
      for (int tau = frame - 1; tau > previous_end; --tau) {
        if (!signals.known[static_cast<size_t>(tau)]) continue;
        start = tau;
        if (is_still(tau)) break;
      }
      moving = true;
      still_count = 0;
      first_still_frame = -1;
      continue;
    }
    if (is_still(frame)) {
      if (still_count == 0) first_still_frame = frame;
      ++still_count;
      if (still_count >= params.rest_frames) {
        Segment segment;
        segment.obj_id = track.obj_id;
        segment.start_frame = start;
        segment.end_frame = first_still_frame;
        raw.push_back(segment);
        previous_end = first_still_frame;
        moving = false;
        set_rest(frame);
      }
    } else {
      still_count = 0;
    }
  }
  if (moving && last_known > start) {
    Segment segment;
    segment.obj_id = track.obj_id;
    segment.start_frame = start;
    segment.end_frame = still_count > 0 ? first_still_frame : last_known;
    raw.push_back(segment);
  }

  std::vector<Segment> merged;
  for (const Segment& s : raw) {
    if (!merged.empty() && s.start_frame - merged.back().end_frame <= params.merge_gap_frames) {
      merged.back().end_frame = s.end_frame;
    } else {
      merged.push_back(s);
    }
  }
  // A manipulation moves its object: a segment whose position (the median
  // of the observations around each frame: robust to a stray outlier and to
  // the one-sided fit at a track's end) never leaves its start by the
  // minimum displacement, and whose rotation never turns past the rotation
  // threshold, is noise.
  const auto moved_enough = [&](const Segment& s) {
    const PoseSample* first = nullptr;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    for (int f = s.start_frame; f <= s.end_frame; ++f) {
      const size_t i = static_cast<size_t>(f);
      if (!signals.known[i] || !smoothed.known[i]) continue;
      if (first == nullptr) {
        first = &track.samples[i];
        p0 = LocalMedian(f);
        continue;
      }
      if ((LocalMedian(f) - p0).norm() >= th.min_displacement) return true;
      if (rotation_between(first->X_WO.linear(), track.samples[i].X_WO.linear()) >= th.rotation_enter) return true;
    }
    return false;
  };
  std::vector<Segment> kept;
  for (const Segment& s : merged)
    if (s.end_frame - s.start_frame + 1 >= params.min_segment_frames && moved_enough(s)) kept.push_back(s);
  return kept;
}

namespace {

std::vector<Segment> SegmentAll(const Domain* domain, const DemoTracks& tracks,
                                const SegmentationParams& params) {
  std::vector<Segment> segments;
  for (const ObjectTrack& track : tracks.tracks) {
    const ObjectModel* model = domain ? domain->FindObjectById(track.obj_id) : nullptr;
    const std::vector<Segment> own = SegmentTrack(track, tracks.fps, model ? &model->mesh : nullptr, params,
                                                  model ? model->symmetries : ObjectSymmetries{});
    segments.insert(segments.end(), own.begin(), own.end());
  }
  std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
    if (a.start_frame != b.start_frame) return a.start_frame < b.start_frame;
    return a.obj_id < b.obj_id;
  });
  return segments;
}

}  // namespace

std::vector<Segment> SegmentDemo(const Domain& domain, const DemoTracks& tracks,
                                 const SegmentationParams& params) {
  return SegmentAll(&domain, tracks, params);
}

std::vector<Segment> SegmentDemo(const DemoTracks& tracks, const SegmentationParams& params) {
  return SegmentAll(nullptr, tracks, params);
}

}  // namespace motive
