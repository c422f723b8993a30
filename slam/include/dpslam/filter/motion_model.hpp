#pragma once
// The DP-SLAM motion model (DESIGN.md section 5, "Motion model"): D along the mean heading,
// C across it, T the turn, each Gaussian with a mean linear in the odometry distance d and
// turn t and a deviation linear in |d| and |t| with a floor; optionally a wide outlier
// component per variable for rare motion errors. Reverse motion (d < 0) and turns of
// any size (t wrapped to [-pi, pi), no +-60 degree clipping) are handled.

#include <optional>

#include "dpslam/filter/proposal.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/random.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam {

// The odometry's motion between two processed scans, as the model reads it.
struct OdometryIncrement {
  double distance_cells = 0.0;  // signed: negative when the robot moved backwards
  double turn_rad = 0.0;        // wrapped to [-pi, pi)
};

// The increment from odometry pose `from` to `to` (metres, radians); the sign of the distance is
// that of the displacement along the mean odometry heading.
OdometryIncrement ComputeOdometryIncrement(const Pose2& from, const Pose2& to,
                                           double cells_per_m);

// One sampled motion: C and D in cells, T in radians.
struct MotionSample {
  double c_cells = 0.0;
  double d_cells = 0.0;
  double t_rad = 0.0;
};

// Means and deviations of C, D, T for one increment, and the outlier mixture
// (MotionModelOptions::outlier_share).
struct MotionDistribution {
  MotionSample mean;
  MotionSample sigma;
  double outlier_share = 0.0;
  MotionSample outlier_sigma;
};

MotionDistribution ComputeMotionDistribution(const MotionModelOptions& options,
                                             const OdometryIncrement& increment);

// Draws C, D, T in this order from `rng`: one Gaussian each, and with outlier_share > 0 a
// uniform before each Gaussian that picks the outlier deviation when below the share.
MotionSample SampleMotion(const MotionDistribution& distribution, Random& rng);

// Moves a robot (pivot) pose by a sample: the heading turns by T, the pivot moves D along the
// mean heading theta + T/2 and C to its left. Metres and radians in and out.
Pose2 ApplyMotion(const Pose2& world_T_robot, const MotionSample& motion, double cells_per_m);

// The inverse of ApplyMotion: the C, D, T (cells, radians) that move `from` to `to` (metres,
// radians), D along and C across the mean heading from.theta + T/2.
MotionSample MotionBetween(const Pose2& from, const Pose2& to, double cells_per_m);

// The scan-matched component of a step's proposals (MotionModelOptions::scan_match_share):
// C, D, T Gaussian around the motion the scan match found.
struct ScanMatchedMotion {
  double share = 0.0;
  MotionSample mean;
  MotionSample sigma;
};

// The log density of `motion` under `distribution` (the outlier mixture included), C, D and T
// independent; deviations of 0 are taken as 1e-12.
double MotionLogDensity(const MotionDistribution& distribution, const MotionSample& motion);
double MotionLogDensity(const ScanMatchedMotion& component, const MotionSample& motion);

// The scan level's proposal sampler (FilterEngine): one motion applied to the parent's pose,
// drawn from `distribution`, or, when `scan_matched` is set, first a uniform that picks the
// scan-matched component when below its share (then C, D, T from it in this order). With the
// component, each proposal carries the importance factor model / mixture at its motion
// (Proposal), so that the mixture only changes where the proposals are, not what the filter
// believes: a scan-matched proposal the model finds unlikely must be that much better a match
// with the map.
struct MotionSampler {
  MotionDistribution distribution;
  double cells_per_m = 35.0;
  std::optional<ScanMatchedMotion> scan_matched;
  Proposal operator()(const Pose2& parent, Random& rng) const;
};

// The scan-matched component for a step whose scans matched at `reference_T_current` (the
// robot's motion since the last processed scan) and whose model distribution is `model`, under
// `options` (scan_match_*); nullopt when the share is 0, there is no match, or the match is
// within scan_match_gate_sigmas of the model's mean in each of C, D and T (in deviations of the
// difference, hypot of the model's and the match's).
std::optional<ScanMatchedMotion> ScanMatchedComponent(
    const MotionModelOptions& options, const MotionDistribution& model,
    const std::optional<Pose2>& reference_T_current, double cells_per_m);

// The recovery proposals' distribution (FilterOptions::recovery_drop): the same means, every
// variable at its outlier deviation, no mixture.
MotionDistribution RecoveryDistribution(const MotionDistribution& distribution);

}  // namespace dpslam
