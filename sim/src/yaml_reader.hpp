#pragma once
// Strict reading of YAML maps for world and scenario files: unknown keys, wrong types and bad
// values throw dpslam::InputError naming the file, the 1-based line and the dotted key.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "dpslam/pose.hpp"

namespace dpsim::internal {

// An allowed interval of a number, [lo, hi] or with open ends; `unit` names it in messages.
struct Range {
  double lo;
  double hi;
  const char* unit = "";
  bool lo_open = false;
  bool hi_open = false;

  static Range Closed(double lo, double hi, const char* unit) { return {lo, hi, unit}; }
  static Range AboveZero(double hi, const char* unit) { return {0.0, hi, unit, true}; }
  static Range Finite();  // any finite number
  bool Contains(double value) const;
  std::string Text() const;  // "(0, 0.05] s"
};

class MapReader {
 public:
  // `prefix` is the dotted path of this map ("" at the top level). Throws unless `node` is a map.
  MapReader(std::string file, YAML::Node node, std::string prefix);

  // Throws for the first key not in `allowed`.
  void AllowOnly(std::initializer_list<std::string_view> allowed) const;

  bool Has(const std::string& key) const;
  // A finite number within `range` ("V is outside the allowed range R" otherwise).
  double Number(const std::string& key, double fallback, const Range& range) const;
  double Double(const std::string& key, double fallback) const;  // any finite number
  int Int(const std::string& key, int fallback) const;           // any int
  // A whole number within [lo, hi] (also written as 1e3 or 2.0).
  long long Integer(const std::string& key, long long fallback, long long lo, long long hi) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  // Required [x, y] world coordinates, each within +-kMaxWorldCoordinate_m.
  dpslam::Point2 Point(const std::string& key) const;
  std::vector<double> Doubles(const std::string& key) const;  // finite numbers
  // At least `min_count` points [x, y], world coordinates as Point.
  std::vector<dpslam::Point2> Points(const std::string& key, std::size_t min_count) const;
  YAML::Node Raw(const std::string& key) const;
  MapReader Map(const std::string& key) const;
  // A required or optional (absent -> empty) list of maps.
  std::vector<MapReader> MapList(const std::string& key) const;

  std::string Field(const std::string& key) const;
  int Line(const std::string& key) const;  // line of the key, or of the map when absent
  // The line of a dotted field below this map ("robot.laser_offset_m"; list indexes are
  // skipped): of the deepest key found.
  int FieldLine(const std::string& dotted) const;
  int line() const;
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }
  const YAML::Node& node() const { return node_; }
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  std::string file_;
  YAML::Node node_;
  std::string prefix_;
};

}  // namespace dpsim::internal
