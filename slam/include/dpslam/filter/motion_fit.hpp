#pragma once
// Fitting the DP-SLAM motion model (DESIGN.md section 5, "Motion model") to a robot from a log
// and its ground truth (`dpslam fit-motion --truth`) or the path SLAM estimated (MotionLearner
// online, `dpslam fit-motion` without --truth): pairs of (odometry increment d, t; true motion C,
// D, T) between the scans the filter would process, least squares for the linear means and a
// regression of the residuals' magnitudes on |d| and |t| for the deviations. The paper (section 2)
// describes a motion model as "a shift, to account for systematic errors and Gaussian noise";
// DESIGN.md section 5 gives the linear form and notes that each robot needs its own numbers.

#include <cstddef>
#include <vector>

#include "dpslam/filter/motion_model.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/pose.hpp"

namespace dpslam {

// One step between two processed scans: what the odometry reported and what the robot did.
struct MotionPair {
  OdometryIncrement odometry;  // d (cells, signed) and t (rad)
  MotionSample truth;          // C, D (cells) and T (rad) of the true motion
};

// Pairs for the scans a filter would process with this gate (ScanGate's rule: the first
// scan, then each scan after gate_distance_m of odometry motion or gate_angle_rad of odometry
// turn since the last processed one). odometry[i] and truth[i] are scan i's poses; throws
// std::invalid_argument when the sizes differ.
std::vector<MotionPair> GatedMotionPairs(const std::vector<Pose2>& odometry,
                                         const std::vector<Pose2>& truth, double gate_distance_m,
                                         double gate_angle_rad, double cells_per_m);

struct MotionFitOptions {
  double sigma_scale = 1.0;         // inflation: deviations and floors are multiplied by it
  double min_floor_c_cells = 0.05;  // the fitted floors are at least these (before scaling)
  double min_floor_d_cells = 0.05;
  double min_floor_t_rad = 0.001;
};

struct MotionFitResult {
  MotionModelOptions model;  // means, deviations (scaled) and floors (scaled)
  std::size_t pairs = 0;
  MotionSample residual_rms;  // RMS of truth minus fitted mean, per component
  MotionSample consistency;   // RMS of residual / unscaled sigma (1 = consistent)
};

// Fits the model to `pairs` (at least 3). Means: per component y in {C, D, T}, least squares
// y = a d + b t. Deviations: non-negative least squares |r| = alpha |d| + beta |t| + gamma over
// the residuals r; for a Gaussian E|r| = sigma sqrt(2/pi), so sigma_y_d = alpha sqrt(pi/2),
// sigma_y_t = beta sqrt(pi/2) and the floor is max(gamma sqrt(pi/2), the option's minimum).
// Each component's deviations are then scaled so that r / sigma has RMS 1 over the pairs when
// it was above 1 (heavy tails widen the model, they never narrow it), and finally multiplied
// by options.sigma_scale. Throws std::invalid_argument for fewer than 3 pairs.
MotionFitResult FitMotionModel(const std::vector<MotionPair>& pairs,
                               const MotionFitOptions& options = {});

}  // namespace dpslam
