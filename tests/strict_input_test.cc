// Input that was dropped or guessed at silently (issue 14): numbers in a
// form no format writes, a LaserScan header with a column left out or named
// twice, ranges the sensor model cannot have measured, the wording of the
// readers' limits, and the command line's parsers (apps/cli_args.h).

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "core/error.h"
#include "core/internal/laser_scan_csv.h"
#include "core/internal/map_index.h"
#include "core/internal/preprocess.h"
#include "core/internal/text_fields.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/internal/candidates.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::ThrowsInputError;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(StrictNumbers, DecimalNumbersAndInfNanAreRead) {
  const std::vector<std::pair<std::string, double>> good = {
      {"1", 1.0},          {"-1.5", -1.5},
      {"+2", 2.0},         {".5", 0.5},
      {"5.", 5.0},         {"1e-3", 1e-3},
      {"2E+2", 200.0},     {"inf", INFINITY},
      {"-Inf", -INFINITY}, {"Infinity", INFINITY}};
  for (const auto& [text, want] : good) {
    double v = 0.0;
    EXPECT_TRUE(internal::ParseDouble(text, &v)) << text;
    EXPECT_EQ(v, want) << text;
  }
  double v = 0.0;
  EXPECT_TRUE(internal::ParseDouble("nan", &v) && std::isnan(v));
  EXPECT_TRUE(internal::ParseDouble("-NaN", &v) && std::isnan(v));
}

TEST(StrictNumbers, HexFloatsAndOtherStrtodFormsAreRefused) {
  // strtod reads each of these ("0x1p3" as 8); no format of lrfcal writes
  // them, so each was a silent guess.
  for (const std::string text :
       {"0x1p3", "0X10", "-0x1.8p1", "nan(1)", " 1", "1 ", "1e", "e5", ".", "+",
        "-", "1e+", "1.2.3", "infx", "0x", "1e400"}) {
    double v = 0.0;
    EXPECT_FALSE(internal::ParseDouble(text, &v)) << "'" << text << "'";
  }
}

TEST(StrictNumbers, EveryReaderRefusesAHexFloat) {
  std::istringstream scans("scan,angle_deg,range_m\n0,0,0x1p3\n");
  EXPECT_TRUE(
      ThrowsInputError([&] { ParseScans(scans, "s.csv"); },
                       {"s.csv:2:", "range_m '0x1p3' is not a number"}));
  std::istringstream laser(
      "angle_min,angle_increment,range_min,range_max,ranges\n"
      "0,0.1,0,10,1,0x1p3\n");
  EXPECT_TRUE(
      ThrowsInputError([&] { ParseLaserScanCsv(laser, "l.csv"); },
                       {"l.csv:2:", "range 1 '0x1p3' is not a number"}));
  std::istringstream model(
      "fov_deg: 0x1p7\nstd_m: 0.05\nmax_range_m: 4\nmin_range_m: 0.02\n"
      "linear_resolution_m: 0.001\nangular_resolution_deg: 0.5\n");
  EXPECT_TRUE(
      ThrowsInputError([&] { ParseSensorModel(model, "m.yaml"); },
                       {"m.yaml:1:", "fov_deg '0x1p7' is not a number"}));
}

// rostopic's columns ranges0..ranges4, with 'header' for the ranges' names.
Scans ParseLaser(const std::string& header, const std::string& row) {
  std::istringstream in(header + "\n" + row + "\n");
  return ParseLaserScanCsv(in, "scan.csv");
}

TEST(StrictLaserScanCsv, AGapInTheRangeColumnsIsAnError) {
  // ranges2 left out: the reader used beams 0-1 and ignored 3 and 4.
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ParseLaser(
            "angle_min,angle_increment,range_min,range_max,ranges0,"
            "ranges1,ranges3,ranges4",
            "0,0.1,0,10,1,2,3,4");
      },
      {"scan.csv:1:", "column 'ranges2' is missing: ranges0 to ranges4"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ParseLaser(
            "angle_min,angle_increment,range_min,range_max,ranges1,"
            "ranges2",
            "0,0.1,0,10,1,2");
      },
      {"scan.csv:1:", "column 'ranges0' is missing"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ParseLaser(
            "angle_min,angle_increment,range_min,range_max,ranges0,"
            "ranges1,intensities0,intensities2",
            "0,0.1,0,10,1,2,5,5");
      },
      {"scan.csv:1:", "column 'intensities1' is missing"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ParseLaser(
            "angle_min,angle_increment,range_min,range_max,ranges0,"
            "ranges01",
            "0,0.1,0,10,1,2");
      },
      {"scan.csv:1:", "column 'ranges01' is not one of ranges0, ranges1"}));
  // Complete, the columns are read in index order.
  const Scans scans = ParseLaser(
      "angle_min,angle_increment,range_min,range_max,ranges0,ranges1,ranges2,"
      "intensities0,intensities1,intensities2",
      "0,0.5,0,10,1,2,3,7,7,7");
  EXPECT_EQ(scans[0].ranges_m, (std::vector<double>{1, 2, 3}));
}

TEST(StrictLaserScanCsv, AColumnNamedTwiceIsAnError) {
  // The first angle_min won.
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ParseLaser(
            "angle_min,angle_increment,range_min,range_max,angle_min,"
            "ranges",
            "0,0.1,0,10,1,1,2");
      },
      {"scan.csv:1:", "column 'angle_min' appears twice (columns 1 and 5)"}));
  // rostopic's "field." prefix names the same column.
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ParseLaser(
            "field.angle_min,angle_increment,range_min,range_max,"
            "angle_min,ranges",
            "0,0.1,0,10,1,1,2");
      },
      {"column 'angle_min' appears twice"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        ParseLaser(
            "angle_min,angle_increment,range_min,range_max,ranges0,"
            "ranges",
            "0,0.1,0,10,1,1");
      },
      {"scan.csv:1:", "both a column 'ranges' and ranges0"}));
}

// The message said a whole number was none: the limit is the problem.
TEST(StrictLimits, ASensorModelsFovBelowTheFinestResolutionNamesTheFov) {
  std::istringstream in(
      "fov_deg: 1e-9\nstd_m: 0.05\nmax_range_m: 4\nmin_range_m: 0.02\n"
      "linear_resolution_m: 0.001\nangular_resolution_deg: 0.5\n");
  try {
    ParseSensorModel(in, "m.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    // Was "angular_resolution_deg: must be in [0.001, 1e-09]", an empty range.
    EXPECT_EQ(std::string(e.what()),
              "m.yaml:1: fov_deg: must be in [0.001, 360], is 1e-9");
  }
}

// Scans of 'model' at 'pose' in the room (test::RoomMap), 'sweeps' of them.
// Scenario A's guess of (x, y, theta).
InitialGuess FullGuess(double x, double y, double theta_deg) {
  InitialGuess guess;
  guess.x = x;
  guess.y = y;
  guess.theta_rad = DegToRad(theta_deg);
  return guess;
}

Scans RoomScans(const SensorModel& model, int sweeps) {
  SimulatorOptions options;
  options.num_scans = sweeps;
  return Simulate(test::RoomMap(), Pose2(4, 3, DegToRad(30)), model, options);
}

TEST(StrictSensorModel, ReturnsBelowTheMinRangeAreNoReturns) {
  const SensorModel model = SensorModel::Urg04lx();  // min range 20 mm
  Scans scans = RoomScans(SensorModel::Sim180(), 10);
  // The URG's error codes: 1-19 "mm" on beams 0-9 of every sweep.
  for (Scan& s : scans) {
    for (int i = 0; i < 10; ++i) s.ranges_m[i] = 0.001 * (i + 1);
  }
  const PreprocessedScan p = Preprocess(scans, model, PreprocessOptions());
  EXPECT_EQ(p.returns_below_min_range, 100);
  for (double r : p.ranges_m) EXPECT_GE(r, model.min_range_m);
  const std::vector<std::string> warnings = ScanModelWarnings(scans, model);
  ASSERT_FALSE(warnings.empty());
  EXPECT_TRUE(Contains(warnings[0], "100 of "));
  EXPECT_TRUE(Contains(warnings[0],
                       " returns lie below the min range 0.02 m of sensor "
                       "model 'urg04lx': taken as no return"))
      << warnings[0];
}

TEST(StrictSensorModel, FarReturnsBeyondTheModelsMaxRangeAreTold) {
  const Scans scans = RoomScans(SensorModel::Sim180(), 5);
  // The right model: nothing to say.
  EXPECT_TRUE(ScanModelWarnings(scans, SensorModel::Sim180()).empty());
  // The URG reaches 4 m; most of the room lies farther.
  const std::vector<std::string> warnings =
      ScanModelWarnings(scans, SensorModel::Urg04lx());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(Contains(warnings[0],
                       "lie beyond the max range 4 m of sensor "
                       "model 'urg04lx'"))
      << warnings[0];
  EXPECT_TRUE(Contains(warnings[0], "another sensor model?")) << warnings[0];
  // A few spurious far returns (0.5% of them) are no sign of a wrong model.
  SensorModel longer = SensorModel::Sim180();
  Scans few = scans;
  int changed = 0;
  const int valid = [&] {
    int n = 0;
    for (const Scan& s : few) n += s.NumValid();
    return n;
  }();
  for (Scan& s : few) {
    for (double& r : s.ranges_m) {
      if (Scan::IsValidRange(r) && changed < valid / 200) {
        r = 150.0;
        ++changed;
      }
    }
  }
  EXPECT_TRUE(ScanModelWarnings(few, longer).empty());
}

TEST(StrictSensorModel, CalibrateNotesAWrongModel) {
  const Scans scans = RoomScans(SensorModel::Sim180(), 5);
  const CalibrationResult result =
      Calibrate(test::RoomMap(), scans, SensorModel::Urg04lx(),
                FullGuess(4.2, 2.8, 28.0), CalibrationSettings());
  bool noted = false;
  for (const std::string& note : result.notes) {
    noted = noted || Contains(note, "beyond the max range 4 m");
    // No note reads a negative share.
    EXPECT_FALSE(std::regex_search(note, std::regex("-[0-9.]+%"))) << note;
  }
  EXPECT_TRUE(noted);
}

// The room's walls (about 10 m across) as if drawn in other units and read
// as metres: scaled by 'factor'.
Map ScaledRoom(double factor) {
  std::vector<Segment> walls = test::RoomMap().segments();
  for (Segment& w : walls) {
    w.a *= factor;
    w.b *= factor;
  }
  return Map(walls);
}

// Issue 15: a map whose size disagrees with the scans' ranges by orders of
// magnitude is told, naming the override.
TEST(MapScale, AMapInTheWrongUnitsIsToldFromTheScans) {
  const Scans scans = RoomScans(SensorModel::Sim180(), 2);
  // In metres, and a site of walls 100 times the room: nothing to say.
  EXPECT_TRUE(MapScaleWarnings(scans, test::RoomMap().bounds()).empty());
  EXPECT_TRUE(MapScaleWarnings(scans, ScaledRoom(100.0).bounds()).empty());
  // Millimetres read as metres: 1000 times too wide.
  const std::vector<std::string> wide =
      MapScaleWarnings(scans, ScaledRoom(1000.0).bounds());
  ASSERT_EQ(wide.size(), 1u);
  EXPECT_TRUE(Contains(wide[0], "wrong map units?")) << wide[0];
  EXPECT_TRUE(Contains(wide[0], "--map_units=m|mm|cm|in|ft")) << wide[0];
  // Metres read as centimetres: a map a hundredth of the returns.
  const std::vector<std::string> narrow =
      MapScaleWarnings(scans, ScaledRoom(0.01).bounds());
  ASSERT_EQ(narrow.size(), 1u);
  EXPECT_TRUE(Contains(narrow[0], "times the scans' median return"))
      << narrow[0];
  // No return, nothing to compare.
  Scans none = scans;
  for (Scan& s : none) {
    for (double& r : s.ranges_m) r = std::nan("");
  }
  EXPECT_TRUE(MapScaleWarnings(none, ScaledRoom(1000.0).bounds()).empty());
}

TEST(MapScale, CalibrateNotesAMapInTheWrongUnits) {
  const Scans scans = RoomScans(SensorModel::Sim180(), 2);
  // The pose guessed in the map's units (without a guess the global search
  // over 12 km refuses its raster: an InputError, which the CLI prints after
  // this warning).
  const CalibrationResult result =
      Calibrate(ScaledRoom(1000.0), scans, SensorModel::Sim180(),
                FullGuess(4000.0, 3000.0, 30.0), CalibrationSettings());
  EXPECT_FALSE(result.IsUsable());
  bool noted = false;
  for (const std::string& note : result.notes) {
    noted = noted || Contains(note, "wrong map units?");
  }
  EXPECT_TRUE(noted);
}

// The fall-back note once printed "-86% of the beams on walls": inliers
// minus beams through walls, which counts a beam that is both twice. Each
// beam is now tested for both at once.
TEST(StrictNotes, ExplainedBeamsAreCountedBeamByBeam) {
  const MapIndex index(test::RoomMap(), MapIndexOptions());
  // From (3, 7) facing down: both beams end on the south wall (inliers),
  // and both cross the diagonal wall (2, 5)-(4, 6.5) on their way.
  const std::vector<Eigen::Vector2d> down = {{7.0, 0.0}, {7.0, 0.01}};
  const std::vector<double> radius = {0.15, 0.15};
  const TruncatedError e = TruncatedErrorStats(down, Pose2(3, 7, DegToRad(-90)),
                                               index, 0.25, true, &radius);
  EXPECT_EQ(e.through_walls, 2);
  EXPECT_EQ(e.explained, 0);
  // From (1, 4) facing +x: one on the east wall, one 1 m short of it.
  const std::vector<Eigen::Vector2d> east = {{11.0, 0.0}, {10.0, 0.0}};
  const TruncatedError clear =
      TruncatedErrorStats(east, Pose2(1, 4, 0), index, 0.25, true, &radius);
  EXPECT_EQ(clear.through_walls, 0);
  EXPECT_EQ(clear.explained, 1);
}

TEST(StrictNotes, ACandidatesExplainedShareIsAShare) {
  // A map with the room's diagonal wall moved: many beams end near a wall
  // beyond one they cross.
  const Scans scans = RoomScans(SensorModel::Sim180(), 3);
  const Map moved = [] {
    std::vector<Segment> walls = test::RoomMap().segments();
    walls.back() = {Eigen::Vector2d(5, 1), Eigen::Vector2d(7, 2.5)};
    return Map(walls);
  }();
  const CalibrationResult result =
      Calibrate(moved, scans, SensorModel::Sim180(), InitialGuess(),
                CalibrationSettings());
  ASSERT_FALSE(result.candidates.empty());
  for (const RefinedCandidate& c : result.candidates) {
    EXPECT_GE(c.explained_fraction, 0.0);
    EXPECT_LE(c.explained_fraction, c.inlier_fraction + 1e-12);
    EXPECT_GE(c.explained_fraction + 1e-12,
              c.inlier_fraction - c.through_wall_fraction);
  }
  for (const std::string& note : result.notes) {
    EXPECT_FALSE(std::regex_search(note, std::regex("-[0-9.]+%"))) << note;
  }
}

TEST(CliArgs, AFlagGivenTwiceWarnsNamingTheValueUsed) {
  const cli::ParsedFlags parsed = cli::ParseFlagArgs(
      {"--x=1", "--resume", "--x=2", "--y=3", "--y=4", "--y=5"},
      [](const std::string& name) { return name == "resume"; });
  ASSERT_TRUE(parsed.error.empty()) << parsed.error;
  ASSERT_EQ(parsed.flags.size(), 6u);
  EXPECT_EQ(parsed.flags[1].name, "resume");
  EXPECT_EQ(parsed.flags[1].value, "true");
  EXPECT_EQ(parsed.warnings,
            (std::vector<std::string>{
                "--x given twice; the last value '2' is used",
                "--y given 3 times; the last value '5' is used"}));
  EXPECT_TRUE(cli::ParseFlagArgs({"--x=1", "--y=2"}, [](const std::string&) {
                return false;
              }).warnings.empty());
  EXPECT_EQ(cli::ParseFlagArgs({"--x=1", "seven"},
                               [](const std::string&) { return false; })
                .error,
            "unexpected argument 'seven' (flags are --name=value)");
}

TEST(CliArgs, NumbersOfGflagsFlagsAreDecimalAndFinite) {
  // gflags reads 0x1p3 as 8, "nan" and "inf" as themselves, 0x10 as 16.
  for (const std::string value : {"0x1p3", "nan", "inf", "-inf", "1e400"}) {
    EXPECT_FALSE(cli::FlagValueProblem("double", value).empty()) << value;
  }
  EXPECT_EQ(cli::FlagValueProblem("double", "0x1p3"),
            "'0x1p3' is not a finite decimal number");
  for (const std::string value : {"0x10", "1e3", "1.0", "", "-", " 3"}) {
    EXPECT_FALSE(cli::FlagValueProblem("int32", value).empty()) << value;
    EXPECT_FALSE(cli::FlagValueProblem("uint64", value).empty()) << value;
  }
  EXPECT_EQ(cli::FlagValueProblem("double", "-2.5e-3"), "");
  EXPECT_EQ(cli::FlagValueProblem("int32", "-4"), "");
  EXPECT_FALSE(cli::FlagValueProblem("uint64", "-4").empty());
  EXPECT_EQ(cli::FlagValueProblem("string", "0x1p3"), "");
}

TEST(CliArgs, APoseIsFiniteAndWithinTheLimits) {
  const Pose2 pose = cli::ParsePose("pose", "1,-2,450");
  EXPECT_EQ(pose.x(), 1.0);
  EXPECT_EQ(pose.y(), -2.0);
  EXPECT_NEAR(pose.theta(), DegToRad(90), 1e-12);
  // 1e308 deg overflowed to an infinite angle: "-nan deg", exit 0.
  EXPECT_TRUE(
      ThrowsInputError([] { cli::ParsePose("pose", "0,0,1e308"); },
                       {"--pose: heading 1e+308 deg is beyond +-10000 deg"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { cli::ParsePose("pose", "2e8,0,0"); },
      {"--pose: X = 2e+08 m is beyond the maps' +-100000000 m"}));
  EXPECT_TRUE(ThrowsInputError([] { cli::ParsePose("truth", "0,0,nan"); },
                               {"--truth: 'nan' is not a finite number"}));
  // getline dropped the empty last part: "1,2,3," was a pose.
  EXPECT_TRUE(ThrowsInputError([] { cli::ParsePose("pose", "1,2,3,"); },
                               {"--pose: want X,Y,THETA_DEG, got '1,2,3,'"}));
  EXPECT_TRUE(ThrowsInputError([] { cli::ParsePose("pose", "0x1p3,0,0"); },
                               {"'0x1p3' is not a finite number"}));
  EXPECT_TRUE(ThrowsInputError([] { cli::HeadingRad("theta_deg", 2e4); },
                               {"--theta_deg: heading 20000 deg"}));
}

TEST(CliArgs, GuessStdAndSweepCounts) {
  const cli::GuessStd std = cli::ParseGuessStd("0.5,4");
  EXPECT_EQ(std.position_m, 0.5);
  EXPECT_NEAR(std.heading_rad, DegToRad(4), 1e-15);
  EXPECT_TRUE(ThrowsInputError([] { cli::ParseGuessStd("2,10,"); },
                               {"--guess_std: want two positive numbers"}));
  // fuzz/cli_args_fuzzer: 1e308 deg made an infinite heading std, 1e-320
  // deg a zero one in radians; 1e-300 m made the guess infinitely sure.
  EXPECT_TRUE(ThrowsInputError([] { cli::ParseGuessStd("77,1e308"); },
                               {"--guess_std: '77,1e308' is outside [1e-06, "
                                "1000000] m, [1e-06, 10000] deg"}));
  EXPECT_TRUE(ThrowsInputError([] { cli::ParseGuessStd("2,1e-320"); },
                               {"--guess_std: '2,1e-320' is outside"}));
  EXPECT_TRUE(ThrowsInputError([] { cli::ParseGuessStd("1e-300,10"); },
                               {"--guess_std: '1e-300,10' is outside"}));
  EXPECT_EQ(cli::ParseSweepCount("scans", "100", "simulate"), 100);
  // The message gave only the lower bound; 2e6 is a whole number >= 1.
  EXPECT_TRUE(ThrowsInputError(
      [] { cli::ParseSweepCount("scans", "2e6", "crlb"); },
      {"--scans: crlb wants a whole number of sweeps from 1 to 1000000, got "
       "'2e6'"}));
  EXPECT_TRUE(
      ThrowsInputError([] { cli::ParseSweepCount("scans", "2.5", "simulate"); },
                       {"simulate wants a whole number of sweeps"}));
}

}  // namespace
}  // namespace lrfcal
