#include "cli/map_yaml.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "dpsim/yaml_file.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/input_file.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/occupancy_image_io.hpp"

namespace dpslam::cli {
namespace {

using dpsim::YamlLine;

YAML::Node Required(const YAML::Node& root, const std::string& file, const char* key) {
  const YAML::Node node = root[key];
  if (!node) throw InputError(file, 0, key, "required key is missing");
  return node;
}

template <typename T>
T As(const YAML::Node& node, const std::string& file, const char* key, const char* what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file, YamlLine(node), key, std::string("expected ") + what);
  }
}

std::string FormatLimit(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

// A finite number in [lo, hi] (open at lo when `open_lo`).
double Number(const YAML::Node& node, const std::string& file, const char* key, double lo,
              double hi, bool open_lo = false) {
  const double value = As<double>(node, file, key, "a number");
  const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    throw InputError(file, YamlLine(node), key,
                     node.Scalar() + " is outside the allowed range " + (open_lo ? "(" : "[") +
                         FormatLimit(lo) + ", " + FormatLimit(hi) + "]");
  }
  return value;
}

}  // namespace

OccupancyImage LoadMapYaml(const std::filesystem::path& yaml_path, std::uint64_t max_memory_bytes) {
  const std::string file = yaml_path.string();
  const YAML::Node root = dpsim::LoadYamlFile(yaml_path);
  if (!root.IsMap())
    throw InputError(file, YamlLine(root), "", "expected a map_server YAML mapping");

  const YAML::Node image_node = Required(root, file, "image");
  const std::string image_name = As<std::string>(image_node, file, "image", "a file name");
  const double resolution_m =
      Number(Required(root, file, "resolution"), file, "resolution", 0.0, 100.0, /*open_lo=*/true);
  const YAML::Node origin_node = Required(root, file, "origin");
  if (!origin_node.IsSequence() || origin_node.size() != 3) {
    throw InputError(file, YamlLine(origin_node), "origin", "expected three numbers [x, y, yaw]");
  }
  const double origin_x =
      Number(origin_node[0], file, "origin", -kMaxLogCoordinate_m, kMaxLogCoordinate_m);
  const double origin_y =
      Number(origin_node[1], file, "origin", -kMaxLogCoordinate_m, kMaxLogCoordinate_m);
  const double origin_yaw =
      Number(origin_node[2], file, "origin", -2 * std::numbers::pi, 2 * std::numbers::pi);
  const YAML::Node occupied_node = Required(root, file, "occupied_thresh");
  const double occupied_thresh = Number(occupied_node, file, "occupied_thresh", 0.0, 1.0, true);
  const YAML::Node free_node = Required(root, file, "free_thresh");
  const double free_thresh = Number(free_node, file, "free_thresh", 0.0, 1.0);
  if (!(free_thresh < occupied_thresh)) {
    throw InputError(file, YamlLine(free_node), "free_thresh", "must be below occupied_thresh");
  }
  int negate = 0;
  if (const YAML::Node negate_node = root["negate"]) {
    negate = As<int>(negate_node, file, "negate", "0 or 1");
    if (negate != 0 && negate != 1) {
      throw InputError(file, YamlLine(negate_node), "negate", "expected 0 or 1");
    }
  }

  std::filesystem::path image_path(image_name);
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  try {
    CheckInputFile(image_path);
  } catch (const InputError& e) {
    throw InputError(file, YamlLine(image_node), "image",
                     "image file " + e.file() + ": " + e.message());
  }
  OccupancyImage map = ReadPgm(image_path, max_memory_bytes);
  const double need = static_cast<double>(map.pixels.size()) * kEvalBytesPerPixel;
  if (need > static_cast<double>(max_memory_bytes)) {
    throw InputError(file, YamlLine(image_node), "image",
                     std::to_string(map.width) + " x " + std::to_string(map.height) +
                         " pixels need about " + FormatBytes(need) +
                         " to score, above the memory budget of " +
                         FormatBytes(static_cast<double>(max_memory_bytes)));
  }
  if (negate == 1) {
    for (std::uint8_t& v : map.pixels) v = static_cast<std::uint8_t>(255 - v);
  }
  map.resolution_m = resolution_m;
  map.origin_x_m = origin_x;
  map.origin_y_m = origin_y;
  map.origin_yaw_rad = origin_yaw;
  map.occupied_thresh = occupied_thresh;
  map.free_thresh = free_thresh;
  return map;
}

}  // namespace dpslam::cli
