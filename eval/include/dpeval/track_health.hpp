#pragma once
// Track health (issue 15): tells from the filter's own statistics, and with ground truth from
// the position error, whether and when a run lost track, and what the filter saw then.
//
// The filter's signs, per iteration of one filter level, once `window` iterations have been
// seen (the released code's culling and the recovery step of FilterOptions::recovery_drop work
// on the same quantities):
// - the best log weight collapses against the median of the last `window` iterations outside
//   a collapse (the reference): it starts when the best falls below onset_ratio x the reference
//   and min_drop below it, and holds while it stays below hold_ratio x the reference and
//   min_drop / 2 below it (log weights are sums of per-beam log likelihoods, never positive);
// - the distinct particles kept fall to one (with P > 1);
// - culling leaves almost nothing: at most max(1, starved_share x proposals) survive the full
//   passes.
// Consecutive iterations with any sign (gaps of up to merge_gap quiet iterations bridged) form
// one episode; the reference stays frozen through it. Iterations without proposals (a level's
// initialisation) are skipped.
//
// Without ground truth a run lost track when an episode's weight stayed collapsed for at least
// lost_iterations iterations: a brief collapse that the filter recovers from (a bump that the
// recovery proposals or the outlier mixture catch) leaves the weights normal within a few
// iterations, while a lineage that follows a wrong pose keeps scoring its scans against a map
// that disagrees with them until it has rebuilt its surroundings. With ground truth the error
// decides: the run lost track when the position error rose by at least error_jump_m within
// error_window_s and stayed at least half that above its low point for error_hold_s (a bump the
// filter follows a few scans late is no loss); the loss is dated at the start of the episode
// nearest the start of the rise among those that began between error_window_s before it and the
// moment the rise crossed the threshold (what the filter saw then), else at the start of the rise.
// Episodes without an error jump are collapses survived.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dpeval/trajectory_metrics.hpp"

namespace dpeval {

// One iteration of one filter level as `dpslam map` records it in run.json (the fields of
// dpslam::IterationStats), with the timestamp of its scan.
struct FilterIteration {
  std::size_t iteration = 0;
  std::size_t first_scan = 0;  // the first scan it covers (a high-level step covers several)
  std::size_t scan = 0;        // the (last) scan it covers, index among all scans fed
  double time_s = 0.0;         // timestamp of `scan` (its index for logs without timestamps)
  std::size_t proposals = 0;   // scored this iteration, recovery proposals included
  std::size_t recovery_proposals = 0;
  std::size_t after_cheap = 0;  // survivors of the cheap culling passes
  std::size_t after_full = 0;   // survivors of the full passes
  std::size_t kept_distinct = 0;
  std::size_t ancestry_nodes = 0;
  std::size_t grid_entries = 0;
  std::size_t cache_rows = 0;
  double best_log_weight = 0.0;
  double ms = 0.0;  // wall time (not used by the detector: it must not depend on timing)
};

// The iterations of one level of the filter ("flat", or "low" and "high").
struct FilterLevel {
  std::string name = "flat";
  std::size_t particles = 0;  // P
  std::size_t samples = 0;    // S
  std::vector<FilterIteration> iterations;
};

struct TrackHealthOptions {
  std::size_t window = 20;           // iterations in the reference median (as recovery_window)
  double onset_ratio = 3.0;          // a collapse starts below onset_ratio x the reference ...
  double min_drop = 50.0;            // ... and at least this far below it (log units)
  double hold_ratio = 2.0;           // and holds below hold_ratio x the reference (min_drop / 2)
  double starved_share = 0.01;       // culling starved: <= max(1, share x proposals) survive
  std::size_t merge_gap = 2;         // quiet iterations bridged inside one episode
  std::size_t lost_iterations = 10;  // without truth: a collapse this long is a loss
  double error_jump_m = 0.25;        // with truth: a rise of the position error this large ...
  double error_window_s = 10.0;      // ... within this time is a loss ...
  double error_hold_s = 5.0;         // ... when it stays half the jump up this long (or to the end)
};

// Throws std::invalid_argument naming the field when `options` cannot be used.
void CheckTrackHealthOptions(const TrackHealthOptions& options);

// A stretch of iterations of one level with signs of a collapse (see the file comment).
struct CollapseEpisode {
  std::size_t level = 0;  // index into the levels given
  std::size_t first = 0;  // indices into that level's iterations, both flagged
  std::size_t last = 0;
  double start_time_s = 0.0;  // time_s of the first and last iteration
  double end_time_s = 0.0;
  std::size_t first_scan = 0;         // scan of the first iteration
  double reference_log_weight = 0.0;  // the median before the episode
  double worst_log_weight = 0.0;
  std::size_t distinct_before = 0;  // median distinct particles over the same window
  std::size_t fewest_distinct = 0;
  std::size_t fewest_survivors = 0;      // least after_full in the episode ...
  std::size_t survivors_of = 0;          // ... out of this many proposals
  std::size_t collapsed_iterations = 0;  // best log weight below the hold threshold
  std::size_t single_lineage_iterations = 0;
  std::size_t starved_iterations = 0;
  std::size_t recovery_iterations = 0;  // iterations that drew recovery proposals
  bool long_collapse = false;           // collapsed_iterations >= lost_iterations
};

// The first rise of the position error by error_jump_m within error_window_s that holds.
struct ErrorJump {
  double rise_start_s = 0.0;    // the last time before time_s the error was within a tenth
                                // of error_jump_m of the window's low
  double time_s = 0.0;          // where the rise reached error_jump_m above the low
  double error_before_m = 0.0;  // the window's low (the least error in error_window_s before
                                // time_s), which the rise is measured from
  double error_after_m = 0.0;   // error at time_s
};

struct TrackHealth {
  bool truth_used = false;  // errors were given: the error decided
  bool lost = false;
  std::optional<double> lost_at_s;
  std::optional<std::size_t> cause;  // index into `episodes` of what the filter saw then
  std::optional<ErrorJump> error_jump;
  std::vector<CollapseEpisode> episodes;  // in time order (levels interleaved by start time)
};

// The episodes of one level (level index `level` written into each).
std::vector<CollapseEpisode> FindCollapseEpisodes(const FilterLevel& level, std::size_t level_index,
                                                  const TrackHealthOptions& options = {});

// The first error jump of `errors` (in time order), if any.
std::optional<ErrorJump> FindErrorJump(std::span<const PoseErrorSample> errors,
                                       const TrackHealthOptions& options = {});

// The verdict of the file comment over every level; `errors` empty: no ground truth.
TrackHealth AssessTrackHealth(std::span<const FilterLevel> levels,
                              std::span<const PoseErrorSample> errors,
                              const TrackHealthOptions& options = {});

}  // namespace dpeval
