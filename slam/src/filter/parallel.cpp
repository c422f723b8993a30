#include "dpslam/filter/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace dpslam {

struct ParallelExecutor::Arena {
  explicit Arena(std::size_t threads)
      : arena(threads == 0 ? tbb::task_arena::automatic : static_cast<int>(threads)) {}
  tbb::task_arena arena;
};

ParallelExecutor::ParallelExecutor(std::size_t threads)
    : arena_(threads == 1 ? nullptr : std::make_unique<Arena>(threads)) {}

ParallelExecutor::~ParallelExecutor() = default;

std::size_t ParallelExecutor::Concurrency() const {
  return arena_ == nullptr ? 1 : static_cast<std::size_t>(arena_->arena.max_concurrency());
}

void ParallelExecutor::For(std::size_t n, const std::function<void(std::size_t)>& body,
                           std::size_t grain) const {
  if (arena_ == nullptr) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, std::max<std::size_t>(grain, 1)),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                      });
  });
}

}  // namespace dpslam
