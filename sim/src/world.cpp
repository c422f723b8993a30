#include "dpsim/world.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dpsim/yaml_file.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/input_file.hpp"
#include "dpslam/io/occupancy_image_io.hpp"
#include "format.hpp"
#include "yaml_reader.hpp"

namespace dpsim {
namespace {

using internal::MapReader;
using internal::Range;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int kMaxImageSide = 1'000'000;

std::string Bytes(double bytes) { return dpslam::FormatBytes(bytes); }

// Sends stderr (file descriptor 2) to /dev/null while it lives.
class QuietStderr {
 public:
  QuietStderr() : saved_(::dup(2)) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_;
};

// Refuses an image of `cols` x `rows` pixels that does not fit the budget.
void CheckImageSize(double cols, double rows, std::uint64_t budget, const MapReader& reader) {
  if (cols < 1 || rows < 1 || cols > kMaxImageSide || rows > kMaxImageSide) {
    reader.Fail("file", "the image is " + internal::FormatNumber(cols) + " x " +
                            internal::FormatNumber(rows) + " pixels; sides must be in [1, " +
                            std::to_string(kMaxImageSide) + "]");
  }
  const double need = cols * rows * kImageBytesPerPixel;
  if (need > static_cast<double>(budget)) {
    reader.Fail("file", "the image's " + internal::FormatNumber(cols) + " x " +
                            internal::FormatNumber(rows) + " pixels need about " + Bytes(need) +
                            ", above the memory budget of " + Bytes(static_cast<double>(budget)) +
                            " (--max-memory)");
  }
}

// The grey pixels of a PGM (dpslam's reader) or a PNG (OpenCV, once its header says the image
// fits); other files are refused before OpenCV sees them, and OpenCV's own log stays silent.
cv::Mat ReadGreyImage(const std::filesystem::path& file, std::uint64_t budget,
                      const MapReader& reader) {
  try {
    dpslam::CheckInputFile(file);
  } catch (const dpslam::InputError& e) {
    reader.Fail("file", "cannot read image '" + file.string() + "': " + e.message());
  }
  unsigned char head[24] = {};
  std::ifstream(file, std::ios::binary).read(reinterpret_cast<char*>(head), sizeof(head));
  if (head[0] == 'P' && (head[1] == '5' || head[1] == '2')) {
    dpslam::OccupancyImage pgm;
    try {
      pgm = dpslam::ReadPgm(file, budget);
    } catch (const dpslam::InputError& e) {
      reader.Fail("file", std::string("cannot read image: ") + e.what());
    }
    CheckImageSize(pgm.width, pgm.height, budget, reader);
    return cv::Mat(pgm.height, pgm.width, CV_8U, pgm.pixels.data()).clone();
  }
  constexpr unsigned char kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(std::begin(kPng), std::end(kPng), head) ||
      !std::equal(head + 12, head + 16, "IHDR")) {
    reader.Fail("file", "cannot read image '" + file.string() + "': not a PGM (P5, P2) or PNG");
  }
  auto big_endian = [&](int at) {
    return static_cast<double>((std::uint32_t{head[at]} << 24) |
                               (std::uint32_t{head[at + 1]} << 16) |
                               (std::uint32_t{head[at + 2]} << 8) | head[at + 3]);
  };
  CheckImageSize(big_endian(16), big_endian(20), budget, reader);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  cv::Mat grey;
  {
    // libpng reports damaged data on stderr itself; the error below says it instead.
    const QuietStderr quiet;
    try {
      grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
      grey = cv::Mat();
    }
  }
  if (grey.empty()) {
    reader.Fail("file", "cannot read image '" + file.string() + "': the PNG data is damaged");
  }
  return grey;
}

// The occupied pixels of the layer's image (ImageLayer::occupied).
void ReadOccupancy(ImageLayer& layer, std::uint64_t budget, const MapReader& reader) {
  const cv::Mat grey = ReadGreyImage(layer.file, budget, reader);
  layer.width = grey.cols;
  layer.height = grey.rows;
  layer.occupied.assign(static_cast<std::size_t>(grey.cols) * grey.rows, 0);
  for (int row = 0; row < grey.rows; ++row) {
    for (int col = 0; col < grey.cols; ++col) {
      const double value = grey.at<std::uint8_t>(row, col);
      const double occupancy = layer.negate ? value / 255.0 : (255.0 - value) / 255.0;
      if (occupancy > layer.occupied_thresh) {
        layer.occupied[static_cast<std::size_t>(row) * grey.cols + col] = 1;
      }
    }
  }
}

// Outlines of the occupied pixels of an image layer as closed chains in world metres.
std::vector<WallChain> ImageOutlines(const ImageLayer& layer) {
  cv::Mat occupied(layer.height, layer.width, CV_8U);
  for (std::size_t i = 0; i < layer.occupied.size(); ++i)
    occupied.data[i] = layer.occupied[i] * 255;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(occupied, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  std::vector<WallChain> outlines;
  const double res = layer.resolution_m;
  for (const auto& contour : contours) {
    std::vector<cv::Point> simplified;
    cv::approxPolyDP(contour, simplified, 0.7, true);
    simplified.erase(std::unique(simplified.begin(), simplified.end()), simplified.end());
    WallChain chain;
    chain.closed = simplified.size() >= 3;
    for (const cv::Point& p : simplified) {
      // Pixel centre; row 0 is the top of the image.
      chain.points.push_back(
          {layer.origin.x + (p.x + 0.5) * res, layer.origin.y + (layer.height - p.y - 0.5) * res});
    }
    if (chain.points.size() == 1) {
      // A single occupied pixel: a short segment so that the laser still sees it.
      chain.points.push_back({chain.points[0].x + 0.5 * res, chain.points[0].y});
    }
    outlines.push_back(std::move(chain));
  }
  return outlines;
}

// Refuses consecutive points of a chain closer than kMinWorldFeature_m (Box2D cannot collide
// with a degenerate edge).
void CheckChain(const WallChain& chain, const MapReader& wall, const std::string& key) {
  const std::size_t n = chain.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (i + 1 == n && !chain.closed) break;
    const Point2 a = chain.points[i];
    const Point2 b = chain.points[(i + 1) % n];
    if (std::hypot(b.x - a.x, b.y - a.y) < kMinWorldFeature_m) {
      wall.Fail(key, "points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                         " are closer than " + internal::FormatNumber(kMinWorldFeature_m) +
                         " m (a wall segment needs a length)");
    }
  }
}

std::size_t SegmentCount(const World& world) {
  std::size_t n = world.doors.size() + 4 * world.boxes.size() + world.circles.size();
  for (const auto* chains : {&world.walls, &world.image_outlines}) {
    for (const WallChain& chain : *chains) n += chain.points.size();
  }
  return n;
}

void ReadWalls(const MapReader& top, World& world) {
  for (const MapReader& wall : top.MapList("walls")) {
    wall.AllowOnly({"polygon", "polyline"});
    const bool polygon = wall.Has("polygon");
    if (polygon == wall.Has("polyline")) {
      wall.Fail("", "needs exactly one of 'polygon' or 'polyline'");
    }
    const std::string key = polygon ? "polygon" : "polyline";
    WallChain chain;
    chain.closed = polygon;
    chain.points = wall.Points(key, polygon ? 3 : 2);
    CheckChain(chain, wall, key);
    world.walls.push_back(std::move(chain));
  }
}

void ReadObstacles(const MapReader& top, World& world) {
  const Range side = Range::Closed(kMinWorldFeature_m, 2 * kMaxWorldCoordinate_m, "m");
  for (const MapReader& box : top.MapList("boxes")) {
    box.AllowOnly({"center", "size", "angle_deg"});
    BoxObstacle b;
    b.center = box.Point("center");
    const std::vector<double> size = box.Doubles("size");
    if (size.size() != 2) box.Fail("size", "must be [width, height]");
    if (!side.Contains(size[0]) || !side.Contains(size[1])) {
      box.Fail("size", "width and height must be in the allowed range " + side.Text());
    }
    b.width_m = size[0];
    b.height_m = size[1];
    b.angle_rad = box.Number("angle_deg", 0.0, Range::Closed(-3600, 3600, "deg")) * kDegToRad;
    world.boxes.push_back(b);
  }
  for (const MapReader& circle : top.MapList("circles")) {
    circle.AllowOnly({"center", "radius_m"});
    CircleObstacle c;
    c.center = circle.Point("center");
    if (!circle.Has("radius_m")) circle.Fail("radius_m", "is required");
    c.radius_m = circle.Number("radius_m", 0.25,
                               Range::Closed(kMinWorldFeature_m, kMaxWorldCoordinate_m, "m"));
    world.circles.push_back(c);
  }
  for (const MapReader& door : top.MapList("doors")) {
    door.AllowOnly({"from", "to", "open"});
    Door d;
    d.from = door.Point("from");
    d.to = door.Point("to");
    if (std::hypot(d.to.x - d.from.x, d.to.y - d.from.y) < kMinWorldFeature_m) {
      door.Fail("to", "a door needs two distinct end points (at least " +
                          internal::FormatNumber(kMinWorldFeature_m) + " m apart)");
    }
    d.open = door.Bool("open", false);
    world.doors.push_back(d);
  }
}

ImageLayer ReadImageLayer(const MapReader& image, const std::filesystem::path& world_path,
                          std::uint64_t budget) {
  image.AllowOnly({"file", "resolution_m", "origin", "occupied_thresh", "negate"});
  ImageLayer layer;
  const std::string name = image.String("file", "");
  if (name.empty()) image.Fail("file", "is required");
  layer.file = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                         : world_path.parent_path() / name;
  if (!image.Has("resolution_m")) image.Fail("resolution_m", "is required");
  layer.resolution_m = image.Number("resolution_m", 0.05, Range::Closed(0.001, 10.0, "m"));
  layer.origin = image.Has("origin") ? image.Point("origin") : Point2{};
  layer.occupied_thresh = image.Number("occupied_thresh", 0.65, Range::Closed(0.0, 1.0, ""));
  layer.negate = image.Integer("negate", 0, 0, 1) != 0;
  ReadOccupancy(layer, budget, image);
  const double far_x = layer.origin.x + layer.width * layer.resolution_m;
  const double far_y = layer.origin.y + layer.height * layer.resolution_m;
  if (std::max(std::abs(far_x), std::abs(far_y)) > kMaxWorldCoordinate_m) {
    image.Fail("resolution_m", "the image reaches (" + internal::FormatNumber(far_x) + ", " +
                                   internal::FormatNumber(far_y) +
                                   ") m; the world must lie within +-" +
                                   internal::FormatNumber(kMaxWorldCoordinate_m) + " m");
  }
  return layer;
}

}  // namespace

bool ImageLayer::Occupied(Point2 p) const {
  const double col = std::floor((p.x - origin.x) / resolution_m);
  const double row = height - 1 - std::floor((p.y - origin.y) / resolution_m);
  if (col < 0 || row < 0 || col >= width || row >= height) return false;
  return occupied[static_cast<std::size_t>(row) * width + static_cast<std::size_t>(col)] != 0;
}

World LoadWorld(const std::filesystem::path& path, std::uint64_t max_memory_bytes) {
  const std::string file = path.string();
  const MapReader top(file, LoadYamlFile(path), "");
  top.AllowOnly({"name", "walls", "boxes", "circles", "doors", "image"});
  World world;
  world.source = path;
  world.name = top.String("name", path.stem().string());
  ReadWalls(top, world);
  ReadObstacles(top, world);
  if (top.Has("image")) {
    const MapReader image = top.Map("image");
    world.image = ReadImageLayer(image, path, max_memory_bytes);
    world.image_outlines = ImageOutlines(*world.image);
  }
  if (world.walls.empty() && world.boxes.empty() && world.circles.empty() && world.doors.empty() &&
      !world.image) {
    throw dpslam::InputError(file, 0, "",
                             "the world is empty (no walls, boxes, circles, doors or image)");
  }
  const std::size_t segments = SegmentCount(world);
  const double need = static_cast<double>(segments) * kSegmentBytes;
  if (segments > kMaxWorldSegments || need > static_cast<double>(max_memory_bytes)) {
    throw dpslam::InputError(
        file, 0, world.image ? "image" : "walls",
        "the world has " + std::to_string(segments) + " wall segments (image outlines included; " +
            Bytes(need) + " in the simulator), more than the " + std::to_string(kMaxWorldSegments) +
            " allowed or the memory budget of " + Bytes(static_cast<double>(max_memory_bytes)) +
            " (--max-memory)");
  }
  return world;
}

std::vector<Segment> WallSegments(const World& world) {
  std::vector<Segment> segments;
  auto add_chain = [&](const WallChain& chain) {
    const std::size_t n = chain.points.size();
    for (std::size_t i = 0; i + 1 < n; ++i)
      segments.push_back({chain.points[i], chain.points[i + 1]});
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
  for (const WallChain& chain : world.walls)
    for (Point2 p : chain.points) add(p, 0.0);
  for (const WallChain& chain : world.image_outlines)
    for (Point2 p : chain.points) add(p, 0.0);
  for (const Door& door : world.doors) {
    add(door.from, 0.0);
    add(door.to, 0.0);
  }
  for (const BoxObstacle& box : world.boxes)
    for (Point2 p : BoxCorners(box)) add(p, 0.0);
  for (const CircleObstacle& c : world.circles) add(c.center, c.radius_m);
  return b;
}

RasterGrid WorldRasterGrid(const World& world, double resolution_m) {
  const Bounds bounds = WorldBounds(world);
  constexpr double kMarginM = 1.0;
  RasterGrid grid;
  grid.origin_x_m = std::floor((bounds.min_x - kMarginM) / resolution_m) * resolution_m;
  grid.origin_y_m = std::floor((bounds.min_y - kMarginM) / resolution_m) * resolution_m;
  grid.cols = std::ceil((bounds.max_x + kMarginM - grid.origin_x_m) / resolution_m);
  grid.rows = std::ceil((bounds.max_y + kMarginM - grid.origin_y_m) / resolution_m);
  return grid;
}

}  // namespace dpsim
