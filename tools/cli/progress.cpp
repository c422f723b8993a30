#include "cli/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "dpslam/io/log_summary.hpp"

namespace dpslam::cli {

std::string FormatDuration(double seconds) {
  const auto total = static_cast<long long>(std::max(0.0, std::floor(seconds)));
  const long long h = total / 3600, m = total / 60 % 60, s = total % 60;
  return h > 0 ? fmt::format("{}:{:02}:{:02}", h, m, s) : fmt::format("{}:{:02}", m, s);
}

std::string FormatProgress(const std::string& label, const std::string& unit, std::size_t done,
                           std::size_t total, double elapsed_s) {
  std::string line = total > 0 ? fmt::format("{}: {}/{} {} ({:.1f} %)", label, done, total, unit,
                                             100.0 * static_cast<double>(std::min(done, total)) /
                                                 static_cast<double>(total))
                               : fmt::format("{}: {} {}", label, done, unit);
  line += fmt::format(", {} elapsed", FormatDuration(elapsed_s));
  if (done > 0 && elapsed_s > 0.0) {
    const double rate = static_cast<double>(done) / elapsed_s;
    line += fmt::format(", {:.1f} {}/s", rate, unit);
    if (total > 0) {
      line += ", ETA " + FormatDuration(static_cast<double>(total - std::min(done, total)) / rate);
    }
  }
  return line;
}

ProgressLine::ProgressLine(std::string label, std::string unit, std::size_t total, bool quiet)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(!quiet && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressLine::~ProgressLine() { Finish(); }

void ProgressLine::SetTotalFromLog(const std::filesystem::path& log, std::size_t max_scans) {
  if (enabled_) total_ = max_scans > 0 ? max_scans : CountScanLines(log);
}

void ProgressLine::Update(std::size_t done, const std::string& detail) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done != total_ &&
      detail == last_detail_) {
    return;
  }
  last_draw_ = now;
  last_detail_ = detail;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const std::string tail = detail.empty() ? "" : ", " + detail;
  // \033[K clears what a longer previous line left.
  fmt::print(stderr, "\r{}{}\033[K", FormatProgress(label_, unit_, done, total_, elapsed_s), tail);
  std::fflush(stderr);
}

void ProgressLine::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  fmt::print(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace dpslam::cli
