#pragma once
// A one-line progress display on stderr for long work: done/total, ms per item, ETA.
// It draws only when stderr is a terminal and quiet is false, so logs and CI stay clean.

#include <chrono>
#include <cstddef>
#include <string>

namespace dpslam::cli {

class ProgressLine {
 public:
  // `label` names the work ("map", "simulate"); `total` is 0 when unknown.
  ProgressLine(std::string label, std::size_t total, bool quiet);
  ~ProgressLine();
  // Reports that `done` items are complete, with an optional `detail` after the ETA (e.g.
  // "1 failed, 2 running"); redraws at most every 100 ms, and whenever the detail changes.
  void Update(std::size_t done, const std::string& detail = "");
  // Clears the line.
  void Finish();

 private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  std::string last_detail_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace dpslam::cli
