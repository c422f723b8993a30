#pragma once
// What each metric of metrics.json means to a person (issue 15): its group in the report's
// table, a readable name, its unit and a one-line meaning (DESIGN.md section 6).

#include <string>
#include <vector>

#include "report/html_report.hpp"

namespace dpslam::report {

struct MetricInfo {
  std::string key;      // as in metrics.json
  std::string group;    // one of MetricGroups()
  std::string name;     // e.g. "Position error, RMS"
  std::string unit;     // e.g. "m", "deg", "%" (shown as is), "" for counts and ratios
  std::string meaning;  // one line, shown on hover
};

// The groups in display order: track, trajectory, relations, loop closure, drift, map, other.
const std::vector<std::string>& MetricGroups();

// The description of `key`; a key the catalogue does not know gets group "other", its key as
// name and no meaning.
MetricInfo DescribeMetric(const std::string& key);

// The metrics in table order: by group (MetricGroups order), within a group in the order given.
std::vector<MetricEntry> GroupMetrics(const std::vector<MetricEntry>& metrics);

}  // namespace dpslam::report
