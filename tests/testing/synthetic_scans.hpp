#pragma once
// A tiny laser simulator for filter tests that need no Box2D: a 10 m x 8 m box room with a few
// boxes, a robot driving a loop (with turns in place and a short reverse), noisy odometry and
// 181-beam scans over 180 degrees. Deterministic for a given seed.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpslam::testing {

struct SyntheticLogOptions {
  std::size_t scans = 60;
  double step_m = 0.12;             // forward motion per scan on straight legs
  double range_noise_m = 0.01;      // Gaussian range noise
  double odometry_noise = 0.03;     // relative noise of odometry increments
  double odometry_distance_factor = 1.0;  // the odometry reports this x the true travel ...
  double odometry_turn_factor = 1.0;      // ... and this x the true turn (a biased robot)
  double max_range_m = 8.18;        // reported for no return (as loop5)
  double laser_x_m = 0.40;          // laser ahead of the pivot (the filter's default)
  bool state_mounting = false;      // scans carry robot_T_laser stated (MountingSource::kParam)
  std::uint64_t seed = 7;
};

struct SyntheticLog {
  std::vector<LaserScan> scans;
  std::vector<Pose2> truth;  // true pivot pose per scan
};

SyntheticLog MakeSyntheticLog(const SyntheticLogOptions& options = {});

// The log with a false jump in its odometry at scan `at`, as an encoder spike or a bump (the
// robot moved and the odometry did not) gives: from scan `at` on, every odometry pose is moved
// so that the odometry reports a motion by `jump` (robot frame of scan `at`) that the robot
// did not make. The truth is unchanged.
std::vector<LaserScan> WithOdometryJump(std::vector<LaserScan> scans, std::size_t at,
                                        const Pose2& jump);

// Range from `origin` along `angle_rad` to the first wall of the synthetic room (metres), or
// +infinity if nothing is hit.
double CastSyntheticRay(const Pose2& origin, double angle_rad);

}  // namespace dpslam::testing
