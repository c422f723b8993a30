#pragma once
// Locale-independent number formatting for the simulator's text outputs.

#include <charconv>
#include <string>

namespace dpsim::internal {

// The shortest text that reads back as the same double (C locale).
inline std::string FormatNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace dpsim::internal
