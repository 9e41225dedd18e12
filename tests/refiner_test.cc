#include "solvers/internal/refiner.h"

#include <gtest/gtest.h>

#include <random>

#include "core/internal/preprocess.h"
#include "core/simulator.h"
#include "solver_test_helpers.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

class RefinerTest : public ::testing::Test {
 protected:
  RefinerTest()
      : map_(test::RoomMap()),
        index_(map_, MapIndexOptions()),
        model_(SensorModel::Sim180()),
        truth_(3.0, 2.0, DegToRad(50.0)) {}

  // One sweep at the true pose: its points and per-beam sigmas.
  void Sweep(uint64_t seed, bool noise, std::vector<Eigen::Vector2d>* points,
             std::vector<double>* sigmas) const {
    SimulatorOptions sim;
    sim.seed = seed;
    sim.add_noise = noise;
    const PreprocessedScan scan = Preprocess(
        Simulate(map_, truth_, model_, sim), model_, PreprocessOptions());
    *points = scan.Points();
    *sigmas = scan.range_std_m;
  }

  Map map_;
  MapIndex index_;
  SensorModel model_;
  Pose2 truth_;
};

TEST_F(RefinerTest, ConvergesToTruthOnNoiseFreeData) {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> sigmas;
  Sweep(1, false, &points, &sigmas);
  const Pose2 start = Pose2(0.15, -0.1, DegToRad(2.0)) * truth_;
  const RefinerResult result =
      Refine(points, sigmas, index_, start, RefinerOptions());
  EXPECT_TRUE(result.converged) << result.reason;
  // Only the 1 mm rounding of the ranges is left.
  EXPECT_TRUE(test::PosesNear(truth_, result.pose, 2e-4, 2e-5));
  EXPECT_EQ(result.inliers, static_cast<int>(points.size()));
}

// The last round's solve is reported as a Ceres summary would be: it starts
// where the round's matches put it, never ends costlier, and says why it
// stopped. At a converged pose the last round's matches are already fitted,
// so its solve stops on a tolerance, not on the iteration cap.
TEST_F(RefinerTest, ReportsTheLastRoundsSolve) {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> sigmas;
  Sweep(3, true, &points, &sigmas);
  const Pose2 start = Pose2(0.1, 0.05, DegToRad(-1.5)) * truth_;
  const RefinerResult result =
      Refine(points, sigmas, index_, start, RefinerOptions());
  ASSERT_TRUE(result.converged) << result.reason;
  const SolveSummary& solve = result.last_solve;
  EXPECT_TRUE(solve.usable);
  EXPECT_GE(solve.iterations, 1);
  EXPECT_LE(solve.iterations, RefinerOptions().max_solver_iterations);
  EXPECT_LE(solve.final_cost, solve.initial_cost);
  EXPECT_TRUE(solve.termination ==
                  "the step is below the parameter tolerance" ||
              solve.termination == "the cost changes within its rounding")
      << solve.termination;
  EXPECT_LE(solve.iterations, result.solver_iterations);
}

TEST_F(RefinerTest, ErrorMatchesPredictedStatisticalLimit) {
  const test::PredictedStd limit = test::PredictPoseStd(map_, truth_, model_);
  RefinerOptions huber;
  huber.loss = LossType::kHuber;
  double sum_position = 0.0, sum_heading = 0.0;
  const int trials = 30;
  for (int k = 0; k < trials; ++k) {
    std::vector<Eigen::Vector2d> points;
    std::vector<double> sigmas;
    Sweep(100 + k, true, &points, &sigmas);
    const RefinerResult result = Refine(points, sigmas, index_, truth_, huber);
    const PoseError e = ComparePoses(truth_, result.pose);
    sum_position += e.position_m * e.position_m;
    sum_heading += e.heading_rad * e.heading_rad;
  }
  const double rms_position = std::sqrt(sum_position / trials);
  const double rms_heading = std::sqrt(sum_heading / trials);
  // Over 30 trials the RMS is within ~25% of the true std; allow for the
  // Huber loss's 5% efficiency loss and the angular jitter with 1.5x.
  EXPECT_LT(rms_position, 1.5 * limit.position_m);
  EXPECT_LT(rms_heading, 1.5 * limit.heading_rad);
  // And the fit is not trivially perfect: noise is really there.
  EXPECT_GT(rms_position, 0.3 * limit.position_m);
}

TEST_F(RefinerTest, RobustLossIgnoresUnmappedObjects) {
  // An unmapped box in front of the sensor: a fifth of the beams end 0.3 to
  // 1.5 m short of the walls.
  std::vector<Eigen::Vector2d> points;
  std::vector<double> sigmas;
  Sweep(7, true, &points, &sigmas);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> shorter(0.3, 1.5);
  for (size_t i = points.size() / 3; i < points.size() / 3 + points.size() / 5;
       ++i) {
    points[i] *= (points[i].norm() - shorter(rng)) / points[i].norm();
  }
  RefinerOptions plain;
  plain.loss = LossType::kNone;
  RefinerOptions cauchy;
  cauchy.loss = LossType::kCauchy;
  const PoseError e_none =
      ComparePoses(truth_, Refine(points, sigmas, index_, truth_, plain).pose);
  RefinerOptions huber;
  huber.loss = LossType::kHuber;
  const PoseError e_huber =
      ComparePoses(truth_, Refine(points, sigmas, index_, truth_, huber).pose);
  const PoseError e_cauchy =
      ComparePoses(truth_, Refine(points, sigmas, index_, truth_, cauchy).pose);
  const test::PredictedStd limit = test::PredictPoseStd(map_, truth_, model_);
  EXPECT_GT(e_none.position_m, 5.0 * limit.position_m);
  EXPECT_LT(e_huber.position_m, 0.5 * e_none.position_m);
  EXPECT_LT(e_cauchy.position_m, 4.0 * limit.position_m);
}

// A third of the beams on an unmapped box (as in TrimmedIcp's test): the
// trimmed loss leaves them out and ends within the noise of the others.
TEST_F(RefinerTest, TrimmedLossIgnoresAThirdOfTheBeamsOnAnUnmappedBox) {
  const Map world =
      test::WithBox(map_, Eigen::Vector2d(3.8, 3.3), Eigen::Vector2d(0.6, 0.6));
  const double on_box = test::FractionOfBeamsOn(
      world, static_cast<int>(map_.segments().size()), truth_, model_);
  const test::PredictedStd limit = test::PredictPoseStd(map_, truth_, model_);
  const double position_tolerance =
      4.0 * limit.position_m / std::sqrt(1.0 - on_box);
  const double heading_tolerance =
      4.0 * limit.heading_rad / std::sqrt(1.0 - on_box);
  const Pose2 start = Pose2(0.1, -0.05, DegToRad(2.0)) * truth_;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    SimulatorOptions sim;
    sim.seed = seed;
    const PreprocessedScan scan = Preprocess(
        Simulate(world, truth_, model_, sim), model_, PreprocessOptions());
    const std::vector<Eigen::Vector2d> points = scan.Points();
    RefinerOptions trimmed;
    trimmed.loss = LossType::kTrimmed;
    trimmed.angular_std_rad = model_.angular_std_rad;
    const RefinerResult t =
        Refine(points, scan.range_std_m, index_, start, trimmed);
    EXPECT_TRUE(t.converged) << t.reason;
    EXPECT_TRUE(
        test::PosesNear(truth_, t.pose, position_tolerance, heading_tolerance));
    // The box's beams, and few others, are left out.
    EXPECT_GT(t.trimmed, (on_box - 0.02) * points.size());
    EXPECT_LT(t.trimmed, (on_box + 0.02) * points.size());
    RefinerOptions plain = trimmed;
    plain.loss = LossType::kNone;
    const RefinerResult p =
        Refine(points, scan.range_std_m, index_, start, plain);
    EXPECT_GT(ComparePoses(truth_, p.pose).position_m, 10 * position_tolerance);
    EXPECT_EQ(p.trimmed, 0);
  }
}

TEST_F(RefinerTest, TrimmedLossOnCleanDataIsAtTheStatisticalLimit) {
  const test::PredictedStd limit = test::PredictPoseStd(map_, truth_, model_);
  RefinerOptions trimmed;
  trimmed.loss = LossType::kTrimmed;
  double sum_position = 0.0, sum_heading = 0.0;
  const int trials = 30;
  for (int k = 0; k < trials; ++k) {
    std::vector<Eigen::Vector2d> points;
    std::vector<double> sigmas;
    Sweep(100 + k, true, &points, &sigmas);
    const RefinerResult result =
        Refine(points, sigmas, index_, truth_, trimmed);
    EXPECT_TRUE(result.converged) << result.reason;
    // Beyond 3 sigma: 0.27% of Gaussian beams, 1 of 361 on average.
    EXPECT_LE(result.trimmed, 6);
    const PoseError e = ComparePoses(truth_, result.pose);
    sum_position += e.position_m * e.position_m;
    sum_heading += e.heading_rad * e.heading_rad;
  }
  // As ErrorMatchesPredictedStatisticalLimit: 30 trials put the RMS within
  // ~25% of the true std.
  EXPECT_LT(std::sqrt(sum_position / trials), 1.5 * limit.position_m);
  EXPECT_LT(std::sqrt(sum_heading / trials), 1.5 * limit.heading_rad);
}

TEST_F(RefinerTest, SampledPointResidualIsCoarserThanSegments) {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> sigmas;
  Sweep(1, false, &points, &sigmas);
  RefinerOptions sampled;
  sampled.residual = Correspondence::kSampledPoint;
  const RefinerResult result = Refine(points, sigmas, index_, truth_, sampled);
  // Within the map's sampling: points 2 cm apart.
  EXPECT_TRUE(test::PosesNear(truth_, result.pose, 0.01, DegToRad(0.2)));
  EXPECT_GT(result.mean_squared_error, 1e-6);
}

TEST(LossName, RoundTrips) {
  for (LossType loss : {LossType::kNone, LossType::kHuber, LossType::kCauchy,
                        LossType::kTrimmed}) {
    LossType parsed = LossType::kNone;
    ASSERT_TRUE(ParseLoss(LossName(loss), &parsed));
    EXPECT_EQ(parsed, loss);
  }
  LossType unused;
  EXPECT_FALSE(ParseLoss("l2", &unused));
}

}  // namespace
}  // namespace lrfcal
