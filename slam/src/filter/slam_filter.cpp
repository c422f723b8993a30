#include "dpslam/filter/slam_filter.hpp"

#include <stdexcept>

#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/hierarchical_filter.hpp"

namespace dpslam {
namespace {

class FlatSlamFilter final : public SlamFilter {
 public:
  explicit FlatSlamFilter(const SlamOptions& options) : filter_(options) {}
  std::optional<IterationStats> ProcessScan(const LaserScan& scan) override {
    return filter_.ProcessScan(scan);
  }
  void Finish() override {}
  std::vector<Pose2> EstimatedPoses() const override { return filter_.EstimatedPoses(); }
  OccupancyImage BestMap() const override { return filter_.BestMap(); }
  const std::vector<Pose2>& ParticlePoses() const override { return filter_.ParticlePoses(); }
  std::size_t LevelCount() const override { return 1; }
  const std::vector<IterationStats>& Statistics(std::size_t level) const override {
    if (level != 0) throw std::out_of_range("the flat filter has one level");
    return filter_.Statistics();
  }
  const MotionLearner* Motion() const override { return filter_.Motion(); }

 private:
  FlatFilter filter_;
};

class HierarchicalSlamFilter final : public SlamFilter {
 public:
  explicit HierarchicalSlamFilter(const SlamOptions& options) : filter_(options) {}
  std::optional<IterationStats> ProcessScan(const LaserScan& scan) override {
    return filter_.ProcessScan(scan);
  }
  void Finish() override { filter_.Finish(); }
  std::vector<Pose2> EstimatedPoses() const override { return filter_.EstimatedPoses(); }
  OccupancyImage BestMap() const override { return filter_.BestMap(); }
  const std::vector<Pose2>& ParticlePoses() const override {
    return filter_.ScanLevelParticlePoses();
  }
  std::size_t LevelCount() const override { return filter_.LevelCount(); }
  const std::vector<IterationStats>& Statistics(std::size_t level) const override {
    return filter_.Statistics(level);
  }
  const MotionLearner* Motion() const override { return filter_.Motion(); }

 private:
  HierarchicalFilter filter_;
};

}  // namespace

std::unique_ptr<SlamFilter> MakeSlamFilter(const SlamOptions& options) {
  if (options.filter.mode == FilterMode::kFlat) return std::make_unique<FlatSlamFilter>(options);
  return std::make_unique<HierarchicalSlamFilter>(options);
}

}  // namespace dpslam
