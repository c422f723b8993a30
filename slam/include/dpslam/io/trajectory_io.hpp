#pragma once
// Trajectories in the TUM text format and relations in the format of Kümmerle et al. 2009.

#include <filesystem>
#include <ostream>
#include <vector>

#include "dpslam/pose.hpp"

namespace dpslam {

struct StampedPose {
  double timestamp_s = 0.0;
  Pose2 pose;
};
using Trajectory = std::vector<StampedPose>;

// A relation: the motion from the pose at t1 to the pose at t2, in the frame of the pose at t1.
struct Relation {
  double t1_s = 0.0;
  double t2_s = 0.0;
  Pose2 motion;
};

// TUM: `t x y z qx qy qz qw` per line, z = 0 and the yaw as a quaternion about z. `#` comments
// and blank lines are skipped. The reader rejects (InputError with file:line:field) a wrong
// number of fields, a non-number, a non-unit or non-planar quaternion, and timestamps that go
// backwards. Limits as for logs (log_io.hpp): t in [0, 1e10] s, |x|, |y|, |z| <= 1e7 m; for
// relations also t1, t2 in [0, 1e10] s and |roll|, |pitch|, |yaw| <= 1e6 rad.
Trajectory ReadTum(const std::filesystem::path& path);
void WriteTum(std::ostream& out, const Trajectory& trajectory);

// Relations: `t1 t2 x y z roll pitch yaw` per line.
std::vector<Relation> ReadRelations(const std::filesystem::path& path);
void WriteRelations(std::ostream& out, const std::vector<Relation>& relations);

}  // namespace dpslam
