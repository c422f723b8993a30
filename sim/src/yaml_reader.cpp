#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "dpslam/error.hpp"

namespace dpsim::internal {
namespace {

int NodeLine(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& file) {
  if (!std::filesystem::is_regular_file(file)) {
    throw dpslam::InputError(file, 0, "", "cannot open file");
  }
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw dpslam::InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                             "YAML syntax error: " + e.msg);
  }
}

YAML::Node LoadYamlText(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw dpslam::InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                             "YAML syntax error: " + e.msg);
  }
}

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
  return prefix_.empty() ? key : prefix_ + "." + key;
}

int MapReader::line() const { return NodeLine(node_); }

int MapReader::Line(const std::string& key) const {
  for (const auto& entry : node_) {
    if (entry.first.as<std::string>() == key) return NodeLine(entry.first);
  }
  return line();
}

void MapReader::Fail(const std::string& key, const std::string& message) const {
  throw dpslam::InputError(file_, Line(key), Field(key), message);
}

double MapReader::Double(const std::string& key, double fallback) const {
  const YAML::Node value = node_[key];
  if (!value) return fallback;
  if (!value.IsScalar()) Fail(key, "must be a number");
  double result = 0.0;
  try {
    result = value.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be a number, not '" + value.Scalar() + "'");
  }
  if (!std::isfinite(result)) Fail(key, "must be a finite number");
  return result;
}

double MapReader::PositiveDouble(const std::string& key, double fallback) const {
  const double value = Double(key, fallback);
  if (!(value > 0.0)) Fail(key, "must be greater than 0");
  return value;
}

double MapReader::NonNegativeDouble(const std::string& key, double fallback) const {
  const double value = Double(key, fallback);
  if (value < 0.0) Fail(key, "must not be negative");
  return value;
}

double MapReader::Probability(const std::string& key, double fallback) const {
  const double value = Double(key, fallback);
  if (value < 0.0 || value > 1.0) Fail(key, "must be between 0 and 1");
  return value;
}

int MapReader::Int(const std::string& key, int fallback) const {
  const YAML::Node value = node_[key];
  if (!value) return fallback;
  if (!value.IsScalar()) Fail(key, "must be an integer");
  try {
    return value.as<int>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be an integer, not '" + value.Scalar() + "'");
  }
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
  return {xy[0], xy[1]};
}

std::vector<dpslam::Point2> MapReader::Points(const std::string& key,
                                              std::size_t min_count) const {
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
