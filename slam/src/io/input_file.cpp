#include "dpslam/io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "dpslam/error.hpp"
#include "dpslam/memory_budget.hpp"

namespace dpslam {
namespace {

const char* KindName(std::filesystem::file_type type) {
  switch (type) {
    case std::filesystem::file_type::character:
      return "a character device";
    case std::filesystem::file_type::block:
      return "a block device";
    case std::filesystem::file_type::fifo:
      return "a pipe (FIFO)";
    case std::filesystem::file_type::socket:
      return "a socket";
    default:
      return "not a plain file";
  }
}

// "FILE: why", naming the target of a symbolic link as well.
[[noreturn]] void Refuse(const std::filesystem::path& path, const std::string& why) {
  std::error_code error;
  std::string message = why;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, error))) {
    const std::filesystem::path target = std::filesystem::weakly_canonical(path, error);
    if (!error) message += " (the link resolves to " + target.string() + ")";
  }
  throw InputError(path.string(), 0, "", message);
}

}  // namespace

void CheckInputFile(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error && error != std::errc::no_such_file_or_directory) Refuse(path, error.message());
  switch (status.type()) {
    case std::filesystem::file_type::not_found:
      Refuse(path, "no such file");
    case std::filesystem::file_type::directory:
      Refuse(path, "is a directory, not a file");
    case std::filesystem::file_type::regular:
      break;
    default:
      Refuse(path, std::string("is not a regular file (") + KindName(status.type()) + ")");
  }
  std::ifstream probe(path, std::ios::binary);
  if (!probe) Refuse(path, std::string("cannot open for reading: ") + std::strerror(errno));
}

std::string ReadSmallFile(const std::filesystem::path& path, std::uint64_t max_bytes) {
  CheckInputFile(path);
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) Refuse(path, "cannot read its size: " + error.message());
  if (size > max_bytes) {
    Refuse(path, "is " + FormatBytes(static_cast<double>(size)) + ", more than the " +
                     FormatBytes(static_cast<double>(max_bytes)) + " such a file may have");
  }
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) Refuse(path, std::string("read error: ") + std::strerror(errno));
  if (text.size() > max_bytes) Refuse(path, "grew while it was read");
  return text;
}

}  // namespace dpslam
