#pragma once
// The verdict of a run in words (issue 15): the scenario's bounds and the track health of
// dpeval::AssessTrackHealth, for the report's first lines and the one line that `dpslam map`
// and `dpslam run` print.

#include <string>
#include <vector>

#include "dpeval/track_health.hpp"
#include "report/html_report.hpp"

namespace dpslam::report {

enum class VerdictStatus {
  kPass,     // every bound met (or none set) and the track held
  kFail,     // a bound missed, the track held
  kLost,     // the track was lost (whatever the bounds say)
};

struct Verdict {
  VerdictStatus status = VerdictStatus::kPass;
  std::string headline;  // e.g. "LOST TRACK at 60.2 s; 5 of 5 bounds missed"
  std::string bounds;    // e.g. "bounds: 3 of 5 missed: ate_rmse_m = 0.56 (<= 0.098), ..."
  std::string track;     // what the detector found, in words (TrackHealthLine)
};

// What the filter saw in one episode, e.g. "best log weight -386 against a median of -38,
// distinct particles 25 -> 1, 1 of 300 proposals surviving culling, for 25 iterations (60.2 to
// 65.0 s)"; the level is named when there are several.
std::string DescribeEpisode(const dpeval::CollapseEpisode& episode,
                            const std::vector<dpeval::FilterLevel>& levels);

// The track health in one line: lost (when, the error jump, what the filter saw) or held (and
// the collapses survived).
std::string TrackHealthLine(const dpeval::TrackHealth& health,
                            const std::vector<dpeval::FilterLevel>& levels);

// The verdict from the bound checks (CheckBounds; empty: no bounds set) and the track health
// (nullptr: not assessed, e.g. `dpslam eval` without the filter's statistics).
Verdict MakeVerdict(const std::vector<BoundCheck>& checks, const dpeval::TrackHealth* health,
                    const std::vector<dpeval::FilterLevel>& levels);

// The headline and the track health as one sentence, for the command line: "PASS: all 4 bounds
// met; track held: no collapse ..." or "LOST TRACK at 60.2 s (scan 301): ...; 5 of 5 bounds
// missed".
std::string VerdictLine(const Verdict& verdict);

}  // namespace dpslam::report
