#include "core/internal/laser_scan_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::ThrowsInputError;

constexpr char kFile[] = "scan.csv";
constexpr char kHeader[] =
    "angle_min,angle_increment,range_min,range_max,ranges\n";

Scans Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseLaserScanCsv(in, kFile);
}

TEST(ParseLaserScanCsv, CompactFormOneMessageARow) {
  const Scans scans = Parse(std::string(kHeader) +
                            "-0.5,0.25,0.1,5,1.0,2.0,nan,inf,0.05\n"
                            "-0.5,0.25,0.1,5,1.1,,6,-1,4.5\n");
  ASSERT_EQ(scans.size(), 2u);
  ASSERT_EQ(scans[0].size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(scans[0].angles_rad[i], -0.5 + 0.25 * i);
  }
  EXPECT_EQ(scans[0].ranges_m[0], 1.0);
  // nan, inf, below range_min, empty, above range_max, negative: NaN.
  for (int i : {2, 3, 4}) EXPECT_TRUE(std::isnan(scans[0].ranges_m[i])) << i;
  for (int i : {1, 2, 3}) EXPECT_TRUE(std::isnan(scans[1].ranges_m[i])) << i;
  EXPECT_EQ(scans[1].ranges_m[4], 4.5);
}

TEST(ParseLaserScanCsv, ReadsRostopicEchoP) {
  // What `rostopic echo -p /scan` writes: extra columns, "field." names,
  // ranges0..N and intensities0..N.
  const Scans scans = Parse(
      "%time,field.header.seq,field.header.stamp,field.header.frame_id,"
      "field.angle_min,field.angle_max,field.angle_increment,"
      "field.time_increment,field.scan_time,field.range_min,field.range_max,"
      "field.ranges0,field.ranges1,field.ranges2,field.intensities0,"
      "field.intensities1,field.intensities2\n"
      "1500000000000000000,7,1500000000000000000,laser,-1.0,1.0,1.0,0.0,0.1,"
      "0.02,30.0,1.5,2.5,3.5,100,110,120\n");
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].angles_rad, (std::vector<double>{-1, 0, 1}));
  EXPECT_EQ(scans[0].ranges_m, (std::vector<double>{1.5, 2.5, 3.5}));
}

TEST(ParseLaserScanCsv, NegativeIncrementReversesTheBeams) {
  const Scans scans = Parse(std::string(kHeader) + "1,-0.5,0,9,1,2,3\n");
  EXPECT_EQ(scans[0].angles_rad, (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(scans[0].ranges_m, (std::vector<double>{3, 2, 1}));
}

// fuzz/laser_scan_csv_fuzzer's contract check: an increment too small to
// change the angle gave three beams at 1 rad, not strictly increasing.
TEST(ParseLaserScanCsv, AnIncrementTooSmallToSeparateTheBeamsIsAnError) {
  for (const std::string increment : {"1e-300", "-1e-300"}) {
    EXPECT_TRUE(ThrowsInputError(
        [&] {
          Parse(std::string(kHeader) + "1," + increment + ",0,9,1,2,3\n");
        },
        {"scan.csv:2:", "angle_increment " + increment +
                            " rad is too small to tell beams 0 and 1 apart "
                            "from angle_min 1"}));
  }
  // From 0 the same increment still separates them.
  EXPECT_EQ(Parse(std::string(kHeader) + "0,1e-300,0,9,1,2,3\n")[0].angles_rad,
            (std::vector<double>{0, 1e-300, 2e-300}));
}

TEST(IsLaserScanCsvHeader, NamesAngleMinAndIncrement) {
  EXPECT_TRUE(IsLaserScanCsvHeader(
      {"angle_min", "angle_increment", "range_min", "range_max", "ranges"}));
  EXPECT_TRUE(IsLaserScanCsvHeader(
      {"%time", "field.angle_min", "field.angle_increment"}));
  EXPECT_FALSE(IsLaserScanCsvHeader({"scan", "angle_deg", "range_m"}));
  EXPECT_FALSE(IsLaserScanCsvHeader({}));
}

struct BadRow {
  const char* name;
  std::string text;  // after the compact header and one good row
  int line;
  const char* problem;
};

void PrintTo(const BadRow& bad, std::ostream* os) { *os << bad.name; }

class ParseLaserScanCsvBadInput : public ::testing::TestWithParam<BadRow> {};

TEST_P(ParseLaserScanCsvBadInput, ThrowsNamingFileLineAndProblem) {
  const std::string text =
      std::string(kHeader) + "-0.5,0.25,0.1,5,1,2,3\n" + GetParam().text;
  const std::string where =
      std::string(kFile) +
      (GetParam().line > 0 ? ":" + std::to_string(GetParam().line) + ":" : ":");
  EXPECT_TRUE(
      ThrowsInputError([&] { Parse(text); }, {where, GetParam().problem}));
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, ParseLaserScanCsvBadInput,
    ::testing::Values(
        BadRow{"TooFewColumns", "-0.5,0.25,0.1\n", 3,
               "expected at least 5 fields, found 3"},
        BadRow{"OtherBeamCount", "-0.5,0.25,0.1,5,1,2\n", 3,
               "2 beams from angle_min -0.5 by 0.25 differ from the first"},
        BadRow{"OtherAngleMin", "-0.4,0.25,0.1,5,1,2,3\n", 3,
               "differ from the first row's"},
        BadRow{"NonNumericRange", "-0.5,0.25,0.1,5,1,far,3\n", 3,
               "range 1 'far' is not a number"},
        BadRow{"NonNumericAngle", "abc,0.25,0.1,5,1,2,3\n", 3,
               "angle_min 'abc' is not a number"},
        BadRow{"NaNIncrement", "-0.5,nan,0.1,5,1,2,3\n", 3,
               "angle_increment is nan"},
        BadRow{"InfRangeMax", "-0.5,0.25,0.1,inf,1,2,3\n", 3,
               "range_max is inf"},
        BadRow{"ZeroIncrement", "-0.5,0,0.1,5,1,2,3\n", 3,
               "angle_increment 0 rad is zero"},
        BadRow{"Degrees", "-90,0.25,0.1,5,1,2,3\n", 3, "degrees?"},
        BadRow{"RangeMaxBelowMin", "-0.5,0.25,5,1,1,2,3\n", 3,
               "need 0 <= range_min < range_max"},
        BadRow{"Binary", "-0.5,\x01\n", 3, "binary"}),
    [](const ::testing::TestParamInfo<BadRow>& info) {
      return std::string(info.param.name);
    });

TEST(ParseLaserScanCsv, BadHeaders) {
  EXPECT_TRUE(ThrowsInputError(
      [] { Parse("angle_min,angle_increment,ranges\n0,1,1\n"); },
      {"scan.csv:1:", "must name angle_min, angle_increment, range_min"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { Parse("angle_min,angle_increment,range_min,range_max,ranges,x\n"); },
      {"scan.csv:1:", "column 'ranges' must be the last"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { Parse("angle_min,angle_increment,range_min,range_max\n"); },
      {"scan.csv:1:", "no ranges"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        Parse(
            "angle_min,angle_increment,range_min,range_max,ranges0,x,"
            "ranges1\n");
      },
      {"scan.csv:1:", "side by side"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        Parse(
            "angle_min,angle_increment,range_min,range_max,ranges0,ranges1\n"
            "0,1,0,9,1\n");
      },
      {"scan.csv:2:", "expected 6 fields as in the header, found 5"}));
  EXPECT_TRUE(ThrowsInputError([] { Parse(kHeader); },
                               {"scan.csv", "no messages after the header"}));
  EXPECT_TRUE(
      ThrowsInputError([] { Parse(""); }, {"scan.csv", "empty LaserScan CSV"}));
}

}  // namespace
}  // namespace lrfcal
