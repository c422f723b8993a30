#include "dpslam/filter/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dpslam {

OdometryIncrement ComputeOdometryIncrement(const Pose2& from, const Pose2& to,
                                           double cells_per_m) {
  OdometryIncrement increment;
  increment.turn_rad = AngleDifference(to.theta, from.theta);
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  const double mean_heading = from.theta + 0.5 * increment.turn_rad;
  const double along = dx * std::cos(mean_heading) + dy * std::sin(mean_heading);
  const double distance = std::hypot(dx, dy) * cells_per_m;
  increment.distance_cells = along < 0.0 ? -distance : distance;
  return increment;
}

MotionDistribution ComputeMotionDistribution(const MotionModelOptions& o,
                                             const OdometryIncrement& increment) {
  const double d = increment.distance_cells;
  const double t = increment.turn_rad;
  MotionDistribution dist;
  dist.mean.c_cells = o.mean_c_d * d + o.mean_c_t * t;
  dist.mean.d_cells = o.mean_d_d * d + o.mean_d_t * t;
  dist.mean.t_rad = o.mean_t_d * d + o.mean_t_t * t;
  dist.sigma.c_cells =
      std::max(std::fabs(o.sigma_c_d * d) + std::fabs(o.sigma_c_t * t), o.min_sigma_c_cells);
  dist.sigma.d_cells =
      std::max(std::fabs(o.sigma_d_d * d) + std::fabs(o.sigma_d_t * t), o.min_sigma_d_cells);
  dist.sigma.t_rad =
      std::max(std::fabs(o.sigma_t_d * d) + std::fabs(o.sigma_t_t * t), o.min_sigma_t_rad);
  dist.outlier_share = o.outlier_share;
  dist.outlier_sigma = {o.outlier_sigma_c_cells, o.outlier_sigma_d_cells, o.outlier_sigma_t_rad};
  return dist;
}

MotionSample SampleMotion(const MotionDistribution& distribution, Random& rng) {
  const double share = distribution.outlier_share;
  auto draw = [&](double mean, double sigma, double outlier_sigma) {
    if (share > 0.0 && rng.Uniform01() < share) sigma = outlier_sigma;
    return mean + sigma * rng.Gaussian();
  };
  MotionSample sample;
  sample.c_cells = draw(distribution.mean.c_cells, distribution.sigma.c_cells,
                        distribution.outlier_sigma.c_cells);
  sample.d_cells = draw(distribution.mean.d_cells, distribution.sigma.d_cells,
                        distribution.outlier_sigma.d_cells);
  sample.t_rad =
      draw(distribution.mean.t_rad, distribution.sigma.t_rad, distribution.outlier_sigma.t_rad);
  return sample;
}

Pose2 ApplyMotion(const Pose2& world_T_robot, const MotionSample& motion, double cells_per_m) {
  const double mean_heading = world_T_robot.theta + 0.5 * motion.t_rad;
  const double c = std::cos(mean_heading);
  const double s = std::sin(mean_heading);
  const double d_m = motion.d_cells / cells_per_m;
  const double c_m = motion.c_cells / cells_per_m;
  return {world_T_robot.x + d_m * c - c_m * s, world_T_robot.y + d_m * s + c_m * c,
          WrapAngle(world_T_robot.theta + motion.t_rad)};
}

MotionSample MotionBetween(const Pose2& from, const Pose2& to, double cells_per_m) {
  MotionSample motion;
  motion.t_rad = AngleDifference(to.theta, from.theta);
  const double heading = from.theta + 0.5 * motion.t_rad;
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  motion.d_cells = (dx * std::cos(heading) + dy * std::sin(heading)) * cells_per_m;
  motion.c_cells = (-dx * std::sin(heading) + dy * std::cos(heading)) * cells_per_m;
  return motion;
}

MotionDistribution RecoveryDistribution(const MotionDistribution& distribution) {
  MotionDistribution wide = distribution;
  wide.sigma = distribution.outlier_sigma;
  wide.outlier_share = 0.0;
  return wide;
}

}  // namespace dpslam
