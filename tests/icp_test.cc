#include "solvers/internal/icp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/internal/preprocess.h"
#include "core/simulator.h"
#include "solver_test_helpers.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

TEST(SolveRigidTransform, RecoversKnownTransformExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
  const Pose2 transform(1.5, -2.25, DegToRad(37.0));
  std::vector<Eigen::Vector2d> source(50), target(50);
  for (size_t i = 0; i < source.size(); ++i) {
    source[i] = Eigen::Vector2d(coordinate(rng), coordinate(rng));
    target[i] = transform * source[i];
  }
  EXPECT_TRUE(test::PosesNear(transform, SolveRigidTransform(source, target),
                              1e-12, 1e-12));
}

TEST(SolveRigidTransform, HalfTurnIsARotationNotAReflection) {
  // Arun's determinant check: a rotation by pi has H = -I, where a careless
  // SVD step returns a reflection.
  const Pose2 transform(0.0, 0.0, M_PI);
  std::vector<Eigen::Vector2d> source = {{1, 0}, {0, 1}, {-1, 0.5}, {2, -1}};
  std::vector<Eigen::Vector2d> target;
  for (const auto& p : source) target.push_back(transform * p);
  EXPECT_TRUE(test::PosesNear(transform, SolveRigidTransform(source, target),
                              1e-12, 1e-12));
}

class IcpTest : public ::testing::Test {
 protected:
  IcpTest()
      : map_(test::RoomMap()),
        index_(map_, MapIndexOptions()),
        truth_(4.0, 3.0, DegToRad(30.0)) {
    SimulatorOptions sim;
    sim.add_noise = false;
    SensorModel model = SensorModel::Sim180();
    model.fov_rad = DegToRad(360.0) - model.angular_resolution_rad;
    const Scans scans = Simulate(map_, truth_, model, sim);
    points_ = Preprocess(scans, model, PreprocessOptions()).Points();
  }

  Map map_;
  MapIndex index_;
  Pose2 truth_;
  std::vector<Eigen::Vector2d> points_;
};

TEST_F(IcpTest, RecoversKnownTransformOnNoiseFreeData) {
  IcpOptions options;
  options.max_iterations = 2000;
  options.min_step_m = 1e-12;
  options.min_step_rad = 1e-12;
  const Pose2 start = Pose2(0.3, -0.2, DegToRad(4.0)) * truth_;
  const IcpResult result = AlignIcp(points_, index_, start, options);
  EXPECT_TRUE(result.converged) << result.stop_reason;
  // Noise-free ranges are rounded to the 1 mm linear resolution only.
  EXPECT_TRUE(test::PosesNear(truth_, result.pose, 1e-4, 1e-5));
  EXPECT_LT(result.mean_squared_error, 1e-6);
  EXPECT_EQ(result.path.size(), static_cast<size_t>(result.iterations));
}

TEST_F(IcpTest, PointToLineConvergesInAFewIterationsWherePointToPointCrawls) {
  // Slid 0.3 m along a wall and turned: point to point crawls along the
  // walls (linear convergence), point to line takes the slide in one step
  // and stops when the walls matched repeat.
  const Pose2 start = Pose2(0.3, -0.2, DegToRad(4.0)) * truth_;
  IcpOptions options;
  options.max_iterations = 2000;
  options.min_step_m = 0.0;
  options.min_step_rad = 0.0;
  options.metric = IcpMetric::kPointToLine;
  const IcpResult line = AlignIcp(points_, index_, start, options);
  EXPECT_TRUE(line.converged) << line.stop_reason;
  EXPECT_EQ(line.stop_reason, "associations repeat");
  EXPECT_TRUE(test::PosesNear(truth_, line.pose, 1e-4, 1e-5));
  options.metric = IcpMetric::kPointToPoint;
  options.min_step_m = 1e-6;
  options.min_step_rad = 1e-7;
  const IcpResult point = AlignIcp(points_, index_, start, options);
  EXPECT_TRUE(test::PosesNear(truth_, point.pose, 1e-4, 1e-5));
  EXPECT_LE(line.iterations, 10);
  EXPECT_GT(point.iterations, 3 * line.iterations);
}

TEST(IcpMetric, NamesParseBack) {
  for (IcpMetric m : {IcpMetric::kPointToPoint, IcpMetric::kPointToLine}) {
    IcpMetric parsed;
    ASSERT_TRUE(ParseIcpMetric(IcpMetricName(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  IcpMetric parsed = IcpMetric::kPointToLine;
  EXPECT_TRUE(ParseIcpMetric("svd", &parsed));
  EXPECT_EQ(parsed, IcpMetric::kPointToPoint);
  EXPECT_FALSE(ParseIcpMetric("plane", &parsed));
}

TEST_F(IcpTest, SampledPointsStopWhenAssociationsRepeat) {
  IcpOptions options;
  options.correspondence = Correspondence::kSampledPoint;
  // Only the paper's criterion may stop it.
  options.min_step_m = 0.0;
  options.min_step_rad = 0.0;
  const Pose2 start = Pose2(0.2, 0.1, DegToRad(-3.0)) * truth_;
  const IcpResult result = AlignIcp(points_, index_, start, options);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(result.stop_reason, "associations repeat");
  // Matched to points 2 cm apart (50 per metre), not to the walls.
  EXPECT_TRUE(test::PosesNear(truth_, result.pose, 0.01, DegToRad(0.2)));
}

TEST_F(IcpTest, IterationCapIsReported) {
  IcpOptions options;
  options.max_iterations = 1;
  options.min_step_m = 0.0;
  options.min_step_rad = 0.0;
  const IcpResult result =
      AlignIcp(points_, index_, Pose2(0.5, 0.0, 0.1) * truth_, options);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.iterations, 1);
  EXPECT_EQ(result.stop_reason, "iteration cap");
}

// An unmapped box in front of the sensor catches about a third of its
// beams: the paper's ICP fits the box too, trimmed ICP leaves it out and
// ends within the noise of the beams left.
TEST(TrimmedIcp, IgnoresAThirdOfTheBeamsOnAnUnmappedBox) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(3.0, 2.0, DegToRad(50.0));
  const Map world =
      test::WithBox(map, Eigen::Vector2d(3.8, 3.3), Eigen::Vector2d(0.6, 0.6));
  const double on_box = test::FractionOfBeamsOn(
      world, static_cast<int>(map.segments().size()), truth, model);
  ASSERT_GT(on_box, 0.3);
  ASSERT_LT(on_box, 0.35);
  // 4 stds of a fit to the beams the box leaves.
  const test::PredictedStd limit = test::PredictPoseStd(map, truth, model);
  const double position_tolerance =
      4.0 * limit.position_m / std::sqrt(1.0 - on_box);
  const double heading_tolerance =
      4.0 * limit.heading_rad / std::sqrt(1.0 - on_box);
  const Pose2 start = Pose2(0.4, -0.3, DegToRad(5.0)) * truth;
  IcpOptions trimmed;
  trimmed.sigma_m = model.std_m;
  IcpOptions plain;
  plain.trim_sigmas = 0.0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const std::vector<Eigen::Vector2d> points =
        test::SweepPoints(world, truth, seed);
    const IcpResult t = AlignIcp(points, index, start, trimmed);
    EXPECT_TRUE(
        test::PosesNear(truth, t.pose, position_tolerance, heading_tolerance));
    // The box's beams, and few others, are left out.
    EXPECT_LT(t.inliers, (1.0 - on_box + 0.02) * points.size());
    EXPECT_GT(t.inliers, (1.0 - on_box - 0.02) * points.size());
    const IcpResult p = AlignIcp(points, index, start, plain);
    EXPECT_GT(ComparePoses(truth, p.pose).position_m, 10 * position_tolerance);
    EXPECT_EQ(p.inliers, static_cast<int>(points.size()));
  }
}

TEST(TrimmedIcp, CleanDataLosesNothingToTheCut) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(3.0, 2.0, DegToRad(50.0));
  const test::PredictedStd limit = test::PredictPoseStd(map, truth, model);
  const Pose2 start = Pose2(0.4, -0.3, DegToRad(5.0)) * truth;
  IcpOptions trimmed;
  trimmed.sigma_m = model.std_m;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const std::vector<Eigen::Vector2d> points =
        test::SweepPoints(map, truth, seed);
    const IcpResult t = AlignIcp(points, index, start, trimmed);
    EXPECT_TRUE(test::PosesNear(truth, t.pose, 4 * limit.position_m,
                                4 * limit.heading_rad));
    // 3 sigma: about 0.3% of Gaussian beams fall beyond it.
    EXPECT_GE(t.inliers, 0.98 * points.size());
  }
}

}  // namespace
}  // namespace lrfcal
