#include "dpeval/metric_direction.hpp"

namespace dpeval {

bool IsLowerBound(const std::string& key) {
  const std::string suffix = "_min";
  if (key.size() >= suffix.size() &&
      key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return true;
  }
  return key == "map_f1" || key == "map_precision" || key == "map_recall";
}

}  // namespace dpeval
