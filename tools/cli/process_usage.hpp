#pragma once
// What this process has used so far (getrusage): the numbers `dpslam map` writes to run.json
// and the benchmarks print.

namespace dpslam::cli {

// User plus system CPU seconds of the process, all its threads.
double ProcessCpuSeconds();

// The process's peak resident set (ru_maxrss), in kilobytes.
long PeakMemoryKb();

}  // namespace dpslam::cli
