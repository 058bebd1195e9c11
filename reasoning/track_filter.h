// Track filtering before anything uses the poses (DESIGN.md "The method",
// step 1): a real tracker's output has noise, dropouts, gross outliers and,
// for symmetric objects, rotations known only up to the symmetries.
//   1. Symmetric rotations are brought to their canonical member (symmetry.h).
//   2. Gross outliers are rejected: observations that are physically
//      impossible (under the table, far off it), inconsistent with a robust
//      fit of their neighbouring frames, or far from where the object rests
//      over the second around them, beyond what the track's own measured
//      noise explains, or that need an implausible speed to reach. Rejected observations move to the track's
//      `rejected` list (kept as data, never used as poses).
//   3. The noise of each track is measured from its rest periods: the spread
//      of positions and rotations while the object lies still.
// Interpolation of the gaps that are left is the caller's (tracks.h).
#pragma once

#include "reasoning/params.h"
#include "reasoning/types.h"

#include <string_view>
#include <vector>

namespace motive {

/// The filter's parameters, by name (`filter_*`), stored with the demos they
/// filtered and with every run over them.
struct TrackFilterParams {
  bool enabled = true;                 ///< 0: keep every observation (symmetries still apply)
  int fit_half_window = 6;             ///< frames each side of the robust local fit
  double outlier_sigmas = 6.0;         ///< residual, in measured noise sigmas, that rejects
  double outlier_min_distance = 0.04;  ///< m: a position residual below this is never gross
  double outlier_min_rotation = 0.6;   ///< rad: a rotation residual below this is never gross
  double max_speed = 3.0;              ///< m/s: faster than a hand moves an object
  double below_table = 0.03;           ///< m: lowest point this far under the table is impossible
  double off_table = 0.5;              ///< m: origin this far outside the table's edges is impossible
  double max_height = 1.5;             ///< m: origin this far above the table is impossible

  ParamSet ToParamSet() const;
  static TrackFilterParams FromParamSet(const ParamSet& params);
  void Set(std::string_view name, double value);
};

/// The tracking noise of one object in one demo, measured at rest.
struct TrackNoise {
  double position_sigma = 0.0;  ///< m, per axis (robust standard deviation)
  double rotation_sigma = 0.0;  ///< rad, per axis, modulo the symmetries
  int rest_frames = 0;          ///< observed frames the estimate rests on
  bool measured = false;        ///< enough rest to measure; else the values are 0
  std::vector<bool> at_rest;    ///< per frame, observed or not: inside a window judged at rest
};

/// Measures `track`'s noise from its rest periods: windows of about a
/// second in which the object's positions stay within a few noise levels of
/// their median are rest; the noise is the robust spread of the observed
/// (not interpolated) poses about each rest window's median. Robust to gross
/// outliers and to the motions between rests.
TrackNoise EstimateTrackNoise(const ObjectTrack& track, double fps,
                              const ObjectSymmetries& symmetries = {});

/// What FilterTracks did to one object's track.
struct TrackFilterSummary {
  int obj_id = 0;
  int canonicalized = 0;  ///< samples whose rotation was brought to the canonical member
  int rejected = 0;       ///< observations moved to `rejected`
  TrackNoise noise;       ///< measured after rejection
};

/// Filters every track of `tracks` in place (steps 1-3 above), using the
/// domain's object models (symmetries, meshes for the under-the-table test,
/// table bounds). Deterministic. Interpolated samples are left alone; call
/// it on observed poses, before interpolation.
std::vector<TrackFilterSummary> FilterTracks(const Domain& domain, DemoTracks& tracks,
                                             const TrackFilterParams& params);

}  // namespace motive
