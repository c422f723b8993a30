#include "cli/map_job.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cli/progress.hpp"
#include "cli/slam_config.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/occupancy_image_io.hpp"
#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "report/map_image.hpp"

namespace dpslam::cli {
namespace {

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

long PeakMemoryKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;  // kilobytes on Linux
}

}  // namespace

MapJobResult RunMapJob(const MapJobOptions& options) {
  try {
    options.slam.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", 0, "", e.what());
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = CpuSeconds();

  auto reader = OpenLog(options.log_path);
  FlatFilter filter(options.slam);
  std::vector<LaserScan> scans;
  MapJobResult result;
  ProgressLine progress("map", "scans", 0, options.quiet);
  progress.SetTotalFromLog(options.log_path, options.max_scans);
  while (options.max_scans == 0 || scans.size() < options.max_scans) {
    std::optional<LaserScan> scan = NextScan(*reader);
    if (!scan) break;
    result.no_return_readings += scan->CountNoReturn();
    filter.ProcessScan(*scan);
    scans.push_back(std::move(*scan));
    progress.Update(scans.size());
  }
  progress.Finish();
  if (scans.empty()) throw InputError(options.log_path.string(), 0, "", "the log has no scans");
  result.scans = scans.size();
  result.iterations = filter.Statistics().size();

  std::filesystem::create_directories(options.output_dir);
  const std::vector<Pose2> poses = filter.EstimatedPoses();

  // Trajectory: one pose per scan, stamped with its timestamp (or index).
  Trajectory trajectory;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const double t = scans[i].has_timestamp ? scans[i].stamp.ipc_timestamp_s
                                            : static_cast<double>(i);
    trajectory.push_back({t, poses[i]});
  }
  result.trajectory_tum = options.output_dir / "trajectory.tum";
  {
    AtomicOutputFile out(result.trajectory_tum);
    WriteTum(out.stream(), trajectory);
    out.Commit();
  }
  {
    AtomicOutputFile out(options.output_dir / "trajectory.clf");
    CarmenWriter writer(out.stream());
    writer.WriteComment("dpslam map: estimated poses (both pose triples) with the log's beams");
    for (std::size_t i = 0; i < scans.size(); ++i) {
      LaserScan estimate = scans[i];
      if (estimate.kind == LaserMessageKind::kNative) estimate.kind = LaserMessageKind::kFlaser;
      estimate.logged_laser_pose = poses[i];
      estimate.odom_T_robot = poses[i];
      estimate.has_odometry = true;
      if (!estimate.has_timestamp) {
        estimate.stamp.ipc_timestamp_s = static_cast<double>(i);
        estimate.stamp.logger_timestamp_s = static_cast<double>(i);
      }
      writer.Write(LogRecord{estimate});
    }
    out.Commit();
  }

  // Map.
  const OccupancyImage map = filter.BestMap();
  result.map_yaml = options.output_dir / "map.yaml";
  WriteOccupancyImage(map, options.output_dir / "map.pgm", result.map_yaml);
  report::WriteMapPng(map, {report::MapOverlay{poses, {220, 30, 30}, 1}},
                      options.output_dir / "map.png");

  // Statistics.
  std::vector<double> ms;
  for (const IterationStats& s : filter.Statistics()) ms.push_back(s.ms);
  if (!ms.empty()) {
    double sum = 0.0;
    for (double v : ms) sum += v;
    result.ms_per_scan_mean = sum / static_cast<double>(ms.size());
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(sorted.size())));
    result.ms_per_scan_p95 = sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
  }
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.cpu_s = CpuSeconds() - cpu_start;

  nlohmann::json json;
  json["version"] = DPSLAM_VERSION;
  json["log"] = options.log_path.string();
  json["mode"] = "flat";
  json["config"] = SlamOptionsToJson(options.slam);
  json["config"]["filter"]["samples_resolved"] = options.slam.filter.Samples();
  json["max_scans"] = options.max_scans;
  json["wall_s"] = result.wall_s;
  json["cpu_s"] = result.cpu_s;
  json["ms_per_scan_mean"] = result.ms_per_scan_mean;
  json["ms_per_scan_p95"] = result.ms_per_scan_p95;
  json["peak_memory_kb"] = PeakMemoryKb();
  json["scans_used"] = result.scans;
  json["scans_processed"] = result.iterations;
  json["no_return_readings"] = result.no_return_readings;
  json["map"] = {{"width", map.width}, {"height", map.height},
                 {"resolution_m", map.resolution_m},
                 {"origin_m", {map.origin_x_m, map.origin_y_m}}};
  nlohmann::json iterations = nlohmann::json::array();
  for (const IterationStats& s : filter.Statistics()) {
    iterations.push_back({{"iteration", s.iteration},
                          {"scan", s.scan_index},
                          {"proposals", s.proposals},
                          {"recovery_proposals", s.recovery_proposals},
                          {"after_cheap", s.after_cheap},
                          {"after_full", s.after_full},
                          {"kept_distinct", s.kept_distinct},
                          {"ancestry_nodes", s.ancestry_nodes},
                          {"grid_entries", s.grid_entries},
                          {"cache_rows", s.cache_rows},
                          {"best_log_weight", s.best_log_weight},
                          {"ms", s.ms}});
  }
  json["iterations"] = std::move(iterations);
  result.run_json = options.output_dir / "run.json";
  WriteFileAtomically(result.run_json, json.dump(2) + "\n");
  return result;
}

}  // namespace dpslam::cli
