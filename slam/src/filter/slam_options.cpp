#include "dpslam/filter/slam_options.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

namespace dpslam {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The shortest text that reads back as `value`.
std::string Text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

// `value` must be finite and in [lo, hi], or (lo, hi] when `open_lo`.
void RequireIn(double value, const char* field, double lo, double hi, bool open_lo = false) {
  const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    throw OptionError(field, Text(value) + " is outside the allowed range " +
                                 (open_lo ? "(" : "[") + Text(lo) + ", " + Text(hi) + "]");
  }
}

void RequireCount(std::size_t value, const char* field, std::size_t lo, std::size_t hi) {
  if (value < lo || value > hi) {
    throw OptionError(field, std::to_string(value) + " is outside the allowed range [" +
                                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

void LaserModelOptions::Validate() const {
  RequireIn(cells_per_m, "laser.cells_per_m", 1.0, 1000.0);
  RequireIn(sigma_m, "laser.sigma_m", 0.0, 10.0, true);
  RequireIn(max_range_m, "laser.max_range_m", 0.0, 200.0, true);
  RequireIn(prior_stop_distance_m, "laser.prior_stop_distance_m", 0.0, 1e4, true);
  RequireIn(prior_distance_cells, "laser.prior_distance_cells", 0.0, 1e4, true);
  RequireIn(trace_past_cells, "laser.trace_past_cells", 0.0, 1000.0);
  RequireIn(error_cutoff_cells, "laser.error_cutoff_cells", 0.0, 1000.0, true);
  RequireIn(floor_exponent, "laser.floor_exponent", 0.0, 1e4, true);
  RequireIn(cheap_before_cells, "laser.cheap_before_cells", 0.0, 1000.0);
  RequireIn(cheap_after_cells, "laser.cheap_after_cells", 0.0, 1000.0);
  RequireCount(max_beams, "laser.max_beams", 1, 100000);
  RequireCount(beam_stride, "laser.beam_stride", 1, 100000);
  RequireIn(laser_x_m, "laser.laser_x_m", -10.0, 10.0);
  RequireIn(laser_y_m, "laser.laser_y_m", -10.0, 10.0);
  RequireIn(laser_yaw_rad, "laser.laser_yaw_rad", -kTwoPi, kTwoPi);
}

const char* LaserSigmaSourceName(LaserSigmaSource source) {
  switch (source) {
    case LaserSigmaSource::kByLogFormat:
      return "auto";
    case LaserSigmaSource::kGiven:
      return "given";
  }
  return "";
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
  RequireCount(every, "motion.learn.every", 1, 1000000);
  RequireCount(window, "motion.learn.window", 3, 1000000);
  RequireIn(prior_weight, "motion.learn.prior_weight", 0.0, 1e9);
  RequireIn(inflate, "motion.learn.inflate", 0.0, 100.0, true);
  RequireIn(max_mean_change, "motion.learn.max_mean_change", 0.0, 1000.0);
  RequireIn(min_sigma_share, "motion.learn.min_sigma_share", 0.0, 1.0, true);
  RequireIn(min_rate_share, "motion.learn.min_rate_share", 0.0, 1.0, true);
  RequireIn(max_sigma_factor, "motion.learn.max_sigma_factor", 1.0, 1000.0);
  RequireCount(passes, "motion.learn.passes", 1, 5);
  RequireIn(min_turn_rad, "motion.learn.min_turn_rad", 0.0, 1e6);
  RequireIn(min_travel_m, "motion.learn.min_travel_m", 0.0, 1e6);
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
  // The deviations are the unbiased model's (the same robot's); the floors its own.
  m.min_sigma_c_cells = 0.8;
  m.min_sigma_d_cells = 0.8;
  m.min_sigma_t_rad = 0.10;
  return m;
}

void MotionModelOptions::Validate() const {
  const double means[] = {mean_c_d, mean_c_t, mean_d_d, mean_d_t, mean_t_d, mean_t_t};
  const char* mean_names[] = {"motion.mean_c_d", "motion.mean_c_t", "motion.mean_d_d",
                              "motion.mean_d_t", "motion.mean_t_d", "motion.mean_t_t"};
  for (int i = 0; i < 6; ++i) RequireIn(means[i], mean_names[i], -1000.0, 1000.0);
  const double sigmas[] = {sigma_c_d, sigma_c_t, sigma_d_d, sigma_d_t, sigma_t_d, sigma_t_t};
  const char* sigma_names[] = {"motion.sigma_c_d", "motion.sigma_c_t", "motion.sigma_d_d",
                               "motion.sigma_d_t", "motion.sigma_t_d", "motion.sigma_t_t"};
  for (int i = 0; i < 6; ++i) RequireIn(sigmas[i], sigma_names[i], 0.0, 1000.0);
  RequireIn(min_sigma_c_cells, "motion.min_sigma_c_cells", 0.0, 1000.0);
  RequireIn(min_sigma_d_cells, "motion.min_sigma_d_cells", 0.0, 1000.0);
  RequireIn(min_sigma_t_rad, "motion.min_sigma_t_rad", 0.0, kTwoPi);
  RequireIn(outlier_share, "motion.outlier_share", 0.0, 1.0);
  RequireIn(outlier_sigma_c_cells, "motion.outlier_sigma_c_cells", 0.0, 1000.0);
  RequireIn(outlier_sigma_d_cells, "motion.outlier_sigma_d_cells", 0.0, 1000.0);
  RequireIn(outlier_sigma_t_rad, "motion.outlier_sigma_t_rad", 0.0, kTwoPi);
  RequireIn(scan_match_share, "motion.scan_match_share", 0.0, 1.0);
  RequireIn(scan_match_sigma_cells, "motion.scan_match_sigma_cells", 0.0, 1000.0);
  RequireIn(scan_match_sigma_rad, "motion.scan_match_sigma_rad", 0.0, kTwoPi);
  RequireIn(scan_match_gate_sigmas, "motion.scan_match_gate_sigmas", 0.0, 1000.0);
  learn.Validate();
}

void FilterOptions::Validate() const {
  RequireCount(particles, "filter.particles", 1, 100000);
  if (samples != 0) RequireCount(samples, "filter.samples", particles, 1000000);
  RequireCount(culling_passes, "filter.culling_passes", 1, 1000);
  RequireIn(cull_threshold, "filter.cull_threshold", 0.0, 1e6, true);
  RequireCount(threads, "filter.threads", 0, 1024);
  RequireIn(gate_distance_m, "filter.gate_distance_m", 0.0, 100.0);
  RequireIn(gate_angle_rad, "filter.gate_angle_rad", 0.0, kTwoPi);
  RequireIn(recovery_drop, "filter.recovery_drop", 0.0, 1e9);
  RequireCount(recovery_window, "filter.recovery_window", 1, 1000000);
  RequireCount(recovery_factor, "filter.recovery_factor", 1, 100);
  if (max_memory_bytes < (std::uint64_t{1} << 20) || max_memory_bytes > (std::uint64_t{1} << 40)) {
    throw OptionError("filter.max_memory_bytes",
                      FormatBytes(static_cast<double>(max_memory_bytes)) +
                          " is outside the allowed range [1 MiB, 1 TiB]");
  }
}

void HierarchyOptions::Validate() const {
  RequireCount(levels, "hierarchy.levels", 2, 4);
  RequireCount(segment_scans, "hierarchy.segment_scans", 2, 100000);
  RequireCount(segments_per_step, "hierarchy.segments_per_step", 2, 100000);
  RequireCount(particles, "hierarchy.particles", 1, 100000);
  if (samples != 0) RequireCount(samples, "hierarchy.samples", particles, 1000000);
  RequireIn(sigma_m, "hierarchy.sigma_m", 0.0, 10.0, true);
  RequireIn(cull_threshold, "hierarchy.cull_threshold", 0.0, 1e6, true);
  RequireIn(drift_sigma_xy_cells, "hierarchy.drift_sigma_xy_cells", 0.0, 1e4);
  RequireIn(drift_sigma_theta_rad, "hierarchy.drift_sigma_theta_rad", 0.0, kTwoPi);
}

void SlamOptions::Validate() const {
  laser.Validate();
  motion.Validate();
  filter.Validate();
  if (filter.mode == FilterMode::kHierarchical) hierarchy.Validate();
}

}  // namespace dpslam
