// Calibrate on inputs that are legal but hostile (issue 14): guesses that
// are no numbers, scans of another building, an upside-down sensor, a glass
// wall's constant far beam, maps that give a fit nothing to start from.
// Each case once crashed, exited 2 for a failed fit, or gave a silent wrong
// pose.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/map.h"
#include "core/simulator.h"
#include "solver_test_helpers.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

Map ShippedMap(const std::string& name) {
  return LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/" + name);
}

Scans Sweeps(const Map& map, const Pose2& pose, int sweeps, uint64_t seed) {
  SimulatorOptions options;
  options.num_scans = sweeps;
  options.seed = seed;
  return Simulate(map, pose, SensorModel::Sim180(), options);
}

// What an upside-down sensor records: the range of the beam at angle a
// arrives labelled -a (the sensor's angles run clockwise in the map).
Scans Mirrored(Scans scans) {
  for (Scan& scan : scans) {
    std::reverse(scan.ranges_m.begin(), scan.ranges_m.end());
  }
  return scans;
}

TEST(Calibrate, AGuessThatIsNoNumberIsBadInput) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Scans scans = Sweeps(map, Pose2(3, 2, 0.5), 1, 1);
  const double inf = std::numeric_limits<double>::infinity();
  for (const double theta : {inf, -inf, std::nan(""), 1e308, -1e308}) {
    InitialGuess guess = test::GuessAt(Pose2(3, 2, 0.5));
    guess.theta_rad = theta;
    EXPECT_TRUE(test::ThrowsInputError(
        [&] {
          Calibrate(index, scans, SensorModel::Sim180(), guess,
                    CalibrationSettings());
        },
        {"initial guess", "is not a heading"}))
        << theta;
  }
  for (const double x : {inf, std::nan("")}) {
    InitialGuess guess = test::GuessAt(Pose2(3, 2, 0.5));
    guess.x = x;
    EXPECT_TRUE(test::ThrowsInputError(
        [&] {
          Calibrate(index, scans, SensorModel::Sim180(), guess,
                    CalibrationSettings());
        },
        {"initial guess", "x = ", "is not a number"}))
        << x;
  }
  // Twenty turns is still a heading (within kMaxHeadingDeg).
  InitialGuess turns = test::GuessAt(Pose2(3, 2, 0.5));
  turns.theta_rad = 0.5 + 2.0 * M_PI * 20.0;
  const CalibrationResult r = Calibrate(index, scans, SensorModel::Sim180(),
                                        turns, CalibrationSettings());
  EXPECT_TRUE(test::PosesNear(Pose2(3, 2, 0.5), r.pose, 0.05, 0.01));
}

TEST(Calibrate, NoMappedWallWithinReachOfTheGuessIsNoWallsInView) {
  // Two walls 400 m apart: the guess between them lies inside the map's
  // bounds but over the sensor's 100 m max range (and 3 guess stds) from
  // either, so nothing the scans hold can be on this map.
  const Map map({Segment{{0, 0}, {1, 0}}, Segment{{400, 0}, {401, 0}}});
  const MapIndex index(map, MapIndexOptions());
  const Scans scans = Sweeps(test::RoomMap(), Pose2(3, 2, 0.5), 1, 1);
  const CalibrationResult r =
      Calibrate(index, scans, SensorModel::Sim180(),
                test::GuessAt(Pose2(200, 0, 0.5)), CalibrationSettings());
  EXPECT_EQ(r.status, CalibrationStatus::kNoWallsInView);
  EXPECT_NE(r.reason.find("no mapped wall within 106.0 m"), std::string::npos)
      << r.reason;
}

TEST(Calibrate, AMapThatEnclosesNoPlaceIsAFailedFitNotBadInput) {
  // One wall, no guess: the walls are in view of the scans, but no search
  // finds a position inside walls to start from. That is a fit that fails
  // (the CLI's exit 1, with the reason), not unusable input.
  const Map map({Segment{{0, 0}, {10, 0}}});
  const MapIndex index(map, MapIndexOptions());
  const Scans scans = Sweeps(map, Pose2(5, 3, -M_PI / 2), 1, 1);
  const CalibrationResult r = Calibrate(index, scans, SensorModel::Sim180(),
                                        InitialGuess(), CalibrationSettings());
  EXPECT_NE(r.status, CalibrationStatus::kNoWallsInView) << r.reason;
  EXPECT_NE(r.status, CalibrationStatus::kOk) << r.reason;
}

TEST(Calibrate, ScansOfAnotherBuildingAreNeverUsable) {
  // Scans of the basement against the asymmetric hall, with scenario A
  // guesses in the hall, and the other way round: every pose found is on
  // the wrong building, so none may be usable.
  const Map hall = ShippedMap("asymmetric.csv");
  const Map basement = ShippedMap("iter_basement.csv");
  const MapIndex hall_index(hall, MapIndexOptions());
  const MapIndex basement_index(basement, MapIndexOptions());
  const Pose2 in_hall[] = {Pose2(75, 0, M_PI / 2), Pose2(50, 5, M_PI)};
  const Pose2 in_basement[] = {Pose2(33.75, 1, M_PI / 2),
                               Pose2(40, 8, M_PI / 4)};
  for (int i = 0; i < 2; ++i) {
    const CalibrationResult on_hall =
        Calibrate(hall_index, Sweeps(basement, in_basement[i], 10, 3),
                  SensorModel::Sim180(), test::GuessAt(in_hall[i]),
                  CalibrationSettings());
    EXPECT_FALSE(on_hall.IsUsable()) << on_hall.pose.ToString();
    const CalibrationResult on_basement = Calibrate(
        basement_index, Sweeps(hall, in_hall[i], 10, 3), SensorModel::Sim180(),
        test::GuessAt(in_basement[i]), CalibrationSettings());
    EXPECT_FALSE(on_basement.IsUsable()) << on_basement.pose.ToString();
  }
}

TEST(Calibrate, AnUpsideDownSensorIsFlaggedAndFoundWhenMirrored) {
  const Map hall = ShippedMap("asymmetric.csv");
  const MapIndex index(hall, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  for (const Pose2& truth : {Pose2(75, 0, M_PI / 2), Pose2(20, 10, 0)}) {
    const Scans scans = Mirrored(Sweeps(hall, truth, 10, 3));
    const test::PredictedStd limit = test::PredictPoseStd(hall, truth, model);
    // The guess is the truth itself: the unmirrored beams still fit nowhere
    // near it, which must be said, and the note names the way out.
    const CalibrationResult plain = Calibrate(
        index, scans, model, test::GuessAt(truth), CalibrationSettings());
    EXPECT_FALSE(plain.IsUsable()) << plain.pose.ToString();
    EXPECT_TRUE(std::any_of(plain.notes.begin(), plain.notes.end(),
                            [](const std::string& note) {
                              return note.find("--mirrored") !=
                                     std::string::npos;
                            }))
        << truth.ToString();
    CalibrationSettings options;
    options.mirrored = true;
    const CalibrationResult mirrored =
        Calibrate(index, scans, model, test::GuessAt(truth), options);
    EXPECT_TRUE(mirrored.IsUsable()) << mirrored.reason;
    // 10 averaged sweeps: 4 stds of the averaged fit.
    EXPECT_TRUE(test::PosesNear(truth, mirrored.pose,
                                4 * limit.position_m / std::sqrt(10.0),
                                4 * limit.heading_rad / std::sqrt(10.0)));
  }
}

TEST(Calibrate, OneBeamReadingFarInEverySweepDoesNotFailTheFit) {
  // A glass pane: one beam of 361 passes it and reads 99.9 m in every
  // sweep, so averaging keeps it. One beam is 0.3% of the scan; a test on
  // the inliers must not call that a bad fit.
  const Map hall = ShippedMap("asymmetric.csv");
  const MapIndex index(hall, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(75, 0, M_PI / 2);
  Scans scans = Sweeps(hall, truth, 100, 5);
  for (Scan& scan : scans) scan.ranges_m[180] = 99.9;
  const CalibrationResult r =
      Calibrate(index, scans, model, test::GuessAt(Pose2(73.55, -5.28, 1.274)),
                CalibrationSettings());
  EXPECT_TRUE(r.IsUsable()) << r.reason;
  const test::PredictedStd limit = test::PredictPoseStd(hall, truth, model);
  EXPECT_TRUE(test::PosesNear(truth, r.pose, 4 * limit.position_m / 10.0,
                              4 * limit.heading_rad / 10.0));
}

}  // namespace
}  // namespace lrfcal
