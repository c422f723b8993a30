#include "dpsim/semireal.hpp"

#include <cmath>
#include <sstream>

#include "dpsim/simulation_output.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/random.hpp"

namespace dpsim {

std::vector<Pose2> SyntheticOdometry(const std::vector<Pose2>& truth,
                                     const SyntheticOdometryOptions& o) {
  std::vector<Pose2> odometry;
  if (truth.empty()) return odometry;
  odometry.push_back(truth.front());
  dpslam::Random rng(o.seed);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const Pose2 motion = dpslam::Between(truth[k - 1], truth[k]);
    const double d = std::hypot(motion.x, motion.y);
    // Three draws per step whatever the motion, so that the streams stay aligned.
    const double n_x = rng.Gaussian() * o.noise_m * std::sqrt(d);
    const double n_y = rng.Gaussian() * o.noise_m * std::sqrt(d);
    const double n_theta = rng.Gaussian() * o.noise_rad * std::sqrt(std::abs(motion.theta) + d);
    const Pose2 reported{(1.0 + o.scale_error) * motion.x + n_x,
                         (1.0 + o.scale_error) * motion.y + n_y,
                         (1.0 + o.turn_error) * motion.theta + o.drift_rad_per_m * d + n_theta};
    odometry.push_back(odometry.back() * reported);
  }
  return odometry;
}

SemiRealSummary WriteSemiRealLog(const std::filesystem::path& input,
                                 const std::filesystem::path& out_dir,
                                 const SemiRealOptions& options) {
  // The output is restamped, so the input's stamps are not read (the corrected Freiburg campus
  // log's go back to 3.7e-86 s at its line 10007).
  dpslam::LogReadOptions read;
  read.format = dpslam::LogFormat::kCarmen;
  read.ignore_timestamps = true;
  auto reader = dpslam::OpenLog(input, read);
  std::vector<dpslam::ParamRecord> params;
  std::vector<dpslam::LaserScan> scans;
  while (std::optional<dpslam::LogRecord> record = reader->Next()) {
    if (const auto* param = std::get_if<dpslam::ParamRecord>(&*record)) {
      params.push_back(*param);
    } else if (auto* scan = std::get_if<dpslam::LaserScan>(&*record)) {
      scans.push_back(std::move(*scan));
    }
  }
  std::vector<Pose2> truth;
  truth.reserve(scans.size());
  for (const dpslam::LaserScan& scan : scans) truth.push_back(scan.odom_T_robot);
  const std::vector<Pose2> odometry = SyntheticOdometry(truth, options.odometry);

  std::filesystem::create_directories(out_dir);
  dpslam::Trajectory truth_tum, odometry_tum;
  dpslam::AtomicOutputFile log_file(out_dir / "log.clf");
  dpslam::CarmenWriter writer(log_file.stream());
  writer.WriteComment("dpslam semi-real log: the scans of " + input.filename().string() +
                      ", its corrected poses as truth (truth.tum), synthetic odometry");
  for (dpslam::ParamRecord param : params) {
    param.stamp = {0.0, param.stamp.hostname, 0.0};
    writer.Write(param);
  }
  SemiRealSummary summary;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    dpslam::LaserScan scan = scans[k];
    // From period_s, not 0: an ipc stamp of exactly 0 reads as "not stamped" (log_io.hpp).
    const double t = static_cast<double>(k + 1) * options.period_s;
    scan.stamp.ipc_timestamp_s = t;
    scan.stamp.logger_timestamp_s = t;
    scan.odom_T_robot = odometry[k];
    scan.logged_laser_pose = odometry[k] * scan.robot_T_laser;
    writer.Write(scan);
    truth_tum.push_back({t, truth[k]});
    odometry_tum.push_back({t, odometry[k]});
    if (k > 0) summary.truth_path_m += std::hypot(truth[k].x - truth[k - 1].x,
                                                  truth[k].y - truth[k - 1].y);
  }
  log_file.Commit();
  summary.scans = scans.size();
  if (!scans.empty()) {
    summary.odometry_end_error_m =
        std::hypot(odometry.back().x - truth.back().x, odometry.back().y - truth.back().y);
  }
  auto write_text = [&](const char* name, auto&& fill) {
    std::ostringstream text;
    fill(text);
    dpslam::WriteFileAtomically(out_dir / name, text.str());
  };
  write_text("truth.tum", [&](std::ostream& out) { dpslam::WriteTum(out, truth_tum); });
  write_text("odometry.tum", [&](std::ostream& out) { dpslam::WriteTum(out, odometry_tum); });
  write_text("truth.relations",
             [&](std::ostream& out) { dpslam::WriteRelations(out, TruthRelations(truth_tum)); });
  return summary;
}

}  // namespace dpsim
