// Object symmetries (BOP models_info.json `symmetries_continuous` and
// `symmetries_discrete`; FORMATS.md). A tracker's rotation of a symmetric
// object is known only up to its symmetries: X_WO and X_WO · S look the same
// for every S they generate. Nothing in motive may depend on the part of a
// rotation a symmetry leaves unknown, so every pose is brought to one
// canonical member of its class before anything looks at it, and rotations
// are compared modulo the symmetries.
#pragma once

#include "reasoning/types.h"

#include <optional>

namespace motive {

/// The model-frame direction that points up when the object stands as
/// modelled (+z), made invariant under the symmetries: for an object with a
/// continuous symmetry whose axis is within 60° of model z, that axis (signed
/// towards +z); else model z. Its world direction R_WO · u is what "upright"
/// and "tilt" mean for the object (a can's axis for pouring).
Eigen::Vector3d UprightAxis(const ObjectSymmetries& symmetries);

/// The world direction of UprightAxis at X_WO: independent of the unknown
/// part of the rotation.
Eigen::Vector3d UprightDirection(const ObjectSymmetries& symmetries, const Eigen::Isometry3d& X_WO);

/// The angle between two orientations of the object modulo its symmetries:
/// min over the symmetries S of the angle of R_A⁻¹ · R_B · S. For a
/// continuous symmetry about a this is the angle between R_A·a and R_B·a
/// (the swing; the twist about the axis is unknown).
double SymmetricRotationAngle(const ObjectSymmetries& symmetries, const Eigen::Matrix3d& R_A,
                              const Eigen::Matrix3d& R_B);

/// The canonical member of X_WO's class {X_WO · S}. For a continuous
/// symmetry: the rotation that takes the axis from its direction at the
/// reference (or from world-aligned when there is none) to its observed
/// direction by the smallest turn, so that the twist about the axis is fixed
/// by a rule rather than by the tracker; the axis point X_WO · offset is kept
/// where it is. For discrete symmetries: the member nearest `R_reference`
/// (the previous frame's canonical rotation), or without one the member whose
/// UprightAxis points most nearly up. Without symmetries, X_WO itself.
Eigen::Isometry3d CanonicalPose(const ObjectSymmetries& symmetries, const Eigen::Isometry3d& X_WO,
                                const Eigen::Matrix3d* R_reference = nullptr);

/// Brings every known sample of `track` to its canonical pose, in frame
/// order, each discrete choice made nearest the previous canonical rotation
/// (temporal continuity). Returns how many samples changed by more than
/// 1e-9 rad.
int CanonicalizeTrack(const ObjectSymmetries& symmetries, ObjectTrack& track);

/// A short text for `info`: "continuous about (0, 0, 1)", "2 discrete", ...
/// Empty without symmetries.
std::string DescribeSymmetries(const ObjectSymmetries& symmetries);

}  // namespace motive
