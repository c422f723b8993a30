#include "dpeval/track_health.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

namespace dpeval {
namespace {

template <class T>
T Median(std::deque<T> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The reference and thresholds of one episode (or of the iteration that may start one).
struct Thresholds {
  double reference = 0.0;
  double onset = 0.0;
  double hold = 0.0;
};

Thresholds ThresholdsFor(double reference, const TrackHealthOptions& o) {
  // Log weights are never positive; a reference of 0 leaves only the absolute drop.
  const double r = std::min(reference, 0.0);
  return {reference, std::min(o.onset_ratio * r, reference - o.min_drop),
          std::min(o.hold_ratio * r, reference - 0.5 * o.min_drop)};
}

bool SingleLineage(const FilterIteration& it, const FilterLevel& level) {
  return level.particles > 1 && it.kept_distinct <= 1;
}

bool Starved(const FilterIteration& it, const TrackHealthOptions& o) {
  const double most =
      std::max(1.0, std::floor(o.starved_share * static_cast<double>(it.proposals)));
  return static_cast<double>(it.after_full) <= most;
}

}  // namespace

void CheckTrackHealthOptions(const TrackHealthOptions& o) {
  auto fail = [](const char* field, const char* why) {
    throw std::invalid_argument(std::string("track health: ") + field + " " + why);
  };
  if (o.window == 0) fail("window", "must be at least 1");
  if (!(o.onset_ratio > 1.0)) fail("onset_ratio", "must be above 1");
  if (!(o.hold_ratio > 1.0) || o.hold_ratio > o.onset_ratio) {
    fail("hold_ratio", "must be above 1 and at most onset_ratio");
  }
  if (!(o.min_drop >= 0.0)) fail("min_drop", "must be non-negative");
  if (!(o.starved_share >= 0.0 && o.starved_share < 1.0))
    fail("starved_share", "must be in [0, 1)");
  if (o.lost_iterations == 0) fail("lost_iterations", "must be at least 1");
  if (!(o.error_jump_m > 0.0)) fail("error_jump_m", "must be positive");
  if (!(o.error_window_s > 0.0)) fail("error_window_s", "must be positive");
  if (!(o.error_hold_s >= 0.0)) fail("error_hold_s", "must be non-negative");
}

std::vector<CollapseEpisode> FindCollapseEpisodes(const FilterLevel& level, std::size_t level_index,
                                                  const TrackHealthOptions& o) {
  CheckTrackHealthOptions(o);
  std::vector<CollapseEpisode> episodes;
  std::deque<double> weights;  // the last `window` iterations outside episodes
  std::deque<std::size_t> distinct;
  std::vector<std::size_t> gap;  // quiet iterations since the episode's last flagged one
  std::optional<CollapseEpisode> open;
  Thresholds frozen;

  auto remember = [&](const FilterIteration& it) {
    weights.push_back(it.best_log_weight);
    distinct.push_back(it.kept_distinct);
    if (weights.size() > o.window) weights.pop_front(), distinct.pop_front();
  };
  auto close = [&] {
    open->long_collapse = open->collapsed_iterations >= o.lost_iterations;
    episodes.push_back(*open);
    open.reset();
    for (std::size_t i : gap) remember(level.iterations[i]);
    gap.clear();
  };
  auto flag = [&](std::size_t i, bool collapsed, bool single, bool starved) {
    const FilterIteration& it = level.iterations[i];
    CollapseEpisode& e = *open;
    e.last = i;
    e.end_time_s = it.time_s;
    e.worst_log_weight = std::min(e.worst_log_weight, it.best_log_weight);
    e.fewest_distinct = std::min(e.fewest_distinct, it.kept_distinct);
    if (it.after_full < e.fewest_survivors) {
      e.fewest_survivors = it.after_full;
      e.survivors_of = it.proposals;
    }
    e.collapsed_iterations += collapsed;
    e.single_lineage_iterations += single;
    e.starved_iterations += starved;
    e.recovery_iterations += it.recovery_proposals > 0;
    // The quiet iterations bridged belong to the episode, not to the reference.
    gap.clear();
  };

  for (std::size_t i = 0; i < level.iterations.size(); ++i) {
    const FilterIteration& it = level.iterations[i];
    if (it.proposals == 0) continue;
    const bool single = SingleLineage(it, level);
    const bool starved = Starved(it, o);
    if (!open) {
      if (weights.size() < o.window) {
        remember(it);
        continue;
      }
      const Thresholds t = ThresholdsFor(Median(weights), o);
      const bool onset = it.best_log_weight < t.onset;
      if (!onset && !single && !starved) {
        remember(it);
        continue;
      }
      frozen = t;
      CollapseEpisode e;
      e.level = level_index;
      e.first = i;
      e.start_time_s = it.time_s;
      e.first_scan = it.scan;
      e.reference_log_weight = t.reference;
      e.worst_log_weight = it.best_log_weight;
      e.distinct_before = Median(distinct);
      e.fewest_distinct = it.kept_distinct;
      e.fewest_survivors = it.after_full;
      e.survivors_of = it.proposals;
      open = e;
      flag(i, it.best_log_weight < t.hold, single, starved);
      continue;
    }
    const bool collapsed = it.best_log_weight < frozen.hold;
    if (collapsed || single || starved) {
      flag(i, collapsed, single, starved);
    } else {
      gap.push_back(i);
      if (gap.size() > o.merge_gap) close();
    }
  }
  if (open) close();
  return episodes;
}

// The band above the window's low, as a share of error_jump_m, within which the error has not
// started its rise yet (FindErrorJump).
constexpr double kRiseBandShare = 0.1;

std::optional<ErrorJump> FindErrorJump(std::span<const PoseErrorSample> errors,
                                       const TrackHealthOptions& o) {
  CheckTrackHealthOptions(o);
  // True when the error stays at least half the jump above `low_m` from sample `from` on for
  // error_hold_s (or to the end of the run).
  auto holds = [&](std::size_t from, double low_m) {
    const double until_s = errors[from].timestamp_s + o.error_hold_s;
    for (std::size_t k = from; k < errors.size() && errors[k].timestamp_s <= until_s; ++k) {
      if (errors[k].position_error_m < low_m + 0.5 * o.error_jump_m) return false;
    }
    return true;
  };
  std::deque<std::size_t> lows;  // indices of increasing errors within the window (sliding min)
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const PoseErrorSample& e = errors[i];
    while (!lows.empty() && errors[lows.front()].timestamp_s < e.timestamp_s - o.error_window_s) {
      lows.pop_front();
    }
    while (!lows.empty() && errors[lows.back()].position_error_m >= e.position_error_m) {
      lows.pop_back();
    }
    lows.push_back(i);
    const PoseErrorSample& low = errors[lows.front()];
    if (e.position_error_m - low.position_error_m >= o.error_jump_m &&
        holds(i, low.position_error_m)) {
      // The rise starts where the error last left the window's low: the last sample before
      // this one within a tenth of the jump of it. (The low itself may lie long before: the
      // first sample of a run has no error at all, and the error then hovers above it.)
      const double band_m = low.position_error_m + kRiseBandShare * o.error_jump_m;
      std::size_t start = i;
      while (start > lows.front() && errors[start].position_error_m > band_m) --start;
      return ErrorJump{errors[start].timestamp_s, e.timestamp_s, low.position_error_m,
                       e.position_error_m};
    }
  }
  return std::nullopt;
}

TrackHealth AssessTrackHealth(std::span<const FilterLevel> levels,
                              std::span<const PoseErrorSample> errors,
                              const TrackHealthOptions& o) {
  TrackHealth health;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    std::vector<CollapseEpisode> found = FindCollapseEpisodes(levels[l], l, o);
    health.episodes.insert(health.episodes.end(), found.begin(), found.end());
  }
  std::stable_sort(health.episodes.begin(), health.episodes.end(),
                   [](const CollapseEpisode& a, const CollapseEpisode& b) {
                     return a.start_time_s < b.start_time_s;
                   });
  health.truth_used = !errors.empty();
  if (health.truth_used) {
    health.error_jump = FindErrorJump(errors, o);
    if (!health.error_jump) return health;
    health.lost = true;
    health.lost_at_s = health.error_jump->rise_start_s;
    const ErrorJump& jump = *health.error_jump;
    for (std::size_t i = 0; i < health.episodes.size(); ++i) {
      const double start = health.episodes[i].start_time_s;
      if (start > jump.time_s || start < jump.rise_start_s - o.error_window_s) continue;
      if (!health.cause ||
          std::abs(start - jump.rise_start_s) < std::abs(*health.lost_at_s - jump.rise_start_s)) {
        health.cause = i;
        health.lost_at_s = start;
      }
    }
    return health;
  }
  for (std::size_t i = 0; i < health.episodes.size(); ++i) {
    if (health.episodes[i].long_collapse) {
      health.lost = true;
      health.cause = i;
      health.lost_at_s = health.episodes[i].start_time_s;
      break;
    }
  }
  return health;
}

}  // namespace dpeval
