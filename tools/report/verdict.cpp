#include "report/verdict.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace dpslam::report {
namespace {

std::string Seconds(double t) { return fmt::format("{:.1f} s", t); }

std::string LevelPrefix(const dpeval::CollapseEpisode& e,
                        const std::vector<dpeval::FilterLevel>& levels) {
  if (levels.size() < 2 || e.level >= levels.size()) return "";
  return levels[e.level].name + " level: ";
}

std::string BoundText(const BoundCheck& c) {
  return fmt::format("{} = {} ({} {:.4g})", c.metric,
                     c.value ? fmt::format("{:.4g}", *c.value) : std::string("missing"),
                     c.lower ? ">=" : "<=", c.bound);
}

}  // namespace

std::string DescribeEpisode(const dpeval::CollapseEpisode& e,
                            const std::vector<dpeval::FilterLevel>& levels) {
  std::vector<std::string> parts;
  if (e.collapsed_iterations > 0) {
    parts.push_back(fmt::format("best log weight {:.0f} against a median of {:.0f}",
                                e.worst_log_weight, e.reference_log_weight));
  }
  if (e.fewest_distinct < e.distinct_before) {
    parts.push_back(fmt::format("distinct particles {} -> {}", e.distinct_before,
                                e.fewest_distinct));
  }
  parts.push_back(fmt::format("{} of {} proposals surviving culling", e.fewest_survivors,
                              e.survivors_of));
  if (e.recovery_iterations > 0) {
    parts.push_back(fmt::format("recovery proposals in {} iteration{}", e.recovery_iterations,
                                e.recovery_iterations == 1 ? "" : "s"));
  }
  const std::size_t n = e.last - e.first + 1;
  std::string span = n == 1 ? fmt::format("for 1 iteration (at {})", Seconds(e.start_time_s))
                            : fmt::format("for {} iterations ({} to {})", n,
                                          Seconds(e.start_time_s), Seconds(e.end_time_s));
  std::string text = LevelPrefix(e, levels);
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i == 0 ? "" : ", ") + parts[i];
  return text + ", " + span;
}

std::string TrackHealthLine(const dpeval::TrackHealth& health,
                            const std::vector<dpeval::FilterLevel>& levels) {
  if (health.lost) {
    std::string line = fmt::format("lost track at {}", Seconds(health.lost_at_s.value_or(0.0)));
    if (health.cause) {
      const dpeval::CollapseEpisode& e = health.episodes[*health.cause];
      line += fmt::format(" (scan {})", e.first_scan);
    }
    if (health.error_jump) {
      const dpeval::ErrorJump& j = *health.error_jump;
      line += fmt::format(": position error {:.2f} m -> {:.2f} m by {}", j.error_before_m,
                          j.error_after_m, Seconds(j.time_s));
    } else {
      line += " (from the filter's statistics)";
    }
    if (health.cause) {
      line += "; the filter saw: " + DescribeEpisode(health.episodes[*health.cause], levels);
    } else {
      line += "; the filter's statistics showed no collapse";
    }
    return line;
  }
  std::string line = "track held";
  if (health.episodes.empty()) {
    line += ": no collapse of the scan match";
  } else {
    std::string times;
    const std::size_t shown = std::min<std::size_t>(health.episodes.size(), 5);
    for (std::size_t i = 0; i < shown; ++i) {
      times += (i == 0 ? "" : ", ") + Seconds(health.episodes[i].start_time_s);
    }
    if (shown < health.episodes.size()) times += ", ...";
    const auto worst = std::min_element(
        health.episodes.begin(), health.episodes.end(),
        [](const dpeval::CollapseEpisode& a, const dpeval::CollapseEpisode& b) {
          return a.worst_log_weight - a.reference_log_weight <
                 b.worst_log_weight - b.reference_log_weight;
        });
    line += fmt::format(": {} collapse{} of the scan match survived ({}; worst: {})",
                        health.episodes.size(), health.episodes.size() == 1 ? "" : "s", times,
                        DescribeEpisode(*worst, levels));
  }
  if (health.truth_used) line += "; the position error never jumped";
  return line;
}

Verdict MakeVerdict(const std::vector<BoundCheck>& checks, const dpeval::TrackHealth* health,
                    const std::vector<dpeval::FilterLevel>& levels) {
  Verdict v;
  std::vector<const BoundCheck*> missed;
  for (const BoundCheck& c : checks) {
    if (!c.pass) missed.push_back(&c);
  }
  std::string bounds_short;
  if (checks.empty()) {
    v.bounds = "bounds: none set";
    bounds_short = "no bounds set";
  } else if (missed.empty()) {
    v.bounds = fmt::format("bounds: all {} met", checks.size());
    bounds_short = fmt::format("all {} bounds met", checks.size());
  } else {
    v.bounds = fmt::format("bounds: {} of {} missed:", missed.size(), checks.size());
    for (std::size_t i = 0; i < missed.size(); ++i) {
      v.bounds += (i == 0 ? " " : ", ") + BoundText(*missed[i]);
    }
    bounds_short = fmt::format("{} of {} bounds missed", missed.size(), checks.size());
  }
  if (health == nullptr) {
    v.track = "track health not assessed (no filter statistics)";
  } else {
    v.track = TrackHealthLine(*health, levels);
  }
  if (health != nullptr && health->lost) {
    v.status = VerdictStatus::kLost;
    v.headline =
        fmt::format("LOST TRACK at {}; {}", Seconds(health->lost_at_s.value_or(0.0)), bounds_short);
  } else {
    const std::string track = health != nullptr ? "; track held" : "";
    v.status = missed.empty() ? VerdictStatus::kPass : VerdictStatus::kFail;
    v.headline = checks.empty() && health == nullptr
                     ? std::string("No bounds set")
                     : fmt::format("{}: {}{}", missed.empty() ? "PASS" : "FAIL", bounds_short, track);
  }
  return v;
}

std::string VerdictLine(const Verdict& verdict) {
  const std::string held = "; track held";
  const std::string& h = verdict.headline;
  if (verdict.status == VerdictStatus::kLost) {
    // "LOST TRACK at T s; bounds" + "lost track at T s...: details" -> one sentence.
    const std::string details = verdict.track.substr(std::string("lost track").size());
    return "LOST TRACK" + details + "; " + h.substr(h.find("; ") + 2);
  }
  if (h.size() >= held.size() && h.compare(h.size() - held.size(), held.size(), held) == 0) {
    return h.substr(0, h.size() - held.size()) + "; " + verdict.track;
  }
  return h + "; " + verdict.track;
}

}  // namespace dpslam::report
