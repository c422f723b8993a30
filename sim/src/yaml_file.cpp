#include "dpsim/yaml_file.hpp"

#include <map>
#include <string>

#include "dpslam/error.hpp"
#include "dpslam/io/input_file.hpp"

namespace dpsim {
namespace {

// Walks the tree once, refusing repeated keys, deep nesting and node counts beyond the limits.
class Checker {
 public:
  explicit Checker(const std::string& source) : source_(source) {}

  void Check(const YAML::Node& node, int depth, const std::string& path) {
    if (++nodes_ > kMaxYamlNodes) {
      throw dpslam::InputError(source_, YamlLine(node), "",
                               "more than " + std::to_string(kMaxYamlNodes) +
                                   " YAML nodes (aliases count each time they are used)");
    }
    if (depth > kMaxYamlDepth) {
      throw dpslam::InputError(source_, YamlLine(node), "",
                               "nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    }
    if (node.IsSequence()) {
      std::size_t index = 0;
      for (const YAML::Node& item : node)
        Check(item, depth + 1, path + "[" + std::to_string(index++) + "]");
    } else if (node.IsMap()) {
      std::map<std::string, int> lines;
      for (const auto& entry : node) {
        if (entry.first.IsScalar()) {
          const std::string& key = entry.first.Scalar();
          const auto [at, fresh] = lines.emplace(key, YamlLine(entry.first));
          if (!fresh) {
            throw dpslam::InputError(
                source_, YamlLine(entry.first), path.empty() ? key : path + "." + key,
                "key given twice in one map (first on line " + std::to_string(at->second) + ")");
          }
          Check(entry.second, depth + 1, path.empty() ? key : path + "." + key);
        } else {
          // A list, a map or nothing as a key (`? [a]: 1`, `? : 1`): no reader can mean it.
          throw dpslam::InputError(source_, YamlLine(entry.first), path,
                                   "a key must be a plain name, not a list, a map or empty");
        }
      }
    }
  }

 private:
  const std::string& source_;
  std::size_t nodes_ = 0;
};

}  // namespace

int YamlLine(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw dpslam::InputError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                             "YAML syntax error: " + e.msg);
  }
  Checker(source).Check(root, 0, "");
  return root;
}

YAML::Node LoadYamlFile(const std::filesystem::path& path) {
  return ParseYaml(dpslam::ReadSmallFile(path, dpslam::kMaxYamlBytes), path.string());
}

}  // namespace dpsim
