// PGM + map_server YAML output and the PGM reader (DESIGN.md section 3).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "dpslam/error.hpp"
#include "dpslam/io/occupancy_image_io.hpp"

namespace dpslam {
namespace {

namespace fs = std::filesystem;

class OccupancyImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (std::string("dpslam_pgm_io_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "maps");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST_F(OccupancyImageIo, WritesPgmAndYamlThatReadBack) {
  OccupancyImage image;
  image.width = 37;
  image.height = 11;
  std::mt19937_64 engine(3);
  for (int i = 0; i < image.width * image.height; ++i) {
    image.pixels.push_back(static_cast<std::uint8_t>(engine() % 256));
  }
  image.resolution_m = 0.1;
  image.origin_x_m = -1.5;
  image.origin_y_m = 2.25;
  const fs::path pgm = dir_ / "maps" / "map.pgm";
  const fs::path yaml = dir_ / "maps" / "map.yaml";
  WriteOccupancyImage(image, pgm, yaml);
  const OccupancyImage read = ReadPgm(pgm);
  EXPECT_EQ(read.width, 37);
  EXPECT_EQ(read.height, 11);
  EXPECT_EQ(read.pixels, image.pixels);
  EXPECT_EQ(ReadText(yaml),
            "image: map.pgm\nresolution: 0.1\norigin: [-1.5, 2.25, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  for (const auto& entry : fs::directory_iterator(dir_ / "maps")) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

TEST_F(OccupancyImageIo, ImageNameIsRelativeToTheYaml) {
  OccupancyImage image;
  image.width = 1;
  image.height = 1;
  image.pixels = {OccupancyImage::kUnknown};
  WriteOccupancyImage(image, dir_ / "maps" / "world.pgm", dir_ / "world.yaml");
  EXPECT_NE(ReadText(dir_ / "world.yaml").find("image: maps/world.pgm\n"), std::string::npos);
  OccupancyImage bad = image;
  bad.pixels.clear();
  EXPECT_THROW(WriteOccupancyImage(bad, dir_ / "b.pgm", dir_ / "b.yaml"), std::invalid_argument);
}

TEST_F(OccupancyImageIo, ReadsAsciiPgmWithCommentsAndScalesMaxval) {
  const fs::path path = dir_ / "ascii.pgm";
  std::ofstream(path) << "P2\n# made by hand\n3 2 # width height\n15\n0 15 5\n# mid\n1 2 3\n";
  const OccupancyImage image = ReadPgm(path);
  ASSERT_EQ(image.width, 3);
  ASSERT_EQ(image.height, 2);
  EXPECT_EQ(image.pixels, (std::vector<std::uint8_t>{0, 255, 85, 17, 34, 51}));
  EXPECT_EQ(image.at(1, 0), 255);
}

TEST_F(OccupancyImageIo, RejectsWhatIsNotAPgm) {
  const fs::path path = dir_ / "p6.pgm";
  std::ofstream(path) << "P6\n1 1\n255\nabc";
  try {
    ReadPgm(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "magic");
    EXPECT_EQ(e.line(), 1);
  }
}

}  // namespace
}  // namespace dpslam
