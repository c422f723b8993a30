#pragma once
// Semi-real logs (issue 11): the real scans of a published log whose poses were corrected by a
// SLAM system, those poses as ground truth, and seeded synthetic odometry with a scale and a
// heading bias and noise, restamped at a fixed period (the corrected logs' own stamps jump).
// The corrected poses are themselves a SLAM result, a few centimetres off the unknown truth.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "dpslam/io/trajectory_io.hpp"
#include "dpslam/pose.hpp"

namespace dpsim {

using dpslam::Pose2;

// The synthetic odometry's errors. Per step between consecutive true poses, with the true
// motion (dx, dy, dtheta) in the frame of the earlier pose and d = hypot(dx, dy):
//   odometry motion = ((1 + scale_error) dx + n_x, (1 + scale_error) dy + n_y,
//                      (1 + turn_error) dtheta + drift_rad_per_m d + n_theta),
// n_x, n_y ~ N(0, noise_m^2 d) and n_theta ~ N(0, noise_rad^2 (|dtheta| + d)), so the noise
// grows with the square root of distance and turn like an encoder's random walk.
struct SyntheticOdometryOptions {
  double scale_error = 0.02;     // odometry reports 1 + scale_error times the true distance
  double turn_error = -0.02;     // ... and 1 + turn_error times the true turn
  double drift_rad_per_m = 0.0;  // heading drift per metre (a wheel-radius difference)
  double noise_m = 0.005;        // metres after 1 m
  double noise_rad = 0.005;      // radians after 1 rad (or 1 m)
  std::uint64_t seed = 1;
};

// Odometry poses for a true path: starts at truth[0] (so the map frame is the truth's) and
// composes the erroneous motions above. Deterministic for a seed.
std::vector<Pose2> SyntheticOdometry(const std::vector<Pose2>& truth,
                                     const SyntheticOdometryOptions& options);

struct SemiRealOptions {
  SyntheticOdometryOptions odometry;
  double period_s = 1.0;  // scan k (from 0) is stamped (k + 1) * period_s
};

struct SemiRealSummary {
  std::size_t scans = 0;
  double truth_path_m = 0.0;
  double odometry_end_error_m = 0.0;  // distance of the last odometry pose from the truth
};

// Reads a corrected CARMEN log (`input`, maybe gzipped) and writes into `out_dir`: `log.clf`
// (the input's PARAM lines, then one FLASER or ROBOTLASER1 line per scan with the real ranges,
// the synthetic odometry as robot pose and odometry * robot_T_laser as laser pose, restamped),
// `truth.tum` (the corrected robot poses, the odometry triple of the input's scans),
// `odometry.tum` and `truth.relations` (TruthRelations). The input's time stamps are ignored
// (records in file order). Throws dpslam::InputError as the log readers do.
SemiRealSummary WriteSemiRealLog(const std::filesystem::path& input,
                                 const std::filesystem::path& out_dir,
                                 const SemiRealOptions& options);

}  // namespace dpsim
