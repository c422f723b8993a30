#pragma once
// A one-line progress display on stderr for long work: done/total, percentage, elapsed time,
// rate and ETA. It draws only when stderr is a terminal and quiet is false, so logs and CI stay
// clean.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>

namespace dpslam::cli {

// The text of one progress line: "map: 120/551 scans (21.8 %), 0:12 elapsed, 9.8 scans/s, ETA
// 0:44"; without a total (0) "map: 120 scans, 0:12 elapsed, 9.8 scans/s". No rate or ETA
// before anything is done or time has passed.
std::string FormatProgress(const std::string& label, const std::string& unit, std::size_t done,
                           std::size_t total, double elapsed_s);

// "m:ss" below an hour, else "h:mm:ss" (rounded down to whole seconds).
std::string FormatDuration(double seconds);

class ProgressLine {
 public:
  // `label` names the work ("map", "simulate"), `unit` what is counted ("scans", "s"); `total`
  // is 0 when unknown.
  ProgressLine(std::string label, std::string unit, std::size_t total, bool quiet);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Whether the line is drawn: a caller computes a total only then (see CountScanLines).
  bool enabled() const { return enabled_; }
  // The total of a pass over `log`: `max_scans` when it is not 0, else a quick count of the
  // log's scans (CountScanLines), made only when the line is drawn.
  void SetTotalFromLog(const std::filesystem::path& log, std::size_t max_scans);
  // Reports that `done` items are complete, with an optional `detail` after the rest (e.g.
  // "1 failed, 2 running"); redraws at most every 100 ms, at the total and whenever the detail
  // changes.
  void Update(std::size_t done, const std::string& detail = "");
  // Clears the line.
  void Finish();

 private:
  std::string label_;
  std::string unit_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  std::string last_detail_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace dpslam::cli
