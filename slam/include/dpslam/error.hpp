#pragma once
// The one error type for bad input: a file, line or field that cannot be meant.

#include <stdexcept>
#include <string>

namespace dpslam {

// Thrown when an input file (log, trajectory, world, scenario, config) or a parameter cannot be
// used. what() reads "FILE:LINE: FIELD: MESSAGE" (LINE omitted when 0, FIELD when empty), so
// that a tool can print it as it is and exit 1.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when the error is not about one line
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

}  // namespace dpslam
