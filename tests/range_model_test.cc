// The sensor's own range error fitted with the pose (issue 18): a bias (and
// a scale) recovered within the stds its fit reports, near its Cramer-Rao
// bound, and a corridor that cannot tell a bias from a position said so.

#include <gtest/gtest.h>

#include <cmath>

#include "core/observability.h"
#include "core/simulator.h"
#include "solver_test_helpers.h"
#include "solvers/calibrate.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

Scans Biased(const Map& map, const Pose2& truth, double bias, double scale,
             uint64_t seed) {
  SimulatorOptions sim;
  sim.num_scans = 100;
  sim.seed = seed;
  sim.range_bias_m = bias;
  sim.range_scale = scale;
  return Simulate(map, truth, SensorModel::Sim180(), sim);
}

TEST(RangeModel, RecoversABiasWithinItsStd) {
  const Map map = test::RoomMap();
  const Pose2 truth(3.0, 2.0, DegToRad(50.0));
  CalibrationOptions options;
  options.estimate_range_bias = true;
  const Calibrator calibrator(map, options);
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const CalibrationResult r =
        calibrator.Calibrate(Biased(map, truth, 0.02, 1.0, seed),
                             SensorModel::Sim180(), test::GuessAt(truth));
    ASSERT_TRUE(r.IsUsable()) << r.reason;
    ASSERT_TRUE(r.range_model.has_value());
    const RangeModelEstimate& m = *r.range_model;
    ASSERT_FALSE(m.degenerate);
    EXPECT_NEAR(m.bias_m, 0.02, 4.0 * m.bias_std_m);
    // 100 sweeps of 50 mm on a dozen walls: a fraction of a millimetre,
    // within a fifth of its bound of the Cramer-Rao bound.
    EXPECT_LT(m.bias_std_m, 1e-3);
    EXPECT_NEAR(m.bias_std_m, m.bias_bound_std_m, 0.2 * m.bias_bound_std_m);
    EXPECT_NEAR(r.pose.x(), truth.x(), 4.0 * r.std.x_m);
    EXPECT_NEAR(r.pose.y(), truth.y(), 4.0 * r.std.y_m);
    EXPECT_NEAR(r.pose.theta(), truth.theta(), 4.0 * r.std.theta_rad);
  }
}

TEST(RangeModel, RecoversABiasAndAScale) {
  const Map map = test::RoomMap();
  const Pose2 truth(4.0, 3.0, DegToRad(-20.0));
  CalibrationOptions options;
  options.estimate_range_scale = true;  // with the bias
  const CalibrationResult r =
      Calibrate(map, Biased(map, truth, -0.015, 1.003, 7),
                SensorModel::Sim180(), test::GuessAt(truth), options);
  ASSERT_TRUE(r.IsUsable()) << r.reason;
  ASSERT_TRUE(r.range_model.has_value());
  const RangeModelEstimate& m = *r.range_model;
  ASSERT_FALSE(m.degenerate);
  ASSERT_TRUE(m.with_scale);
  EXPECT_NEAR(m.bias_m, -0.015, 4.0 * m.bias_std_m);
  EXPECT_NEAR(m.scale, 1.003, 4.0 * m.scale_std);
}

// Between two parallel walls a bias moves both ranges apart alike, which no
// position does, but in a single corridor with the sensor between them a
// bias and the corridor's width trade: the bias is refused, the pose kept.
TEST(RangeModel, ACorridorCannotTellABiasFromThePose) {
  const Map corridor({{Eigen::Vector2d(-100, 0), Eigen::Vector2d(100, 0)},
                      {Eigen::Vector2d(-100, 2), Eigen::Vector2d(100, 2)}});
  const Pose2 truth(0.0, 0.8, DegToRad(60.0));
  CalibrationOptions options;
  options.estimate_range_bias = true;
  const CalibrationResult r =
      Calibrate(corridor, Biased(corridor, truth, 0.0, 1.0, 3),
                SensorModel::Sim180(), test::GuessAt(truth), options);
  ASSERT_TRUE(r.range_model.has_value());
  EXPECT_TRUE(r.range_model->degenerate);
  bool noted = false;
  for (const std::string& note : r.notes)
    noted = noted || note.find("range bias") != std::string::npos;
  EXPECT_TRUE(noted);
}

// The joint information's pose block is the pose's own information.
TEST(RangeModel, InformationExtendsThePosesInformation) {
  const Map map = test::RoomMap();
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(3.0, 2.0, DegToRad(50.0));
  std::vector<double> angles;
  std::vector<int> returns;
  for (int i = 0; i < model.NumBeams(); ++i) {
    angles.push_back(model.BeamAngle(i));
    returns.push_back(10);
  }
  const Eigen::MatrixXd joint =
      RangeModelInformation(map, pose, model, angles, returns, true);
  ASSERT_EQ(joint.rows(), 5);
  const Eigen::Matrix3d own = RangeFisherInformation(map, pose, model, 10);
  EXPECT_LT((joint.topLeftCorner<3, 3>() - own).norm(), 1e-9 * own.norm());
  // A bias is worth one unit of every beam's range information.
  EXPECT_GT(joint(3, 3), 0.0);
}

}  // namespace
}  // namespace lrfcal
namespace lrfcal {
namespace {

// On the basement map a 20 mm bias leaves the plain fit 25 mm off with a
// subset of the beams that agrees with it; a hard cut from there kept that
// subset and found a 4 mm bias. The joint fit's Cauchy phase lets the
// misfit beams pull first (lrfcal_study --name=living, its trial 57).
TEST(RangeModel, FindsTheBiasFromABiasedStart) {
  const Map map =
      LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/iter_basement.csv");
  const Pose2 truth(13.738, 22.708, DegToRad(-28.958));
  CalibrationOptions options;
  options.estimate_range_bias = true;
  const CalibrationResult r =
      Calibrate(map, Biased(map, truth, 0.02, 1.0, 17), SensorModel::Sim180(),
                test::GuessAt(truth), options);
  ASSERT_TRUE(r.IsUsable()) << r.reason;
  ASSERT_TRUE(r.range_model.has_value());
  ASSERT_TRUE(r.range_model->settled);
  EXPECT_NEAR(r.range_model->bias_m, 0.02, 4.0 * r.range_model->bias_std_m);
  EXPECT_NEAR(r.pose.x(), truth.x(), 4.0 * r.std.x_m);
  EXPECT_NEAR(r.pose.y(), truth.y(), 4.0 * r.std.y_m);
}

// 20 sweeps of the demo pose: the trimmed set alternates a beam or two at
// the round cap, and the parameters with it by far under their stds; the
// fit has settled (as the refiner's round cap rule says), not failed.
TEST(RangeModel, SettlesWhenTheTrimAlternatesAtTheRoundCap) {
  const Map map =
      LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/asymmetric.csv");
  const Pose2 truth(75.0, 0.0, DegToRad(90.0));
  SimulatorOptions sim;
  sim.num_scans = 20;
  sim.seed = 1;
  CalibrationOptions options;
  options.estimate_range_scale = true;
  const CalibrationResult r =
      Calibrate(map, Simulate(map, truth, SensorModel::Sim180(), sim),
                SensorModel::Sim180(), test::GuessAt(truth), options);
  ASSERT_TRUE(r.IsUsable()) << r.reason;
  ASSERT_TRUE(r.range_model.has_value());
  EXPECT_TRUE(r.range_model->settled);
  EXPECT_NEAR(r.range_model->bias_m, 0.0, 4.0 * r.range_model->bias_std_m);
}

}  // namespace
}  // namespace lrfcal
