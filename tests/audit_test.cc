// AuditMap (solvers/monitor.h): walls that disagree with what the sensors
// see, each found by a test at a stated false-alarm rate.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/internal/statistics.h"
#include "core/simulator.h"
#include "solver_test_helpers.h"
#include "solvers/monitor.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

TEST(BinomialSurvival, MatchesItsSums) {
  // P(X >= 1) = 1 - (1 - p)^n; P(X >= n) = p^n.
  EXPECT_NEAR(internal::BinomialSurvival(1, 20, 0.05), 1.0 - std::pow(0.95, 20),
              1e-12);
  EXPECT_NEAR(internal::BinomialSurvival(20, 20, 0.05), std::pow(0.05, 20),
              1e-30);
  EXPECT_EQ(internal::BinomialSurvival(0, 20, 0.05), 1.0);
  EXPECT_EQ(internal::BinomialSurvival(21, 20, 0.05), 0.0);
  // Large n stays finite: the mean's tail is about a half.
  const double half = internal::BinomialSurvival(50000, 1000000, 0.05);
  EXPECT_GT(half, 0.4);
  EXPECT_LT(half, 0.6);
}

// A sim180 sensor of 100 sweeps of 'world' at 'truth'.
AuditedSensor SimulatedSensor(const Map& world, const Pose2& truth,
                              uint64_t seed, const std::string& name) {
  SimulatorOptions sim;
  sim.num_scans = 100;
  sim.seed = seed;
  AuditedSensor sensor;
  sensor.name = name;
  sensor.model = SensorModel::Sim180();
  sensor.scans = Simulate(world, truth, sensor.model, sim);
  sensor.pose = truth;
  return sensor;
}

// The sensors calibrated on 'drawn' from their poses (the audit runs after a
// calibration), then audited with it.
AuditResult CalibrateThenAudit(const Map& drawn,
                               std::vector<AuditedSensor> sensors) {
  const Calibrator calibrator(drawn, CalibrationOptions());
  for (AuditedSensor& sensor : sensors) {
    sensor.pose =
        calibrator
            .Calibrate(sensor.scans, sensor.model, test::GuessAt(sensor.pose))
            .pose;
  }
  return AuditMap(calibrator, sensors);
}

// The room of test::RoomMap seen from two sensors of 100 sweeps each.
class AuditTest : public ::testing::Test {
 protected:
  AuditTest() : map_(test::RoomMap()) {}

  std::vector<AuditedSensor> Sensors(const Map& world, uint64_t seed) const {
    return {SimulatedSensor(world, Pose2(3.0, 2.0, DegToRad(50.0)), seed, "s0"),
            SimulatedSensor(world, Pose2(10.0, 6.5, DegToRad(-140.0)), seed + 1,
                            "s1")};
  }

  static const WallAudit* Find(const AuditResult& r, int wall) {
    for (const WallAudit& w : r.walls) {
      if (w.wall == wall) return &w;
    }
    return nullptr;
  }

  Map map_;
};

// A correct map shows no suspect wall, at a run-wise level of 1%: of 5 runs
// two would be called with a chance of 0.1%.
TEST_F(AuditTest, ACorrectMapHasNoSuspectWall) {
  int runs_with_alarm = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const AuditResult r = CalibrateThenAudit(map_, Sensors(map_, 10 * seed));
    int tested = 0, suspects = 0;
    for (const WallAudit& w : r.walls) {
      tested += w.dof > 0;
      suspects += w.suspect;
    }
    EXPECT_GE(tested, 6);
    runs_with_alarm += suspects > 0 || !r.phantom_walls.empty();
    EXPECT_TRUE(r.missing_walls.empty()) << r.missing_walls.size();
    EXPECT_TRUE(r.refits.empty());
  }
  EXPECT_LE(runs_with_alarm, 1);
}

// A wall drawn 50 mm from where it was built is the suspect, its offset
// estimated within 4 of its stds, and the sensors that see it are refitted
// without it.
TEST_F(AuditTest, AShiftedWallIsFoundWithItsOffset) {
  std::vector<Segment> walls = map_.segments();
  // The right wall, x = 12, drawn at x = 12.05: its normal (left of a -> b,
  // a = (12, 0), b = (12, 8)) is -x, so the wall seen lies +50 mm along it.
  walls[1].a.x() += 0.05;
  walls[1].b.x() += 0.05;
  walls[0].b.x() += 0.05;
  walls[2].a.x() += 0.05;
  const Map drawn(walls);
  const AuditResult r = CalibrateThenAudit(drawn, Sensors(map_, 7));
  const WallAudit* right = Find(r, 1);
  ASSERT_NE(right, nullptr);
  EXPECT_TRUE(right->suspect) << right->reason;
  EXPECT_NEAR(right->offset_m, 0.05, 4.0 * right->offset_std_m + 1e-3)
      << right->reason;
  int suspects = 0;
  for (const WallAudit& w : r.walls) suspects += w.suspect;
  EXPECT_EQ(suspects, 1);
  EXPECT_FALSE(r.refits.empty());
}

// A wall the map lacks shows as a missing wall where it stands.
TEST_F(AuditTest, AWallMissingFromTheMapIsFound) {
  std::vector<Segment> walls = map_.segments();
  walls.pop_back();  // the free-standing diagonal wall (2, 5)-(4, 6.5)
  const Map drawn(walls);
  const AuditResult r = CalibrateThenAudit(drawn, Sensors(map_, 3));
  ASSERT_FALSE(r.missing_walls.empty());
  bool found = false;
  for (const MissingWall& m : r.missing_walls) {
    const Eigen::Vector2d mid = 0.5 * (m.segment.a + m.segment.b);
    const SegmentPoint on = ClosestPointOnSegment(map_.segments().back(), mid);
    found |= (on.point - mid).norm() < 0.05;
  }
  EXPECT_TRUE(found);
}

// A wall drawn that was never built: beams pass through it.
TEST_F(AuditTest, AWallNeverBuiltIsAPhantom) {
  std::vector<Segment> walls = map_.segments();
  walls.pop_back();
  const Map world(walls);
  const AuditResult r = CalibrateThenAudit(map_, Sensors(world, 5));
  ASSERT_EQ(r.phantom_walls.size(), 1u);
  EXPECT_EQ(r.phantom_walls[0].wall, 8);
  EXPECT_GT(r.phantom_walls[0].through, r.phantom_walls[0].beams / 2);
}

// The asymmetric map, one sensor of 100 sweeps at 'truth' on 'world',
// calibrated and audited on 'drawn'.
AuditResult AuditOnAsymmetric(const std::vector<Segment>& world,
                              const std::vector<Segment>& drawn,
                              const Pose2& truth) {
  return CalibrateThenAudit(Map(drawn),
                            {SimulatedSensor(Map(world), truth, 1, "s")});
}

std::vector<Segment> AsymmetricWalls() {
  return LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/asymmetric.csv")
      .segments();
}

// Near the top-left corner only the left wall (x = 0) and the niche's back
// (x = -3) fix the sensor's x: with the left wall drawn 50 mm off, the
// calibration follows one of them, and the audit cannot tell which is off.
// It must name the shifted wall (suspect, or the other wall of the suspect)
// and blame no wall without naming it.
TEST(AuditAsymmetric, TwoWallsThatAloneFixAPoseAreNamedTogether) {
  const std::vector<Segment> world = AsymmetricWalls();
  std::vector<Segment> drawn = world;
  const int left = 14;  // 0,16,0,10
  drawn[left].a.x() += 0.05;
  drawn[left].b.x() += 0.05;
  const AuditResult r =
      AuditOnAsymmetric(world, drawn, Pose2(17.377, 15.462, DegToRad(118.489)));
  bool named = false;
  for (const WallAudit& w : r.walls) {
    if (!w.suspect) continue;
    const bool names =
        w.wall == left ||
        std::find(w.confounded_with.begin(), w.confounded_with.end(), left) !=
            w.confounded_with.end();
    EXPECT_TRUE(names) << w.wall << ": " << w.reason;
    named |= names;
  }
  EXPECT_TRUE(named);
}

// A wall missing from the map (the stub at x = 12) whose beams end nearest
// another wall is found as a missing wall, not taken for that wall turned.
TEST(AuditAsymmetric, AMissingWallIsNotItsNeighbourTurned) {
  const std::vector<Segment> world = AsymmetricWalls();
  std::vector<Segment> drawn = world;
  const int stub = 20;  // 12,-0.8,12,5
  drawn.erase(drawn.begin() + stub);
  const AuditResult r =
      AuditOnAsymmetric(world, drawn, Pose2(45.819, 13.274, DegToRad(-87.748)));
  for (const WallAudit& w : r.walls) {
    EXPECT_FALSE(w.suspect) << w.wall << ": " << w.reason;
    if (w.dof > 0) {
      EXPECT_LT(std::abs(w.rotation_rad), 0.2) << w.reason;
    }
  }
  bool found = false;
  for (const MissingWall& m : r.missing_walls) {
    const Eigen::Vector2d mid = 0.5 * (m.segment.a + m.segment.b);
    found |=
        (ClosestPointOnSegment(world[stub], mid).point - mid).norm() < 0.05;
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace lrfcal
