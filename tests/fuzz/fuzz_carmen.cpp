// libFuzzer harness: the CARMEN reader (and format detection), with and without
// ignore_timestamps, and the log summary of `dpslam info`.
#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/log_summary.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = dpslam::fuzz::WriteInput(data, size, "input.clf");
  for (const bool ignore : {false, true}) {
    try {
      dpslam::LogReadOptions options;
      options.format = dpslam::LogFormat::kCarmen;
      options.ignore_timestamps = ignore;
      auto reader = dpslam::OpenLog(path, options);
      while (reader->Next()) {
      }
    } catch (const dpslam::InputError&) {
    }
  }
  try {
    dpslam::SummarizeLog(path);
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
