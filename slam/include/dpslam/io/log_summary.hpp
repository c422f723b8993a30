#pragma once
// A one-pass summary of a log for `dpslam info` and run reports (DESIGN.md sections 2 and 3).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "dpslam/io/log_io.hpp"

namespace dpslam {

struct LogSummary {
  std::filesystem::path path;
  LogFormat format = LogFormat::kAuto;
  bool gzipped = false;
  LogReadStats stats;  // message counts, skipped types, comments, readings, no-return readings

  std::map<std::size_t, std::size_t> scans_by_beam_count;  // beams per scan -> scans
  // Angular span from the first to the last beam, degrees (179 for 180-beam FLASER).
  double min_fov_deg = 0.0;
  double max_fov_deg = 0.0;
  double min_max_range_m = 0.0;  // the scans' max_range_m, smallest and largest
  double max_max_range_m = 0.0;
  // Scans whose max range the log does not state, so that the reader assumed it: FLASER lines
  // with no `PARAM robot_front_laser_max` before them (kDefaultFlaserMaxRange_m) and native
  // scans (kNativeMaxRange_m, the format's convention). ROBOTLASER1 lines state their own.
  std::size_t scans_with_assumed_max_range = 0;
  bool max_range_assumed() const { return scans_with_assumed_max_range > 0; }

  // A pile of identical readings at the top of the log's ranges, below the max range: most
  // likely the laser's own "no return" value, counted as returns at that range (the ACES log:
  // 620 readings of exactly 50 m under an assumed 81.91 m). Found among the returns (readings
  // that are not no-return) as the most frequent value within 10 % below the largest return,
  // when it occurs at least kMinPileReadings times and at least 10 times as often as any other
  // value there. (A robot that stands still before the same far wall for many scans can look
  // like one: hence "likely".)
  struct ReadingPile {
    double range_m = 0.0;
    std::size_t readings = 0;
  };
  std::optional<ReadingPile> likely_no_return;
  static constexpr std::size_t kMinPileReadings = 50;
  std::size_t scans_with_odometry = 0;
  // Where the scans' laser mounting comes from (log_io.hpp): scans per source, and the
  // mounting of the first scan of each source.
  std::map<MountingSource, std::size_t> scans_by_mounting;
  std::map<MountingSource, Pose2> first_mounting;
  std::size_t true_poses = 0;  // TRUEPOS records

  // Earliest and latest ipc timestamps of ODOM, TRUEPOS and laser records (PARAM and stamps of
  // exactly 0, "not stamped", left out). has_timestamps is false for native logs and logs read
  // with ignore_timestamps (the stamps' problems are then in stats).
  bool has_timestamps = false;
  double first_timestamp_s = 0.0;
  double last_timestamp_s = 0.0;
  double duration_s() const { return last_timestamp_s - first_timestamp_s; }

  // Odometry: the scans' own odometry poses when every scan has one, else the ODOM records.
  enum class OdometrySource { kNone, kScans, kOdomMessages };
  OdometrySource odometry_source = OdometrySource::kNone;
  std::size_t odometry_poses = 0;
  double odometry_path_m = 0.0;   // sum of the distances between consecutive poses
  double odometry_min_x_m = 0.0;  // bounding box of the odometry positions
  double odometry_max_x_m = 0.0;
  double odometry_min_y_m = 0.0;
  double odometry_max_y_m = 0.0;

  double no_return_share() const {
    return stats.readings == 0 ? 0.0
                               : static_cast<double>(stats.no_return_readings) /
                                     static_cast<double>(stats.readings);
  }
};

// "none", "scans" or "ODOM messages".
const char* OdometrySourceName(LogSummary::OdometrySource source);

// Reads the whole log at `path` once (streaming) and summarises it. `on_progress`, if set, is
// called every few hundred records with the number of scans read so far. Throws InputError as
// the readers do.
LogSummary SummarizeLog(const std::filesystem::path& path, const LogReadOptions& options = {},
                        const std::function<void(std::size_t scans)>& on_progress = {});

// A quick count of the laser lines of a log (FLASER, ROBOTLASER1, native `Laser`: the lines the
// readers turn into scans), reading lines without parsing their numbers; gzipped logs too. For
// progress totals: a file that cannot be read counts what was read before the fault (the
// readers report the fault itself).
std::size_t CountScanLines(const std::filesystem::path& path);

}  // namespace dpslam
