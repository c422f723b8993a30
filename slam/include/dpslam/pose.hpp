#pragma once
// SE(2) poses: the robot's (or a sensor's) position in metres and heading in radians.
//
// Frames are named in variables as `a_T_b`: the pose of frame b expressed in frame a, so that
// `world_T_laser = world_T_robot * robot_T_laser`.

#include <cmath>
#include <numbers>

namespace dpslam {

// Returns `angle_rad` wrapped to [-pi, pi).
inline double WrapAngle(double angle_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle_rad + std::numbers::pi, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  wrapped -= std::numbers::pi;
  // fmod can round up to exactly pi for inputs just below an odd multiple of pi.
  return wrapped >= std::numbers::pi ? -std::numbers::pi : wrapped;
}

struct Point2 {
  double x = 0.0;  // metres
  double y = 0.0;  // metres
};

// A rigid motion in the plane: translation (x, y) in metres, rotation theta in radians.
// theta is kept as given; Composition and Inverse wrap their result to [-pi, pi).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  // Composition: (a * b) is b expressed in a's parent frame.
  Pose2 operator*(const Pose2& b) const {
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    return {x + c * b.x - s * b.y, y + s * b.x + c * b.y, WrapAngle(theta + b.theta)};
  }

  // Maps a point given in this pose's frame to the parent frame.
  Point2 operator*(const Point2& p) const {
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y};
  }

  // The inverse motion: Inverse() * (*this) is the identity.
  Pose2 Inverse() const {
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, WrapAngle(-theta)};
  }

  bool operator==(const Pose2&) const = default;
};

// The motion from pose `a` to pose `b` in a's frame: inv(a) * b.
inline Pose2 Between(const Pose2& a, const Pose2& b) { return a.Inverse() * b; }

// Smallest signed difference a - b of two angles, in [-pi, pi).
inline double AngleDifference(double a_rad, double b_rad) { return WrapAngle(a_rad - b_rad); }

}  // namespace dpslam
