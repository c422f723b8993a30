#include "dpsim/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dpslam/error.hpp"
#include "yaml_reader.hpp"

namespace dpsim {
namespace {

using internal::MapReader;

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Outlines of the occupied pixels of an image layer as closed chains in world metres.
std::vector<WallChain> ImageOutlines(const ImageLayer& layer, const MapReader& reader) {
  const cv::Mat grey = std::filesystem::is_regular_file(layer.file)
                           ? cv::imread(layer.file.string(), cv::IMREAD_GRAYSCALE)
                           : cv::Mat();
  if (grey.empty()) reader.Fail("file", "cannot read image '" + layer.file.string() + "'");
  cv::Mat occupied(grey.size(), CV_8U, cv::Scalar(0));
  for (int row = 0; row < grey.rows; ++row) {
    for (int col = 0; col < grey.cols; ++col) {
      const double value = grey.at<std::uint8_t>(row, col);
      const double occupancy = layer.negate ? value / 255.0 : (255.0 - value) / 255.0;
      if (occupancy > layer.occupied_thresh) occupied.at<std::uint8_t>(row, col) = 255;
    }
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(occupied, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  std::vector<WallChain> outlines;
  const double res = layer.resolution_m;
  for (const auto& contour : contours) {
    std::vector<cv::Point> simplified;
    cv::approxPolyDP(contour, simplified, 0.7, true);
    WallChain chain;
    chain.closed = simplified.size() >= 3;
    for (const cv::Point& p : simplified) {
      // Pixel centre; row 0 is the top of the image.
      chain.points.push_back({layer.origin.x + (p.x + 0.5) * res,
                              layer.origin.y + (grey.rows - p.y - 0.5) * res});
    }
    if (chain.points.size() == 1) {
      // A single occupied pixel: a short segment so that the laser still sees it.
      chain.points.push_back({chain.points[0].x + 0.5 * res, chain.points[0].y});
    }
    outlines.push_back(std::move(chain));
  }
  return outlines;
}

}  // namespace

World LoadWorld(const std::filesystem::path& path) {
  const std::string file = path.string();
  const MapReader top(file, internal::LoadYamlFile(file), "");
  top.AllowOnly({"name", "walls", "boxes", "circles", "doors", "image"});
  World world;
  world.source = path;
  world.name = top.String("name", path.stem().string());

  for (const MapReader& wall : top.MapList("walls")) {
    wall.AllowOnly({"polygon", "polyline"});
    const bool polygon = wall.Has("polygon");
    if (polygon == wall.Has("polyline")) {
      throw dpslam::InputError(file, wall.line(), wall.prefix(),
                               "needs exactly one of 'polygon' or 'polyline'");
    }
    WallChain chain;
    chain.closed = polygon;
    chain.points = wall.Points(polygon ? "polygon" : "polyline", polygon ? 3 : 2);
    world.walls.push_back(std::move(chain));
  }
  for (const MapReader& box : top.MapList("boxes")) {
    box.AllowOnly({"center", "size", "angle_deg"});
    BoxObstacle b;
    b.center = box.Point("center");
    const Point2 size = box.Point("size");
    if (!(size.x > 0.0 && size.y > 0.0)) box.Fail("size", "width and height must be positive");
    b.width_m = size.x;
    b.height_m = size.y;
    b.angle_rad = box.Double("angle_deg", 0.0) * kDegToRad;
    world.boxes.push_back(b);
  }
  for (const MapReader& circle : top.MapList("circles")) {
    circle.AllowOnly({"center", "radius_m"});
    CircleObstacle c;
    c.center = circle.Point("center");
    if (!circle.Has("radius_m")) circle.Fail("radius_m", "is required");
    c.radius_m = circle.PositiveDouble("radius_m", 0.25);
    world.circles.push_back(c);
  }
  for (const MapReader& door : top.MapList("doors")) {
    door.AllowOnly({"from", "to", "open"});
    Door d;
    d.from = door.Point("from");
    d.to = door.Point("to");
    if (std::hypot(d.to.x - d.from.x, d.to.y - d.from.y) < 1e-6) {
      door.Fail("to", "a door needs two distinct end points");
    }
    d.open = door.Bool("open", false);
    world.doors.push_back(d);
  }
  if (top.Has("image")) {
    const MapReader image = top.Map("image");
    image.AllowOnly({"file", "resolution_m", "origin", "occupied_thresh", "negate"});
    ImageLayer layer;
    const std::string name = image.String("file", "");
    if (name.empty()) image.Fail("file", "is required");
    layer.file = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                            : path.parent_path() / name;
    if (!image.Has("resolution_m")) image.Fail("resolution_m", "is required");
    layer.resolution_m = image.PositiveDouble("resolution_m", 0.05);
    layer.origin = image.Has("origin") ? image.Point("origin") : Point2{};
    layer.occupied_thresh = image.Probability("occupied_thresh", 0.65);
    layer.negate = image.Int("negate", 0) != 0;
    world.image_outlines = ImageOutlines(layer, image);
    world.image = layer;
  }
  if (world.walls.empty() && world.boxes.empty() && world.circles.empty() &&
      world.doors.empty() && !world.image) {
    throw dpslam::InputError(file, 0, "", "the world is empty (no walls, boxes, circles, doors or image)");
  }
  return world;
}

std::vector<Segment> WallSegments(const World& world) {
  std::vector<Segment> segments;
  auto add_chain = [&](const WallChain& chain) {
    const std::size_t n = chain.points.size();
    for (std::size_t i = 0; i + 1 < n; ++i) segments.push_back({chain.points[i], chain.points[i + 1]});
    if (chain.closed && n >= 3) segments.push_back({chain.points[n - 1], chain.points[0]});
  };
  for (const WallChain& chain : world.walls) add_chain(chain);
  for (const Door& door : world.doors) {
    if (!door.open) segments.push_back({door.from, door.to});
  }
  for (const WallChain& chain : world.image_outlines) add_chain(chain);
  return segments;
}

std::vector<Point2> BoxCorners(const BoxObstacle& box) {
  const dpslam::Pose2 pose{box.center.x, box.center.y, box.angle_rad};
  const double hx = box.width_m / 2.0;
  const double hy = box.height_m / 2.0;
  return {pose * Point2{-hx, -hy}, pose * Point2{hx, -hy}, pose * Point2{hx, hy},
          pose * Point2{-hx, hy}};
}

Bounds WorldBounds(const World& world) {
  bool any = false;
  Bounds b;
  auto add = [&](Point2 p, double pad) {
    if (!any) {
      b = {p.x - pad, p.y - pad, p.x + pad, p.y + pad};
      any = true;
      return;
    }
    b.min_x = std::min(b.min_x, p.x - pad);
    b.min_y = std::min(b.min_y, p.y - pad);
    b.max_x = std::max(b.max_x, p.x + pad);
    b.max_y = std::max(b.max_y, p.y + pad);
  };
  for (const WallChain& chain : world.walls) for (Point2 p : chain.points) add(p, 0.0);
  for (const WallChain& chain : world.image_outlines) for (Point2 p : chain.points) add(p, 0.0);
  for (const Door& door : world.doors) { add(door.from, 0.0); add(door.to, 0.0); }
  for (const BoxObstacle& box : world.boxes) for (Point2 p : BoxCorners(box)) add(p, 0.0);
  for (const CircleObstacle& c : world.circles) add(c.center, c.radius_m);
  return b;
}

}  // namespace dpsim
