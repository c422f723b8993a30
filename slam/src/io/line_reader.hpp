#pragma once
// A streaming line source over a plain or gzipped text file (private to dpslam_slam).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dpslam::detail {

// Reads a text file one line at a time through zlib, which passes plain files through and
// inflates gzip files (recognised by their magic bytes 1f 8b). Only a buffer of the file is held.
// Rejects, with an InputError naming file and line: a missing or unreadable file, binary data
// (control bytes other than tab, CR, VT, FF), a line longer than kMaxLineBytes, a damaged gzip.
class LineSource {
 public:
  static constexpr std::size_t kMaxLineBytes = std::size_t{4} << 20;

  explicit LineSource(const std::filesystem::path& path);
  ~LineSource();
  LineSource(const LineSource&) = delete;
  LineSource& operator=(const LineSource&) = delete;

  // The next line without its '\n' (valid until the next call), or false at the end.
  bool Next(std::string_view& line);
  int line_number() const { return line_number_; }  // of the line Next() returned last
  const std::string& file() const { return file_; }
  bool gzipped() const { return gzipped_; }

 private:
  void Fill();
  void CheckText(std::string_view line) const;

  std::string file_;
  void* gz_ = nullptr;  // gzFile, kept opaque so that zlib.h stays out of this header
  bool gzipped_ = false;
  bool eof_ = false;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  int line_number_ = 0;
  std::string pending_error_;
};

}  // namespace dpslam::detail
