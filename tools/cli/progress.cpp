#include "cli/progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace dpslam::cli {

ProgressLine::ProgressLine(std::string label, std::size_t total, bool quiet)
    : label_(std::move(label)),
      total_(total),
      enabled_(!quiet && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressLine::~ProgressLine() { Finish(); }

void ProgressLine::Update(std::size_t done, const std::string& detail) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done != total_ &&
      detail == last_detail_) {
    return;
  }
  last_draw_ = now;
  last_detail_ = detail;
  const double elapsed_ms = std::chrono::duration<double, std::milli>(now - start_).count();
  const double ms_per_item = done > 0 ? elapsed_ms / static_cast<double>(done) : 0.0;
  const std::string each = ms_per_item < 1e4 ? fmt::format("{:.1f} ms each", ms_per_item)
                                             : fmt::format("{:.1f} s each", ms_per_item / 1e3);
  const std::string tail = detail.empty() ? "" : "  " + detail;
  if (total_ > 0) {
    const std::string eta =
        done > 0
            ? fmt::format("{:.0f} s",
                          ms_per_item * static_cast<double>(total_ - std::min(done, total_)) / 1e3)
            : "?";
    fmt::print(stderr, "\r{}: {}/{}  {}  ETA {}{}\033[K", label_, done, total_, each, eta, tail);
  } else {
    fmt::print(stderr, "\r{}: {}  {}{}\033[K", label_, done, each, tail);
  }
  std::fflush(stderr);
}

void ProgressLine::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  fmt::print(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace dpslam::cli
