#include "cli/map_job.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cli/process_usage.hpp"
#include "cli/progress.hpp"
#include "cli/slam_config.hpp"
#include "dpslam/error.hpp"
#include "dpslam/filter/motion_fit.hpp"
#include "dpslam/filter/motion_learner.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/filter/slam_filter.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/occupancy_image_io.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "report/map_image.hpp"
#include "report/run_stats.hpp"

namespace dpslam::cli {
namespace {

// "low" for the scan level, "high" above it (and "high2", ... further up).
std::string LevelName(const SlamOptions& slam, std::size_t level) {
  if (slam.filter.mode == FilterMode::kFlat) return "flat";
  if (level == 0) return "low";
  return level == 1 ? "high" : "high" + std::to_string(level);
}

// The statistics of every step of one level, as run.json keeps them.
nlohmann::json LevelJson(const SlamOptions& slam, const SlamFilter& filter, std::size_t level) {
  const bool scan_level = level == 0;
  nlohmann::json iterations = nlohmann::json::array();
  for (const IterationStats& s : filter.Statistics(level)) {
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
    if (scan_level && slam.motion.scan_match_share > 0.0) {
      iterations.back()["scan_matched"] = s.scan_matched;
    }
  }
  return {{"level", level},
          {"name", LevelName(slam, level)},
          {"particles", scan_level ? slam.filter.particles : slam.hierarchy.particles},
          {"samples", scan_level ? slam.filter.Samples() : slam.hierarchy.Samples()},
          {"iterations", std::move(iterations)}};
}

// Each scan's timestamp, or its index where the log has none.
std::vector<double> ScanTimes(const std::vector<LaserScan>& scans) {
  std::vector<double> times;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    times.push_back(scans[i].has_timestamp ? scans[i].stamp.ipc_timestamp_s
                                           : static_cast<double>(i));
  }
  return times;
}

// trajectory.tum (one pose per scan, stamped with its timestamp or index) and trajectory.clf.
void WriteTrajectories(const std::vector<LaserScan>& scans, const std::vector<Pose2>& poses,
                       const std::filesystem::path& tum_path,
                       const std::filesystem::path& clf_path) {
  Trajectory trajectory;
  const std::vector<double> times = ScanTimes(scans);
  for (std::size_t i = 0; i < scans.size(); ++i) trajectory.push_back({times[i], poses[i]});
  {
    AtomicOutputFile out(tum_path);
    WriteTum(out.stream(), trajectory);
    out.Commit();
  }
  AtomicOutputFile out(clf_path);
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

// Mean milliseconds per processed scan over all levels (a segment's high-level step counts
// towards its scans), and the 95th percentile of the scan level's steps.
void FillScanTimes(const SlamFilter& filter, MapJobResult& result) {
  std::vector<double> ms;
  for (const IterationStats& s : filter.Statistics(0)) ms.push_back(s.ms);
  if (ms.empty()) return;
  double total = 0.0;
  for (std::size_t level = 0; level < filter.LevelCount(); ++level) {
    for (const IterationStats& s : filter.Statistics(level)) total += s.ms;
  }
  result.ms_per_scan_mean = total / static_cast<double>(ms.size());
  std::sort(ms.begin(), ms.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(ms.size())));
  result.ms_per_scan_p95 = ms[std::min(ms.size() - 1, rank == 0 ? 0 : rank - 1)];
}

// run.json's `motion`: the model the first pass started from, why, every update of its learner
// and each refit between passes ("kind": "online" or "refit"); `final` is the model the last
// pass used.
nlohmann::json MotionJson(const MotionLearner& first_pass, const std::vector<MotionRefit>& refits) {
  nlohmann::json updates = nlohmann::json::array();
  for (const MotionModelUpdate& u : first_pass.updates()) {
    updates.push_back({{"step", u.step},
                       {"pairs", u.pairs},
                       {"kind", "online"},
                       {"model", MotionNumbersToJson(u.model)}});
  }
  for (const MotionRefit& r : refits) {
    updates.push_back({{"step", r.steps},
                       {"pairs", r.pairs},
                       {"kind", "refit"},
                       {"model", MotionNumbersToJson(r.model)}});
  }
  return {{"source", first_pass.start().source},
          {"learn", first_pass.start().learn},
          {"passes", refits.size() + 1},
          {"start", MotionNumbersToJson(first_pass.start().model)},
          {"final", MotionNumbersToJson(refits.empty() ? first_pass.model() : refits.back().model)},
          {"updates", std::move(updates)}};
}

// The model fitted (FitMotionModel, the learner's inflation) to the whole of `path` (one pose per
// scan) against the scans' odometry, between the scans the filter processed, with the
// learner's limits on the means and on what the log did not excite (LimitedLikeTheLearner:
// `before` the model the pass ended with, `start` the run's first); nullopt when fewer than 3
// such steps have odometry.
std::optional<MotionRefit> RefitMotion(const std::vector<LaserScan>& scans,
                                       const std::vector<Pose2>& path, const SlamOptions& slam,
                                       const MotionModelOptions& before,
                                       const MotionModelOptions& start) {
  const PosesWithOdometry poses = WithOdometry(scans, path);
  const std::vector<MotionPair> pairs =
      GatedMotionPairs(poses.odometry, poses.path, slam.filter.gate_distance_m,
                       slam.filter.gate_angle_rad, slam.laser.cells_per_m);
  if (pairs.size() < 3) return std::nullopt;
  MotionFitOptions fit;
  fit.sigma_scale = slam.motion.learn.inflate;
  const MotionModelOptions fitted = FitMotionModel(pairs, fit).model;
  return MotionRefit{0, pairs.size(),
                     LimitedLikeTheLearner(fitted, fitted, before, start, pairs, slam.motion.learn,
                                           slam.laser.cells_per_m, /*before_weight=*/0.0,
                                           DeviationLimits::kNone)};
}

// run.json's `beams`: for each beam count among the scans, which beams the filter uses and how
// many scans had it.
nlohmann::json BeamsJson(const std::vector<LaserScan>& scans, const LaserModelOptions& laser) {
  std::map<std::size_t, std::size_t> scans_by_beam_count;
  for (const LaserScan& scan : scans) ++scans_by_beam_count[scan.size()];
  nlohmann::json beams = nlohmann::json::array();
  for (const auto& [beam_count, scan_count] : scans_by_beam_count) {
    nlohmann::json entry = BeamSelectionToJson(SelectBeams(beam_count, laser), laser);
    entry["scans"] = scan_count;
    beams.push_back(std::move(entry));
  }
  return beams;
}

// The mounting the filter used, where it came from, and how many scans had each source.
nlohmann::json MountingJson(const std::vector<LaserScan>& scans, const LaserModelOptions& laser) {
  std::map<std::string, std::size_t> by_source;
  for (const LaserScan& scan : scans) {
    ++by_source[laser.mounting_from_log && scan.StatesMounting() ? MountingSourceName(scan.mounting)
                                                                 : "config"];
  }
  const LaserScan& first = scans.front();
  const Pose2 mounting = LaserMounting(first, laser);
  return {{"source", laser.mounting_from_log && first.StatesMounting()
                         ? MountingSourceName(first.mounting)
                         : "config"},
          {"x_m", mounting.x},
          {"y_m", mounting.y},
          {"yaw_rad", mounting.theta},
          {"scans_by_source", by_source}};
}

// A map for a log whose scans observed no cell: one unknown pixel at the origin.
OccupancyImage UnknownMap(const LaserModelOptions& laser) {
  OccupancyImage map;
  map.width = map.height = 1;
  map.pixels = {OccupancyImage::kUnknown};
  map.resolution_m = 1.0 / laser.cells_per_m;
  return map;
}

// Feeds the log's scans to the filter (then Finish) and keeps them for the outputs, within the
// budget; a budget refusal names the log line of the scan.
std::vector<LaserScan> FeedScans(const MapJobOptions& options, const std::string& label,
                                 SlamFilter& filter, MapJobResult& result) {
  auto reader = OpenLog(options.log_path, options.log_read);
  std::vector<LaserScan> scans;
  double kept_bytes = 0.0;
  ProgressLine progress(label, "scans", 0, options.quiet);
  progress.SetTotalFromLog(options.log_path, options.max_scans);
  while (options.max_scans == 0 || scans.size() < options.max_scans) {
    std::optional<LaserScan> scan = NextScan(*reader);
    if (!scan) break;
    kept_bytes += static_cast<double>(sizeof(LaserScan) +
                                      8 * (scan->ranges_m.size() + scan->remissions.size()));
    try {
      if (kept_bytes > static_cast<double>(options.max_memory_bytes)) {
        throw MemoryBudgetError("the scans kept for the outputs", kept_bytes,
                                options.max_memory_bytes);
      }
      result.no_return_readings += scan->CountNoReturn();
      const std::optional<IterationStats> stats = filter.ProcessScan(*scan);
      if (stats && options.record_particles) {
        result.particle_history.push_back({stats->scan_index, filter.ParticlePoses()});
      }
    } catch (const MemoryBudgetError& e) {
      throw InputError(options.log_path.string(), reader->line_number(), "",
                       "scan " + std::to_string(scans.size()) + ": " + e.what());
    }
    scans.push_back(std::move(*scan));
    progress.Update(scans.size());
  }
  progress.Finish();
  if (scans.empty()) throw InputError(options.log_path.string(), 0, "", "the log has no scans");
  try {
    filter.Finish();
  } catch (const MemoryBudgetError& e) {
    throw InputError(options.log_path.string(), reader->line_number(), "",
                     std::string("the last segments: ") + e.what());
  }
  return scans;
}

}  // namespace

PosesWithOdometry WithOdometry(const std::vector<LaserScan>& scans,
                               const std::vector<Pose2>& path) {
  PosesWithOdometry poses;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    if (!scans[i].has_odometry) {
      ++poses.without_odometry;
      continue;
    }
    poses.odometry.push_back(scans[i].odom_T_robot);
    poses.path.push_back(path.at(i));
  }
  return poses;
}

MappedLog MapLog(const MapJobOptions& options, const SlamOptions& slam, MapJobResult& result) {
  MappedLog mapped;
  SlamOptions pass_slam = slam;
  for (std::size_t pass = 1;; ++pass) {
    mapped.filter = MakeSlamFilter(pass_slam);
    result = MapJobResult{};
    mapped.scans = FeedScans(options, pass == 1 ? "map" : fmt::format("map, pass {}", pass),
                             *mapped.filter, result);
    if (pass == 1 && mapped.filter->Motion() != nullptr) {
      mapped.first_pass_learner = *mapped.filter->Motion();
    }
    const bool learning = mapped.first_pass_learner && mapped.first_pass_learner->start().learn;
    if (!learning || pass >= slam.motion.learn.passes) break;
    const MotionLearner& first = *mapped.first_pass_learner;
    std::optional<MotionRefit> refit = RefitMotion(
        mapped.scans, mapped.filter->EstimatedPoses(), pass_slam,
        mapped.refits.empty() ? first.model() : mapped.refits.back().model, first.start().model);
    if (!refit) break;
    refit->steps = mapped.filter->Statistics(0).size();
    mapped.refits.push_back(*refit);
    pass_slam.motion.SetNumbers(refit->model);
    pass_slam.motion.prior = MotionPrior::kGiven;
    pass_slam.motion.learn.enabled = LearnMode::kOff;
    mapped.filter.reset();  // the next pass's filter and scans do not share the memory with these
    mapped.scans.clear();
  }
  return mapped;
}

MapJobResult RunMapJob(const MapJobOptions& options) {
  SlamOptions slam = options.slam;
  slam.filter.max_memory_bytes = options.max_memory_bytes;
  try {
    slam.Validate();
  } catch (const OptionError& e) {
    throw InputError("options", 0, e.field(), e.message());
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = ProcessCpuSeconds();

  MapJobResult result;
  const MappedLog mapped = MapLog(options, slam, result);
  const std::unique_ptr<SlamFilter>& filter = mapped.filter;
  const std::vector<LaserScan>& scans = mapped.scans;
  result.scans = scans.size();
  result.iterations = filter->Statistics(0).size();

  std::filesystem::create_directories(options.output_dir);
  const std::vector<Pose2> poses = filter->EstimatedPoses();
  result.trajectory_tum = options.output_dir / "trajectory.tum";
  WriteTrajectories(scans, poses, result.trajectory_tum, options.output_dir / "trajectory.clf");

  OccupancyImage map = filter->BestMap();
  if (map.pixels.empty()) map = UnknownMap(slam.laser);
  result.map_yaml = options.output_dir / "map.yaml";
  WriteOccupancyImage(map, options.output_dir / "map.pgm", result.map_yaml);
  report::WriteMapPng(map, {report::MapOverlay{poses, {220, 30, 30}, 2, "estimate"}},
                      options.output_dir / "map.png");

  FillScanTimes(*filter, result);
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.cpu_s = ProcessCpuSeconds() - cpu_start;

  nlohmann::json json;
  json["version"] = DPSLAM_VERSION;
  json["log"] = options.log_path.string();
  json["mode"] = FilterModeName(slam.filter.mode);
  json["config"] = SlamOptionsToJson(slam);
  json["config"]["filter"]["samples_resolved"] = slam.filter.Samples();
  json["max_memory_bytes"] = options.max_memory_bytes;
  json["ignore_timestamps"] = options.log_read.ignore_timestamps;
  json["laser_mounting"] = MountingJson(scans, slam.laser);
  const ResolvedLaserSigma sigma = ResolveLaserSigma(slam.laser, scans.front().kind);
  json["laser_sigma"] = {{"sigma_m", sigma.sigma_m}, {"source", sigma.source}};
  json["max_scans"] = options.max_scans;
  json["wall_s"] = result.wall_s;
  json["cpu_s"] = result.cpu_s;
  json["ms_per_scan_mean"] = result.ms_per_scan_mean;
  json["ms_per_scan_p95"] = result.ms_per_scan_p95;
  json["peak_memory_kb"] = PeakMemoryKb();
  json["scans_used"] = result.scans;
  json["scans_processed"] = result.iterations;
  json["no_return_readings"] = result.no_return_readings;
  json["beams"] = BeamsJson(scans, slam.laser);
  json["motion"] = mapped.first_pass_learner ? MotionJson(*mapped.first_pass_learner, mapped.refits)
                                             : nlohmann::json(nullptr);
  json["map"] = {{"width", map.width},
                 {"height", map.height},
                 {"resolution_m", map.resolution_m},
                 {"origin_m", {map.origin_x_m, map.origin_y_m}}};
  nlohmann::json levels = nlohmann::json::array();
  for (std::size_t level = 0; level < filter->LevelCount(); ++level) {
    levels.push_back(LevelJson(slam, *filter, level));
  }
  json["levels"] = std::move(levels);
  if (slam.motion.scan_match_share > 0.0) {
    // How often the scan-to-scan match disagreed with the odometry and its proposals were drawn.
    const auto& scan_level = filter->Statistics(0);
    json["scan_matched_steps"] =
        std::count_if(scan_level.begin(), scan_level.end(),
                      [](const IterationStats& s) { return s.scan_matched; });
  }
  // Track health from the filter's statistics alone (dpeval/track_health.hpp).
  const std::vector<double> scan_times_s = ScanTimes(scans);
  for (std::size_t level = 0; level < filter->LevelCount(); ++level) {
    const bool scan_level = level == 0;
    result.levels.push_back(report::LevelFromStatistics(
        filter->Statistics(level), scan_times_s,
        scan_level ? slam.filter.particles : slam.hierarchy.particles,
        scan_level ? slam.filter.Samples() : slam.hierarchy.Samples(), LevelName(slam, level)));
  }
  result.health = dpeval::AssessTrackHealth(result.levels, {});
  json["track_health"] =
      nlohmann::json::parse(report::TrackHealthToJson(result.health, result.levels).dump());
  result.run_json = options.output_dir / "run.json";
  WriteFileAtomically(result.run_json, json.dump(2) + "\n");
  return result;
}

}  // namespace dpslam::cli
