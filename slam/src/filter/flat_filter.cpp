#include "dpslam/filter/flat_filter.hpp"

#include <sstream>

namespace dpslam {

EngineOptions ScanLevelEngineOptions(const SlamOptions& options) {
  const FilterOptions& filter = options.filter;
  EngineOptions engine;
  engine.particles = filter.particles;
  engine.samples = filter.Samples();
  engine.cull_threshold = filter.cull_threshold;
  engine.seed = filter.seed;
  engine.level = 0;
  engine.recovery_drop = filter.recovery_drop;
  engine.recovery_window = filter.recovery_window;
  engine.recovery_factor = filter.recovery_factor;
  return engine;
}

std::string DescribeStep(const IterationStats& stats) {
  std::ostringstream line;
  line << "iteration " << stats.iteration << ": " << stats.proposals << " proposals, "
       << stats.after_cheap << " after cheap, " << stats.after_full << " after full, "
       << stats.kept_distinct << " kept, " << stats.ancestry_nodes << " nodes, "
       << stats.grid_entries << " entries, " << stats.ms << " ms";
  return line.str();
}

template class BasicFlatFilter<AncestryMap>;

}  // namespace dpslam
