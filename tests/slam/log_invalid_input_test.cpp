// One fixture per failure mode in tests/data/invalid/, each checked for the message it must
// produce: file, line and field (DESIGN.md section 3; STYLE.md "one folder of invalid inputs").

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/occupancy_image_io.hpp"
#include "dpslam/io/trajectory_io.hpp"

namespace dpslam {
namespace {

namespace fs = std::filesystem;

enum class Reader { kLog, kNative, kTum, kRelations, kPgm };

struct InvalidCase {
  const char* fixture;
  Reader reader;
  int line;                           // the line the error must name (0: none)
  std::vector<const char*> contains;  // substrings of what()
};

void ReadWith(Reader reader, const fs::path& path) {
  switch (reader) {
    case Reader::kLog:
    case Reader::kNative: {
      auto log = OpenLog(path);
      while (log->Next()) {
      }
      break;
    }
    case Reader::kTum:
      ReadTum(path);
      break;
    case Reader::kRelations:
      ReadRelations(path);
      break;
    case Reader::kPgm:
      ReadPgm(path);
      break;
  }
}

const std::vector<InvalidCase>& Cases() {
  static const std::vector<InvalidCase> cases = {
      {"truncated_line.clf", Reader::kLog, 3, {"truncated_line.clf:3: tv: ", "line ends early"}},
      {"beam_count_mismatch.clf",
       Reader::kLog,
       2,
       {"beam_count_mismatch.clf:2: num_readings: ", "says 5 readings", "disagrees"}},
      {"not_a_number.clf",
       Reader::kLog,
       2,
       {"not_a_number.clf:2: range[2]: ", "'abc' is not a number"}},
      {"time_backwards.clf",
       Reader::kLog,
       3,
       {"time_backwards.clf:3: ipc_timestamp: ", "time goes backwards by 2.5 s"}},
      {"native_unknown_keyword.log",
       Reader::kNative,
       3,
       {"native_unknown_keyword.log:3: keyword: ", "unknown keyword 'Sonar'"}},
      {"empty.clf", Reader::kLog, 0, {"empty.clf: ", "empty file"}},
      {"comments_only.clf", Reader::kLog, 0, {"comments_only.clf: ", "no messages"}},
      {"not_a_log.txt",
       Reader::kLog,
       1,
       {"not_a_log.txt:1: keyword: ", "not a CARMEN or DP-SLAM log", "'hello'"}},
      {"binary_garbage.clf", Reader::kLog, 1, {"binary_garbage.clf:1: ", "binary data (byte 0x00"}},
      {"truncated_gzip.clf.gz",
       Reader::kLog,
       -1,
       {"truncated_gzip.clf.gz:", "truncated"}},  // line: below
      {"no_such_file.clf", Reader::kLog, 0, {"no_such_file.clf: ", "no such file"}},
      {"tum_wrong_field_count.tum",
       Reader::kTum,
       3,
       {"tum_wrong_field_count.tum:3: qw: ", "expected 8 fields, found 7"}},
      {"tum_bad_quaternion.tum", Reader::kTum, 2, {"tum_bad_quaternion.tum:2: qw: ", "not unit"}},
      {"tum_non_planar.tum", Reader::kTum, 2, {"tum_non_planar.tum:2: qx: ", "not a planar"}},
      {"tum_time_backwards.tum",
       Reader::kTum,
       3,
       {"tum_time_backwards.tum:3: t: ", "goes backwards"}},
      {"no_such_file.tum", Reader::kTum, 0, {"no_such_file.tum: ", "no such file"}},
      {"relations_not_a_number.relations",
       Reader::kRelations,
       2,
       {"relations_not_a_number.relations:2: y: ", "'x' is not a number"}},
      {"pgm_truncated.pgm", Reader::kPgm, 5, {"pgm_truncated.pgm:5: pixels: ", "ends early"}},
      {"pgm_value_above_maxval.pgm",
       Reader::kPgm,
       4,
       {"pgm_value_above_maxval.pgm:4: pixels: ", "'300'"}},
      {"no_such_file.pgm", Reader::kPgm, 0, {"no_such_file.pgm: ", "no such file"}},
  };
  return cases;
}

TEST(InvalidInput, EveryFixtureGivesItsMessage) {
  const fs::path dir = fs::path(DPSLAM_TEST_DATA_DIR) / "invalid";
  for (const InvalidCase& c : Cases()) {
    SCOPED_TRACE(c.fixture);
    const fs::path path = dir / c.fixture;
    if (std::string(c.fixture).rfind("no_such_file", 0) == 0) {
      ASSERT_FALSE(fs::exists(path));
    } else {
      ASSERT_TRUE(fs::exists(path));
    }
    try {
      ReadWith(c.reader, path);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path.string());
      if (c.line >= 0) {
        EXPECT_EQ(e.line(), c.line) << what;
      }
      for (const char* part : c.contains) {
        EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
      }
    }
  }
}

TEST(InvalidInput, TruncatedGzipIsReportedAfterTheLinesBeforeTheDamage) {
  auto log = OpenLog(fs::path(DPSLAM_TEST_DATA_DIR) / "invalid/truncated_gzip.clf.gz");
  std::size_t records = 0;
  try {
    while (log->Next()) ++records;
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    // The fixture is the first half of a gzipped 400-line ODOM log.
    EXPECT_GT(records, 100u);
    EXPECT_LT(records, 400u);
    EXPECT_EQ(e.line(), static_cast<int>(records) + 1);
  }
}

TEST(InvalidInput, EveryFixtureInTheFolderIsChecked) {
  const fs::path dir = fs::path(DPSLAM_TEST_DATA_DIR) / "invalid";
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    bool listed = false;
    for (const InvalidCase& c : Cases()) listed = listed || entry.path().filename() == c.fixture;
    EXPECT_TRUE(listed) << entry.path() << " has no test case";
  }
  EXPECT_GE(files, 17u);
}

TEST(InvalidInput, DetectRejectsWhatIsNotALog) {
  const fs::path dir = fs::path(DPSLAM_TEST_DATA_DIR) / "invalid";
  for (const char* name : {"empty.clf", "binary_garbage.clf", "not_a_log.txt", "no_such_file"}) {
    EXPECT_THROW(DetectLogFormat(dir / name), InputError) << name;
  }
}

}  // namespace
}  // namespace dpslam
