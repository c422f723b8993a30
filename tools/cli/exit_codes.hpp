#pragma once

namespace dpslam::cli {

// The exit codes of every verb (DESIGN.md section 2).
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;            // a file, line or field that cannot be used
inline constexpr int kExitBadUsage = 2;            // a command line that cannot be meant
inline constexpr int kExitExpectationsFailed = 3;  // `run`: a scenario's expect: bound failed
inline constexpr int kExitRunsIncomplete = 4;      // `sweep`: a run failed or has not run
// Stopped by signal N: 128 + N (SIGINT 2 -> 130, SIGTERM 15 -> 143).
inline constexpr int kExitSignalBase = 128;

// The list that ends every verb's --help.
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 ok, 1 bad input (the message names file, line and field) or an output that\n"
    "  cannot be written, 2 bad usage, 3 expectations failed (run: an expect: bound missed),\n"
    "  130 / 143 interrupted (SIGINT / SIGTERM: temporaries removed, the output folder left\n"
    "  marked incomplete by its dpslam-incomplete file).\n";

}  // namespace dpslam::cli
