#pragma once
// A parallel loop over proposals (TBB stays out of the headers). Results of the filters never
// depend on the number of threads: every index writes only its own slot.

#include <cstddef>
#include <functional>
#include <memory>

namespace dpslam {

class ParallelExecutor {
 public:
  // `threads` 0 means all cores; 1 runs every loop on the calling thread.
  explicit ParallelExecutor(std::size_t threads);
  ~ParallelExecutor();
  ParallelExecutor(const ParallelExecutor&) = delete;
  ParallelExecutor& operator=(const ParallelExecutor&) = delete;

  // Runs body(i) for every i in [0, n), in any order and possibly concurrently; a thread takes
  // at least `grain` consecutive i at a time (1: every i may go to its own thread).
  void For(std::size_t n, const std::function<void(std::size_t)>& body,
           std::size_t grain = 4) const;
  // How many threads For may use.
  std::size_t Concurrency() const;

 private:
  struct Arena;
  std::unique_ptr<Arena> arena_;
};

}  // namespace dpslam
