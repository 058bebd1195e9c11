#include "reasoning/symmetry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace motive {
namespace {

constexpr double kCos60 = 0.5;

Eigen::Vector3d UnitOr(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : fallback;
}

double AngleOf(const Eigen::Matrix3d& R) {
  // Numerically safe angle of a rotation matrix.
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  if (c > 0.999) {
    // Small angles: from the skew part, which keeps precision.
    const Eigen::Vector3d w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
    return std::asin(std::min(1.0, 0.5 * w.norm()));
  }
  return std::acos(c);
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Two or more non-parallel continuous axes make every rotation a symmetry
// (a sphere).
bool IsSpherical(const ObjectSymmetries& s) {
  if (s.continuous.size() < 2) return false;
  const Eigen::Vector3d a = UnitOr(s.continuous[0].axis, Eigen::Vector3d::UnitZ());
  for (size_t i = 1; i < s.continuous.size(); ++i)
    if (a.cross(UnitOr(s.continuous[i].axis, Eigen::Vector3d::UnitZ())).norm() > 1e-6) return true;
  return false;
}

// The members S of the discrete group to try: the identity first.
std::vector<Eigen::Isometry3d> DiscreteMembers(const ObjectSymmetries& s) {
  std::vector<Eigen::Isometry3d> members{Eigen::Isometry3d::Identity()};
  members.insert(members.end(), s.discrete.begin(), s.discrete.end());
  return members;
}

// The rotation taking unit vector `from` to unit vector `to` by the smallest
// turn (a fixed half turn about a perpendicular axis when they are opposite).
Eigen::Matrix3d MinimalRotation(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return Eigen::Quaterniond::FromTwoVectors(from, to).normalized().toRotationMatrix();
}

// The canonical rotation of an object with a continuous symmetry about model
// axis `a` whose world direction is `d`: world-aligned (axis to world z by the
// smallest turn), then the axis turned from z to d by the smallest turn. A
// function of d alone.
Eigen::Matrix3d ContinuousCanonical(const Eigen::Vector3d& a, const Eigen::Vector3d& d) {
  const Eigen::Matrix3d base = MinimalRotation(a, Eigen::Vector3d::UnitZ());
  return MinimalRotation(Eigen::Vector3d::UnitZ(), d) * base;
}

}  // namespace

Eigen::Vector3d UprightAxis(const ObjectSymmetries& symmetries) {
  if (!symmetries.continuous.empty() && !IsSpherical(symmetries)) {
    const Eigen::Vector3d a = UnitOr(symmetries.continuous.front().axis, Eigen::Vector3d::UnitZ());
    if (std::abs(a.z()) >= kCos60) return a.z() >= 0 ? a : Eigen::Vector3d(-a);
  }
  return Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d UprightDirection(const ObjectSymmetries& symmetries, const Eigen::Isometry3d& X_WO) {
  return X_WO.linear() * UprightAxis(symmetries);
}

double SymmetricRotationAngle(const ObjectSymmetries& symmetries, const Eigen::Matrix3d& R_A,
                              const Eigen::Matrix3d& R_B) {
  if (IsSpherical(symmetries)) return 0.0;
  const Eigen::Matrix3d R_AB = R_A.transpose() * R_B;
  const bool continuous = !symmetries.continuous.empty();
  const Eigen::Vector3d a =
      continuous ? UnitOr(symmetries.continuous.front().axis, Eigen::Vector3d::UnitZ()) : Eigen::Vector3d::UnitZ();
  // The members of DiscreteMembers, the identity first, without a copy of them (this runs for every pair of
  // poses the track filter compares).
  static const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();
  double best = std::numeric_limits<double>::infinity();
  for (size_t member = 0; member <= symmetries.discrete.size(); ++member) {
    const Eigen::Isometry3d& S = member == 0 ? kIdentity : symmetries.discrete[member - 1];
    const Eigen::Matrix3d M = R_AB * S.linear();
    // Continuous: min over θ of angle(M · Rot(a, θ)) is the swing that takes a to M·a.
    const double angle = continuous ? AngleBetween(a, M * a) : AngleOf(M);
    best = std::min(best, angle);
  }
  return best;
}

Eigen::Isometry3d CanonicalPose(const ObjectSymmetries& symmetries, const Eigen::Isometry3d& X_WO,
                                const Eigen::Matrix3d* R_reference) {
  if (symmetries.empty()) return X_WO;
  const Eigen::Vector3d up_model = UprightAxis(symmetries);
  // Choose the discrete member: nearest the reference, else most upright
  // (ties to the member listed first, the identity before all others).
  const std::vector<Eigen::Isometry3d> members = DiscreteMembers(symmetries);
  Eigen::Isometry3d chosen = X_WO;
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Isometry3d& S : members) {
    const Eigen::Isometry3d X = X_WO * S;
    double score;
    if (R_reference != nullptr) {
      ObjectSymmetries continuous_only;
      continuous_only.continuous = symmetries.continuous;
      score = SymmetricRotationAngle(continuous_only, *R_reference, X.linear());
    } else {
      score = -(X.linear() * up_model).z();
    }
    if (score < best - 1e-9) {
      best = score;
      chosen = X;
    }
  }
  if (symmetries.continuous.empty()) return chosen;
  if (IsSpherical(symmetries)) {
    // Every rotation is the same object: keep the centre where it is.
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d offset = symmetries.continuous.front().offset;
    X.translation() = chosen * offset - offset;
    return X;
  }
  const ContinuousSymmetry& symmetry = symmetries.continuous.front();
  const Eigen::Vector3d a = UnitOr(symmetry.axis, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d d = UnitOr(chosen.linear() * a, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d canonical = Eigen::Isometry3d::Identity();
  canonical.linear() = ContinuousCanonical(a, d);
  // Keep the point of the axis at `offset` where the tracker put it.
  canonical.translation() = chosen * symmetry.offset - canonical.linear() * symmetry.offset;
  return canonical;
}

int CanonicalizeTrack(const ObjectSymmetries& symmetries, ObjectTrack& track) {
  if (symmetries.empty()) return 0;
  // Discrete choices follow the previous canonical rotation, so that a track
  // does not jump between members. A choice far from it (an outlier) does not
  // become the reference.
  constexpr double kReferenceJump = 60.0 * M_PI / 180.0;
  int changed = 0;
  bool has_reference = false;
  Eigen::Matrix3d reference = Eigen::Matrix3d::Identity();
  for (PoseSample& sample : track.samples) {
    if (!sample.known()) continue;
    const Eigen::Isometry3d canonical =
        CanonicalPose(symmetries, sample.X_WO, has_reference && !symmetries.discrete.empty() ? &reference : nullptr);
    if (AngleOf(canonical.linear().transpose() * sample.X_WO.linear()) > 1e-9 ||
        (canonical.translation() - sample.X_WO.translation()).norm() > 1e-12)
      ++changed;
    sample.X_WO = canonical;
    ObjectSymmetries continuous_only;
    continuous_only.continuous = symmetries.continuous;
    if (!has_reference || SymmetricRotationAngle(continuous_only, reference, canonical.linear()) < kReferenceJump) {
      reference = canonical.linear();
      has_reference = true;
    }
  }
  return changed;
}

std::string DescribeSymmetries(const ObjectSymmetries& symmetries) {
  std::string text;
  for (const ContinuousSymmetry& c : symmetries.continuous) {
    const Eigen::Vector3d a = UnitOr(c.axis, Eigen::Vector3d::UnitZ());
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "continuous about (%.3g, %.3g, %.3g)", a.x() == 0 ? 0.0 : a.x(),
                  a.y() == 0 ? 0.0 : a.y(), a.z() == 0 ? 0.0 : a.z());
    text += (text.empty() ? "" : ", ") + std::string(buffer);
    if (c.offset.norm() > 1e-9) {
      std::snprintf(buffer, sizeof buffer, " through (%.4g, %.4g, %.4g) mm", 1e3 * c.offset.x(), 1e3 * c.offset.y(),
                    1e3 * c.offset.z());
      text += buffer;
    }
  }
  if (!symmetries.discrete.empty())
    text += (text.empty() ? "" : ", ") + std::to_string(symmetries.discrete.size()) + " discrete";
  return text;
}

}  // namespace motive
