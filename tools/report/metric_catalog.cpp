#include "report/metric_catalog.hpp"

#include <algorithm>

namespace dpslam::report {
namespace {

const std::vector<MetricInfo>& Catalogue() {
  static const std::vector<MetricInfo> kCatalogue = {
      // Track health (dpeval/track_health.hpp).
      {"track_lost", "track", "Lost track", "", "1 when the lost-track detector fired, else 0"},
      {"track_lost_at_s", "track", "Lost track at", "s",
       "log time of the loss: the start of the collapse the filter saw, or of the error's rise"},
      {"track_collapses_count", "track", "Collapses of the scan match", "",
       "episodes of a collapsed best log weight, one distinct particle or starved culling"},
      // Trajectory (ATE against the truth).
      {"ate_rmse_m", "trajectory", "Position error, RMS", "m",
       "root mean square distance from estimate to truth at every scan, in the map frame"},
      {"ate_max_m", "trajectory", "Position error, max", "m",
       "largest distance from estimate to truth at any scan"},
      {"ate_mean_m", "trajectory", "Position error, mean", "m",
       "mean distance from estimate to truth over the scans"},
      {"ate_aligned_rmse_m", "trajectory", "Position error after alignment, RMS", "m",
       "RMS error after the least-squares rigid motion that best fits the estimate to the truth"},
      {"ate_aligned_max_m", "trajectory", "Position error after alignment, max", "m",
       "largest error after the least-squares alignment"},
      {"ate_heading_rmse_deg", "trajectory", "Heading error, RMS", "deg",
       "root mean square of the wrapped heading difference from the truth"},
      {"ate_count", "trajectory", "Poses matched", "", "truth poses paired with an estimate"},
      {"ate_unmatched", "trajectory", "Poses unmatched", "",
       "truth poses outside the estimate's time range"},
      {"odometry_ate_rmse_m", "trajectory", "Odometry position error, RMS", "m",
       "the same RMS error for raw wheel odometry: what the filter had to correct"},
      {"odometry_ate_max_m", "trajectory", "Odometry position error, max", "m",
       "largest position error of raw odometry"},
      {"odometry_ate_aligned_rmse_m", "trajectory", "Odometry error after alignment, RMS", "m",
       "RMS error of raw odometry after its own least-squares alignment"},
      {"ate_ratio_to_odometry", "trajectory", "Error relative to odometry", "",
       "position error RMS of the estimate divided by that of raw odometry (below 1 helps)"},
      // Relations (Kümmerle et al. 2009).
      {"relations_trans_mean_m", "relations", "Relative motion error, mean", "m",
       "mean translation error of the estimated motion between pairs of scan times"},
      {"relations_trans_std_m", "relations", "Relative motion error, std", "m",
       "standard deviation of that translation error"},
      {"relations_rot_mean_deg", "relations", "Relative rotation error, mean", "deg",
       "mean rotation error of the estimated motion between pairs of scan times"},
      {"relations_rot_std_deg", "relations", "Relative rotation error, std", "deg",
       "standard deviation of that rotation error"},
      {"relations_count", "relations", "Relations scored", "",
       "pairs of times with a reference relative motion"},
      {"relations_skipped", "relations", "Relations skipped", "",
       "relations with a time outside the estimate"},
      // Loop closure.
      {"loop_closure_error_mean_m", "loop closure", "Loop closure error, mean", "m",
       "mean error of the estimated relative pose between two visits of one place"},
      {"loop_closure_error_max_m", "loop closure", "Loop closure error, max", "m",
       "worst such error: how far apart the map's two copies of a revisited place are"},
      {"loop_closure_rot_error_mean_deg", "loop closure", "Loop closure rotation error, mean",
       "deg", "mean heading error of the relative pose between two visits"},
      {"loop_closure_rot_error_max_deg", "loop closure", "Loop closure rotation error, max", "deg",
       "worst heading error between two visits"},
      {"loop_closure_count", "loop closure", "Revisits", "",
       "times the true path came back within 1 m of a place at least 10 m of travel earlier"},
      // Drift.
      {"drift_per_100m_slam", "drift", "Drift of the estimate", "m / 100 m",
       "position error growth per 100 m travelled (least-squares slope)"},
      {"drift_per_100m_odometry", "drift", "Drift of odometry", "m / 100 m",
       "the same slope for raw odometry"},
      {"final_error_m", "drift", "Final position error", "m",
       "distance from estimate to truth at the last scan"},
      {"distance_travelled_m", "drift", "Distance travelled", "m", "length of the true path"},
      {"alignment_x_m", "drift", "Alignment x", "m",
       "x of the least-squares rigid motion from the estimate to the truth"},
      {"alignment_y_m", "drift", "Alignment y", "m", "y of that rigid motion"},
      {"alignment_yaw_deg", "drift", "Alignment yaw", "deg", "rotation of that rigid motion"},
      // Map.
      {"map_precision", "map", "Map precision", "",
       "share of mapped wall cells within 2 cells of a true wall"},
      {"map_recall", "map", "Map recall", "",
       "share of the true walls the laser saw that were mapped within 2 cells"},
      {"map_f1", "map", "Map F1", "", "harmonic mean of precision and recall"},
      {"map_ghost_share", "map", "Ghost walls", "",
       "share of mapped wall cells more than 6 cells from any true wall (doubled walls)"},
      {"crispness_m", "map", "Crispness, mean", "m",
       "mean distance of the scan endpoints, placed by the estimate, to the nearest mapped wall"},
      {"crispness_median_m", "map", "Crispness, median", "m", "median of that distance"},
      {"crispness_endpoints", "map", "Endpoints scored", "", "scan endpoints in the crispness"},
  };
  return kCatalogue;
}

}  // namespace

const std::vector<std::string>& MetricGroups() {
  static const std::vector<std::string> kGroups = {
      "track", "trajectory", "relations", "loop closure", "drift", "map", "other"};
  return kGroups;
}

MetricInfo DescribeMetric(const std::string& key) {
  for (const MetricInfo& info : Catalogue()) {
    if (info.key == key) return info;
  }
  return {key, "other", key, "", ""};
}

std::vector<MetricEntry> GroupMetrics(const std::vector<MetricEntry>& metrics) {
  std::vector<MetricEntry> grouped;
  for (const std::string& group : MetricGroups()) {
    for (const MetricEntry& m : metrics) {
      if (DescribeMetric(m.first).group == group) grouped.push_back(m);
    }
  }
  return grouped;
}

}  // namespace dpslam::report
