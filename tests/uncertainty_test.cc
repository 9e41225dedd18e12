// The reported uncertainty against Monte Carlo, and the degenerate and
// ambiguous flags end to end through Calibrate.

#include <gtest/gtest.h>

#include <cmath>

#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

InitialGuess FullGuess(const Pose2& p) {
  InitialGuess g;
  g.x = p.x();
  g.y = p.y();
  g.theta_rad = p.theta();
  return g;
}

TEST(Uncertainty, ReportedStdMatchesMonteCarloAndTheBound) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(8.3, 2.7, DegToRad(140.0));
  CalibrationSettings options;
  options.verify_guess = false;
  const int trials = 200;
  Eigen::Vector3d sum_squared = Eigen::Vector3d::Zero(),
                  sum_std = Eigen::Vector3d::Zero();
  PoseStd bound;
  for (int k = 0; k < trials; ++k) {
    SimulatorOptions sim;
    sim.seed = 500 + k;
    const CalibrationResult r =
        Calibrate(index, Simulate(map, truth, model, sim), model,
                  FullGuess(Pose2(0.1, -0.1, 0.02) * truth), options);
    ASSERT_TRUE(r.covariance_valid);
    const Eigen::Vector3d e(r.pose.x() - truth.x(), r.pose.y() - truth.y(),
                            NormalizeAngle(r.pose.theta() - truth.theta()));
    sum_squared += e.cwiseProduct(e);
    sum_std += Eigen::Vector3d(r.std.x_m, r.std.y_m, r.std.theta_rad);
    bound = r.observability.bound_std;
    EXPECT_FALSE(r.degenerate);
  }
  const Eigen::Vector3d empirical = (sum_squared / trials).cwiseSqrt();
  const Eigen::Vector3d reported = sum_std / trials;
  // 200 trials estimate a std to about 5%: within 20% is the bar.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(reported(i) / empirical(i), 0.8) << i;
    EXPECT_LT(reported(i) / empirical(i), 1.2) << i;
  }
  // One sweep: the estimator is at its Cramer-Rao bound, within 25%.
  EXPECT_LT(empirical(0) / bound.x_m, 1.25);
  EXPECT_LT(empirical(1) / bound.y_m, 1.25);
  EXPECT_LT(empirical(2) / bound.theta_rad, 1.25);
}

TEST(Uncertainty, CorridorIsReportedDegenerate) {
  const Map corridor(
      {Segment{{-1000, -1}, {1000, -1}}, Segment{{-1000, 1}, {1000, 1}}});
  const MapIndex index(corridor, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(0.0, 0.2, DegToRad(10.0));
  CalibrationSettings options;
  options.verify_guess = false;
  const CalibrationResult r =
      Calibrate(index, Simulate(corridor, truth, model, {}), model,
                FullGuess(Pose2(0.5, 0.05, 0.02) * truth), options);
  EXPECT_TRUE(r.degenerate);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.reason.find("x"), std::string::npos) << r.reason;
  EXPECT_NEAR(std::abs(r.observability.weakest(0)), 1.0, 1e-6);
  // Across the corridor and in heading the pose is still right.
  EXPECT_NEAR(r.pose.y(), truth.y(), 0.02);
  EXPECT_NEAR(NormalizeAngle(r.pose.theta() - truth.theta()), 0.0,
              DegToRad(0.2));
}

TEST(Uncertainty, BareRectangleIsAmbiguous) {
  // Two poses related by a half turn about the centre fit exactly.
  const Map rectangle({Segment{{0, 0}, {10, 0}}, Segment{{10, 0}, {10, 6}},
                       Segment{{10, 6}, {0, 6}}, Segment{{0, 6}, {0, 0}}});
  const MapIndex index(rectangle, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(3.0, 2.0, DegToRad(30.0));
  const CalibrationResult r =
      Calibrate(index, Simulate(rectangle, truth, model, {}), model,
                InitialGuess(), CalibrationSettings());
  EXPECT_TRUE(r.ambiguous);
  ASSERT_GE(r.candidates.size(), 2u);
  const Pose2 twin(10.0 - truth.x(), 6.0 - truth.y(), truth.theta() + M_PI);
  bool truth_listed = false, twin_listed = false;
  for (const RefinedCandidate& c : r.candidates) {
    truth_listed |= test::PosesNear(truth, c.pose, 0.03, DegToRad(0.5));
    twin_listed |= test::PosesNear(twin, c.pose, 0.03, DegToRad(0.5));
  }
  EXPECT_TRUE(truth_listed);
  EXPECT_TRUE(twin_listed);
}

}  // namespace
}  // namespace lrfcal
