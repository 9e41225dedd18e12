#include "solvers/monitor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/internal/statistics.h"
#include "core/simulator.h"
#include "solver_test_helpers.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

// The chi-square survival function against its closed forms and tables.
TEST(ChiSquareSurvival, MatchesKnownQuantiles) {
  // The 1% points of chi-square with 1..5 degrees of freedom.
  const double upper_1pc[] = {6.6349, 9.2103, 11.3449, 13.2767, 15.0863};
  for (int dof = 1; dof <= 5; ++dof) {
    EXPECT_NEAR(internal::ChiSquareSurvival(upper_1pc[dof - 1], dof), 0.01,
                1e-5)
        << dof;
  }
  EXPECT_NEAR(internal::ChiSquareSurvival(2.0, 2), std::exp(-1.0), 1e-15);
  EXPECT_EQ(internal::ChiSquareSurvival(0.0, 3), 1.0);
}

class CheckPoseTest : public ::testing::Test {
 protected:
  CheckPoseTest()
      : map_(test::RoomMap()),
        model_(SensorModel::Sim180()),
        calibrator_(map_, CalibrationOptions()),
        truth_(3.0, 2.0, DegToRad(50.0)) {}

  Scans Sweeps(const Map& world, const Pose2& pose, uint64_t seed) const {
    SimulatorOptions sim;
    sim.num_scans = 10;
    sim.seed = seed;
    return Simulate(world, pose, model_, sim);
  }

  // A calibration of 10 sweeps at the truth, as its report would keep it.
  EarlierCalibration Earlier(uint64_t seed) const {
    const CalibrationResult r = calibrator_.Calibrate(
        Sweeps(map_, truth_, seed), model_, test::GuessAt(truth_));
    EXPECT_TRUE(r.IsUsable()) << r.reason;
    EXPECT_TRUE(r.covariance_valid);
    return {r.pose, r.covariance, r.preprocessed.num_sweeps};
  }

  Map map_;
  SensorModel model_;
  Calibrator calibrator_;
  Pose2 truth_;
};

// At the 1% level an unmoved sensor is called moved in 1% of checks: of 20,
// three or more would happen with a chance of 0.1% (binomial).
TEST_F(CheckPoseTest, AnUnmovedSensorHasNotMoved) {
  int alarms = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const CheckResult r = CheckPose(
        calibrator_, Sweeps(map_, truth_, 100 + seed), model_, Earlier(seed));
    EXPECT_NE(r.moved, Moved::kCannotTell) << r.reason;
    EXPECT_EQ(r.dof, 3);
    EXPECT_GE(r.p_value, 0.0);
    EXPECT_LE(r.p_value, 1.0);
    alarms += r.moved == Moved::kYes;
    EXPECT_LT(r.changed_fraction, 0.05) << r.reason;
  }
  EXPECT_LE(alarms, 2);
}

// A move ten times the shift's std is found every time, and estimated
// within 4 of its stds.
TEST_F(CheckPoseTest, AMovedSensorHasMoved) {
  const Pose2 moved(truth_.x() + 0.03, truth_.y() - 0.02,
                    truth_.theta() + DegToRad(0.5));
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const CheckResult r = CheckPose(
        calibrator_, Sweeps(map_, moved, 200 + seed), model_, Earlier(seed));
    EXPECT_EQ(r.moved, Moved::kYes) << r.reason;
    EXPECT_LT(r.p_value, 0.01);
    EXPECT_NEAR(r.shift(0), 0.03, 4.0 * r.shift_std.x_m);
    EXPECT_NEAR(r.shift(1), -0.02, 4.0 * r.shift_std.y_m);
    EXPECT_NEAR(r.shift(2), DegToRad(0.5), 4.0 * r.shift_std.theta_rad);
    // Its beams fit at the new pose, not at the old one.
    EXPECT_LT(r.changed_fraction, 0.05);
    EXPECT_GT(r.unexplained_at_earlier_fraction, r.changed_fraction);
  }
}

// A box the map lacks in front of the sensor is a changed scene, not a
// moved sensor: its beams are unexplained at both poses, the rest fit where
// they were.
TEST_F(CheckPoseTest, ANewObjectIsNoMove) {
  const Map world =
      test::WithBox(map_, Eigen::Vector2d(4.5, 3.5), Eigen::Vector2d(0.4, 0.4));
  const double on_box = test::FractionOfBeamsOn(
      world, static_cast<int>(map_.segments().size()), truth_, model_);
  ASSERT_GT(on_box, 0.1);
  int alarms = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const CheckResult r = CheckPose(
        calibrator_, Sweeps(world, truth_, 300 + seed), model_, Earlier(seed));
    EXPECT_NE(r.moved, Moved::kCannotTell) << r.reason;
    alarms += r.moved == Moved::kYes;
    EXPECT_NEAR(r.changed_fraction, on_box, 0.05);
  }
  EXPECT_LE(alarms, 1);
}

// Between two long parallel walls a shift along them does not show: the
// check cannot tell, and says which direction it cannot see.
TEST(CheckPoseCorridor, AMoveAlongACorridorCannotBeTold) {
  const Map corridor({{Eigen::Vector2d(-100, 0), Eigen::Vector2d(100, 0)},
                      {Eigen::Vector2d(-100, 2), Eigen::Vector2d(100, 2)}});
  const SensorModel model = SensorModel::Sim180();
  const Calibrator calibrator(corridor, CalibrationOptions());
  const Pose2 truth(0.0, 0.8, DegToRad(60.0));
  SimulatorOptions sim;
  sim.num_scans = 10;
  EarlierCalibration earlier;
  earlier.pose = truth;
  earlier.num_sweeps = 10;
  const Pose2 moved(0.3, 0.8, truth.theta());
  const CheckResult r = CheckPose(
      calibrator, Simulate(corridor, moved, model, sim), model, earlier);
  EXPECT_EQ(r.moved, Moved::kCannotTell) << r.reason;
  EXPECT_EQ(r.dof, 2);
  EXPECT_FALSE(std::isfinite(r.shift_std.x_m));
  EXPECT_NE(r.reason.find("would not show"), std::string::npos) << r.reason;
  // Across the corridor the same move is seen.
  const Pose2 across(0.0, 0.85, truth.theta());
  const CheckResult a = CheckPose(
      calibrator, Simulate(corridor, across, model, sim), model, earlier);
  EXPECT_EQ(a.moved, Moved::kYes) << a.reason;
}

TEST(CheckOptions, RefusesALevelOutsideZeroToOne) {
  CheckOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.level = 1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("level"), std::string::npos);
}

}  // namespace
}  // namespace lrfcal
