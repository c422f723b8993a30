// PGM + map_server YAML occupancy images (DESIGN.md section 3).

#include "dpslam/io/occupancy_image_io.hpp"

#include <cctype>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/io/input_file.hpp"
#include "dpslam/memory_budget.hpp"
#include "number_parsing.hpp"

namespace dpslam {
namespace {

// A cursor over a whole PGM file that tracks line numbers for messages.
class PgmCursor {
 public:
  PgmCursor(std::string file, std::string bytes)
      : file_(std::move(file)), bytes_(std::move(bytes)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(file_, line_, field, message);
  }

  // Skips white space and `#` comments (header only).
  void SkipSpace() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  std::string Token() {
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_])) &&
           bytes_[pos_] != '#') {
      ++pos_;
    }
    return bytes_.substr(start, pos_ - start);
  }

  std::size_t Count(const char* field, std::size_t max_value) {
    const std::string token = Token();
    if (token.empty()) Fail(field, "file ends before " + std::string(field));
    std::size_t value = 0;
    if (!detail::ParseCount(token, value, max_value)) {
      Fail(field, detail::Quote(token) + " is not an integer in 0.." + std::to_string(max_value));
    }
    return value;
  }

  // After maxval: exactly one white-space byte, then binary data.
  void SkipOneSpace() {
    if (pos_ >= bytes_.size() || !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
      Fail("maxval", "expected one white-space byte before the pixel data");
    }
    if (bytes_[pos_] == '\n') ++line_;
    ++pos_;
  }

  std::size_t remaining() const { return bytes_.size() - pos_; }
  const char* data() const { return bytes_.data() + pos_; }

 private:
  std::string file_;
  std::string bytes_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

std::uint8_t Scale(std::size_t value, std::size_t maxval) {
  if (maxval == 255) return static_cast<std::uint8_t>(value);
  return static_cast<std::uint8_t>((value * 255 + maxval / 2) / maxval);
}

}  // namespace

void WriteOccupancyImage(const OccupancyImage& image, const std::filesystem::path& pgm_path,
                         const std::filesystem::path& yaml_path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    throw std::invalid_argument("WriteOccupancyImage: pixels must hold width * height values");
  }
  if (!(image.resolution_m > 0.0)) {
    throw std::invalid_argument("WriteOccupancyImage: resolution_m must be positive");
  }
  {
    AtomicOutputFile pgm(pgm_path, /*binary=*/true);
    pgm.stream() << "P5\n" << image.width << ' ' << image.height << "\n255\n";
    pgm.stream().write(reinterpret_cast<const char*>(image.pixels.data()),
                       static_cast<std::streamsize>(image.pixels.size()));
    pgm.Commit();
  }
  const std::filesystem::path yaml_dir = std::filesystem::absolute(yaml_path).parent_path();
  std::filesystem::path image_name =
      std::filesystem::absolute(pgm_path).lexically_normal().lexically_relative(
          yaml_dir.lexically_normal());
  if (image_name.empty()) image_name = std::filesystem::absolute(pgm_path);
  std::string yaml = "image: " + image_name.generic_string() + "\n";
  yaml += "resolution: " + detail::FormatDouble(image.resolution_m) + "\n";
  yaml += "origin: [" + detail::FormatDouble(image.origin_x_m) + ", " +
          detail::FormatDouble(image.origin_y_m) + ", " +
          detail::FormatDouble(image.origin_yaw_rad) + "]\n";
  yaml += "negate: 0\n";
  yaml += "occupied_thresh: " + detail::FormatDouble(image.occupied_thresh) + "\n";
  yaml += "free_thresh: " + detail::FormatDouble(image.free_thresh) + "\n";
  WriteFileAtomically(yaml_path, yaml);
}

OccupancyImage ReadPgm(const std::filesystem::path& path, std::uint64_t max_bytes) {
  const std::string file = path.string();
  std::string bytes = ReadSmallFile(path, max_bytes);
  if (bytes.empty()) throw InputError(file, 0, "", "empty file: not a PGM");
  const std::size_t bytes_read = bytes.size();
  PgmCursor cursor(file, std::move(bytes));
  const std::string magic = cursor.Token();
  if (magic != "P5" && magic != "P2") {
    cursor.Fail("magic", "not a PGM: expected P5 or P2, found " + detail::Quote(magic));
  }
  constexpr std::size_t kMaxSide = 1'000'000;
  OccupancyImage image;
  image.width = static_cast<int>(cursor.Count("width", kMaxSide));
  image.height = static_cast<int>(cursor.Count("height", kMaxSide));
  if (image.width == 0 || image.height == 0) cursor.Fail("width", "image has no pixels");
  const std::size_t maxval = cursor.Count("maxval", 65535);
  if (maxval == 0 || maxval > 255) {
    cursor.Fail("maxval", "maxval " + std::to_string(maxval) + " is not in 1..255 (8-bit PGM)");
  }
  const std::size_t count = static_cast<std::size_t>(image.width) * image.height;
  if (count + bytes_read > max_bytes) {
    cursor.Fail("width", std::to_string(image.width) + " x " + std::to_string(image.height) +
                             " pixels (" + FormatBytes(static_cast<double>(count)) +
                             ") exceed the memory budget of " +
                             FormatBytes(static_cast<double>(max_bytes)) + " (--max-memory)");
  }
  image.pixels.resize(count);
  if (magic == "P5") {
    cursor.SkipOneSpace();
    if (cursor.remaining() < count) {
      cursor.Fail("pixels", "file ends early: " + std::to_string(cursor.remaining()) + " of " +
                                std::to_string(count) + " pixel bytes");
    }
    for (std::size_t i = 0; i < count; ++i) {
      const auto value = static_cast<unsigned char>(cursor.data()[i]);
      if (value > maxval) cursor.Fail("pixels", "pixel value above maxval");
      image.pixels[i] = Scale(value, maxval);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const std::string token = cursor.Token();
      if (token.empty()) {
        cursor.Fail("pixels", "file ends early: " + std::to_string(i) + " of " +
                                  std::to_string(count) + " pixels");
      }
      std::size_t value = 0;
      if (!detail::ParseCount(token, value, maxval)) {
        cursor.Fail("pixels",
                    detail::Quote(token) + " is not a pixel value in 0.." + std::to_string(maxval));
      }
      image.pixels[i] = Scale(value, maxval);
    }
  }
  return image;
}

}  // namespace dpslam
