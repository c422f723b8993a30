#pragma once

namespace dpslam::cli {

// The exit codes of every verb (DESIGN.md section 2).
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;            // a file, line or field that cannot be used
inline constexpr int kExitBadUsage = 2;            // a command line that cannot be meant
inline constexpr int kExitExpectationsFailed = 3;  // `run`: a scenario's expect: bound failed
inline constexpr int kExitRunsIncomplete = 4;      // `sweep`: a run failed or has not run

}  // namespace dpslam::cli
