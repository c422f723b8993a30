#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <utility>

#include "dpsim/world.hpp"
#include "dpsim/yaml_file.hpp"
#include "dpslam/error.hpp"
#include "format.hpp"

namespace dpsim::internal {
namespace {

int NodeLine(const YAML::Node& node) { return YamlLine(node); }

std::string CoordinateMessage() {
  return "coordinates must lie within the allowed range [-" + FormatNumber(kMaxWorldCoordinate_m) +
         ", " + FormatNumber(kMaxWorldCoordinate_m) +
         "] m (the simulator works in single precision)";
}

}  // namespace

MapReader::MapReader(std::string file, YAML::Node node, std::string prefix)
    : file_(std::move(file)), node_(std::move(node)), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) {
    throw dpslam::InputError(file_, NodeLine(node_), prefix_.empty() ? "(top level)" : prefix_,
                             "must be a map of keys");
  }
}

void MapReader::AllowOnly(std::initializer_list<std::string_view> allowed) const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw dpslam::InputError(file_, NodeLine(entry.first), Field(key),
                               "unknown key (allowed: " + list + ")");
    }
  }
}

bool MapReader::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

std::string MapReader::Field(const std::string& key) const {
  if (key.empty()) return prefix_;
  return prefix_.empty() ? key : prefix_ + "." + key;
}

int MapReader::line() const { return NodeLine(node_); }

int MapReader::FieldLine(const std::string& dotted) const {
  YAML::Node node = node_;
  int line = this->line();
  std::size_t begin = 0;
  while (begin < dotted.size()) {
    const std::size_t end = std::min(dotted.find('.', begin), dotted.size());
    const std::string part = dotted.substr(begin, end - begin);
    const std::string key = part.substr(0, part.find('['));
    bool found = false;
    if (node.IsMap()) {
      for (const auto& entry : node) {
        if (entry.first.IsScalar() && entry.first.Scalar() == key) {
          line = NodeLine(entry.first);
          node.reset(entry.second);
          found = true;
          break;
        }
      }
    }
    if (!found) break;
    // "[i]": into item i of a list.
    for (std::size_t open = part.find('['); open != std::string::npos;
         open = part.find('[', open + 1)) {
      const std::size_t index = std::strtoul(part.c_str() + open + 1, nullptr, 10);
      if (!node.IsSequence() || index >= node.size()) return line;
      const YAML::Node item = static_cast<const YAML::Node&>(node)[index];
      node.reset(item);
      if (NodeLine(node) > 0) line = NodeLine(node);
    }
    begin = end + 1;
  }
  return line;
}

int MapReader::Line(const std::string& key) const {
  for (const auto& entry : node_) {
    if (entry.first.as<std::string>() == key) return NodeLine(entry.first);
  }
  return line();
}

void MapReader::Fail(const std::string& key, const std::string& message) const {
  throw dpslam::InputError(file_, FieldLine(key), Field(key), message);
}

bool Range::Contains(double value) const {
  const bool above = lo_open ? value > lo : value >= lo;
  const bool below = hi_open ? value < hi : value <= hi;
  return above && below;
}

std::string Range::Text() const {
  std::string text =
      (lo_open ? "(" : "[") + FormatNumber(lo) + ", " + FormatNumber(hi) + (hi_open ? ")" : "]");
  if (*unit != '\0') text += std::string(" ") + unit;
  return text;
}

Range Range::Finite() {
  return {-std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
}

double MapReader::Double(const std::string& key, double fallback) const {
  return Number(key, fallback, Range::Finite());
}

int MapReader::Int(const std::string& key, int fallback) const {
  return static_cast<int>(
      Integer(key, fallback, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

double MapReader::Number(const std::string& key, double fallback, const Range& range) const {
  const YAML::Node value = node_[key];
  if (!value) return fallback;
  if (!value.IsScalar()) Fail(key, "must be a number");
  double result = 0.0;
  try {
    result = value.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be a number, not '" + value.Scalar() + "'");
  }
  if (!std::isfinite(result)) Fail(key, "must be a finite number, not '" + value.Scalar() + "'");
  if (!range.Contains(result)) {
    Fail(key, value.Scalar() + " is outside the allowed range " + range.Text());
  }
  return result;
}

long long MapReader::Integer(const std::string& key, long long fallback, long long lo,
                             long long hi) const {
  const YAML::Node value = node_[key];
  if (!value) return fallback;
  if (!value.IsScalar()) Fail(key, "must be a whole number");
  double number = 0.0;
  try {
    number = value.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be a whole number, not '" + value.Scalar() + "'");
  }
  if (!std::isfinite(number) || number != std::floor(number)) {
    Fail(key, "must be a whole number, not '" + value.Scalar() + "'");
  }
  if (number < static_cast<double>(lo) || number > static_cast<double>(hi)) {
    Fail(key, value.Scalar() + " is outside the allowed range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  }
  return static_cast<long long>(number);
}

bool MapReader::Bool(const std::string& key, bool fallback) const {
  const YAML::Node value = node_[key];
  if (!value) return fallback;
  if (!value.IsScalar()) Fail(key, "must be true or false");
  try {
    return value.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be true or false, not '" + value.Scalar() + "'");
  }
}

std::string MapReader::String(const std::string& key, const std::string& fallback) const {
  const YAML::Node value = node_[key];
  if (!value) return fallback;
  if (!value.IsScalar()) Fail(key, "must be a string");
  return value.Scalar();
}

std::vector<double> MapReader::Doubles(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) Fail(key, "is required");
  if (!value.IsSequence()) Fail(key, "must be a list of numbers");
  std::vector<double> result;
  for (const auto& item : value) {
    try {
      result.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      throw dpslam::InputError(file_, NodeLine(item), Field(key), "must be a list of numbers");
    }
    if (!std::isfinite(result.back())) Fail(key, "must hold finite numbers");
  }
  return result;
}

dpslam::Point2 MapReader::Point(const std::string& key) const {
  const std::vector<double> xy = Doubles(key);
  if (xy.size() != 2) Fail(key, "must be a point [x, y]");
  if (std::abs(xy[0]) > kMaxWorldCoordinate_m || std::abs(xy[1]) > kMaxWorldCoordinate_m) {
    Fail(key, CoordinateMessage());
  }
  return {xy[0], xy[1]};
}

std::vector<dpslam::Point2> MapReader::Points(const std::string& key, std::size_t min_count) const {
  const YAML::Node value = node_[key];
  if (!value) Fail(key, "is required");
  if (!value.IsSequence()) Fail(key, "must be a list of points [[x, y], ...]");
  std::vector<dpslam::Point2> result;
  for (const auto& item : value) {
    const int item_line = NodeLine(item);
    if (!item.IsSequence() || item.size() != 2) {
      throw dpslam::InputError(file_, item_line, Field(key), "each point must be [x, y]");
    }
    try {
      result.push_back({item[0].as<double>(), item[1].as<double>()});
    } catch (const YAML::Exception&) {
      throw dpslam::InputError(file_, item_line, Field(key), "each point must be [x, y] numbers");
    }
    if (!std::isfinite(result.back().x) || !std::isfinite(result.back().y)) {
      throw dpslam::InputError(file_, item_line, Field(key), "points must be finite");
    }
    if (std::abs(result.back().x) > kMaxWorldCoordinate_m ||
        std::abs(result.back().y) > kMaxWorldCoordinate_m) {
      throw dpslam::InputError(file_, item_line, Field(key), CoordinateMessage());
    }
  }
  if (result.size() < min_count) {
    Fail(key, "needs at least " + std::to_string(min_count) + " points");
  }
  return result;
}

YAML::Node MapReader::Raw(const std::string& key) const { return node_[key]; }

MapReader MapReader::Map(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) Fail(key, "is required");
  if (!value.IsMap()) Fail(key, "must be a map of keys");
  return MapReader(file_, value, Field(key));
}

std::vector<MapReader> MapReader::MapList(const std::string& key) const {
  std::vector<MapReader> result;
  const YAML::Node value = node_[key];
  if (!value || value.IsNull()) return result;
  if (!value.IsSequence()) Fail(key, "must be a list");
  std::size_t index = 0;
  for (const auto& item : value) {
    const std::string field = Field(key) + "[" + std::to_string(index++) + "]";
    if (!item.IsMap()) throw dpslam::InputError(file_, NodeLine(item), field, "must be a map");
    result.emplace_back(file_, item, field);
  }
  return result;
}

}  // namespace dpsim::internal
