#pragma once
// Streaming log readers and the CARMEN writer (DESIGN.md section 3).
//
// A reader holds one line at a time, so a multi-gigabyte log never sits in memory whole.
// Malformed input throws dpslam::InputError naming the file, the 1-based line and the field.

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "dpslam/sensor_data.hpp"

namespace dpslam {

enum class LogFormat {
  kAuto,    // decide from the content (see DetectLogFormat)
  kCarmen,  // CARMEN text log (.clf, .log), possibly gzipped
  kNative,  // DP-SLAM's own `Odometry` / `Laser` line pairs
};

// What a reader has seen so far; complete once Next() has returned nullopt.
struct LogReadStats {
  std::map<std::string, std::size_t> message_counts;  // every message keyword, read or skipped
  std::map<std::string, std::size_t> skipped_counts;  // keywords the reader does not interpret
  std::size_t comment_lines = 0;
  std::size_t blank_lines = 0;
  std::size_t scans = 0;
  std::size_t readings = 0;             // beams over all scans
  std::size_t no_return_readings = 0;   // NaN, inf, <= 0 or >= max range (kept, not dropped)
  std::size_t lines = 0;                // lines read
};

class LogReader {
 public:
  virtual ~LogReader() = default;
  // The next record in file order, or nullopt at the end. Throws InputError on a malformed line.
  virtual std::optional<LogRecord> Next() = 0;
  virtual const LogReadStats& stats() const = 0;
  virtual LogFormat format() const = 0;
  virtual const std::filesystem::path& path() const = 0;
};

// Looks at the first lines of `path` (gunzipped if needed) and says which format it holds.
// Throws InputError for a missing, empty or unrecognisable file.
LogFormat DetectLogFormat(const std::filesystem::path& path);

// Opens a log for streaming. Throws InputError if the file is missing or not a log.
std::unique_ptr<LogReader> OpenLog(const std::filesystem::path& path,
                                   LogFormat format = LogFormat::kAuto);

// Reads records until the next laser scan; nullopt at the end of the log. Scans carry their
// odometry (from the FLASER/ROBOTLASER1 line itself, or the preceding `Odometry` line).
std::optional<LaserScan> NextScan(LogReader& reader);

// Writes CARMEN lines in the C locale with enough digits that the reader gets the same doubles
// back. Scans are written as FLASER or ROBOTLASER1 according to their `kind` (native scans as
// FLASER).
class CarmenWriter {
 public:
  explicit CarmenWriter(std::ostream& out);
  void Write(const LogRecord& record);
  void WriteComment(const std::string& text);  // "# text"

 private:
  std::ostream& out_;
};

}  // namespace dpslam
