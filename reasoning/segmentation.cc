#include "reasoning/segmentation.h"

#include "reasoning/tracks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motive {

ParamSet SegmentationParams::ToParamSet() const {
  ParamSet p;
  p.Declare("seg_smoothing_half_window", smoothing_half_window, 0, 60,
            "frames each side of the local linear fit that smooths positions", true);
  p.Declare("seg_speed_enter", speed_enter, 0.0, 10.0, "m/s above which an object starts moving");
  p.Declare("seg_speed_leave", speed_leave, 0.0, 10.0, "m/s below which a moving object is still");
  p.Declare("seg_displacement_enter", displacement_enter, 0.0, 10.0,
            "m from the rest position that starts a segment");
  p.Declare("seg_rotation_enter", rotation_enter, 0.0, M_PI,
            "rad from the rest orientation that starts a segment");
  p.Declare("seg_angular_speed_enter", angular_speed_enter, 0.0, 100.0,
            "rad/s above which an object starts moving");
  p.Declare("seg_angular_speed_leave", angular_speed_leave, 0.0, 100.0,
            "rad/s below which a moving object is still");
  p.Declare("seg_rest_frames", rest_frames, 1, 1000, "still frames that end a segment", true);
  p.Declare("seg_merge_gap_frames", merge_gap_frames, 0, 1000,
            "segments of one object at most this many frames apart are merged", true);
  p.Declare("seg_min_segment_frames", min_segment_frames, 1, 10000,
            "segments shorter than this are dropped", true);
  p.Declare("seg_require_support", require_support ? 1 : 0, 0, 1,
            "1: an object rests only when lying on the table", true);
  p.Declare("seg_support_tolerance", support_tolerance, 0.0, 1.0,
            "m above the table that still counts as lying on it");
  return p;
}

SegmentationParams SegmentationParams::FromParamSet(const ParamSet& p) {
  SegmentationParams s;
  s.smoothing_half_window = static_cast<int>(p.Get("seg_smoothing_half_window"));
  s.speed_enter = p.Get("seg_speed_enter");
  s.speed_leave = p.Get("seg_speed_leave");
  s.displacement_enter = p.Get("seg_displacement_enter");
  s.rotation_enter = p.Get("seg_rotation_enter");
  s.angular_speed_enter = p.Get("seg_angular_speed_enter");
  s.angular_speed_leave = p.Get("seg_angular_speed_leave");
  s.rest_frames = static_cast<int>(p.Get("seg_rest_frames"));
  s.merge_gap_frames = static_cast<int>(p.Get("seg_merge_gap_frames"));
  s.min_segment_frames = static_cast<int>(p.Get("seg_min_segment_frames"));
  s.require_support = p.Get("seg_require_support") != 0.0;
  s.support_tolerance = p.Get("seg_support_tolerance");
  return s;
}

void SegmentationParams::Set(std::string_view name, double value) {
  ParamSet p = ToParamSet();
  p.Set(name, value);
  *this = FromParamSet(p);
}

namespace {

double RotationAngle(const Eigen::Matrix3d& R_A, const Eigen::Matrix3d& R_B) {
  return Eigen::AngleAxisd(R_A.transpose() * R_B).angle();
}

// Lowest world z of the mesh's bounding box at X_WO: conservative (never
// higher than the mesh itself), and eight points instead of every vertex.
double LowestPointZ(const Eigen::AlignedBox3d& bounds, const Eigen::Isometry3d& X_WO) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner) {
    const auto c = static_cast<Eigen::AlignedBox3d::CornerType>(corner);
    lowest = std::min(lowest, (X_WO * bounds.corner(c)).z());
  }
  return lowest;
}

// Per-frame motion signals of one track.
struct MotionSignals {
  SmoothedTrack smoothed;
  std::vector<bool> known;
  std::vector<double> speed;          // m/s, smoothed
  std::vector<double> angular_speed;  // rad/s
  std::vector<bool> supported;
};

MotionSignals ComputeSignals(const ObjectTrack& track, double fps, const TriangleMesh* mesh,
                             const SegmentationParams& params) {
  const int n = static_cast<int>(track.samples.size());
  MotionSignals signals;
  signals.smoothed = SmoothTrack(track, fps, params.smoothing_half_window);
  const SmoothedTrack& smoothed = signals.smoothed;
  signals.known.assign(static_cast<size_t>(n), false);
  signals.speed.assign(static_cast<size_t>(n), 0.0);
  signals.angular_speed.assign(static_cast<size_t>(n), 0.0);
  signals.supported.assign(static_cast<size_t>(n), true);
  const bool check_support = params.require_support && mesh && !mesh->empty();
  const Eigen::AlignedBox3d bounds = check_support ? mesh->Bounds() : Eigen::AlignedBox3d();
  const int h = std::max(1, params.smoothing_half_window);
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
          RotationAngle(track.samples[static_cast<size_t>(before)].X_WO.rotation(),
                        track.samples[static_cast<size_t>(after)].X_WO.rotation()) *
          fps / (after - before);
    }
    if (check_support)
      signals.supported[f] = LowestPointZ(bounds, sample.X_WO) <= params.support_tolerance;
  }
  return signals;
}

}  // namespace

std::vector<Segment> SegmentTrack(const ObjectTrack& track, double fps, const TriangleMesh* mesh,
                                  const SegmentationParams& params) {
  if (!(params.speed_leave <= params.speed_enter) ||
      !(params.angular_speed_leave <= params.angular_speed_enter)) {
    throw std::invalid_argument("SegmentTrack: leave thresholds must not exceed enter thresholds");
  }
  const int n = static_cast<int>(track.samples.size());
  const MotionSignals signals = ComputeSignals(track, fps, mesh, params);
  const SmoothedTrack& smoothed = signals.smoothed;
  const auto is_still = [&](int frame) {
    const size_t f = static_cast<size_t>(frame);
    return signals.speed[f] < params.speed_leave &&
           signals.angular_speed[f] < params.angular_speed_leave && signals.supported[f];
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
      const bool starts = signals.speed[f] > params.speed_enter ||
                          signals.angular_speed[f] > params.angular_speed_enter ||
                          (smoothed.position[f] - rest_position).norm() > params.displacement_enter ||
                          RotationAngle(rest_rotation, track.samples[f].X_WO.rotation()) >
                              params.rotation_enter;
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
  std::vector<Segment> kept;
  for (const Segment& s : merged)
    if (s.end_frame - s.start_frame + 1 >= params.min_segment_frames) kept.push_back(s);
  return kept;
}

namespace {

std::vector<Segment> SegmentAll(const Domain* domain, const DemoTracks& tracks,
                                const SegmentationParams& params) {
  std::vector<Segment> segments;
  for (const ObjectTrack& track : tracks.tracks) {
    const ObjectModel* model = domain ? domain->FindObjectById(track.obj_id) : nullptr;
    const std::vector<Segment> own =
        SegmentTrack(track, tracks.fps, model ? &model->mesh : nullptr, params);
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
