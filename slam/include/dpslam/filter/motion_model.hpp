#pragma once
// The DP-SLAM motion model (DESIGN.md section 5, "Motion model"): D along the mean heading,
// C across it, T the turn, each Gaussian with a mean linear in the odometry distance d and
// turn t and a deviation linear in |d| and |t| with a floor; optionally a wide outlier
// component per variable for rare motion errors. Reverse motion (d < 0) and turns of
// any size (t wrapped to [-pi, pi), no +-60 degree clipping) are handled.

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

// The scan level's proposal sampler (FilterEngine): one motion drawn from `distribution` and
// applied to the parent's pose.
struct MotionSampler {
  MotionDistribution distribution;
  double cells_per_m = 35.0;
  Pose2 operator()(const Pose2& parent, Random& rng) const {
    return ApplyMotion(parent, SampleMotion(distribution, rng), cells_per_m);
  }
};

// The recovery proposals' distribution (FilterOptions::recovery_drop): the same means, every
// variable at its outlier deviation, no mixture.
MotionDistribution RecoveryDistribution(const MotionDistribution& distribution);

}  // namespace dpslam
