#include "line_reader.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "dpslam/error.hpp"
#include "dpslam/io/input_file.hpp"

namespace dpslam::detail {
namespace {

constexpr std::size_t kInitialBuffer = std::size_t{1} << 18;

gzFile Gz(void* handle) { return static_cast<gzFile>(handle); }

}  // namespace

LineSource::LineSource(const std::filesystem::path& path) : file_(path.string()) {
  CheckInputFile(path);
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(file_, 0, "", "cannot open for reading");
    unsigned char magic[2] = {0, 0};
    probe.read(reinterpret_cast<char*>(magic), 2);
    gzipped_ = probe.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  }
  errno = 0;
  gz_ = gzopen(file_.c_str(), "rb");
  if (gz_ == nullptr) {
    throw InputError(file_, 0, "",
                     std::string("cannot open for reading: ") +
                         (errno != 0 ? std::strerror(errno) : "out of memory"));
  }
  gzbuffer(Gz(gz_), 1u << 17);
  buffer_.resize(kInitialBuffer);
}

LineSource::~LineSource() {
  if (gz_ != nullptr) gzclose(Gz(gz_));
}

void LineSource::Fill() {
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size()) {
    if (buffer_.size() >= kMaxLineBytes) {
      throw InputError(
          file_, line_number_ + 1, "",
          "line longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB: not a text log");
    }
    buffer_.resize(buffer_.size() * 2);
  }
  // A read error is raised only once the lines read before it are used up, so that the message
  // names the line where the damage starts.
  if (!pending_error_.empty()) throw InputError(file_, line_number_ + 1, "", pending_error_);
  const unsigned room = static_cast<unsigned>(buffer_.size() - end_);
  const int got = gzread(Gz(gz_), buffer_.data() + end_, room);
  int error_number = Z_OK;
  const char* message = gzerror(Gz(gz_), &error_number);
  if (got < 0 || (error_number != Z_OK && error_number != Z_STREAM_END)) {
    pending_error_ = error_number == Z_BUF_ERROR
                         ? "gzip data ends early (truncated file)"
                         : std::string("read error: ") + (message ? message : "");
    if (got <= 0) throw InputError(file_, line_number_ + 1, "", pending_error_);
  }
  if (got == 0) eof_ = true;
  end_ += static_cast<std::size_t>(got);
}

void LineSource::CheckText(std::string_view line) const {
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if ((c < 0x20 && c != '\t' && c != '\r' && c != '\v' && c != '\f') || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "0x%02x", c);
      throw InputError(file_, line_number_, "",
                       std::string("binary data (byte ") + hex + " at column " +
                           std::to_string(i + 1) + "): not a text file");
    }
  }
}

bool LineSource::Next(std::string_view& line) {
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const std::size_t available = end_ - begin_;
    const void* newline = available > 0 ? std::memchr(start, '\n', available) : nullptr;
    if (newline != nullptr) {
      const auto length = static_cast<std::size_t>(static_cast<const char*>(newline) - start);
      line = std::string_view(start, length);
      begin_ += length + 1;
      ++line_number_;
      CheckText(line);
      return true;
    }
    if (eof_) {
      if (available == 0) return false;
      line = std::string_view(start, available);
      begin_ = end_;
      ++line_number_;
      CheckText(line);
      return true;
    }
    Fill();
  }
}

}  // namespace dpslam::detail
