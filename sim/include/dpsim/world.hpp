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
//
// Limits (a value outside is an error naming file, line, key and the allowed range; see also
// worlds/README.md): coordinates within +-kMaxWorldCoordinate_m (2000 m: Box2D works in single
// precision); wall segments, door lengths, box sides and circle radii at least
// kMinWorldFeature_m (5 mm); box angles within +-3600 deg; image resolution in [0.001, 10] m
// per pixel, the image a PGM or PNG whose pixels fit the memory budget (kImageBytesPerPixel
// each); at most kMaxWorldSegments wall segments in all, image outlines included.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dpslam/memory_budget.hpp"
#include "dpslam/pose.hpp"

namespace dpsim {

inline constexpr double kMaxWorldCoordinate_m = 2000.0;
inline constexpr double kMinWorldFeature_m = 0.005;
inline constexpr std::size_t kMaxWorldSegments = 1'000'000;
// Memory estimates for the budget checks: bytes per pixel of an image layer while its outlines
// are found, per pixel of the ground-truth raster (the raster, its copy, and the map metrics'
// distance transforms over it), and per wall segment (Box2D's shape, fixture and proxy).
inline constexpr double kImageBytesPerPixel = 8.0;
inline constexpr double kRasterBytesPerPixel = 16.0;
inline constexpr double kSegmentBytes = 512.0;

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
  // The walls: width x height pixels, row-major with row 0 at the top, 1 where occupied.
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> occupied;

  // True when world point `p` lies in an occupied pixel.
  bool Occupied(Point2 p) const;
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
// malformed file, an unknown key, a value outside its limits, or an image that cannot be read
// or whose pixels or outlines would take more than `max_memory_bytes`.
World LoadWorld(const std::filesystem::path& path,
                std::uint64_t max_memory_bytes = dpslam::kDefaultMaxMemoryBytes);

// Every wall surface as segments: walls, closed doors and image outlines (not boxes or circles).
std::vector<Segment> WallSegments(const World& world);

// The bounds of everything in the world; all zero for an empty world.
Bounds WorldBounds(const World& world);

// The ground-truth raster of `world` at `resolution_m` (RasteriseWorld): the world's bounds plus
// a 1 m margin, origin on the resolution grid. Sides are computed in doubles, so that a caller
// can refuse a raster before anything is allocated.
struct RasterGrid {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double cols = 0.0;
  double rows = 0.0;
};
RasterGrid WorldRasterGrid(const World& world, double resolution_m);

// The corners of a box, counter-clockwise.
std::vector<Point2> BoxCorners(const BoxObstacle& box);

}  // namespace dpsim
