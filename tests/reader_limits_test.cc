// Every reader against the limits of core/internal/limits.h: an endless
// input, of NUL bytes, of one line without end or of valid lines without
// end, is refused with an InputError naming the line, after reading a
// bounded part of it (never the whole, which has no end).

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <istream>
#include <sstream>
#include <string>

#include "apps/network_config.h"
#include "core/internal/carmen_log.h"
#include "core/internal/laser_scan_csv.h"
#include "core/internal/limits.h"
#include "core/internal/map_dxf.h"
#include "core/internal/map_ros.h"
#include "core/internal/text_fields.h"
#include "core/map.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

using test::ThrowsInputError;

// 'head', then 'pattern' repeated without end; counts what was read.
class EndlessBuffer : public std::streambuf {
 public:
  EndlessBuffer(const std::string& head, const std::string& pattern)
      : block_(head) {
    while (pattern_.size() < (64u << 10)) pattern_ += pattern;
    setg(block_.data(), block_.data(), block_.data() + block_.size());
  }

  size_t bytes_read() const { return served_ - (egptr() - gptr()); }

 protected:
  int_type underflow() override {
    if (first_) {
      served_ += block_.size();
      first_ = false;
    }
    block_ = pattern_;
    served_ += block_.size();
    setg(block_.data(), block_.data(), block_.data() + block_.size());
    return traits_type::to_int_type(block_[0]);
  }

 private:
  std::string block_;
  std::string pattern_;
  size_t served_ = 0;
  bool first_ = true;
};

struct Endless {
  const char* name;
  std::function<void(std::istream&)> read;
  std::string head;
  std::string pattern;
  std::vector<std::string> expected;
};

void PrintTo(const Endless& e, std::ostream* os) { *os << e.name; }

class ReaderLimits : public ::testing::TestWithParam<Endless> {};

TEST_P(ReaderLimits, StopsEarlyNamingTheLine) {
  const Endless& e = GetParam();
  EndlessBuffer buffer(e.head, e.pattern);
  std::istream in(&buffer);
  try {
    e.read(in);
    ADD_FAILURE() << "did not throw";
  } catch (const InputError& error) {
    for (const std::string& fragment : e.expected) {
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos)
          << error.what() << " lacks " << fragment;
    }
  }
  // At most a line's cap (or a YAML file's) beyond the head.
  EXPECT_LE(buffer.bytes_read(),
            e.head.size() + internal::kMaxLineBytes + (64u << 10));
}

void ReadMapCsv(std::istream& in) { ParseMap(in, "m.csv"); }
void ReadDxf(std::istream& in) { ParseDxfMap(in, "m.dxf", DxfOptions()); }
void ReadRos(std::istream& in) { ParseRosMap(in, "m.yaml"); }
void ReadScansCsv(std::istream& in) { ParseScans(in, "s.csv"); }
void ReadCarmen(std::istream& in) {
  ParseCarmenLog(in, "s.log", CarmenOptions());
}
void ReadLaserScan(std::istream& in) { ParseLaserScanCsv(in, "l.csv"); }
void ReadSensor(std::istream& in) { ParseSensorModel(in, "lrf.yaml"); }
void ReadNetwork(std::istream& in) { ParseNetworkConfig(in, "net.yaml"); }

const std::string kNul(1, '\0');
const char* kBinary = "not a text line (control byte 0): is this a binary";
const char* kLong = "line longer than 8 MiB";
const char* kLaserScanHeader =
    "angle_min,angle_increment,range_min,range_max,ranges\n";

INSTANTIATE_TEST_SUITE_P(
    EveryReader, ReaderLimits,
    ::testing::Values(
        Endless{
            "MapCsvNul", ReadMapCsv, "0,0,1,0\n", kNul, {"m.csv:2: ", kBinary}},
        Endless{"MapCsvNoNewline",
                ReadMapCsv,
                "0,0,1,0\n",
                "1",
                {"m.csv:2: ", kLong}},
        // Duplicates add no wall: the reader would read on forever; their
        // warnings at least are bounded (WallBuilder::kMaxWarnings), and a
        // NUL after a while ends it.
        Endless{
            "DxfNul", ReadDxf, "0\nSECTION\n", kNul, {"m.dxf:3: ", kBinary}},
        Endless{"DxfNoNewline", ReadDxf, "0\n", "1", {"m.dxf:2: ", kLong}},
        Endless{"RosYamlNul",
                ReadRos,
                "image: m.pgm\n",
                kNul,
                {"m.yaml:2: ", kBinary}},
        Endless{"RosYamlEndless",
                ReadRos,
                "image: m.pgm\n",
                "# more\n",
                {"m.yaml:", "larger than 4 MiB"}},
        Endless{"ScansCsvNul",
                ReadScansCsv,
                "0,0,1\n",
                kNul,
                {"s.csv:2: ", kBinary}},
        Endless{"ScansCsvNoNewline",
                ReadScansCsv,
                "0,0,1\n",
                "1",
                {"s.csv:2: ", kLong}},
        Endless{"CarmenNul", ReadCarmen, "", kNul, {"s.log:1: ", kBinary}},
        Endless{"CarmenNoNewline",
                ReadCarmen,
                "FLASER 3",
                " 1",
                {"s.log:1: ", kLong}},
        Endless{"LaserScanNul",
                ReadLaserScan,
                kLaserScanHeader,
                kNul,
                {"l.csv:2: ", kBinary}},
        Endless{"LaserScanNoNewline",
                ReadLaserScan,
                kLaserScanHeader,
                "1,",
                {"l.csv:2: ", kLong}},
        Endless{"SensorNul",
                ReadSensor,
                "fov_deg: 180\n",
                kNul,
                {"lrf.yaml:2: ", kBinary}},
        Endless{"SensorEndless",
                ReadSensor,
                "fov_deg: 180\n",
                "# more\n",
                {"lrf.yaml:", "larger than 4 MiB"}},
        Endless{"NetworkNul", ReadNetwork, "", kNul, {"net.yaml:1: ", kBinary}},
        Endless{"NetworkEndless",
                ReadNetwork,
                "map: m.csv\n",
                "# more\n",
                {"net.yaml:", "larger than 4 MiB"}}),
    [](const ::testing::TestParamInfo<Endless>& info) {
      return std::string(info.param.name);
    });

TEST(ReadTextLine, ReadsLinesAndTheLastWithoutANewline) {
  std::istringstream in("a\r\n\nb");
  std::string line;
  ASSERT_TRUE(internal::ReadTextLine(in, "f", 1, &line));
  EXPECT_EQ(line, "a\r");
  ASSERT_TRUE(internal::ReadTextLine(in, "f", 2, &line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(internal::ReadTextLine(in, "f", 3, &line));
  EXPECT_EQ(line, "b");
  EXPECT_FALSE(internal::ReadTextLine(in, "f", 4, &line));
}

TEST(ReadTextLine, ACtrlZOnlyWhenAllowed) {
  std::istringstream in("a\x1a\n");
  std::string line;
  EXPECT_TRUE(
      ThrowsInputError([&] { internal::ReadTextLine(in, "f", 7, &line); },
                       {"f:7: not a text line (control byte 26)"}));
  std::istringstream dxf("a\x1a\n");
  ASSERT_TRUE(internal::ReadTextLine(dxf, "f", 1, &line, true));
  EXPECT_EQ(line, "a\x1a");
}

TEST(ReadTextLine, TheLongestLineIsAcceptedOneMoreByteIsNot) {
  std::istringstream ok(std::string(internal::kMaxLineBytes, 'x') + "\n");
  std::string line;
  ASSERT_TRUE(internal::ReadTextLine(ok, "f", 1, &line));
  EXPECT_EQ(line.size(), internal::kMaxLineBytes);
  std::istringstream long_line(std::string(internal::kMaxLineBytes + 1, 'x'));
  EXPECT_TRUE(ThrowsInputError(
      [&] { internal::ReadTextLine(long_line, "f", 3, &line); },
      {"f:3: line longer than 8 MiB"}));
}

TEST(WallBuilder, WarningsOfAFileOfDuplicatesAreBounded) {
  std::string text = "0,0,1,0\n";
  for (int i = 0; i < 10000; ++i) text += "0,0,1,0\n";
  std::istringstream in(text);
  std::vector<std::string> warnings;
  const Map map = ParseMap(in, "m.csv", &warnings);
  EXPECT_EQ(map.segments().size(), 1u);
  ASSERT_EQ(warnings.size(), 101u);
  EXPECT_EQ(warnings[0], "m.csv:2: duplicate wall skipped");
  EXPECT_EQ(warnings.back(),
            "m.csv: 9900 more warnings like these (not listed)");
}

}  // namespace
}  // namespace lrfcal
