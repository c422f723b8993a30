#include "testing/synthetic_scans.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "dpslam/random.hpp"

namespace dpslam::testing {
namespace {

struct Segment {
  double x0, y0, x1, y1;
};

std::vector<Segment> RoomSegments() {
  std::vector<Segment> segments;
  auto box = [&](double x0, double y0, double x1, double y1) {
    segments.push_back({x0, y0, x1, y0});
    segments.push_back({x1, y0, x1, y1});
    segments.push_back({x1, y1, x0, y1});
    segments.push_back({x0, y1, x0, y0});
  };
  box(0.0, 0.0, 10.0, 8.0);
  box(4.0, 3.2, 5.0, 4.2);
  box(7.0, 5.6, 7.6, 6.6);
  box(2.0, 5.5, 2.8, 6.0);
  box(6.0, 0.0, 6.3, 0.6);
  return segments;
}

}  // namespace

double CastSyntheticRay(const Pose2& origin, double angle_rad) {
  static const std::vector<Segment> kSegments = RoomSegments();
  const double dx = std::cos(angle_rad);
  const double dy = std::sin(angle_rad);
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : kSegments) {
    const double ex = s.x1 - s.x0;
    const double ey = s.y1 - s.y0;
    const double denom = dx * ey - dy * ex;
    if (std::fabs(denom) < 1e-12) continue;
    const double wx = s.x0 - origin.x;
    const double wy = s.y0 - origin.y;
    const double t = (wx * ey - wy * ex) / denom;
    const double u = (wx * dy - wy * dx) / denom;
    if (t > 1e-9 && u >= 0.0 && u <= 1.0 && t < best) best = t;
  }
  return best;
}

SyntheticLog MakeSyntheticLog(const SyntheticLogOptions& options) {
  // Commands per scan: forward metres and turn radians (true motion).
  struct Command {
    double forward_m;
    double turn_rad;
  };
  std::vector<Command> commands;
  const double quarter = std::numbers::pi / 2.0;
  auto straight = [&](double length_m) {
    const auto steps = static_cast<int>(std::round(length_m / options.step_m));
    for (int i = 0; i < steps; ++i) commands.push_back({options.step_m, 0.0});
  };
  auto turn = [&](double angle_rad, int steps) {
    for (int i = 0; i < steps; ++i) commands.push_back({0.02, angle_rad / steps});
  };
  for (int lap = 0; commands.size() < options.scans; ++lap) {
    straight(5.5);
    turn(quarter, 3);
    straight(3.5);
    turn(quarter, 2);  // 45 degrees per scan: large turns
    for (int i = 0; i < 4; ++i) commands.push_back({-0.08, 0.0});  // reverse a little
    straight(5.8);
    turn(quarter, 3);
    straight(3.5);
    turn(quarter, 3);
  }
  commands.resize(options.scans);

  Random rng(options.seed);
  SyntheticLog log;
  Pose2 truth{1.5, 1.5, 0.0};
  Pose2 odometry = truth;
  for (std::size_t k = 0; k < options.scans; ++k) {
    if (k > 0) {
      const Command& c = commands[k];
      const Pose2 motion{c.forward_m, 0.0, c.turn_rad};
      truth = truth * motion;
      const double forward = c.forward_m * options.odometry_distance_factor;
      const double odometry_turn = c.turn_rad * options.odometry_turn_factor;
      const Pose2 noisy{forward * (1.0 + options.odometry_noise * rng.Gaussian()),
                        0.01 * options.odometry_noise * rng.Gaussian(),
                        odometry_turn * (1.0 + options.odometry_noise * rng.Gaussian()) +
                            0.2 * options.odometry_noise * rng.Gaussian()};
      odometry = odometry * noisy;
    }
    LaserScan scan;
    scan.kind = LaserMessageKind::kNative;
    scan.has_timestamp = false;
    scan.stamp.ipc_timestamp_s = static_cast<double>(k);
    scan.max_range_m = options.max_range_m;
    scan.odom_T_robot = odometry;
    scan.has_odometry = true;
    scan.logged_laser_pose = odometry;
    if (options.state_mounting) {
      scan.robot_T_laser = Pose2{options.laser_x_m, 0.0, 0.0};
      scan.mounting = MountingSource::kParam;
    }
    const Pose2 laser = truth * Pose2{options.laser_x_m, 0.0, 0.0};
    for (int i = 0; i < 181; ++i) {
      const double angle = scan.BeamAngle(static_cast<std::size_t>(i));
      double r = CastSyntheticRay(laser, laser.theta + angle);
      r += options.range_noise_m * rng.Gaussian();
      if (!(r < 7.95)) r = options.max_range_m;
      scan.ranges_m.push_back(r);
    }
    log.scans.push_back(scan);
    log.truth.push_back(truth);
  }
  return log;
}

std::vector<LaserScan> WithOdometryJump(std::vector<LaserScan> scans, std::size_t at,
                                        const Pose2& jump) {
  const Pose2 odom_at = scans.at(at).odom_T_robot;
  const Pose2 correction = odom_at * jump * odom_at.Inverse();
  for (std::size_t i = at; i < scans.size(); ++i) {
    scans[i].odom_T_robot = correction * scans[i].odom_T_robot;
  }
  return scans;
}

}  // namespace dpslam::testing
