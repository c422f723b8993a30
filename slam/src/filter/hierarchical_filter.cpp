#include "dpslam/filter/hierarchical_filter.hpp"

namespace dpslam {

EngineOptions HierarchyEngineOptions(const SlamOptions& options, std::size_t level) {
  EngineOptions engine = ScanLevelEngineOptions(options);
  if (level == 0) return engine;
  const HierarchyOptions& high = options.hierarchy;
  engine.particles = high.particles;
  engine.samples = high.Samples();
  engine.cull_threshold = high.cull_threshold;
  engine.level = static_cast<std::uint32_t>(level);
  engine.recovery_drop = 0.0;  // the drift model covers what the scan level missed
  return engine;
}

BeamModel HierarchyBeamModel(const SlamOptions& options, std::size_t level) {
  LaserModelOptions laser = options.laser;
  if (level > 0) laser.sigma_m = options.hierarchy.sigma_m;
  BeamModel model(laser);
  model.unseen_is_unknown = level > 0 && !options.hierarchy.unseen_prior;
  return model;
}

template class BasicHierarchicalFilter<AncestryMap>;

}  // namespace dpslam
