#include "core/internal/carmen_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/pose2.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::ThrowsInputError;

constexpr char kFile[] = "robot.log";

CarmenLog Parse(const std::string& text,
                const CarmenOptions& options = CarmenOptions()) {
  std::istringstream in(text);
  return ParseCarmenLog(in, kFile, options);
}

// A FLASER line with 'ranges' and pose (x, y, theta).
std::string Flaser(const std::vector<std::string>& ranges, double x = 1,
                   double y = 2, double theta = 0.5, double time = 10) {
  std::ostringstream out;
  out << "FLASER " << ranges.size();
  for (const std::string& r : ranges) out << " " << r;
  out << " " << x << " " << y << " " << theta << " " << x << " " << y << " "
      << theta << " " << time << " host " << time << "\n";
  return out.str();
}

// A ROBOTLASER1 line with 'ranges', no remissions.
std::string RobotLaser(const std::vector<std::string>& ranges,
                       const std::string& start = "-1.5",
                       const std::string& step = "0.5",
                       const std::string& max_range = "8") {
  std::ostringstream out;
  out << "ROBOTLASER1 0 " << start << " 3 " << step << " " << max_range
      << " 0.01 0 " << ranges.size();
  for (const std::string& r : ranges) out << " " << r;
  out << " 0 3 4 0.25 3.1 4.2 0.3 0 0 0.5 0.5 0.1 12.5 host 12.6\n";
  return out.str();
}

TEST(ParseCarmenLog, FlaserSweepsWithPosesAndEvenlySpreadBeams) {
  const std::string text =
      "# a comment\nPARAM robot_frontlaser_offset 0.0 nohost 0\n"
      "ODOM 0 0 0 0 0 0 0.1 pippo 0.1\n" +
      Flaser({"1.5", "2", "0", "3"}, 1, 2, 7.0, 10) + "NEFF 15\n" +
      Flaser({"1.6", "2.1", "2.2", "3.1"}, 1.5, 2.5, -0.5, 11);
  const CarmenLog log = Parse(text);
  EXPECT_EQ(log.message, "FLASER");
  ASSERT_EQ(log.scans.size(), 2u);
  ASSERT_EQ(log.scans[0].size(), 4u);
  // 180 degrees over 4 beams: -90, -45, 0, 45.
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(log.scans[0].angles_rad[i], DegToRad(-90.0 + 45.0 * i), 1e-12);
  }
  EXPECT_EQ(log.scans[1].angles_rad, log.scans[0].angles_rad);
  EXPECT_EQ(log.scans[0].ranges_m[0], 1.5);
  EXPECT_TRUE(std::isnan(log.scans[0].ranges_m[2]));  // 0: no reading
  EXPECT_EQ(log.scans[1].ranges_m[3], 3.1);
  ASSERT_EQ(log.laser_poses.size(), 2u);
  EXPECT_EQ(log.laser_poses[0].x(), 1.0);
  EXPECT_NEAR(log.laser_poses[0].theta(), NormalizeAngle(7.0), 1e-15);
  EXPECT_EQ(log.laser_poses[1].y(), 2.5);
  EXPECT_EQ(log.timestamps_s, (std::vector<double>{10, 11}));
  EXPECT_EQ(log.lines, (std::vector<int>{4, 6}));
  // No value repeats at the top: no no-return threshold.
  EXPECT_TRUE(std::isinf(log.max_range_m));
}

TEST(ParseCarmenLog, FlaserFovIsAnOption) {
  CarmenOptions options;
  options.flaser_fov_deg = 100;
  const CarmenLog log = Parse(Flaser({"1", "1"}), options);
  EXPECT_NEAR(log.scans[0].angles_rad[0], DegToRad(-50.0), 1e-12);
  EXPECT_NEAR(log.scans[0].angles_rad[1], 0.0, 1e-12);
}

TEST(ParseCarmenLog, TheRepeatedLargestRangeIsNoReturn) {
  std::string text;
  for (int k = 0; k < 3; ++k) text += Flaser({"1", "81.83", "2", "81.83"});
  CarmenLog log = Parse(text);
  EXPECT_EQ(log.max_range_m, 81.83);
  EXPECT_TRUE(std::isnan(log.scans[2].ranges_m[1]));
  EXPECT_EQ(log.scans[2].ranges_m[2], 2.0);
  // Given explicitly, the threshold wins.
  CarmenOptions options;
  options.max_range_m = 1.5;
  log = Parse(text, options);
  EXPECT_EQ(log.max_range_m, 1.5);
  EXPECT_EQ(log.scans[0].ranges_m[0], 1.0);
  EXPECT_TRUE(std::isnan(log.scans[0].ranges_m[2]));
}

TEST(ParseCarmenLog, RobotLaserCarriesItsBeamsAndMaximumRange) {
  const CarmenLog log =
      Parse("ODOM 0 0 0 0 0 0 0 h 0\n" +
            RobotLaser({"1", "8", "9.5", "0", "2.25", "3", "4"}) +
            RobotLaser({"1", "2", "3", "4", "5", "6", "7.5"}));
  EXPECT_EQ(log.message, "ROBOTLASER1");
  ASSERT_EQ(log.scans.size(), 2u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(log.scans[0].angles_rad[i], -1.5 + 0.5 * i);
  }
  // At or beyond the maximum range (8 m), or 0: no return.
  for (int i : {1, 2, 3})
    EXPECT_TRUE(std::isnan(log.scans[0].ranges_m[i])) << i;
  EXPECT_EQ(log.scans[0].ranges_m[4], 2.25);
  EXPECT_EQ(log.max_range_m, 8.0);
  EXPECT_EQ(log.laser_poses[0].x(), 3.0);
  EXPECT_EQ(log.laser_poses[0].y(), 4.0);
  EXPECT_EQ(log.laser_poses[0].theta(), 0.25);
  EXPECT_EQ(log.timestamps_s[1], 12.5);
  // A clockwise scanner's beams are turned to increasing angles.
  const CarmenLog clockwise = Parse(RobotLaser({"1", "2", "3"}, "1", "-0.5"));
  EXPECT_EQ(clockwise.scans[0].angles_rad, (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(clockwise.scans[0].ranges_m, (std::vector<double>{3, 2, 1}));
}

TEST(ParseCarmenLog, RemissionsAreSkipped) {
  std::string line = RobotLaser({"1", "2"});
  // Replace "num_remissions 0" by two remissions.
  line.replace(line.find(" 2 0 3 4"), 8, " 2 2 0.5 0.7 3 4");
  const CarmenLog log = Parse(line);
  EXPECT_EQ(log.laser_poses[0].x(), 3.0);
  EXPECT_EQ(log.scans[0].ranges_m, (std::vector<double>{1, 2}));
}

TEST(ParseCarmenLog, BothMessagesNeedAChoice) {
  const std::string text = Flaser({"1", "2"}) + RobotLaser({"1", "2", "3"});
  EXPECT_TRUE(ThrowsInputError(
      [&] { Parse(text); },
      {"robot.log:2:", "the log has FLASER (line 1) and ROBOTLASER1 lines",
       "CarmenOptions::message"}));
  CarmenOptions options;
  options.message = "ROBOTLASER1";
  EXPECT_EQ(Parse(text, options).scans[0].size(), 3u);
  options.message = "FLASER";
  EXPECT_EQ(Parse(text, options).scans[0].size(), 2u);
}

struct BadLog {
  const char* name;
  std::string text;  // the bad line is always line 2, after a good FLASER
  const char* problem;
};

void PrintTo(const BadLog& bad, std::ostream* os) { *os << bad.name; }

class ParseCarmenLogBadLine : public ::testing::TestWithParam<BadLog> {};

TEST_P(ParseCarmenLogBadLine, ThrowsNamingFileLineAndProblem) {
  const std::string text = Flaser({"1", "2", "3"}) + GetParam().text;
  EXPECT_TRUE(ThrowsInputError([&] { Parse(text); },
                               {"robot.log:2:", GetParam().problem}));
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, ParseCarmenLogBadLine,
    ::testing::Values(
        BadLog{"NotAMessage", "0,0,1,1\n", "'0' is not a CARMEN message name"},
        BadLog{"LowerCase", "flaser 3 1 2 3\n", "'flaser' is not a CARMEN"},
        BadLog{"NonNumericCount", "FLASER many 1 2\n",
               "num_readings 'many' is not a number"},
        BadLog{"ZeroCount", "FLASER 0 1 2 3 4 5 6 7 8 9 10\n",
               "num_readings 0 is outside [1, 100000]"},
        // A whole number, beyond the limit: the limit is the problem.
        BadLog{"HugeCount", "FLASER 1e9 1\n",
               "num_readings 1e9 is outside [1, 100000]"},
        BadLog{"FractionalCount", "FLASER 2.5 1 2 3\n",
               "num_readings '2.5' is not a whole number"},
        BadLog{"FieldsShort", "FLASER 3 1 2 3 1 2 0.5 1 2 0.5 10 host\n",
               "FLASER with 3 readings needs 14 fields, has 13"},
        BadLog{"FieldsLong", Flaser({"1", "2", "3"}).replace(0, 8, "FLASER 2"),
               "FLASER with 2 readings needs 13 fields, has 14"},
        BadLog{"OtherBeamCount", Flaser({"1", "2"}),
               "FLASER has 2 readings, the first (line 1) had 3"},
        BadLog{"NonNumericRange", Flaser({"1", "far", "3"}),
               "range 1 'far' is not a number"},
        BadLog{"NaNRange", Flaser({"1", "nan", "3"}), "range 1 is nan"},
        BadLog{"InfRange", Flaser({"inf", "2", "3"}), "range 0 is inf"},
        BadLog{"NegativeRange", Flaser({"1", "2", "-3"}),
               "range 2 -3 is negative"},
        BadLog{"HugeRange", Flaser({"1", "2", "1e6"}), "beyond 100 km"},
        BadLog{"NaNPose", Flaser({"1", "2", "3"}).replace(15, 1, "nan"),
               "laser x is nan"},
        BadLog{"HugePose", Flaser({"1", "2", "3"}, 1, 2e8),
               "laser pose beyond 1e8 m"},
        BadLog{"Binary", "FLASER \x01\x02\n", "binary"}),
    [](const ::testing::TestParamInfo<BadLog>& info) {
      return std::string(info.param.name);
    });

TEST(ParseCarmenLog, BadRobotLaserLines) {
  const std::string good = RobotLaser({"1", "2", "3"});
  auto bad = [&](const std::string& line, const std::string& problem) {
    EXPECT_TRUE(ThrowsInputError([&] { Parse(good + line); },
                                 {"robot.log:2:", problem}))
        << line;
  };
  bad(RobotLaser({"1", "2"}), "differ from the first's (line 1)");
  bad(RobotLaser({"1", "2", "3"}, "-1.4"), "differ from the first's");
  bad(RobotLaser({"1", "2", "3"}, "-1.5", "0"), "angular_resolution 0 rad");
  bad(RobotLaser({"1", "2", "3"}, "-1.5", "4"), "beyond a full turn");
  bad(RobotLaser({"1", "2", "3"}, "9", "0.5"), "start_angle 9 rad");
  bad(RobotLaser({"1", "2", "3"}, "-1.5", "0.5", "-1"),
      "maximum_range -1 is not in (0, 1e5]");
  bad(RobotLaser({"1", "2", "3"}, "-1.5", "0.5", "nan"),
      "maximum_range is nan");
  bad("ROBOTLASER1 0 -1.5 3 0.5 8 0.01 0 3 1 2 3 0\n",
      "needs 27 fields, has 13");
}

// fuzz/carmen_log_fuzzer's contract check: a step too small to change the
// angle gave a sweep of three beams at 1.5 rad, not strictly increasing.
TEST(ParseCarmenLog, AStepTooSmallToSeparateTheBeamsIsAnError) {
  for (const std::string step : {"1e-300", "-1e-300"}) {
    EXPECT_TRUE(ThrowsInputError(
        [&] {
          Parse(RobotLaser({"1", "2", "3"}, "1.5", step));
        },
        {"robot.log:1:", "angular_resolution " + step +
                             " rad is too small to tell beams 0 and 1 apart "
                             "from start_angle 1.5"}));
  }
  // From 0 the same step still separates them.
  const CarmenLog log = Parse(RobotLaser({"1", "2", "3"}, "0", "1e-300"));
  EXPECT_EQ(log.scans[0].angles_rad, (std::vector<double>{0, 1e-300, 2e-300}));
}

TEST(ParseCarmenLog, NoSweepsIsAnError) {
  for (const std::string text :
       {"", "# only a comment\n", "ODOM 0 0 0 0 0 0 0 h 0\nPARAM a 1 h 0\n"}) {
    EXPECT_TRUE(ThrowsInputError(
        [&] { Parse(text); }, {"robot.log", "no FLASER or ROBOTLASER1 lines"}))
        << text;
  }
  CarmenOptions options;
  options.message = "ROBOTLASER1";
  EXPECT_TRUE(ThrowsInputError([&] { Parse(Flaser({"1"}), options); },
                               {"no ROBOTLASER1 lines"}));
}

TEST(LoadCarmenLog, ReadsTheIntelExcerpt) {
  const std::string path =
      std::string(LRFCAL_SOURCE_DIR) + "/experiments/data/intel_excerpt.log";
  const CarmenLog log = LoadCarmenLog(path);
  ASSERT_EQ(log.scans.size(), 20u);
  EXPECT_EQ(log.max_range_m, 81.83);
  for (const Scan& scan : log.scans) {
    ASSERT_EQ(scan.size(), 180u);
    EXPECT_NEAR(scan.angles_rad.front(), DegToRad(-90.0), 1e-12);
    EXPECT_NEAR(scan.angles_rad.back(), DegToRad(89.0), 1e-12);
    EXPECT_GT(scan.NumValid(), 100);
    for (double r : scan.ranges_m) {
      if (Scan::IsValidRange(r)) {
        EXPECT_LT(r, 30.0);
      }
    }
  }
  // The first sweep (line 5 of the excerpt): its first range and its pose.
  EXPECT_EQ(log.lines[0], 5);
  EXPECT_EQ(log.scans[0].ranges_m[0], 1.09);
  EXPECT_EQ(log.laser_poses[0].x(), 0.600266);
  EXPECT_EQ(log.laser_poses[0].y(), -0.0320327);
  EXPECT_NEAR(log.laser_poses[0].theta(), -0.354665, 1e-15);
  EXPECT_EQ(log.timestamps_s[0], 32.9068);
  // The third sweep has no-return beams.
  EXPECT_LT(log.scans[2].NumValid(), 180);
  const std::string missing = ::testing::TempDir() + "lrfcal_no_such.log";
  EXPECT_TRUE(ThrowsInputError([&] { LoadCarmenLog(missing); },
                               {missing, "cannot open CARMEN log"}));
}

}  // namespace
}  // namespace lrfcal
