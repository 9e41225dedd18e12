#include "core/scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/pose2.h"
#include "core/sensor_model.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::SameRange;
using test::ThrowsInputError;

constexpr char kFile[] = "lrf.csv";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Scans Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseScans(in, kFile);
}

// Three sweeps of five beams from -1 to 1 degrees, with invalid returns.
Scans SmallScans() {
  Scans scans(3);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 5; ++i) {
      scans[k].angles_rad.push_back(DegToRad(-1.0 + 0.5 * i));
      scans[k].ranges_m.push_back(1.0 + 0.1234 * i + 0.001 * k);
    }
  }
  scans[0].ranges_m[1] = kNaN;
  scans[2].ranges_m[4] = kNaN;
  return scans;
}

TEST(Scan, ValidRangesArePositive) {
  EXPECT_TRUE(Scan::IsValidRange(0.5));
  EXPECT_FALSE(Scan::IsValidRange(0.0));
  EXPECT_FALSE(Scan::IsValidRange(-1.0));
  EXPECT_FALSE(Scan::IsValidRange(kNaN));
  const Scan scan{{0.0, 0.1, 0.2}, {1.0, kNaN, 2.0}};
  EXPECT_EQ(scan.size(), 3u);
  EXPECT_EQ(scan.NumValid(), 2);
}

TEST(WriteScans, RoundTripsThroughParseScans) {
  const Scans written = SmallScans();
  std::ostringstream out;
  WriteScans(written, out);
  const Scans read = Parse(out.str());
  ASSERT_EQ(read.size(), written.size());
  for (size_t k = 0; k < read.size(); ++k) {
    ASSERT_EQ(read[k].size(), written[k].size());
    for (size_t i = 0; i < read[k].size(); ++i) {
      // Angles are written to a millionth of a degree, ranges to 0.1 mm.
      EXPECT_NEAR(read[k].angles_rad[i], written[k].angles_rad[i],
                  DegToRad(1e-6));
      if (std::isnan(written[k].ranges_m[i])) {
        EXPECT_TRUE(std::isnan(read[k].ranges_m[i])) << k << "," << i;
      } else {
        EXPECT_NEAR(read[k].ranges_m[i], written[k].ranges_m[i], 0.5e-4);
      }
    }
  }
  // Writing what was read gives the same text.
  std::ostringstream again;
  WriteScans(read, again);
  EXPECT_EQ(again.str(), out.str());
}

TEST(WriteScans, RoundTripsAFullSimulatedSensor) {
  const SensorModel model = SensorModel::Urg04lx();
  Scans written(2);
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < model.NumBeams(); ++i) {
      written[k].angles_rad.push_back(model.BeamAngle(i));
      written[k].ranges_m.push_back(i % 7 == 0 ? kNaN : 0.02 + 0.005 * i);
    }
  }
  std::ostringstream out;
  WriteScans(written, out);
  const Scans read = Parse(out.str());
  ASSERT_EQ(read.size(), 2u);
  ASSERT_EQ(read[1].size(), written[1].size());
  EXPECT_EQ(read[0].NumValid(), written[0].NumValid());
  EXPECT_EQ(read[1].angles_rad, read[0].angles_rad);
}

TEST(WriteScans, WritesHeaderAndNan) {
  const Scans scans = {Scan{{0.0, DegToRad(0.5)}, {1.5, kNaN}}};
  std::ostringstream out;
  WriteScans(scans, out);
  EXPECT_EQ(out.str(),
            "scan,angle_deg,range_m\n"
            "0,0.000000,1.5000\n"
            "0,0.500000,nan\n");
}

TEST(ParseScans, HeaderVariants) {
  // No header.
  Scans scans = Parse("0,-1,2.0\n0,1,2.5\n");
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].ranges_m, (std::vector<double>{2.0, 2.5}));
  EXPECT_NEAR(scans[0].angles_rad[0], DegToRad(-1.0), 1e-15);

  // Header with the intensity column, comments, blank separated, CRLF.
  scans = Parse(
      "# exported by a logger\n"
      "scan angle_deg range_m intensity\r\n"
      "0 -1 2.0 300   # first beam\r\n"
      "\r\n"
      "0 1 2.5 280\r\n"
      "1 -1 2.1 310\r\n"
      "1 1 2.4 290\r\n");
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[1].ranges_m, (std::vector<double>{2.1, 2.4}));

  // Without a header, rows may carry an intensity or not.
  EXPECT_EQ(Parse("0,0,1.0,5\n0,1,1.0\n")[0].size(), 2u);
}

TEST(ParseScans, BadHeaderIsAnError) {
  EXPECT_TRUE(ThrowsInputError([] { Parse("sweep,angle,range\n0,0,1\n"); },
                               {"lrf.csv:1:", "header must be"}));
  EXPECT_TRUE(ThrowsInputError([] { Parse("scan,angle_deg\n0,0,1\n"); },
                               {"lrf.csv:1:", "header must be"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { Parse("scan,angle_deg,range_m,intensity,x\n0,0,1,1,1\n"); },
      {"lrf.csv:1:", "more than 4 columns"}));
}

TEST(ParseScans, InvalidReturnsBecomeNaN) {
  const Scans scans = Parse(
      "scan,angle_deg,range_m\n"
      "0,0,\n"
      "0,1,0\n"
      "0,2,nan\n"
      "0,3,NaN\n"
      "0,4,inf\n"
      "0,5,-0\n"
      "0,6,1.25\n");
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].size(), 7u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(std::isnan(scans[0].ranges_m[i])) << "beam " << i;
  }
  EXPECT_EQ(scans[0].ranges_m[6], 1.25);
  EXPECT_EQ(scans[0].NumValid(), 1);
}

// A bad line and what the error must say about it. The bad line is always
// line 4: the header and two good beams of sweep 0 come first.
struct BadScanLine {
  const char* name;
  const char* line;
  const char* problem;
};

void PrintTo(const BadScanLine& bad, std::ostream* os) { *os << bad.name; }

class ParseScansBadLine : public ::testing::TestWithParam<BadScanLine> {};

TEST_P(ParseScansBadLine, ThrowsNamingFileLineAndProblem) {
  const std::string text = std::string("scan,angle_deg,range_m\n") +
                           "0,-0.5,2.0\n0,0.5,2.0\n" + GetParam().line + "\n";
  EXPECT_TRUE(ThrowsInputError([&] { Parse(text); },
                               {"lrf.csv:4:", GetParam().problem}));
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, ParseScansBadLine,
    ::testing::Values(
        BadScanLine{"NonNumericRange", "0,1.5,far", "range_m 'far' is not a"},
        BadScanLine{"NonNumericAngle", "0,abc,2.0", "angle_deg 'abc' is not"},
        BadScanLine{"NonNumericScan", "one,1.5,2.0", "scan 'one' is not"},
        BadScanLine{"NaNAngle", "0,nan,2.0", "angle_deg is nan"},
        BadScanLine{"FractionalScan", "0.5,1.5,2.0", "not a sweep number"},
        BadScanLine{"NegativeScan", "-1,1.5,2.0", "not a sweep number"},
        BadScanLine{"TwoColumns", "0,1.5", "expected 3 fields"},
        BadScanLine{"FiveColumns", "0,1.5,2.0,1,1", "expected 3 fields"},
        BadScanLine{"FourAfterThreeColumnHeader", "0,1.5,2.0,7",
                    "expected 3 fields"},
        BadScanLine{"AngleBeyond360", "0,400,2.0", "beyond +-360"},
        BadScanLine{"NegativeRange", "0,1.5,-2.0", "range_m -2.0 is negative"},
        BadScanLine{"SlightlyNegativeRange", "0,1.5,-0.001",
                    "range_m -0.001 is negative"},
        BadScanLine{"HugeRange", "0,1.5,2e5", "beyond 100 km"},
        BadScanLine{"RepeatedAngle", "0,0.5,2.0", "does not increase"},
        BadScanLine{"UnsortedAngle", "0,0.0,2.0", "does not increase"},
        BadScanLine{"SkippedSweep", "2,-0.5,2.0", "out of order"},
        // Too large for a size_t: must not wrap to a valid sweep number.
        BadScanLine{"HugeSweep", "1e300,1.5,2.0", "out of order"},
        BadScanLine{"SweepTwoToThe64", "18446744073709551616,1.5,2.0",
                    "out of order"},
        BadScanLine{"SweepAngleNotInSweep0", "1,-0.4,2.0",
                    "sweep 1 beam 0 has an angle sweep 0 does not have"},
        BadScanLine{"Binary", "0,1\x01,2", "binary"}),
    [](const ::testing::TestParamInfo<BadScanLine>& info) {
      return std::string(info.param.name);
    });

TEST(ParseScans, SweepsMustNotGoBack) {
  EXPECT_TRUE(
      ThrowsInputError([] { Parse("0,0,1\n0,1,1\n1,0,1\n1,1,1\n0,2,1\n"); },
                       {"lrf.csv:5:", "scan 0 out of order: expected 1 or 2"}));
  EXPECT_TRUE(ThrowsInputError([] { Parse("1,0,1\n"); },
                               {"lrf.csv:1:", "out of order: expected 0"}));
}

TEST(ParseScans, EverySweepHasTheBeamsOfSweep0) {
  // A later sweep with an extra beam fails on that line.
  EXPECT_TRUE(
      ThrowsInputError([] { Parse("0,0,1\n0,1,1\n1,0,1\n1,1,1\n1,2,1\n"); },
                       {"lrf.csv:5:", "sweep 1 beam 2"}));
  // A later sweep that stops short is found at the end of the file.
  EXPECT_TRUE(
      ThrowsInputError([] { Parse("0,0,1\n0,1,1\n1,0,1\n2,0,1\n2,1,1\n"); },
                       {"lrf.csv", "sweep 1 has 1 beams, sweep 0 has 2"}));
}

TEST(ParseScans, NoBeamsIsAnError) {
  for (const char* text : {"", "scan,angle_deg,range_m\n", "# nothing\n\n"}) {
    EXPECT_TRUE(
        ThrowsInputError([&] { Parse(text); }, {"lrf.csv", "no beams"}));
  }
}

TEST(LoadScans, ReadsAFileAndReportsAMissingOne) {
  const std::string path = ::testing::TempDir() + "lrfcal_scans.csv";
  {
    std::ofstream out(path);
    WriteScans(SmallScans(), out);
  }
  EXPECT_EQ(LoadScans(path).size(), 3u);
  const std::string missing = ::testing::TempDir() + "lrfcal_no_scans.csv";
  EXPECT_TRUE(ThrowsInputError([&] { LoadScans(missing); },
                               {missing, "cannot open scans file"}));
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(LoadScans, ChoosesTheReaderByExtensionOrFirstLine) {
  // A CARMEN log by its extension ...
  const Scans carmen = LoadScans(std::string(LRFCAL_SOURCE_DIR) +
                                 "/experiments/data/intel_excerpt.log");
  ASSERT_EQ(carmen.size(), 20u);
  EXPECT_EQ(carmen[0].size(), 180u);
  // ... or by its first line.
  const std::string flaser =
      "FLASER 3 1 2 3 0 0 0 0 0 0 1.5 host 1.5\n"
      "FLASER 3 1 2 3 0 0 0 0 0 0 1.6 host 1.6\n";
  EXPECT_EQ(LoadScans(WriteTemp("lrfcal_carmen.txt", flaser)).size(), 2u);
  // A LaserScan CSV by its header.
  const Scans ros = LoadScans(WriteTemp(
      "lrfcal_laserscan.csv",
      "# exported\nangle_min,angle_increment,range_min,range_max,ranges\n"
      "-0.1,0.1,0,9,1,2,3\n"));
  ASSERT_EQ(ros.size(), 1u);
  EXPECT_EQ(ros[0].ranges_m, (std::vector<double>{1, 2, 3}));
  // The scans CSV, with or without its header.
  EXPECT_EQ(LoadScans(WriteTemp("lrfcal_plain.csv", "0,0,1\n0,1,1\n")).size(),
            1u);
  // Each reader's errors name the file and line.
  const std::string bad_log =
      WriteTemp("lrfcal_bad.log",
                "ODOM 0 0 0 0 0 0 0 h 0\nFLASER 3 1 x 3 0 0 0 0 0 0 1 h 1\n");
  EXPECT_TRUE(
      ThrowsInputError([&] { LoadScans(bad_log); },
                       {bad_log + ":2:", "range 1 'x' is not a number"}));
  const std::string bad_ros = WriteTemp(
      "lrfcal_bad_ros.csv",
      "angle_min,angle_increment,range_min,range_max,ranges\n0,x,0,9,1\n");
  EXPECT_TRUE(ThrowsInputError(
      [&] { LoadScans(bad_ros); },
      {bad_ros + ":2:", "angle_increment 'x' is not a number"}));
}

// A CARMEN log is a robot's as often as a fixed sensor's: its logged laser
// pose tells them apart, and the warning says that averaging a moving
// robot's sweeps is wrong.
TEST(LoadScans, ACarmenLogWhosePoseMovesIsWarnedOf) {
  std::vector<std::string> warnings;
  LoadScans(
      std::string(LRFCAL_SOURCE_DIR) + "/experiments/data/intel_excerpt.log",
      &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("the log's laser pose moves by up to"),
            std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("over its 20 sweeps"), std::string::npos);
  // A fixed sensor's log (the same pose, to its printed digits) is not.
  warnings.clear();
  const std::string still =
      WriteTemp("lrfcal_still.log",
                "FLASER 3 1 2 3 4.5 1.25 0.3 4.5 1.25 0.3 1.5 host 1.5\n"
                "FLASER 3 1 2 3 4.5 1.25 0.3 4.5 1.25 0.3 1.6 host 1.6\n");
  EXPECT_EQ(LoadScans(still, &warnings).size(), 2u);
  EXPECT_TRUE(warnings.empty());
  // Turning on the spot by a hundredth of a degree moves far beams by 2 mm
  // at 10 m: warned of.
  const std::string turning = WriteTemp(
      "lrfcal_turning.log",
      "FLASER 3 1 2 3 4.5 1.25 0.3 4.5 1.25 0.3 1.5 host 1.5\n"
      "FLASER 3 1 2 3 4.5 1.25 0.3002 4.5 1.25 0.3002 1.6 host 1.6\n");
  LoadScans(turning, &warnings);
  EXPECT_EQ(warnings.size(), 1u);
}

Scans ScansAt(std::vector<double> angles_deg, double range) {
  Scan scan;
  for (double a : angles_deg) {
    scan.angles_rad.push_back(DegToRad(a));
    scan.ranges_m.push_back(range);
  }
  return {scan};
}

TEST(CheckScansAgainstModel, AcceptsBeamsInsideTheFieldOfView) {
  const SensorModel sim180 = SensorModel::Sim180();
  EXPECT_NO_THROW(
      CheckScansAgainstModel(ScansAt({-90, 0, 90}, 3.0), sim180, kFile));
  // Half a beam of slack for rounded angles.
  EXPECT_NO_THROW(
      CheckScansAgainstModel(ScansAt({-90.2, 90.2}, 3.0), sim180, kFile));
  // Only some returns valid is fine.
  Scans partly = ScansAt({0, 1}, kNaN);
  partly[0].ranges_m[1] = 2.0;
  EXPECT_NO_THROW(CheckScansAgainstModel(partly, sim180, kFile));
}

TEST(CheckScansAgainstModel, RejectsAnAngleOutsideTheFieldOfView) {
  const SensorModel sim180 = SensorModel::Sim180();
  EXPECT_TRUE(ThrowsInputError(
      [&] {
        CheckScansAgainstModel(ScansAt({-10, 0, 91}, 3.0), sim180, kFile);
      },
      {"lrf.csv", "outside the field of view", "sim180"}));
  EXPECT_TRUE(ThrowsInputError(
      [&] {
        CheckScansAgainstModel(ScansAt({-95, 0}, 3.0), sim180, kFile);
      },
      {"lrf.csv", "outside the field of view"}));
  // A URG-04LX file checked against the 180 degree model.
  const SensorModel urg = SensorModel::Urg04lx();
  Scan wide;
  for (int i = 0; i < urg.NumBeams(); ++i) {
    wide.angles_rad.push_back(urg.BeamAngle(i));
    wide.ranges_m.push_back(1.0);
  }
  EXPECT_NO_THROW(CheckScansAgainstModel({wide}, urg, kFile));
  EXPECT_TRUE(
      ThrowsInputError([&] { CheckScansAgainstModel({wide}, sim180, kFile); },
                       {"outside the field of view"}));
}

TEST(CheckScansAgainstModel, RejectsNoValidReturns) {
  const SensorModel sim180 = SensorModel::Sim180();
  Scans none = ScansAt({-1, 0, 1}, kNaN);
  none.push_back(none[0]);
  EXPECT_TRUE(
      ThrowsInputError([&] { CheckScansAgainstModel(none, sim180, kFile); },
                       {"lrf.csv", "no valid returns"}));
  EXPECT_TRUE(
      ThrowsInputError([&] { CheckScansAgainstModel(Scans(), sim180, kFile); },
                       {"lrf.csv", "no sweeps"}));
  // Parsed invalid returns count as none.
  const Scans parsed = Parse("scan,angle_deg,range_m\n0,0,0\n0,1,nan\n0,2,\n");
  EXPECT_TRUE(
      ThrowsInputError([&] { CheckScansAgainstModel(parsed, sim180, kFile); },
                       {"no valid returns"}));
}

}  // namespace
}  // namespace lrfcal
