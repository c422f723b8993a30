#pragma once
// The scan level's step, shared by the flat filter and the hierarchical filter's lowest level
// (one piece of code for it, issue 9): the scan-to-scan match for the scan-matched proposals,
// the motion model over the odometry increment, the culling plan for the scan's beam count,
// the engine's step with the motion and recovery samplers, and the motion learner's update.

#include <cstddef>
#include <optional>

#include "dpslam/filter/culling.hpp"
#include "dpslam/filter/filter_engine.hpp"
#include "dpslam/filter/motion_learner.hpp"
#include "dpslam/filter/motion_model.hpp"
#include "dpslam/filter/scan_matcher.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/pose.hpp"

namespace dpslam {

class ScanLevelStep {
 public:
  // Call for every processed scan, the first included, before Step: matches `scan` against
  // the last processed scan when motion.scan_match_share > 0. `odometry_motion` is the
  // odometry's motion since the last processed scan (the identity for the first). The match
  // runs on `executor`'s threads (the same result whatever their number).
  void Match(const ObservedScan& scan, const SlamOptions& options, const Pose2& odometry_motion,
             const ParallelExecutor& executor) {
    scan_motion_.reset();
    if (options.motion.scan_match_share > 0.0) {
      scan_motion_ = tracker_.Track(scan.beams, scan.robot_T_laser, options.laser,
                                    odometry_motion, &executor);
    }
  }

  // One step of `engine` (started) for the scan of `observation` whose odometry moved from
  // `odometry_from` to `odometry_to`; the learner records the increment and learns when due.
  template <MapBackend Backend>
  void Step(FilterEngine<Backend>& engine, const SlamOptions& options, MotionLearner& learner,
            const Pose2& odometry_from, const Pose2& odometry_to,
            const StepObservation& observation, IterationStats& stats) {
    const double cpm = options.laser.cells_per_m;
    const OdometryIncrement increment = ComputeOdometryIncrement(odometry_from, odometry_to, cpm);
    const MotionDistribution motion = ComputeMotionDistribution(learner.model(), increment);
    const std::size_t beams = observation.scans[0].beams.size();
    if (plan_.passes.empty() || plan_beams_ != beams) {
      plan_ = CullingPlan::Interleaved(beams, options.filter.culling_passes,
                                       options.filter.cheap_score_first);
      plan_beams_ = beams;
    }
    const auto scan_matched = ScanMatchedComponent(options.motion, motion, scan_motion_, cpm);
    engine.Step(observation, plan_, MotionSampler{motion, cpm, scan_matched},
                MotionSampler{RecoveryDistribution(motion), cpm, std::nullopt}, stats);
    stats.scan_matched = scan_matched.has_value();
    learner.AddStep(increment);
    if (learner.Due()) learner.Learn(engine.BestPath());
  }

 private:
  ScanMatchTracker tracker_;
  std::optional<Pose2> scan_motion_;  // this scan's match, if any (Match)
  CullingPlan plan_;                  // for scans of plan_beams_ beams
  std::size_t plan_beams_ = 0;
};

}  // namespace dpslam
