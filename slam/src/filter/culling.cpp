#include "dpslam/filter/culling.hpp"

namespace dpslam {

CullingPlan CullingPlan::Interleaved(std::size_t num_beams, std::size_t subsets, bool cheap_first) {
  CullingPlan plan;
  plan.cheap_first = cheap_first;
  if (subsets == 0) subsets = 1;
  for (std::size_t first = 0; first < subsets && first < num_beams; ++first) {
    std::vector<BeamRef>& pass = plan.passes.emplace_back();
    for (std::size_t beam = first; beam < num_beams; beam += subsets) {
      pass.push_back({0, static_cast<std::uint32_t>(beam)});
    }
  }
  return plan;
}

CullingPlan CullingPlan::PerScan(const std::vector<std::size_t>& beams_per_scan) {
  CullingPlan plan;
  for (std::size_t scan = 0; scan < beams_per_scan.size(); ++scan) {
    std::vector<BeamRef>& pass = plan.passes.emplace_back();
    for (std::size_t beam = 0; beam < beams_per_scan[scan]; ++beam) {
      pass.push_back({static_cast<std::uint32_t>(scan), static_cast<std::uint32_t>(beam)});
    }
  }
  return plan;
}

}  // namespace dpslam
