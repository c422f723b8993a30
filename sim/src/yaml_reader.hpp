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

// Loads a YAML file; throws InputError for a missing file or a syntax error.
YAML::Node LoadYamlFile(const std::string& file);
// Parses YAML text named `file` in errors; throws InputError for a syntax error.
YAML::Node LoadYamlText(const std::string& text, const std::string& file);

class MapReader {
 public:
  // `prefix` is the dotted path of this map ("" at the top level). Throws unless `node` is a map.
  MapReader(std::string file, YAML::Node node, std::string prefix);

  // Throws for the first key not in `allowed`.
  void AllowOnly(std::initializer_list<std::string_view> allowed) const;

  bool Has(const std::string& key) const;
  double Double(const std::string& key, double fallback) const;
  double PositiveDouble(const std::string& key, double fallback) const;
  double NonNegativeDouble(const std::string& key, double fallback) const;
  double Probability(const std::string& key, double fallback) const;  // in [0, 1]
  int Int(const std::string& key, int fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  dpslam::Point2 Point(const std::string& key) const;  // required [x, y]
  std::vector<double> Doubles(const std::string& key) const;
  std::vector<dpslam::Point2> Points(const std::string& key, std::size_t min_count) const;
  YAML::Node Raw(const std::string& key) const;
  MapReader Map(const std::string& key) const;
  // A required or optional (absent -> empty) list of maps.
  std::vector<MapReader> MapList(const std::string& key) const;

  std::string Field(const std::string& key) const;
  int Line(const std::string& key) const;  // line of the key, or of the map when absent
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
