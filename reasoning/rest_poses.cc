#include "reasoning/rest_poses.h"

#include "reasoning/robust_stats.h"
#include "reasoning/symmetry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motive {
namespace {

// The mean of unit quaternions in one hemisphere, normalised.
Eigen::Quaterniond MeanQuaternion(const std::vector<Eigen::Quaterniond>& qs, const Eigen::Quaterniond& hemisphere) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const auto& q : qs) sum += (q.dot(hemisphere) < 0 ? -1.0 : 1.0) * q.coeffs();
  if (sum.norm() < 1e-12) return hemisphere;
  Eigen::Quaterniond mean;
  mean.coeffs() = sum.normalized();
  return mean;
}

}  // namespace

bool RobustRestPose(const ObjectTrack& track, int first, int last, const ObjectSymmetries& symmetries,
                    Eigen::Isometry3d* X_WO, double* spread) {
  first = std::max(first, 0);
  last = std::min(last, static_cast<int>(track.samples.size()) - 1);
  std::vector<const PoseSample*> used;
  for (int f = first; f <= last; ++f)
    if (track.samples[static_cast<size_t>(f)].status == PoseStatus::kObserved) used.push_back(&track.samples[static_cast<size_t>(f)]);
  if (used.empty())
    for (int f = first; f <= last; ++f)
      if (track.samples[static_cast<size_t>(f)].known()) used.push_back(&track.samples[static_cast<size_t>(f)]);
  if (used.empty()) return false;

  // Positions of a point the symmetries leave in place: the origin, or for
  // a continuous symmetry the axis point at its offset.
  const Eigen::Vector3d anchor =
      symmetries.continuous.empty() ? Eigen::Vector3d::Zero() : symmetries.continuous.front().offset;
  Eigen::Vector3d centre;
  std::vector<double> values;
  for (int axis = 0; axis < 3; ++axis) {
    values.clear();
    for (const PoseSample* s : used) values.push_back((s->X_WO * anchor)(axis));
    centre(axis) = Median(values);
  }
  if (spread) {
    values.clear();
    for (const PoseSample* s : used)
      for (int axis = 0; axis < 3; ++axis) values.push_back(std::abs((s->X_WO * anchor)(axis) - centre(axis)));
    *spread = kMadToSigma * Median(values);
  }

  // Rotation: start from the sample nearest the median position (a real
  // observation), average the quaternions of the samples within three
  // median angles of it (modulo the symmetries), and take the member of the
  // mean's class nearest the start (the mean of canonical rotations is
  // canonical up to the symmetries).
  size_t seed = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < used.size(); ++i) {
    const double d = (used[i]->X_WO * anchor - centre).squaredNorm();
    if (d < nearest) {
      nearest = d;
      seed = i;
    }
  }
  const Eigen::Matrix3d R_seed = used[seed]->X_WO.linear();
  std::vector<double> angles;
  for (const PoseSample* s : used) angles.push_back(SymmetricRotationAngle(symmetries, R_seed, s->X_WO.linear()));
  const double keep = 3.0 * Median(angles) + 1e-9;
  std::vector<Eigen::Quaterniond> inliers;
  for (size_t i = 0; i < used.size(); ++i) {
    if (angles[i] > keep) continue;
    // Bring each rotation to its class member nearest the seed so that
    // members of one class average as one.
    const Eigen::Isometry3d member = CanonicalPose(symmetries, used[i]->X_WO, &R_seed);
    inliers.emplace_back(Eigen::Quaterniond(member.linear()).normalized());
  }
  const Eigen::Quaterniond mean = MeanQuaternion(inliers, Eigen::Quaterniond(R_seed).normalized());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = mean.toRotationMatrix();
  // A continuous symmetry: keep the canonical form (the twist by the rule).
  if (!symmetries.continuous.empty()) pose.linear() = CanonicalPose(symmetries, pose, &R_seed).linear();
  pose.translation() = centre - pose.linear() * anchor;
  *X_WO = pose;
  return true;
}

DemoTracks RestRobustTracks(const Domain& domain, const DemoTracks& tracks, const std::vector<Segment>& segments) {
  DemoTracks out = tracks;
  for (ObjectTrack& track : out.tracks) {
    const int n = static_cast<int>(track.samples.size());
    if (n == 0) continue;
    const ObjectModel* model = domain.FindObjectById(track.obj_id);
    const ObjectSymmetries symmetries = model ? model->symmetries : ObjectSymmetries{};
    const ObjectTrack& original = *tracks.Find(track.obj_id);
    std::vector<bool> moving(static_cast<size_t>(n), false);
    std::vector<const Segment*> own;
    for (const Segment& s : segments) {
      if (s.obj_id != track.obj_id) continue;
      own.push_back(&s);
      for (int f = std::max(0, s.start_frame); f <= std::min(n - 1, s.end_frame); ++f) moving[static_cast<size_t>(f)] = true;
    }
    struct Rest {
      int first, last;
      Eigen::Isometry3d X_WO;
      double spread;
    };
    std::vector<Rest> rests;
    for (int f = 0; f < n;) {
      if (moving[static_cast<size_t>(f)]) {
        ++f;
        continue;
      }
      int last = f;
      while (last + 1 < n && !moving[static_cast<size_t>(last + 1)]) ++last;
      Rest rest{f, last, Eigen::Isometry3d::Identity(), 0.0};
      if (RobustRestPose(original, f, last, symmetries, &rest.X_WO, &rest.spread)) {
        for (int g = f; g <= last; ++g)
          if (track.samples[static_cast<size_t>(g)].known()) track.samples[static_cast<size_t>(g)].X_WO = rest.X_WO;
        rests.push_back(rest);
      }
      f = last + 1;
    }
    // The motion leaves from and comes back to rest at a segment's ends.
    const auto snap = [&](int frame, const Rest& rest) {
      if (frame < 0 || frame >= n) return;
      PoseSample& sample = track.samples[static_cast<size_t>(frame)];
      if (!sample.known()) return;
      const double distance = (sample.X_WO.translation() - rest.X_WO.translation()).norm();
      const double angle = SymmetricRotationAngle(symmetries, sample.X_WO.linear(), rest.X_WO.linear());
      if (distance <= std::max(0.02, 4.0 * std::sqrt(3.0) * rest.spread) && angle <= 0.2) sample.X_WO = rest.X_WO;
    };
    for (const Segment* s : own) {
      for (const Rest& rest : rests) {
        if (rest.last == s->start_frame - 1) snap(s->start_frame, rest);
        if (rest.first == s->end_frame + 1) snap(s->end_frame, rest);
      }
    }
  }
  return out;
}

}  // namespace motive
