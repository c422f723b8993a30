#include "cli/map_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/occupancy_image_io.hpp"

namespace dpslam::cli {
namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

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
    throw InputError(file, LineOf(node), key, std::string("expected ") + what);
  }
}

}  // namespace

OccupancyImage LoadMapYaml(const std::filesystem::path& yaml_path) {
  const std::string file = yaml_path.string();
  if (!std::filesystem::is_regular_file(yaml_path)) {
    throw InputError(file, 0, "", "no such file");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, e.mark.line + 1, "", "not valid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file, 0, "", std::string("cannot read: ") + e.what());
  }
  if (!root.IsMap()) throw InputError(file, LineOf(root), "", "expected a map_server YAML mapping");

  const YAML::Node image_node = Required(root, file, "image");
  const std::string image_name = As<std::string>(image_node, file, "image", "a file name");
  const YAML::Node resolution_node = Required(root, file, "resolution");
  const double resolution_m = As<double>(resolution_node, file, "resolution", "a number");
  if (!(resolution_m > 0.0)) {
    throw InputError(file, LineOf(resolution_node), "resolution", "must be > 0");
  }
  const YAML::Node origin_node = Required(root, file, "origin");
  const std::vector<double> origin =
      As<std::vector<double>>(origin_node, file, "origin", "a list [x, y, yaw] of numbers");
  if (origin.size() != 3) {
    throw InputError(file, LineOf(origin_node), "origin", "expected three numbers [x, y, yaw]");
  }
  const YAML::Node occupied_node = Required(root, file, "occupied_thresh");
  const double occupied_thresh = As<double>(occupied_node, file, "occupied_thresh", "a number");
  const YAML::Node free_node = Required(root, file, "free_thresh");
  const double free_thresh = As<double>(free_node, file, "free_thresh", "a number");
  if (!(occupied_thresh > 0.0 && occupied_thresh <= 1.0)) {
    throw InputError(file, LineOf(occupied_node), "occupied_thresh", "must be in (0, 1]");
  }
  if (!(free_thresh >= 0.0 && free_thresh < occupied_thresh)) {
    throw InputError(file, LineOf(free_node), "free_thresh", "must be in [0, occupied_thresh)");
  }
  int negate = 0;
  if (const YAML::Node negate_node = root["negate"]) {
    negate = As<int>(negate_node, file, "negate", "0 or 1");
    if (negate != 0 && negate != 1) {
      throw InputError(file, LineOf(negate_node), "negate", "expected 0 or 1");
    }
  }

  std::filesystem::path image_path(image_name);
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  if (!std::filesystem::is_regular_file(image_path)) {
    throw InputError(file, LineOf(image_node), "image",
                     "no such image file: " + image_path.string());
  }
  OccupancyImage map = ReadPgm(image_path);
  if (negate == 1) {
    for (std::uint8_t& v : map.pixels) v = static_cast<std::uint8_t>(255 - v);
  }
  map.resolution_m = resolution_m;
  map.origin_x_m = origin[0];
  map.origin_y_m = origin[1];
  map.origin_yaw_rad = origin[2];
  map.occupied_thresh = occupied_thresh;
  map.free_thresh = free_thresh;
  return map;
}

}  // namespace dpslam::cli
