#pragma once
// Outputs are written to a temporary name beside the target and renamed into place, so an
// interrupted run never leaves a half-written file that looks complete.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace dpslam {

// An output file stream that becomes `path` only when Commit() succeeds. Destroying it without
// Commit() removes the temporary file.
class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::filesystem::path path, bool binary = false);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ofstream& stream() { return stream_; }
  // Flushes, closes and renames into place. Throws std::runtime_error naming the path on failure.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_path_;
  std::ofstream stream_;
  bool committed_ = false;
};

// Writes `content` to `path` atomically.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content,
                         bool binary = false);

}  // namespace dpslam
