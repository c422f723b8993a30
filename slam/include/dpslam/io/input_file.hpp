#pragma once
// Opening input files with errors that say why: every reader checks its file here first.

#include <cstdint>
#include <filesystem>
#include <string>

namespace dpslam {

// YAML files (worlds, scenarios, configs, map_server YAML) are small; larger ones are refused.
inline constexpr std::uint64_t kMaxYamlBytes = std::uint64_t{16} << 20;

// Checks that `path` can be read as an input file and throws InputError(path, 0, "", why)
// otherwise: "no such file", "is a directory", "is not a regular file (a character device)"
// (every reader opens its file more than once, which a pipe or a device cannot serve), or the
// system's reason (errno: "Permission denied", ...). A symbolic link is followed and the
// message names the final path too.
void CheckInputFile(const std::filesystem::path& path);

// The whole content of a regular file of at most `max_bytes` (after CheckInputFile); a larger
// file is an InputError that names the size and the limit.
std::string ReadSmallFile(const std::filesystem::path& path, std::uint64_t max_bytes);

}  // namespace dpslam
