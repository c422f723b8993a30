#pragma once
// Locale-independent number parsing and shortest round-trip formatting for the text formats
// (DESIGN.md section 3). Private to dpslam_slam.

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace dpslam::detail {

// Parses the whole of `token` as a double (decimal or exponent notation, "nan", "inf",
// "infinity", with an optional sign); false if any character is left over or it is out of range.
inline bool ParseDouble(std::string_view token, double& value) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = first + token.size();
  if (*first == '+') {
    ++first;
    if (first == last || *first == '-' || *first == '+') return false;
  }
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  return ec == std::errc() && ptr == last;
}

// Parses the whole of `token` as a non-negative decimal integer no larger than `max_value`.
inline bool ParseCount(std::string_view token, std::size_t& value,
                       std::size_t max_value = 100'000'000) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = first + token.size();
  if (*first == '+') ++first;
  std::uint64_t parsed = 0;
  const auto [ptr, ec] = std::from_chars(first, last, parsed);
  if (ec != std::errc() || ptr != last || parsed > max_value) return false;
  value = static_cast<std::size_t>(parsed);
  return true;
}

// Parses the whole of `token` as a (possibly negative) decimal int.
inline bool ParseInt(std::string_view token, int& value) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = first + token.size();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

// Appends the shortest decimal text that parses back to exactly `value` ("nan", "-inf", ...).
inline void AppendDouble(std::string& out, double value) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

inline void AppendNumber(std::string& out, double value) {
  out += ' ';
  AppendDouble(out, value);
}

inline std::string FormatDouble(double value) {
  std::string text;
  AppendDouble(text, value);
  return text;
}

inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Splits `line` at runs of white space into `tokens` (views into `line`).
inline void Tokenize(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && IsSpace(line[i])) ++i;
    if (i == n) break;
    const std::size_t start = i;
    while (i < n && !IsSpace(line[i])) ++i;
    tokens.push_back(line.substr(start, i - start));
  }
}

// `token` quoted for an error message, cut to a readable length.
inline std::string Quote(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string text = "'";
  text += token.substr(0, kMax);
  if (token.size() > kMax) text += "...";
  return text + "'";
}

}  // namespace dpslam::detail
