#pragma once
// The static world of a simulation (DESIGN.md section 4): walls, boxes, circles, doors and an
// optional occupancy image whose outlines become walls. All lengths in metres, in the world
// frame (x right, y up).
//
// World file (`worlds/*.yaml`); every key is optional except that a world must contain
// something, and unknown keys are an error:
//
//   name: loop_corridor
//   walls:                                    # each entry has exactly one of the two keys
//     - polygon: [[0, 0], [16, 0], [16, 14], [0, 14]]   # closed outline
//     - polyline: [[2, 2], [14, 2]]                     # open chain of segments
//   boxes:   [{center: [x, y], size: [w, h], angle_deg: 0}]
//   circles: [{center: [x, y], radius_m: 0.3}]
//   doors:   [{from: [x, y], to: [x, y], open: false}]  # closed: a wall; open: a gap
//   image:   {file: rooms.pgm, resolution_m: 0.05, origin: [x, y], occupied_thresh: 0.65,
//             negate: 0}                                # PGM or PNG, map_server convention
//
// Every wall is two-sided for the robot and visible to the laser from both sides (the Box2D
// layer uses two-sided edge shapes, never one-sided chains). Boxes and circles are solid.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dpslam/pose.hpp"

namespace dpsim {

using dpslam::Point2;
using dpslam::Pose2;

struct Segment {
  Point2 a;
  Point2 b;
};

struct WallChain {
  std::vector<Point2> points;  // at least 2 (polyline) or 3 (polygon)
  bool closed = false;         // polygon: the last point connects to the first
};

struct BoxObstacle {
  Point2 center;
  double width_m = 1.0;   // along the box's own x axis
  double height_m = 1.0;  // along its y axis
  double angle_rad = 0.0;
};

struct CircleObstacle {
  Point2 center;
  double radius_m = 0.25;
};

// A door in a wall gap: closed it is a wall segment from `from` to `to`, open it leaves the gap.
struct Door {
  Point2 from;
  Point2 to;
  bool open = false;
};

// An occupancy image (PGM or PNG) placed in the world: pixel (col, row) with row 0 at the top
// covers x in [origin.x + col * res, ...), y counted from the bottom row, as in map_server.
struct ImageLayer {
  std::filesystem::path file;  // resolved against the world file's folder
  double resolution_m = 0.05;
  Point2 origin;
  double occupied_thresh = 0.65;  // occupancy = (255 - v) / 255 (negate 0) above this is a wall
  bool negate = false;
};

struct World {
  std::string name;
  std::filesystem::path source;  // the file it was loaded from (empty when built in code)
  std::vector<WallChain> walls;
  std::vector<BoxObstacle> boxes;
  std::vector<CircleObstacle> circles;
  std::vector<Door> doors;
  std::optional<ImageLayer> image;
  // Outlines of the image's occupied regions, in world metres (filled by LoadWorld). Each
  // outline runs through the centres of the boundary pixels, so the wall surface sits up to half
  // a pixel inside the occupied region.
  std::vector<WallChain> image_outlines;
};

// Axis-aligned bounds in metres.
struct Bounds {
  double min_x = 0.0;
  double min_y = 0.0;
  double max_x = 0.0;
  double max_y = 0.0;
};

// Loads a world file. Throws dpslam::InputError naming the file, line and key for a missing or
// malformed file, an unknown key, a bad value, or an image that cannot be read.
World LoadWorld(const std::filesystem::path& path);

// Every wall surface as segments: walls, closed doors and image outlines (not boxes or circles).
std::vector<Segment> WallSegments(const World& world);

// The bounds of everything in the world; all zero for an empty world.
Bounds WorldBounds(const World& world);

// The corners of a box, counter-clockwise.
std::vector<Point2> BoxCorners(const BoxObstacle& box);

}  // namespace dpsim
