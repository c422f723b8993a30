#include "dpslam/io/atomic_file.hpp"

#include <unistd.h>

#include <stdexcept>
#include <system_error>
#include <utility>

namespace dpslam {

AtomicOutputFile::AtomicOutputFile(std::filesystem::path path, bool binary)
    : path_(std::move(path)) {
  // The temporary sits in the same folder so that the rename is atomic; the pid keeps two
  // concurrent writers of one folder apart.
  temp_path_ = path_;
  temp_path_ += ".tmp." + std::to_string(::getpid());
  std::ios::openmode mode = std::ios::out | std::ios::trunc;
  if (binary) mode |= std::ios::binary;
  stream_.open(temp_path_, mode);
  if (!stream_) {
    throw std::runtime_error("cannot open " + temp_path_.string() + " for writing");
  }
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    stream_.close();
    std::error_code ignored;
    std::filesystem::remove(temp_path_, ignored);
  }
}

void AtomicOutputFile::Commit() {
  stream_.flush();
  const bool write_ok = static_cast<bool>(stream_);
  stream_.close();
  if (!write_ok || stream_.fail()) {
    throw std::runtime_error("failed writing " + temp_path_.string());
  }
  std::error_code error;
  std::filesystem::rename(temp_path_, path_, error);
  if (error) {
    throw std::runtime_error("cannot rename " + temp_path_.string() + " to " + path_.string() +
                             ": " + error.message());
  }
  committed_ = true;
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content,
                         bool binary) {
  AtomicOutputFile file(path, binary);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.Commit();
}

}  // namespace dpslam
