#include "dpslam/memory_budget.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>

namespace dpslam {

std::uint64_t DefaultMemoryBudget() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    return std::min<std::uint64_t>(kDefaultMaxMemoryBytes, limit.rlim_cur / 4 * 3);
  }
  return kDefaultMaxMemoryBytes;
}

std::string FormatBytes(double bytes) {
  static const char* const kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 6) {
    bytes /= 1024.0;
    ++unit;
  }
  char text[48];
  if (unit == 0) {
    std::snprintf(text, sizeof(text), "%.0f B", bytes);
  } else if (bytes >= 1e6) {
    std::snprintf(text, sizeof(text), "%.3g %s", bytes, kUnits[unit]);
  } else {
    std::snprintf(text, sizeof(text), "%.*f %s", bytes < 10.0 ? 1 : 0, bytes, kUnits[unit]);
  }
  return text;
}

MemoryBudgetError::MemoryBudgetError(const std::string& what, double need_bytes,
                                     std::uint64_t budget_bytes)
    : std::length_error(what + " would need " + FormatBytes(need_bytes) +
                        ", above the memory budget of " +
                        FormatBytes(static_cast<double>(budget_bytes)) + " (--max-memory)") {}

void MemoryAccount::Charge(double bytes, const char* what) {
  const double total = static_cast<double>(charged_bytes_.load(std::memory_order_relaxed)) + bytes;
  if (bytes > 0.0 && total > static_cast<double>(max_bytes_)) {
    throw MemoryBudgetError(what, total, max_bytes_);
  }
  charged_bytes_.fetch_add(static_cast<std::int64_t>(bytes), std::memory_order_relaxed);
}

}  // namespace dpslam
