#pragma once
// The memory budget: how many bytes grids, images, worlds and what the filter holds for its
// particles may take before the program refuses them with a clear error instead of exhausting
// the machine (bad_alloc, the OOM killer). Sizes are estimated from extents, counts and the
// pools' chunks before they are allocated.

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace dpslam {

// The default budget of the library's option structs: 4 GiB.
inline constexpr std::uint64_t kDefaultMaxMemoryBytes = std::uint64_t{4} << 30;

// The default budget of the tools: kDefaultMaxMemoryBytes, or three quarters of the process's
// address-space limit (RLIMIT_AS, `ulimit -v`) when that is lower, so that a refusal comes
// before the limit does.
std::uint64_t DefaultMemoryBudget();

// "1.5 GiB", "320 MiB", "12 KiB", "512 B".
std::string FormatBytes(double bytes);

// Thrown by a structure that would grow past its budget; what() says what, how much, the budget.
class MemoryBudgetError : public std::length_error {
 public:
  MemoryBudgetError(const std::string& what, double need_bytes, std::uint64_t budget_bytes);
};

// One budget charged by several holders at once: the maps of a hierarchical filter's levels are
// alive together and share the filter's max_memory_bytes. Thread-safe.
class MemoryAccount {
 public:
  explicit MemoryAccount(std::uint64_t max_bytes) : max_bytes_(max_bytes) {}
  // Adds `bytes` (negative: frees). A positive charge that would pass the budget throws
  // MemoryBudgetError naming `what` and charges nothing.
  void Charge(double bytes, const char* what);
  std::uint64_t max_bytes() const { return max_bytes_; }
  // What the holders have charged and not yet credited back.
  std::int64_t charged_bytes() const { return charged_bytes_.load(std::memory_order_relaxed); }

 private:
  std::uint64_t max_bytes_;
  std::atomic<std::int64_t> charged_bytes_{0};
};

}  // namespace dpslam
