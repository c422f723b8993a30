#pragma once
// Reading YAML input (worlds, scenarios, SLAM configs, map_server YAML) strictly: yaml-cpp
// accepts a key given twice in one map and keeps the first; here that is an error, as are keys
// that are not plain scalars (a list, a map, nothing),
// syntax errors, files that are not regular, files over kMaxYamlBytes and node trees nested
// deeper than kMaxYamlDepth or holding more than kMaxYamlNodes nodes (aliases included).
// Errors are dpslam::InputError naming the file and the 1-based line.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <filesystem>
#include <string>

namespace dpsim {

inline constexpr int kMaxYamlDepth = 64;
// The largest shipped file (worlds/warehouse.yaml) has under 800 nodes. At 2 million an alias
// bomb took 0.8 s to refuse in the release build and over 10 s under the fuzzers' sanitizers
// (the libFuzzer timeout).
inline constexpr std::size_t kMaxYamlNodes = 100'000;

// Parses `text`, named `source` in errors.
YAML::Node ParseYaml(const std::string& text, const std::string& source);

// Reads and parses a YAML file (dpslam::ReadSmallFile with kMaxYamlBytes).
YAML::Node LoadYamlFile(const std::filesystem::path& path);

// The 1-based line of a node, 0 when unknown.
int YamlLine(const YAML::Node& node);

}  // namespace dpsim
