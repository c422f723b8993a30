#pragma once
// One proposal of a filter step (FilterEngine): the pose a sampler drew and the log of its
// importance factor, target density over proposal density at that pose. A sampler that draws
// from the motion model itself (the released code's proposals) has factor 1 (log 0); one that
// draws from a mixture with another component (the scan-matched proposals, motion_model.hpp)
// weighs each draw by the model's density over the mixture's, so that the map likelihood has
// to earn a proposal the model finds unlikely.

#include "dpslam/pose.hpp"

namespace dpslam {

struct Proposal {
  Pose2 pose;
  double log_importance = 0.0;
};

inline Proposal AsProposal(const Pose2& pose) { return {pose, 0.0}; }
inline Proposal AsProposal(const Proposal& proposal) { return proposal; }

}  // namespace dpslam
