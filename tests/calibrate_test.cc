#include "solvers/calibrate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/internal/map_dxf.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "solver_test_helpers.h"
#include "solvers/internal/calibration_settings.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

InitialGuess Guess(std::optional<double> x, std::optional<double> y,
                   std::optional<double> theta_deg) {
  InitialGuess g;
  g.x = x;
  g.y = y;
  if (theta_deg) g.theta_rad = DegToRad(*theta_deg);
  return g;
}

TEST(ScenarioOf, WhichPartsAreGivenPickTheScenario) {
  EXPECT_EQ(ScenarioOf(Guess(1, 2, 3)), Scenario::kA);
  EXPECT_EQ(ScenarioOf(Guess(1, 2, {})), Scenario::kB);
  EXPECT_EQ(ScenarioOf(Guess({}, {}, 3)), Scenario::kC);
  EXPECT_EQ(ScenarioOf(Guess({}, {}, {})), Scenario::kD);
  // A lone coordinate is no position.
  EXPECT_EQ(ScenarioOf(Guess(1, {}, 3)), Scenario::kC);
  EXPECT_EQ(ScenarioOf(Guess({}, 2, {})), Scenario::kD);
}

TEST(Calibrate, ForcedMethodNeedsItsPartOfTheGuess) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Scans scans =
      Simulate(map, Pose2(3, 2, 0), SensorModel::Sim180(), SimulatorOptions());
  CalibrationSettings options;
  options.method = Method::kSweep;
  EXPECT_TRUE(test::ThrowsInputError(
      [&] {
        Calibrate(index, scans, SensorModel::Sim180(), Guess({}, {}, 10),
                  options);
      },
      {"'sweep' needs x and y"}));
  options.method = Method::kVoting;
  EXPECT_TRUE(test::ThrowsInputError(
      [&] {
        Calibrate(index, scans, SensorModel::Sim180(), Guess(3, 2, {}),
                  options);
      },
      {"'voting' needs theta"}));
}

// One Calibrator per map serves many sensors, from several threads at
// once: each call gives what a one-shot calibration of the same sensor
// gives, to the bit, and two calibrators with other options share one
// index.
TEST(Calibrator, ServesManySensorsOnItsMapAsOneShotCallsDo) {
  const Map map = test::RoomMap();
  const SensorModel model = SensorModel::Sim180();
  const std::vector<Pose2> truths = {Pose2(3, 2, 0.5), Pose2(6, 4, -2.0),
                                     Pose2(9, 3, 2.5), Pose2(2, 5, 1.0)};
  std::vector<Scans> scans;
  for (size_t i = 0; i < truths.size(); ++i) {
    SimulatorOptions sim;
    sim.seed = 11 + i;
    scans.push_back(Simulate(map, truths[i], model, sim));
  }
  const Calibrator calibrator(map, CalibrationSettings());
  EXPECT_GT(calibrator.index_seconds(), 0.0);
  std::vector<CalibrationResult> together(truths.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < truths.size(); ++i) {
    threads.emplace_back([&, i] {
      together[i] = calibrator.Calibrate(scans[i], model, Guess({}, {}, {}));
    });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < truths.size(); ++i) {
    const CalibrationResult alone = Calibrate(
        map, scans[i], model, Guess({}, {}, {}), CalibrationSettings());
    EXPECT_EQ(together[i].pose.x(), alone.pose.x()) << i;
    EXPECT_EQ(together[i].pose.y(), alone.pose.y()) << i;
    EXPECT_EQ(together[i].pose.theta(), alone.pose.theta()) << i;
    EXPECT_EQ(together[i].status, alone.status) << i;
    EXPECT_EQ(together[i].candidates.size(), alone.candidates.size()) << i;
    // The one-shot call also timed building the index.
    ASSERT_FALSE(alone.timings.empty());
    EXPECT_EQ(alone.timings.front().stage, "map_index");
  }
  CalibrationSettings paper;
  paper.icp.correspondence = paper.refiner.residual =
      Correspondence::kSampledPoint;
  const auto index = std::make_shared<const MapIndex>(map, MapIndexOptions());
  const Calibrator ours(index, CalibrationSettings()), papers(index, paper);
  EXPECT_EQ(&ours.index(), &papers.index());
  EXPECT_EQ(ours.index_seconds(), 0.0);
  const CalibrationResult a =
      ours.Calibrate(scans[0], model, Guess({}, {}, {}));
  EXPECT_EQ(a.pose.x(), together[0].pose.x());
  const CalibrationResult b =
      papers.Calibrate(scans[0], model, Guess(3.4, 1.7, 36));
  ASSERT_TRUE(b.IsUsable()) << b.reason;
  EXPECT_TRUE(
      test::PosesNear(truths[0], b.pose, 4 * b.std.x_m, 4 * b.std.theta_rad));
}

// A drawing in a national grid's coordinates (this offset is a
// Gauss-Krueger easting with its zone prefix, as in GDAL's test file
// closed_polyline_with_bulge.dxf): the same scans give the pose of the same
// map near its origin, moved by the offset. In map coordinates the
// kd-tree's floats would be 4 m apart there: the paper's sampled-point
// matching then found no usable pose.
TEST(Calibrate, SurveyCoordinatesGiveThePoseOfTheSameMapNearItsOrigin) {
  const Eigen::Vector2d offset(40585286.3, 3434013.3);
  const Map local = test::RoomMap();
  const Map survey = local.Translated(offset);
  const MapIndex local_index(local, MapIndexOptions());
  const MapIndex survey_index(survey, MapIndexOptions());
  EXPECT_TRUE(local_index.origin().isZero());
  // The walls' median midpoint to the kilometre.
  EXPECT_EQ(survey_index.origin(), Eigen::Vector2d(40585000, 3434000));

  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(3, 2, 0.5);
  SimulatorOptions sim;
  sim.num_scans = 5;
  const Scans scans = Simulate(local, truth, model, sim);
  CalibrationSettings paper;
  paper.icp.correspondence = Correspondence::kSampledPoint;
  paper.refiner.residual = Correspondence::kSampledPoint;
  for (const CalibrationSettings& options : {CalibrationSettings(), paper}) {
    // Exact wall points make the two frames' fits equal to rounding; the
    // samples of the two maps round differently, and so may match other
    // samples: within a std then.
    const double tolerance =
        options.icp.correspondence == Correspondence::kSegment ? 0.01 : 1.0;
    for (const InitialGuess& guess :
         {Guess(3.4, 1.7, RadToDeg(0.5) + 8), Guess({}, {}, {})}) {
      InitialGuess moved = guess;
      if (moved.x) *moved.x += offset.x();
      if (moved.y) *moved.y += offset.y();
      const CalibrationResult near =
          Calibrate(local_index, scans, model, guess, options);
      const CalibrationResult far =
          Calibrate(survey_index, scans, model, moved, options);
      ASSERT_TRUE(near.IsUsable()) << near.reason;
      ASSERT_TRUE(far.IsUsable()) << far.reason;
      ASSERT_TRUE(near.covariance_valid);
      EXPECT_TRUE(test::PosesNear(truth, near.pose, 4 * near.std.x_m,
                                  4 * near.std.theta_rad));
      EXPECT_NEAR(far.pose.x() - offset.x(), near.pose.x(),
                  tolerance * near.std.x_m);
      EXPECT_NEAR(far.pose.y() - offset.y(), near.pose.y(),
                  tolerance * near.std.y_m);
      EXPECT_NEAR(far.pose.theta(), near.pose.theta(),
                  tolerance * near.std.theta_rad);
      EXPECT_NEAR(far.std.x_m, near.std.x_m, 0.1 * near.std.x_m);
      // The candidates are in map coordinates too.
      ASSERT_FALSE(far.candidates.empty());
      EXPECT_NEAR(far.candidates[0].pose.x(), far.pose.x(), 1e-6);
    }
  }
  // A guess off the map is told in map coordinates, not the index's.
  EXPECT_TRUE(test::ThrowsInputError(
      [&] {
        Calibrate(survey_index, scans, model,
                  Guess(offset.x() + 3000, offset.y(), 0), paper);
      },
      {"x, y = (4.05883e+07, 3.43401e+06)", "(4.05853e+07..4.05853e+07"}));
}

// A row of 20 identical rooms (repeated bays): scenario D cannot tell them
// apart, and its list must hold every room's pose, the truth's among them,
// though the global search keeps 8 candidates at first.
TEST(Calibrate, EveryOneOfManyIdenticalRoomsIsListed) {
  constexpr int kRooms = 20;
  const Map room = test::RoomMap();
  std::vector<Segment> walls;
  for (int k = 0; k < kRooms; ++k) {
    const Map moved = room.Translated(Eigen::Vector2d(20.0 * k, 0.0));
    walls.insert(walls.end(), moved.segments().begin(), moved.segments().end());
  }
  const Map row(walls);
  const MapIndex index(row, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 in_room(3, 2, 0.5);
  const int truth_room = 13;
  SimulatorOptions sim;
  sim.num_scans = 3;
  const Scans scans = Simulate(
      row, Pose2(in_room.x() + 20.0 * truth_room, in_room.y(), in_room.theta()),
      model, sim);
  CalibrationSettings options;
  options.num_threads = 2;
  const CalibrationResult r =
      Calibrate(index, scans, model, Guess({}, {}, {}), options);
  EXPECT_EQ(r.status, CalibrationStatus::kAmbiguous) << r.reason;
  for (int k = 0; k < kRooms; ++k) {
    const Pose2 there(in_room.x() + 20.0 * k, in_room.y(), in_room.theta());
    EXPECT_TRUE(std::any_of(r.candidates.begin(), r.candidates.end(),
                            [&](const RefinedCandidate& c) {
                              return test::PosesNear(there, c.pose, 0.05, 0.01);
                            }))
        << "room " << k;
  }
}

TEST(Calibrate, InARoundRoomTheHeadingIsReportedUnknown) {
  // A 6 m round room as a CAD program draws it (one CIRCLE): from off its
  // centre the beams fix the distance to the centre, never the turn about
  // it. The fit converges on the chords; the verdict must say degenerate.
  std::istringstream dxf(
      "0\nSECTION\n2\nENTITIES\n0\nCIRCLE\n10\n0\n20\n0\n40\n6\n"
      "0\nENDSEC\n0\nEOF\n");
  const Map round = ParseDxfMap(dxf, "round.dxf", DxfOptions(), nullptr);
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(2.5, -1.0, DegToRad(35));
  SimulatorOptions sim;
  sim.num_scans = 5;
  const Scans scans = Simulate(round, truth, model, sim);
  const CalibrationResult r = Calibrate(
      round, scans, model, Guess(2.45, -1.05, RadToDeg(truth.theta()) + 1.0),
      CalibrationSettings());
  EXPECT_EQ(r.status, CalibrationStatus::kDegenerate) << r.reason;
  EXPECT_NE(r.reason.find("theta_deg"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.IsUsable());
  // Nor does its std claim the heading the chords' corners seem to fix.
  EXPECT_TRUE(std::isinf(r.std.theta_rad)) << RadToDeg(r.std.theta_rad);
  // Wherever on the family it stopped, it is as far from the centre as the
  // truth (the component the beams do fix), within the range noise.
  EXPECT_NEAR(r.pose.translation().norm(), truth.translation().norm(),
              10 * model.std_m);
}

TEST(Calibrate, AGuessFarOutsideTheMapIsBadInput) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Scans scans = Simulate(map, Pose2(3, 2, 0.5), SensorModel::Sim180(),
                               SimulatorOptions());
  // Millimetres for metres: 3000, 2000 is kilometres off a 12 m room.
  EXPECT_TRUE(test::ThrowsInputError(
      [&] {
        Calibrate(index, scans, SensorModel::Sim180(), Guess(3000, 2000, 0.5),
                  CalibrationSettings());
      },
      {"initial guess", "outside the map's bounds"}));
  // A guess a few metres off the walls is still a guess.
  const CalibrationResult r =
      Calibrate(index, scans, SensorModel::Sim180(), Guess(-2.0, 2.0, 0.5),
                CalibrationSettings());
  EXPECT_TRUE(test::PosesNear(Pose2(3, 2, 0.5), r.pose, 0.05, 0.01));
}

TEST(GuessOutsideMap, SaysWhyAGuessIsNoGuess) {
  const Map map = test::RoomMap();  // (0, 0) to (12, 9)
  EXPECT_EQ(GuessOutsideMap(map, Guess(-5, 4, {})), "");
  EXPECT_EQ(GuessOutsideMap(map, Guess(1e7, {}, {})), "");  // no position
  EXPECT_NE(GuessOutsideMap(map, Guess(1e7, 0, 0))
                .find("x, y = (1e+07, 0) lies 9999988.0 m outside"),
            std::string::npos);
  EXPECT_EQ(GuessOutsideMap(map, Guess(NAN, 0, {})),
            "the guess's x = nan is not a number");
}

TEST(Calibrate, BeamsThatMissEveryWallAreABadFit) {
  // Scans taken in a room, calibrated against a map of a single wall, 3 m
  // behind the guessed pose: a wall is in view, the fit fails (a guess
  // farther off is bad input).
  const Map room = test::RoomMap();
  const Scans scans =
      Simulate(room, Pose2(3, 2, 0), SensorModel::Sim180(), SimulatorOptions());
  const Map far_wall({Segment{{500, 500}, {501, 500}}});
  const MapIndex index(far_wall, MapIndexOptions());
  const CalibrationResult result =
      Calibrate(index, scans, SensorModel::Sim180(),
                Guess(500.5, 503, M_PI / 2), CalibrationSettings());
  EXPECT_FALSE(result.converged);
  EXPECT_NE(result.reason.find("near a wall"), std::string::npos)
      << result.reason;
  EXPECT_TRUE(result.bad_fit);
  EXPECT_EQ(result.status, CalibrationStatus::kBadFit);
  EXPECT_FALSE(result.IsUsable());
}

TEST(InitialGuess, ItsStdsMustBePositive) {
  InitialGuess g = Guess(3, 2, 0);
  std::string error;
  EXPECT_TRUE(g.IsValid(&error));
  g.position_std_m = 0.0;
  EXPECT_FALSE(g.IsValid(&error));
  EXPECT_NE(error.find("position std"), std::string::npos) << error;
  g.position_std_m = 1.0;
  g.heading_std_rad = NAN;
  EXPECT_FALSE(g.IsValid(&error));
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Scans scans =
      Simulate(map, Pose2(3, 2, 0), SensorModel::Sim180(), SimulatorOptions());
  EXPECT_TRUE(test::ThrowsInputError(
      [&] {
        Calibrate(index, scans, SensorModel::Sim180(), g,
                  CalibrationSettings());
      },
      {"initial guess", "heading std"}));
}

// Scans with some beams on unmapped objects (a crate, people): each hit
// 'fraction' of the beams ends 'short_m' nearer than the wall.
Scans WithClutter(Scans scans, double fraction, double short_m, uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (Scan& scan : scans) {
    for (double& range : scan.ranges_m) {
      if (std::isfinite(range) && uniform(random) < fraction) {
        range = std::max(0.2, range - short_m * (0.5 + uniform(random)));
      }
    }
  }
  return scans;
}

TEST(Calibrate, BeamsOnUnmappedObjectsAreNoBadFit) {
  // A third of the beams on things the map lacks lifts e_pp far over 10
  // sigma (the paper's bad-fit test); the beams that do end on walls fit
  // at the sensor's noise, and the verdict says so.
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Pose2 truth(3, 2, 0.3);
  const SensorModel model = SensorModel::Sim180();
  const Scans scans =
      WithClutter(Simulate(map, truth, model, SimulatorOptions()), 0.3, 2.0, 7);
  const CalibrationResult r =
      Calibrate(index, scans, model, Guess(3.3, 2.2, RadToDeg(0.3) + 5), {});
  EXPECT_GT(r.rms_error_m, 10.0 * model.std_m);
  EXPECT_FALSE(r.bad_fit) << r.reason;
  EXPECT_EQ(r.status, CalibrationStatus::kOk) << r.reason;
  EXPECT_TRUE(r.IsUsable());
  // One sweep of 50 mm beams: the inliers measure about that.
  EXPECT_NEAR(r.noise.estimated_m, model.std_m, 0.3 * model.std_m);
  EXPECT_DOUBLE_EQ(r.noise.map_m, 0.0);  // a drawing, taken as built
  EXPECT_TRUE(test::PosesNear(truth, r.pose, 0.05, DegToRad(0.5)));
}

TEST(Calibrate, AMapThatDoesNotMatchIsABadFit) {
  // Scans of the room, calibrated on a triangular hall: no pose puts half
  // the beams on its walls.
  const Map room = test::RoomMap();
  const Map map({Segment{{0, 0}, {20, 0}}, Segment{{20, 0}, {10, 17}},
                 Segment{{10, 17}, {0, 0}}});
  const MapIndex index(map, MapIndexOptions());
  const Scans scans = Simulate(room, Pose2(3, 2, 0.3), SensorModel::Sim180(),
                               SimulatorOptions());
  const CalibrationResult r =
      Calibrate(index, scans, SensorModel::Sim180(),
                Guess(3.9, 2.6, RadToDeg(0.3)), CalibrationSettings());
  EXPECT_TRUE(r.bad_fit);
  EXPECT_EQ(r.status, CalibrationStatus::kBadFit) << r.reason;
  EXPECT_NE(r.reason.find("bad fit"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.IsUsable());
}

TEST(Calibrate, BeamsSeenThroughAMappedWallAreABadFit) {
  // The map has a wall across the room that the world lacks, right in
  // front of the sensor: a third of the beams would pass through it. Light
  // does not, so the map does not match, however well the rest fits.
  const Map room = test::RoomMap();
  std::vector<Segment> walls = room.segments();
  walls.push_back({{6, 0.5}, {6, 7.5}});
  const Map map(walls);
  const MapIndex index(map, MapIndexOptions());
  const Scans scans = Simulate(room, Pose2(3, 2, 0.0), SensorModel::Sim180(),
                               SimulatorOptions());
  CalibrationSettings options;
  options.method = Method::kIcp;  // the fit at the truth, no search
  const CalibrationResult r =
      Calibrate(index, scans, SensorModel::Sim180(), Guess(3, 2, 0), options);
  EXPECT_EQ(r.status, CalibrationStatus::kBadFit) << r.reason;
  EXPECT_NE(r.reason.find("pass through walls"), std::string::npos) << r.reason;
}

TEST(Calibrate, TheMapsStdWidensThePosesStd) {
  // 100 averaged sweeps fix the pose to a fraction of a millimetre against
  // an exact map; against walls each off by 3 cm (one std) the pose is as
  // unsure as those walls: a few centimetres over the handful of walls in
  // view, never the beams' millimetre.
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Pose2 truth(3, 2, 0.3);
  SimulatorOptions sim;
  sim.num_scans = 100;
  const Scans scans = Simulate(map, truth, SensorModel::Sim180(), sim);
  const InitialGuess guess = Guess(3.1, 2.1, RadToDeg(0.3) + 2);
  CalibrationSettings exact;
  const CalibrationResult a =
      Calibrate(index, scans, SensorModel::Sim180(), guess, exact);
  CalibrationSettings surveyed;
  surveyed.map_std_m = 0.03;
  const CalibrationResult b =
      Calibrate(index, scans, SensorModel::Sim180(), guess, surveyed);
  ASSERT_TRUE(a.covariance_valid && b.covariance_valid);
  EXPECT_EQ(a.status, CalibrationStatus::kOk) << a.reason;
  EXPECT_EQ(b.status, CalibrationStatus::kOk) << b.reason;
  const double std_a = std::hypot(a.std.x_m, a.std.y_m);
  const double std_b = std::hypot(b.std.x_m, b.std.y_m);
  EXPECT_LT(std_a, 0.002);
  // The room shows about 9 surfaces: 3 cm over sqrt(9) per direction at
  // the least.
  EXPECT_GT(std_b, 0.01);
  EXPECT_LT(std_b, 0.06);
  EXPECT_DOUBLE_EQ(b.noise.map_m, 0.03);
  EXPECT_NEAR(b.noise.ExpectedM(), std::hypot(b.noise.model_m, 0.03), 1e-12);
}

TEST(Calibrate, ABestFitFarOutsideTheGuessIsFlagged) {
  // The sensor is 3 m from where it is said to be within 0.5 m: the fit
  // finds it, but a pose 6 stds from the guess is no silent answer.
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Pose2 truth(3, 2, 0.3);
  const Scans scans =
      Simulate(map, truth, SensorModel::Sim180(), SimulatorOptions());
  InitialGuess guess = Guess(5.5, 3.5, RadToDeg(0.3));
  guess.position_std_m = 0.5;
  const CalibrationResult r = Calibrate(index, scans, SensorModel::Sim180(),
                                        guess, CalibrationSettings());
  EXPECT_TRUE(test::PosesNear(truth, r.pose, 0.05, DegToRad(0.5)));
  EXPECT_EQ(r.status, CalibrationStatus::kAmbiguous) << r.reason;
  EXPECT_NE(r.reason.find("stds from the guess"), std::string::npos)
      << r.reason;
  EXPECT_FALSE(r.IsUsable());
  // With the default std (2 m) the same guess is a guess, and the pose ok.
  guess.position_std_m = 2.0;
  const CalibrationResult ok = Calibrate(index, scans, SensorModel::Sim180(),
                                         guess, CalibrationSettings());
  EXPECT_TRUE(test::PosesNear(truth, ok.pose, 0.05, DegToRad(0.5)));
  EXPECT_EQ(ok.status, CalibrationStatus::kOk) << ok.reason;
}

TEST(StatusName, NamesEveryStatus) {
  EXPECT_STREQ(StatusName(CalibrationStatus::kOk), "ok");
  EXPECT_STREQ(StatusName(CalibrationStatus::kBadFit), "bad_fit");
  EXPECT_STREQ(StatusName(CalibrationStatus::kNoWallsInView),
               "no_walls_in_view");
  EXPECT_STREQ(StatusName(CalibrationStatus::kNotConverged), "not_converged");
}

bool HasStage(const CalibrationResult& r, const std::string& stage) {
  for (const StageTime& t : r.timings) {
    if (t.stage == stage) return true;
  }
  return false;
}

class DispatcherTest : public ::testing::Test {
 protected:
  DispatcherTest()
      : map_(test::RoomMap()),
        index_(map_, MapIndexOptions()),
        model_(SensorModel::Sim180()),
        truth_(8.3, 2.7, DegToRad(140.0)),
        limit_(test::PredictPoseStd(map_, truth_, model_)) {
    SimulatorOptions sim;
    sim.seed = 21;
    scans_ = Simulate(map_, truth_, model_, sim);
  }

  CalibrationResult Run(
      const InitialGuess& guess,
      const CalibrationSettings& options = CalibrationSettings()) {
    return Calibrate(index_, scans_, model_, guess, options);
  }

  bool Right(const CalibrationResult& r) const {
    return test::PosesNear(truth_, r.pose, 4 * limit_.position_m,
                           4 * limit_.heading_rad);
  }

  Map map_;
  MapIndex index_;
  SensorModel model_;
  Pose2 truth_;
  test::PredictedStd limit_;
  Scans scans_;
};

TEST_F(DispatcherTest, EachSubsetOfTheGuessRunsItsScenario) {
  struct Expect {
    InitialGuess guess;
    Scenario scenario;
    const char* stage;  // the initialiser the scenario starts with
  };
  const std::vector<Expect> cases = {
      {Guess(9.5, 2.0, 128), Scenario::kA, "icp"},
      {Guess(9.5, 2.0, {}), Scenario::kB, "sweep"},
      {Guess({}, {}, 128), Scenario::kC, "bnb"},
      {Guess({}, {}, {}), Scenario::kD, "vertex"},
  };
  for (const Expect& e : cases) {
    const CalibrationResult r = Run(e.guess);
    EXPECT_EQ(r.scenario, e.scenario);
    EXPECT_TRUE(HasStage(r, e.stage)) << e.stage;
    EXPECT_TRUE(Right(r)) << ScenarioName(e.scenario);
    EXPECT_TRUE(r.converged) << r.reason;
    EXPECT_FALSE(r.ambiguous);
    ASSERT_FALSE(r.candidates.empty());
    // The winner heads the candidate list, and the list is best first.
    EXPECT_EQ(r.candidates[0].pose.x(), r.pose.x());
    for (size_t i = 1; i < r.candidates.size(); ++i) {
      EXPECT_GE(r.candidates[i].score, r.candidates[i - 1].score);
    }
  }
}

TEST_F(DispatcherTest, ALoneCoordinateCountsAsUnknownPositionAndIsNoted) {
  const CalibrationResult r = Run(Guess(9.5, {}, 128));
  EXPECT_EQ(r.scenario, Scenario::kC);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("lone coordinate"), std::string::npos)
      << r.notes[0];
  EXPECT_TRUE(Right(r));
}

TEST_F(DispatcherTest, ForcedMethodRunsAlone) {
  CalibrationSettings options;
  options.method = Method::kGrid;
  const CalibrationResult r = Run(Guess(9.5, 2.0, 128), options);
  EXPECT_EQ(r.scenario, Scenario::kA);
  EXPECT_TRUE(HasStage(r, "grid"));
  EXPECT_FALSE(HasStage(r, "icp"));
  EXPECT_TRUE(Right(r));
}

TEST(Dispatcher, ScenarioDFallsBackToGlobalSearchWithoutCorners) {
  // An egg-shaped room of 36 walls, r = 6 + cos(a): every turn is about 10
  // degrees, no corner sharp enough for the vertex method, so D goes on to
  // the global branch and bound. Only mirror-symmetric, so the pose is
  // unique, though the room turned by one wall fits nearly as well.
  std::vector<Segment> walls;
  const int sides = 36;
  auto at = [](double a) {
    const double r = 6.0 + std::cos(a);
    return Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
  };
  for (int k = 0; k < sides; ++k) {
    walls.push_back({at(2 * M_PI * k / sides), at(2 * M_PI * (k + 1) / sides)});
  }
  const Map map(walls);
  const MapIndex index(map, MapIndexOptions());
  const Pose2 truth(1.0, -0.5, DegToRad(60.0));
  const Scans scans =
      Simulate(map, truth, SensorModel::Sim180(), SimulatorOptions());
  const CalibrationResult r =
      Calibrate(index, scans, SensorModel::Sim180(), Guess({}, {}, {}),
                CalibrationSettings());
  EXPECT_TRUE(HasStage(r, "vertex"));
  EXPECT_TRUE(HasStage(r, "bnb_global"));
  EXPECT_TRUE(std::any_of(r.notes.begin(), r.notes.end(), [](const auto& n) {
    return n.find("fell back to bnb") != std::string::npos;
  }));
  // The room turned by one wall's 10 degrees (and shifted a little) fits
  // within the noise too (the scores tie): the best is the truth.
  EXPECT_TRUE(test::PosesNear(truth, r.pose, 0.03, DegToRad(0.3)));
}

TEST_F(DispatcherTest, SameResultForAnyThreadCount) {
  CalibrationSettings one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const CalibrationResult a = Run(Guess({}, {}, {}), one);
  const CalibrationResult b = Run(Guess({}, {}, {}), two);
  EXPECT_EQ(a.pose.x(), b.pose.x());
  EXPECT_EQ(a.pose.y(), b.pose.y());
  EXPECT_EQ(a.pose.theta(), b.pose.theta());
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].score, b.candidates[i].score);
  }
}

// One sweep at a pose on the pillared basement, for the fallbacks from a bad
// full guess.
class BasementFallbackTest : public ::testing::Test {
 protected:
  BasementFallbackTest()
      : map_(LoadMap(std::string(LRFCAL_SOURCE_DIR) +
                     "/data/maps/iter_basement.csv")),
        index_(map_, MapIndexOptions()),
        truth_(33.75, 1.0, DegToRad(90.0)),
        scans_(Simulate(map_, truth_, SensorModel::Sim180(),
                        SimulatorOptions())) {}

  CalibrationResult Run(const InitialGuess& guess,
                        const CalibrationSettings& options) const {
    return Calibrate(index_, scans_, SensorModel::Sim180(), guess, options);
  }

  Map map_;
  MapIndex index_;
  Pose2 truth_;
  Scans scans_;
};

TEST_F(BasementFallbackTest, BadFullGuessFallsBackAndRecovers) {
  // ICP from this guess (3.9 m and 12 degrees off) ends 5.5 m away with a
  // third of the beams off the walls: the paper's cue to try scenario B.
  CalibrationSettings options;
  options.verify_guess = false;  // so that only a bad fit leads on to B
  const CalibrationResult r = Run(Guess(29.9, 0.4, 102.1), options);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("fell back to sweep"), std::string::npos)
      << r.notes[0];
  EXPECT_TRUE(test::PosesNear(truth_, r.pose, 0.02, DegToRad(0.2)));
  EXPECT_FALSE(r.bad_fit);
}

TEST_F(BasementFallbackTest, AFailedIcpDropsTheHeadingNotThePosition) {
  // The position guessed 0.3 m off, the heading 120 degrees off (12 of its
  // stds): ICP fits badly, and the search around the position must try
  // every heading (A -> B), not only those within the guess's 3 stds (as a
  // search narrowed by the heading, the verification's, would).
  const CalibrationResult r =
      Run(Guess(33.95, 1.2, 210.0), CalibrationSettings());
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("icp ended with bad fit"), std::string::npos)
      << r.notes[0];
  EXPECT_TRUE(HasStage(r, "sweep"));
  EXPECT_FALSE(HasStage(r, "vertex")) << "the search around the guess sufficed";
  EXPECT_TRUE(test::PosesNear(truth_, r.pose, 0.02, DegToRad(0.2)));
}

// Scenario A end to end on the shipped maps, at the paper's true poses.
struct ShippedCase {
  const char* map;
  Pose2 truth;
  Pose2 paper_guess;  // Table 1
};

void PrintTo(const ShippedCase& c, std::ostream* os) { *os << c.map; }

class ShippedMapTest : public ::testing::TestWithParam<ShippedCase> {
 protected:
  ShippedMapTest()
      : map_(LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/" +
                     GetParam().map)),
        index_(map_, MapIndexOptions()),
        model_(SensorModel::Sim180()),
        limit_(test::PredictPoseStd(map_, GetParam().truth, model_)) {}

  CalibrationResult Run(const Pose2& guess, int sweeps, uint64_t seed) const {
    SimulatorOptions sim;
    sim.num_scans = sweeps;
    sim.seed = seed;
    const Scans scans = Simulate(map_, GetParam().truth, model_, sim);
    return Calibrate(index_, scans, model_,
                     Guess(guess.x(), guess.y(), RadToDeg(guess.theta())),
                     CalibrationSettings());
  }

  Map map_;
  MapIndex index_;
  SensorModel model_;
  test::PredictedStd limit_;
};

TEST_P(ShippedMapTest, PaperGuessOneSweepIsAtTheStatisticalLimit) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const CalibrationResult r = Run(GetParam().paper_guess, 1, seed);
    EXPECT_TRUE(r.converged) << r.reason;
    EXPECT_FALSE(r.bad_fit);
    EXPECT_EQ(r.scenario, Scenario::kA);
    // 4 predicted standard deviations: fails by chance about once in 10^4.
    EXPECT_TRUE(test::PosesNear(GetParam().truth, r.pose, 4 * limit_.position_m,
                                4 * limit_.heading_rad));
    // One sweep's residuals are the sensor's noise: RMS near sigma.
    EXPECT_LT(r.rms_error_m, model_.std_m * 1.2);
  }
}

TEST_P(ShippedMapTest, HundredSweepsAveragedShrinkTheError) {
  const CalibrationResult r = Run(GetParam().paper_guess, 100, 42);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_EQ(r.preprocessed.num_sweeps, 100);
  // Averaging 100 sweeps divides the std by ~10.
  EXPECT_TRUE(test::PosesNear(GetParam().truth, r.pose, 0.4 * limit_.position_m,
                              0.4 * limit_.heading_rad));
  EXPECT_LT(r.rms_error_m, model_.std_m * 0.2);
}

TEST_P(ShippedMapTest, GuessesOffByPaperMagnitudesConvergeOrSayTheyDidNot) {
  // Guesses 1-5 m and 10-17 degrees off, as in Table 1. ICP is local: where
  // it lands in another minimum, the paper's test (e_pp over 10 sigma) must
  // say so. A wrong pose that looks right would be the failure.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Pose2& truth = GetParam().truth;
  int right = 0;
  const int trials = 20;
  for (int k = 0; k < trials; ++k) {
    const double distance = 1.0 + 4.0 * u(rng), direction = 2 * M_PI * u(rng);
    const double turn = DegToRad(10.0 + 7.0 * u(rng)) * (u(rng) < 0.5 ? -1 : 1);
    const Pose2 guess(truth.x() + distance * std::cos(direction),
                      truth.y() + distance * std::sin(direction),
                      truth.theta() + turn);
    const CalibrationResult r = Run(guess, 1, 200 + k);
    const bool near = test::PosesNear(truth, r.pose, 4 * limit_.position_m,
                                      4 * limit_.heading_rad);
    right += near ? 1 : 0;
    EXPECT_TRUE(near || r.bad_fit)
        << "silent wrong pose from guess " << guess.ToString() << ": "
        << r.pose.ToString() << ", e_pp " << r.rms_error_m;
  }
  // ICP alone is right from 100% of such guesses on the asymmetric map and
  // 61% on the pillared basement (measured over 200); the fallbacks and the
  // search around the guess recover the others.
  EXPECT_GE(right, trials - 1);
}

TEST_P(ShippedMapTest, ScenariosBCDFromThePapersPartialGuesses) {
  SimulatorOptions sim;
  sim.seed = 5;
  const Scans scans = Simulate(map_, GetParam().truth, model_, sim);
  const Pose2& g = GetParam().paper_guess;
  for (const InitialGuess& guess :
       {Guess(g.x(), g.y(), {}), Guess({}, {}, RadToDeg(g.theta())),
        Guess({}, {}, {})}) {
    const CalibrationResult r =
        Calibrate(index_, scans, model_, guess, CalibrationSettings());
    EXPECT_TRUE(test::PosesNear(GetParam().truth, r.pose, 4 * limit_.position_m,
                                4 * limit_.heading_rad))
        << "scenario " << ScenarioName(r.scenario);
    EXPECT_TRUE(r.converged) << r.reason;
    EXPECT_FALSE(r.ambiguous || r.bad_fit);
  }
}

// A third of the beams on an unmapped box (as in the ICP and refiner
// tests): the default loss recovers the pose within the noise of the beams
// left, the paper's method end to end (plain ICP, least squares) does not.
TEST(Calibrate, DefaultLossIgnoresAThirdOfTheBeamsOnAnUnmappedBox) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(3.0, 2.0, DegToRad(50.0));
  const Map world =
      test::WithBox(map, Eigen::Vector2d(3.8, 3.3), Eigen::Vector2d(0.6, 0.6));
  const double on_box = test::FractionOfBeamsOn(
      world, static_cast<int>(map.segments().size()), truth, model);
  const test::PredictedStd limit = test::PredictPoseStd(map, truth, model);
  const double position_tolerance =
      4.0 * limit.position_m / std::sqrt(1.0 - on_box);
  const double heading_tolerance =
      4.0 * limit.heading_rad / std::sqrt(1.0 - on_box);
  const Pose2 start = Pose2(0.4, -0.3, DegToRad(5.0)) * truth;
  const InitialGuess guess =
      Guess(start.x(), start.y(), RadToDeg(start.theta()));
  CalibrationSettings paper;
  UseLoss(LossType::kNone, &paper);
  EXPECT_EQ(paper.icp.trim_sigmas, 0.0);
  for (uint64_t seed = 1; seed <= 2; ++seed) {
    SimulatorOptions sim;
    sim.seed = seed;
    const Scans scans = Simulate(world, truth, model, sim);
    const CalibrationResult r =
        Calibrate(index, scans, model, guess, CalibrationSettings());
    EXPECT_TRUE(
        test::PosesNear(truth, r.pose, position_tolerance, heading_tolerance));
    EXPECT_EQ(r.method, "icp");
    const CalibrationResult p = Calibrate(index, scans, model, guess, paper);
    EXPECT_GT(ComparePoses(truth, p.pose).position_m, 10 * position_tolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Maps, ShippedMapTest,
    ::testing::Values(ShippedCase{"asymmetric.csv",
                                  Pose2(75.0, 0.0, DegToRad(90.0)),
                                  Pose2(73.55, -5.28, DegToRad(73.0))},
                      ShippedCase{"iter_basement.csv",
                                  Pose2(33.75, 1.0, DegToRad(90.0)),
                                  Pose2(32.75, 2.0, DegToRad(80.0))}),
    [](const ::testing::TestParamInfo<ShippedCase>& info) {
      std::string name = info.param.map;
      return name.substr(0, name.find('.'));
    });

}  // namespace
}  // namespace lrfcal

namespace lrfcal {
namespace {

TEST(Calibrate, ARealDrawingOfNestedMirroredBlocksInScenarioD) {
  // BricsCAD's nested, mirrored and rotated INSERTs (ezdxf's example file,
  // tests/data/realfiles/README.md): simulate on the walls read, calibrate
  // with no guess, and recover the pose within 4 stds of the averaged fit.
  const Map map = LoadMap(std::string(LRFCAL_SOURCE_DIR) +
                          "/tests/data/realfiles/"
                          "ezdxf__insert_bricscad_level_1.dxf");
  const MapIndex index(map, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(5.0, 5.0, DegToRad(30.0));
  SimulatorOptions sim;
  sim.num_scans = 10;
  sim.seed = 4;
  const Scans scans = Simulate(map, truth, model, sim);
  const CalibrationResult r =
      Calibrate(index, scans, model, InitialGuess(), CalibrationSettings());
  ASSERT_TRUE(r.IsUsable()) << r.reason;
  const test::PredictedStd limit = test::PredictPoseStd(map, truth, model);
  EXPECT_TRUE(test::PosesNear(truth, r.pose,
                              4 * limit.position_m / std::sqrt(10.0),
                              4 * limit.heading_rad / std::sqrt(10.0)));
}

// A real sweep (Intel Research Lab, sweep 145 of the field study at seed 13,
// tests/data/field/) whose guess, 0.3 m and 10 degrees off, leads ICP into
// a local minimum 28 cm from the recorded pose, with 43% of the beams
// through walls. The search around the guess then finds the true optimum
// within 0.5 m of it; kept as "the same pose found again", the worse one hid
// it, and scenario A fell back to the global search and a place 17 m away.
// The pose must be the recorded one within the field study's "right" (10 cm,
// 2 degrees: the reference is SLAM-corrected, good to a few cm).
TEST(Calibrate, ABetterFitNearAnIcpLocalMinimumReplacesIt) {
  const std::string dir = std::string(LRFCAL_SOURCE_DIR) + "/tests/data/field/";
  const Map map = LoadMap(dir + "intel_145_map.csv");
  const MapIndex index(map, MapIndexOptions());
  const Scans scans = LoadScans(dir + "intel_145_scan.csv");
  const SensorModel model = LoadSensorModel(std::string(LRFCAL_SOURCE_DIR) +
                                            "/data/sensors/sick_lms200.yaml");
  const Pose2 recorded(5.48857, -19.2185, DegToRad(-178.79866));
  InitialGuess guess;
  guess.x = 5.212393332;
  guess.y = -19.33646236;
  guess.theta_rad = DegToRad(-168.5783577);
  guess.position_std_m = 0.40;
  guess.heading_std_rad = DegToRad(10.4);
  // The local minimum is there: ICP alone stops in it.
  CalibrationSettings icp_only;
  icp_only.method = Method::kIcp;
  icp_only.verify_guess = false;
  const CalibrationResult stuck =
      Calibrate(index, scans, model, guess, icp_only);
  EXPECT_GT(ComparePoses(stuck.pose, recorded).position_m, 0.2);
  const CalibrationResult r =
      Calibrate(index, scans, model, guess, CalibrationSettings());
  ASSERT_TRUE(r.IsUsable()) << r.reason;
  const PoseError e = ComparePoses(r.pose, recorded);
  EXPECT_LT(e.position_m, 0.10);
  EXPECT_LT(e.heading_rad, DegToRad(2.0));
}

}  // namespace
}  // namespace lrfcal
