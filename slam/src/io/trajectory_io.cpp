// TUM trajectories and Kümmerle et al. 2009 relations (DESIGN.md section 3).

#include "dpslam/io/trajectory_io.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "line_reader.hpp"
#include "number_parsing.hpp"

namespace dpslam {
namespace {

using detail::AppendNumber;

// A quaternion counts as unit when its norm is within this of 1, and as planar (a rotation
// about z) when |qx| and |qy| are below it: loose enough for files written with 6 digits.
constexpr double kQuaternionTolerance = 1e-3;
// Relations: roll and pitch must be below this, radians.
constexpr double kPlanarTolerance_rad = 1e-3;

// One column of a table: its name and the values it allows (the readers' limits, log_io.hpp).
struct Column {
  const char* name;
  double limit;  // |value| <= limit; time columns: 0 <= value <= limit
  const char* unit;
  bool time = false;
};
constexpr Column Time(const char* name) { return {name, kMaxLogTimestamp_s, "s", true}; }
constexpr Column Length(const char* name) { return {name, kMaxLogCoordinate_m, "m"}; }
constexpr Column Angle(const char* name) { return {name, kMaxLogAngle_rad, "rad"}; }
// Quaternion components: any finite value (the norm check below judges them).
constexpr Column Component(const char* name) {
  return {name, std::numeric_limits<double>::max(), ""};
}

// Reads every data line of a whitespace-separated numeric table with `columns.size()` columns.
template <typename OnRow>
void ReadTable(const std::filesystem::path& path, const std::vector<Column>& columns,
               OnRow on_row) {
  detail::LineSource lines(path);
  std::vector<std::string_view> tokens;
  std::vector<double> values(columns.size());
  std::string_view line;
  while (lines.Next(line)) {
    detail::Tokenize(line, tokens);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    auto fail = [&](const std::string& field, const std::string& message) {
      throw InputError(lines.file(), lines.line_number(), field, message);
    };
    if (tokens.size() != columns.size()) {
      fail(tokens.size() < columns.size() ? columns[tokens.size()].name : "",
           "expected " + std::to_string(columns.size()) + " fields, found " +
               std::to_string(tokens.size()));
    }
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const Column& c = columns[i];
      if (!detail::ParseDouble(tokens[i], values[i])) {
        fail(c.name, detail::Quote(tokens[i]) + " is not a number");
      }
      if (!std::isfinite(values[i])) {
        fail(c.name, detail::Quote(tokens[i]) + " is not a finite number");
      }
      const double lo = c.time ? 0.0 : -c.limit;
      if (values[i] < lo || values[i] > c.limit) {
        fail(c.name, detail::Quote(tokens[i]) + " is outside the allowed range [" +
                         detail::FormatDouble(lo) + ", " + detail::FormatDouble(c.limit) + "]" +
                         (*c.unit != '\0' ? std::string(" ") + c.unit : std::string()));
      }
    }
    on_row(values, lines);
  }
}

}  // namespace

Trajectory ReadTum(const std::filesystem::path& path) {
  Trajectory trajectory;
  ReadTable(
      path,
      {Time("t"), Length("x"), Length("y"), Length("z"), Component("qx"), Component("qy"),
       Component("qz"), Component("qw")},
      [&](const std::vector<double>& v, const detail::LineSource& lines) {
        auto fail = [&](const char* field, const std::string& message) {
          throw InputError(lines.file(), lines.line_number(), field, message);
        };
        const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
        if (std::abs(norm - 1.0) > kQuaternionTolerance) {
          fail("qw", "quaternion is not unit (norm " + detail::FormatDouble(norm) + ")");
        }
        if (std::abs(v[4]) > kQuaternionTolerance) {
          fail("qx", "quaternion is not a rotation about z (qx = " + detail::FormatDouble(v[4]) +
                         "): not a planar trajectory");
        }
        if (std::abs(v[5]) > kQuaternionTolerance) {
          fail("qy", "quaternion is not a rotation about z (qy = " + detail::FormatDouble(v[5]) +
                         "): not a planar trajectory");
        }
        if (!trajectory.empty() && v[0] < trajectory.back().timestamp_s) {
          fail("t", "timestamp goes backwards (from " +
                        detail::FormatDouble(trajectory.back().timestamp_s) + " to " +
                        detail::FormatDouble(v[0]) + ")");
        }
        StampedPose pose;
        pose.timestamp_s = v[0];
        pose.pose = {v[1], v[2], WrapAngle(2.0 * std::atan2(v[6], v[7]))};
        trajectory.push_back(pose);
      });
  return trajectory;
}

void WriteTum(std::ostream& out, const Trajectory& trajectory) {
  std::string line;
  for (const StampedPose& p : trajectory) {
    line.clear();
    detail::AppendDouble(line, p.timestamp_s);
    AppendNumber(line, p.pose.x);
    AppendNumber(line, p.pose.y);
    line += " 0 0 0";
    AppendNumber(line, std::sin(0.5 * p.pose.theta));
    AppendNumber(line, std::cos(0.5 * p.pose.theta));
    line += '\n';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

std::vector<Relation> ReadRelations(const std::filesystem::path& path) {
  std::vector<Relation> relations;
  ReadTable(path,
            {Time("t1"), Time("t2"), Length("x"), Length("y"), Length("z"), Angle("roll"),
             Angle("pitch"), Angle("yaw")},
            [&](const std::vector<double>& v, const detail::LineSource& lines) {
              auto fail = [&](const char* field, const std::string& message) {
                throw InputError(lines.file(), lines.line_number(), field, message);
              };
              if (std::abs(v[5]) > kPlanarTolerance_rad) fail("roll", "not a planar relation");
              if (std::abs(v[6]) > kPlanarTolerance_rad) fail("pitch", "not a planar relation");
              Relation relation;
              relation.t1_s = v[0];
              relation.t2_s = v[1];
              relation.motion = {v[2], v[3], v[7]};
              relations.push_back(relation);
            });
  return relations;
}

void WriteRelations(std::ostream& out, const std::vector<Relation>& relations) {
  std::string line;
  for (const Relation& r : relations) {
    line.clear();
    detail::AppendDouble(line, r.t1_s);
    AppendNumber(line, r.t2_s);
    AppendNumber(line, r.motion.x);
    AppendNumber(line, r.motion.y);
    line += " 0 0 0";
    AppendNumber(line, r.motion.theta);
    line += '\n';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

}  // namespace dpslam
