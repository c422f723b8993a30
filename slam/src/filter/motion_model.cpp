#include "dpslam/filter/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace {

double LogGaussian(double value, double mean, double sigma) {
  constexpr double kLogSqrtTwoPi = 0.91893853320467274178;
  sigma = std::max(sigma, 1e-12);
  const double z = (value - mean) / sigma;
  return -0.5 * z * z - std::log(sigma) - kLogSqrtTwoPi;
}

// log((1 - share) exp(a) + share exp(b)) without overflow.
double LogMix(double share, double a, double b) {
  if (share <= 0.0) return a;
  if (share >= 1.0) return b;
  const double top = std::max(a, b);
  if (top == -std::numeric_limits<double>::infinity()) return top;
  return top + std::log((1.0 - share) * std::exp(a - top) + share * std::exp(b - top));
}

}  // namespace

double MotionLogDensity(const MotionDistribution& distribution, const MotionSample& motion) {
  auto one = [&](double value, double mean, double sigma, double outlier_sigma) {
    return LogMix(distribution.outlier_share, LogGaussian(value, mean, sigma),
                  LogGaussian(value, mean, outlier_sigma));
  };
  const MotionSample& m = distribution.mean;
  const MotionSample& s = distribution.sigma;
  const MotionSample& o = distribution.outlier_sigma;
  return one(motion.c_cells, m.c_cells, s.c_cells, o.c_cells) +
         one(motion.d_cells, m.d_cells, s.d_cells, o.d_cells) +
         one(motion.t_rad, m.t_rad, s.t_rad, o.t_rad);
}

double MotionLogDensity(const ScanMatchedMotion& component, const MotionSample& motion) {
  const MotionSample& m = component.mean;
  const MotionSample& s = component.sigma;
  return LogGaussian(motion.c_cells, m.c_cells, s.c_cells) +
         LogGaussian(motion.d_cells, m.d_cells, s.d_cells) +
         LogGaussian(motion.t_rad, m.t_rad, s.t_rad);
}

Proposal MotionSampler::operator()(const Pose2& parent, Random& rng) const {
  if (!scan_matched) return {ApplyMotion(parent, SampleMotion(distribution, rng), cells_per_m)};
  MotionSample motion;
  if (rng.Uniform01() < scan_matched->share) {
    motion.c_cells = scan_matched->mean.c_cells + scan_matched->sigma.c_cells * rng.Gaussian();
    motion.d_cells = scan_matched->mean.d_cells + scan_matched->sigma.d_cells * rng.Gaussian();
    motion.t_rad = scan_matched->mean.t_rad + scan_matched->sigma.t_rad * rng.Gaussian();
  } else {
    motion = SampleMotion(distribution, rng);
  }
  const double model = MotionLogDensity(distribution, motion);
  const double mixture =
      LogMix(scan_matched->share, model, MotionLogDensity(*scan_matched, motion));
  return {ApplyMotion(parent, motion, cells_per_m), model - mixture};
}

std::optional<ScanMatchedMotion> ScanMatchedComponent(
    const MotionModelOptions& options, const MotionDistribution& model,
    const std::optional<Pose2>& reference_T_current, double cells_per_m) {
  if (options.scan_match_share <= 0.0 || !reference_T_current) return std::nullopt;
  ScanMatchedMotion component;
  component.share = options.scan_match_share;
  component.mean = MotionBetween(Pose2{}, *reference_T_current, cells_per_m);
  component.sigma = {options.scan_match_sigma_cells, options.scan_match_sigma_cells,
                     options.scan_match_sigma_rad};
  // Disagreement in deviations of the difference (the model's and the match's together); a
  // zero deviation counts any difference as disagreement.
  auto sigmas = [](double value, double mean, double model_sigma, double match_sigma) {
    const double difference = std::fabs(value - mean);
    const double sigma = std::hypot(model_sigma, match_sigma);
    return sigma > 0.0 ? difference / sigma : (difference > 0.0 ? HUGE_VAL : 0.0);
  };
  const MotionSample& match = component.mean;
  const double disagreement = std::max(
      {sigmas(match.c_cells, model.mean.c_cells, model.sigma.c_cells, component.sigma.c_cells),
       sigmas(match.d_cells, model.mean.d_cells, model.sigma.d_cells, component.sigma.d_cells),
       sigmas(match.t_rad, model.mean.t_rad, model.sigma.t_rad, component.sigma.t_rad)});
  if (disagreement <= options.scan_match_gate_sigmas) return std::nullopt;
  return component;
}

MotionDistribution RecoveryDistribution(const MotionDistribution& distribution) {
  MotionDistribution wide = distribution;
  wide.sigma = distribution.outlier_sigma;
  wide.outlier_share = 0.0;
  return wide;
}

}  // namespace dpslam
