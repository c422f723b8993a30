#include "dpslam/io/log_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <string_view>
#include <variant>

#include "dpslam/error.hpp"
#include "line_reader.hpp"
#include "number_parsing.hpp"

namespace dpslam {
namespace {

// Path length and bounding box of a sequence of positions.
struct PathAccumulator {
  std::size_t poses = 0;
  double length_m = 0.0;
  double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;
  std::optional<Pose2> last;

  void Add(const Pose2& pose) {
    if (last) {
      length_m += std::hypot(pose.x - last->x, pose.y - last->y);
      min_x = std::min(min_x, pose.x);
      max_x = std::max(max_x, pose.x);
      min_y = std::min(min_y, pose.y);
      max_y = std::max(max_y, pose.y);
    } else {
      min_x = max_x = pose.x;
      min_y = max_y = pose.y;
    }
    last = pose;
    ++poses;
  }
};

// Exact counts of the largest distinct reading values (at most kCapacity of them): once full,
// a value below the smallest kept one is ignored and a new larger one evicts the smallest, so
// the counts of every value kept are exact.
class TopReadings {
 public:
  void Add(double range_m) {
    if (counts_.size() == kCapacity && range_m < counts_.begin()->first) return;
    ++counts_[range_m];
    if (counts_.size() > kCapacity) counts_.erase(counts_.begin());
  }

  // See LogSummary::likely_no_return.
  std::optional<LogSummary::ReadingPile> FindPile() const {
    if (counts_.empty()) return std::nullopt;
    const double band_start_m = 0.9 * counts_.rbegin()->first;
    LogSummary::ReadingPile best;
    std::size_t runner_up = 0;
    for (auto it = counts_.lower_bound(band_start_m); it != counts_.end(); ++it) {
      if (it->second >= best.readings) {
        runner_up = best.readings;
        best = {it->first, it->second};
      } else {
        runner_up = std::max(runner_up, it->second);
      }
    }
    if (best.readings < LogSummary::kMinPileReadings) return std::nullopt;
    if (best.readings < 10 * std::max<std::size_t>(runner_up, 1)) return std::nullopt;
    return best;
  }

 private:
  static constexpr std::size_t kCapacity = 4096;
  std::map<double, std::size_t> counts_;
};

bool IsGzipped(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  return in.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

}  // namespace

std::size_t CountScanLines(const std::filesystem::path& path) {
  std::size_t scans = 0;
  try {
    detail::LineSource lines(path);
    std::string_view line;
    while (lines.Next(line)) {
      std::size_t begin = 0;
      while (begin < line.size() && detail::IsSpace(line[begin])) ++begin;
      std::size_t end = begin;
      while (end < line.size() && !detail::IsSpace(line[end])) ++end;
      const std::string_view keyword = line.substr(begin, end - begin);
      if (keyword == "FLASER" || keyword == "ROBOTLASER1" || keyword == "Laser") ++scans;
    }
  } catch (const InputError&) {
    // Counted up to the fault; the reader will name it.
  }
  return scans;
}

const char* OdometrySourceName(LogSummary::OdometrySource source) {
  switch (source) {
    case LogSummary::OdometrySource::kNone:
      return "none";
    case LogSummary::OdometrySource::kScans:
      return "scans";
    case LogSummary::OdometrySource::kOdomMessages:
      return "ODOM messages";
  }
  return "none";
}

LogSummary SummarizeLog(const std::filesystem::path& path, const LogReadOptions& options,
                        const std::function<void(std::size_t scans)>& on_progress) {
  std::unique_ptr<LogReader> reader = OpenLog(path, options);
  LogSummary summary;
  summary.path = path;
  summary.format = reader->format();
  summary.gzipped = IsGzipped(path);
  PathAccumulator scan_path;
  PathAccumulator odom_path;
  std::size_t records = 0;
  auto stamp = [&summary](const MessageStamp& s) {
    if (s.ipc_timestamp_s == 0.0) return;
    if (!summary.has_timestamps) {
      summary.has_timestamps = true;
      summary.first_timestamp_s = summary.last_timestamp_s = s.ipc_timestamp_s;
    }
    summary.first_timestamp_s = std::min(summary.first_timestamp_s, s.ipc_timestamp_s);
    summary.last_timestamp_s = std::max(summary.last_timestamp_s, s.ipc_timestamp_s);
  };
  std::size_t scans = 0;
  bool max_range_stated = false;  // a PARAM robot_front_laser_max was read
  TopReadings top_readings;
  while (std::optional<LogRecord> record = reader->Next()) {
    if (const auto* param = std::get_if<ParamRecord>(&*record)) {
      max_range_stated = max_range_stated || param->name == kParamFrontLaserMaxRange;
    } else if (const auto* scan = std::get_if<LaserScan>(&*record)) {
      const bool assumed = scan->kind == LaserMessageKind::kNative ||
                           (scan->kind == LaserMessageKind::kFlaser && !max_range_stated);
      if (assumed) ++summary.scans_with_assumed_max_range;
      for (std::size_t i = 0; i < scan->size(); ++i) {
        if (!scan->IsNoReturn(i)) top_readings.Add(scan->ranges_m[i]);
      }
      ++summary.scans_by_beam_count[scan->size()];
      const double fov_deg = scan->size() > 1
                                 ? static_cast<double>(scan->size() - 1) *
                                       scan->angle_increment_rad * 180.0 / std::numbers::pi
                                 : 0.0;
      if (scans == 0) {
        summary.min_fov_deg = summary.max_fov_deg = fov_deg;
        summary.min_max_range_m = summary.max_max_range_m = scan->max_range_m;
      }
      summary.min_fov_deg = std::min(summary.min_fov_deg, fov_deg);
      summary.max_fov_deg = std::max(summary.max_fov_deg, fov_deg);
      summary.min_max_range_m = std::min(summary.min_max_range_m, scan->max_range_m);
      summary.max_max_range_m = std::max(summary.max_max_range_m, scan->max_range_m);
      if (summary.scans_by_mounting[scan->mounting]++ == 0) {
        summary.first_mounting[scan->mounting] = scan->robot_T_laser;
      }
      if (scan->has_odometry) {
        ++summary.scans_with_odometry;
        scan_path.Add(scan->odom_T_robot);
      }
      if (scan->has_timestamp) stamp(scan->stamp);
      ++scans;
    } else if (const auto* odom = std::get_if<OdometryReading>(&*record)) {
      odom_path.Add(odom->odom_T_robot);
      if (summary.format == LogFormat::kCarmen && !options.ignore_timestamps) stamp(odom->stamp);
    } else if (const auto* truth = std::get_if<TruePoseReading>(&*record)) {
      ++summary.true_poses;
      if (!options.ignore_timestamps) stamp(truth->stamp);
    }
    if (on_progress && ++records % 256 == 0) on_progress(scans);
  }
  summary.stats = reader->stats();
  summary.likely_no_return = top_readings.FindPile();
  const PathAccumulator* chosen = nullptr;
  if (scans > 0 && summary.scans_with_odometry == scans) {
    summary.odometry_source = LogSummary::OdometrySource::kScans;
    chosen = &scan_path;
  } else if (odom_path.poses > 0) {
    summary.odometry_source = LogSummary::OdometrySource::kOdomMessages;
    chosen = &odom_path;
  }
  if (chosen != nullptr) {
    summary.odometry_poses = chosen->poses;
    summary.odometry_path_m = chosen->length_m;
    summary.odometry_min_x_m = chosen->min_x;
    summary.odometry_max_x_m = chosen->max_x;
    summary.odometry_min_y_m = chosen->min_y;
    summary.odometry_max_y_m = chosen->max_y;
  }
  return summary;
}

}  // namespace dpslam
