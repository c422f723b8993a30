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

void ProgressLine::Update(std::size_t done) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done != total_) return;
  last_draw_ = now;
  const double elapsed_ms = std::chrono::duration<double, std::milli>(now - start_).count();
  const double ms_per_item = done > 0 ? elapsed_ms / static_cast<double>(done) : 0.0;
  if (total_ > 0) {
    const double eta_s = ms_per_item * static_cast<double>(total_ - std::min(done, total_)) / 1e3;
    fmt::print(stderr, "\r{}: {}/{}  {:.1f} ms each  ETA {:.0f} s   ", label_, done, total_,
               ms_per_item, eta_s);
  } else {
    fmt::print(stderr, "\r{}: {}  {:.1f} ms each   ", label_, done, ms_per_item);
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
