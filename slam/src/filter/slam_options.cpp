#include "dpslam/filter/slam_options.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dpslam {
namespace {

void Require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(field) + ": " + what);
}
void RequirePositive(double value, const char* field) {
  Require(std::isfinite(value) && value > 0.0, field, "must be a positive number");
}
void RequireNonNegative(double value, const char* field) {
  Require(std::isfinite(value) && value >= 0.0, field, "must be a non-negative number");
}
void RequireFinite(double value, const char* field) {
  Require(std::isfinite(value), field, "must be a finite number");
}

}  // namespace

void LaserModelOptions::Validate() const {
  RequirePositive(cells_per_m, "laser.cells_per_m");
  RequirePositive(sigma_m, "laser.sigma_m");
  RequirePositive(max_range_m, "laser.max_range_m");
  RequirePositive(prior_stop_distance_m, "laser.prior_stop_distance_m");
  RequirePositive(prior_distance_cells, "laser.prior_distance_cells");
  RequireNonNegative(trace_past_cells, "laser.trace_past_cells");
  RequirePositive(error_cutoff_cells, "laser.error_cutoff_cells");
  RequirePositive(floor_exponent, "laser.floor_exponent");
  RequireNonNegative(cheap_before_cells, "laser.cheap_before_cells");
  RequireNonNegative(cheap_after_cells, "laser.cheap_after_cells");
  Require(max_beams > 0, "laser.max_beams", "must be at least 1");
  Require(beam_stride > 0, "laser.beam_stride", "must be at least 1");
  RequireFinite(laser_x_m, "laser.laser_x_m");
  RequireFinite(laser_y_m, "laser.laser_y_m");
  RequireFinite(laser_yaw_rad, "laser.laser_yaw_rad");
}

const char* MotionPriorName(MotionPrior prior) {
  switch (prior) {
    case MotionPrior::kByLogFormat:
      return "auto";
    case MotionPrior::kDuke:
      return "duke";
    case MotionPrior::kUnbiased:
      return "unbiased";
    case MotionPrior::kGiven:
      return "given";
  }
  return "";
}

const char* LearnModeName(LearnMode mode) {
  switch (mode) {
    case LearnMode::kAuto:
      return "auto";
    case LearnMode::kOn:
      return "true";
    case LearnMode::kOff:
      return "false";
  }
  return "";
}

void MotionLearnOptions::Validate() const {
  Require(every > 0, "motion.learn.every", "must be at least 1");
  Require(window >= 3, "motion.learn.window", "must be at least 3");
  RequireNonNegative(prior_weight, "motion.learn.prior_weight");
  RequirePositive(inflate, "motion.learn.inflate");
  RequireNonNegative(max_mean_change, "motion.learn.max_mean_change");
  Require(std::isfinite(min_sigma_share) && min_sigma_share > 0.0 && min_sigma_share <= 1.0,
          "motion.learn.min_sigma_share", "must be a number in (0, 1]");
  Require(std::isfinite(max_sigma_factor) && max_sigma_factor >= 1.0,
          "motion.learn.max_sigma_factor", "must be a number of at least 1");
}

void MotionModelOptions::SetNumbers(const MotionModelOptions& n) {
  mean_c_d = n.mean_c_d, mean_c_t = n.mean_c_t, mean_d_d = n.mean_d_d, mean_d_t = n.mean_d_t;
  mean_t_d = n.mean_t_d, mean_t_t = n.mean_t_t;
  sigma_c_d = n.sigma_c_d, sigma_c_t = n.sigma_c_t, sigma_d_d = n.sigma_d_d;
  sigma_d_t = n.sigma_d_t, sigma_t_d = n.sigma_t_d, sigma_t_t = n.sigma_t_t;
  min_sigma_c_cells = n.min_sigma_c_cells, min_sigma_d_cells = n.min_sigma_d_cells;
  min_sigma_t_rad = n.min_sigma_t_rad;
}

MotionModelOptions DukeMotionModel() {
  MotionModelOptions m;
  m.prior = MotionPrior::kDuke;
  m.mean_c_d = -0.0107, m.mean_c_t = 0.0061;
  m.mean_d_d = 0.9577, m.mean_d_t = -0.1731;
  m.mean_t_d = -0.0003, m.mean_t_t = 0.9437;
  return m;  // the deviations and floors are the defaults' (the same robot's)
}

void MotionModelOptions::Validate() const {
  const double means[] = {mean_c_d, mean_c_t, mean_d_d, mean_d_t, mean_t_d, mean_t_t};
  const char* mean_names[] = {"motion.mean_c_d", "motion.mean_c_t", "motion.mean_d_d",
                              "motion.mean_d_t", "motion.mean_t_d", "motion.mean_t_t"};
  for (int i = 0; i < 6; ++i) RequireFinite(means[i], mean_names[i]);
  const double sigmas[] = {sigma_c_d, sigma_c_t, sigma_d_d, sigma_d_t, sigma_t_d, sigma_t_t};
  const char* sigma_names[] = {"motion.sigma_c_d", "motion.sigma_c_t", "motion.sigma_d_d",
                               "motion.sigma_d_t", "motion.sigma_t_d", "motion.sigma_t_t"};
  for (int i = 0; i < 6; ++i) RequireNonNegative(sigmas[i], sigma_names[i]);
  RequireNonNegative(min_sigma_c_cells, "motion.min_sigma_c_cells");
  RequireNonNegative(min_sigma_d_cells, "motion.min_sigma_d_cells");
  RequireNonNegative(min_sigma_t_rad, "motion.min_sigma_t_rad");
  Require(std::isfinite(outlier_share) && outlier_share >= 0.0 && outlier_share <= 1.0,
          "motion.outlier_share", "must be a number in [0, 1]");
  RequireNonNegative(outlier_sigma_c_cells, "motion.outlier_sigma_c_cells");
  RequireNonNegative(outlier_sigma_d_cells, "motion.outlier_sigma_d_cells");
  RequireNonNegative(outlier_sigma_t_rad, "motion.outlier_sigma_t_rad");
  learn.Validate();
}

void FilterOptions::Validate() const {
  Require(particles > 0, "filter.particles", "must be at least 1");
  Require(particles <= 1000000, "filter.particles", "must be at most 1000000");
  Require(samples == 0 || samples >= particles, "filter.samples",
          "must be 0 (= 10 particles) or at least the number of particles");
  Require(culling_passes > 0, "filter.culling_passes", "must be at least 1");
  RequirePositive(cull_threshold, "filter.cull_threshold");
  RequireNonNegative(gate_distance_m, "filter.gate_distance_m");
  RequireNonNegative(gate_angle_rad, "filter.gate_angle_rad");
  RequireNonNegative(recovery_drop, "filter.recovery_drop");
  Require(recovery_window > 0, "filter.recovery_window", "must be at least 1");
  Require(recovery_factor > 0, "filter.recovery_factor", "must be at least 1");
}

void HierarchyOptions::Validate() const {
  Require(levels >= 2 && levels <= 4, "hierarchy.levels", "must be 2, 3 or 4");
  Require(segment_scans >= 2, "hierarchy.segment_scans", "must be at least 2");
  Require(segments_per_step >= 2, "hierarchy.segments_per_step", "must be at least 2");
  Require(particles > 0, "hierarchy.particles", "must be at least 1");
  Require(particles <= 1000000, "hierarchy.particles", "must be at most 1000000");
  Require(samples == 0 || samples >= particles, "hierarchy.samples",
          "must be 0 (= 10 particles) or at least the number of particles");
  RequirePositive(sigma_m, "hierarchy.sigma_m");
  RequirePositive(cull_threshold, "hierarchy.cull_threshold");
  RequireNonNegative(drift_sigma_xy_cells, "hierarchy.drift_sigma_xy_cells");
  RequireNonNegative(drift_sigma_theta_rad, "hierarchy.drift_sigma_theta_rad");
}

void SlamOptions::Validate() const {
  laser.Validate();
  motion.Validate();
  filter.Validate();
  if (filter.mode == FilterMode::kHierarchical) hierarchy.Validate();
}

}  // namespace dpslam
