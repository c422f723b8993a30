#include "dpslam/filter/filter_steps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dpslam {

Pose2 ScanGate::OdometryOf(const LaserScan& scan) const {
  return scan.has_odometry ? scan.odom_T_robot : last_seen_;
}

bool PastGate(const Pose2& last_processed, const Pose2& now, double gate_distance_m,
              double gate_angle_rad) {
  const double moved = std::hypot(now.x - last_processed.x, now.y - last_processed.y);
  const double turned = std::fabs(AngleDifference(now.theta, last_processed.theta));
  return moved >= gate_distance_m || turned >= gate_angle_rad;
}

bool ScanGate::ShouldProcess(const LaserScan& scan) const {
  return !started_ || PastGate(last_processed_, OdometryOf(scan), options_.gate_distance_m,
                               options_.gate_angle_rad);
}

void ScanGate::MarkProcessed(const LaserScan& scan) {
  last_processed_ = OdometryOf(scan);
  started_ = true;
}

void ScanGate::MarkSeen(const LaserScan& scan) { last_seen_ = OdometryOf(scan); }

bool CollapseDetector::Collapsed(double best_log_weight) const {
  if (drop_ <= 0.0 || recent_.size() < window_) return false;
  std::vector<double> sorted(recent_.begin(), recent_.end());
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return best_log_weight < *middle - drop_;
}

void CollapseDetector::Record(double best_log_weight) {
  if (drop_ <= 0.0) return;
  recent_.push_back(best_log_weight);
  if (recent_.size() > window_) recent_.pop_front();
}

std::vector<double> RelativeWeights(const std::vector<double>& log_weights,
                                    std::size_t& best_index) {
  constexpr double kCulled = -std::numeric_limits<double>::infinity();
  best_index = 0;
  double best = kCulled;
  for (std::size_t i = 0; i < log_weights.size(); ++i) {
    if (log_weights[i] > best) {
      best = log_weights[i];
      best_index = i;
    }
  }
  if (best == kCulled) throw std::logic_error("RelativeWeights: every proposal was culled");
  std::vector<double> weights(log_weights.size(), 0.0);
  for (std::size_t i = 0; i < log_weights.size(); ++i) {
    if (log_weights[i] != kCulled) weights[i] = std::exp(log_weights[i] - best);
  }
  return weights;
}

std::vector<Pose2> ScanPoseBook::Resolve(const std::vector<Pose2>& iteration_poses) const {
  std::vector<Pose2> poses;
  poses.reserve(iterations_.size());
  for (std::size_t i = 0; i < iterations_.size(); ++i) {
    poses.push_back(iteration_poses.at(iterations_[i]) * motions_[i]);
  }
  return poses;
}

}  // namespace dpslam
