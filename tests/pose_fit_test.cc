#include "solvers/internal/pose_fit.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

namespace lrfcal {
namespace {

// A room's worth of fixed matches: points on the four walls of a 6 x 4 m
// room seen from 'truth', matched point-to-line to their own wall, every
// fifth a point-to-point match (a wall's end), with range noise 'sigma'
// and a share 'outliers' of the points pushed 0.5-2 m off (clutter).
std::vector<PoseResidual> RoomResiduals(const Pose2& truth, double sigma,
                                        double outliers, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Pose2 inverse = truth.inverse();
  std::vector<PoseResidual> residuals;
  const Eigen::Vector2d normals[] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};
  for (int i = 0; i < 200; ++i) {
    const int wall = i % 4;
    const double t = unit(rng);
    Eigen::Vector2d on_wall;
    switch (wall) {
      case 0:
        on_wall = {6.0 * t, 0.0};
        break;
      case 1:
        on_wall = {0.0, 4.0 * t};
        break;
      case 2:
        on_wall = {6.0 * t, 4.0};
        break;
      default:
        on_wall = {6.0, 4.0 * t};
        break;
    }
    PoseResidual r;
    r.normal = normals[wall];
    r.point_to_line = i % 5 != 0;
    r.target = on_wall;
    Eigen::Vector2d seen = on_wall + noise(rng) * r.normal;
    if (!r.point_to_line) {
      seen += noise(rng) * Eigen::Vector2d(-r.normal.y(), r.normal.x());
    }
    if (unit(rng) < outliers) seen += (0.5 + 1.5 * unit(rng)) * r.normal;
    r.point_sensor = inverse * seen;
    r.weight = 1.0 / sigma;
    residuals.push_back(r);
  }
  return residuals;
}

// The same problem for Ceres, the oracle: autodiff, Ceres's own loss.
struct CeresResidual {
  explicit CeresResidual(const PoseResidual& r) : r_(r) {}
  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(pose[2]), s = sin(pose[2]);
    const T dx = c * r_.point_sensor.x() - s * r_.point_sensor.y() + pose[0] -
                 r_.target.x();
    const T dy = s * r_.point_sensor.x() + c * r_.point_sensor.y() + pose[1] -
                 r_.target.y();
    if (r_.point_to_line) {
      residual[0] = r_.weight * (r_.normal.x() * dx + r_.normal.y() * dy);
      residual[1] = T(0.0);
    } else {
      residual[0] = r_.weight * dx;
      residual[1] = r_.weight * dy;
    }
    return true;
  }
  PoseResidual r_;
};

Pose2 CeresFit(const std::vector<PoseResidual>& residuals, const Pose2& start,
               LossType loss, double scale) {
  double pose[3] = {start.x(), start.y(), start.theta()};
  ceres::Problem problem;
  for (const PoseResidual& r : residuals) {
    ceres::LossFunction* f = nullptr;
    if (loss == LossType::kHuber) f = new ceres::HuberLoss(scale);
    if (loss == LossType::kCauchy) f = new ceres::CauchyLoss(scale);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<CeresResidual, 2, 3>(
            new CeresResidual(r)),
        f, pose);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.max_num_iterations = 200;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  EXPECT_TRUE(summary.IsSolutionUsable());
  return Pose2(pose[0], pose[1], pose[2]);
}

TEST(FitPose, RecoversThePoseFromExactMatchesInAFewSteps) {
  const Pose2 truth(2.5, 1.5, 0.4);
  const std::vector<PoseResidual> residuals =
      RoomResiduals(truth, 0.01, 0.0, 1);
  // Noise-free: move every point back onto its match.
  std::vector<PoseResidual> exact = residuals;
  const Pose2 inverse = truth.inverse();
  for (PoseResidual& r : exact) r.point_sensor = inverse * r.target;
  PoseFitOptions options;
  const PoseFitResult fit = FitPose(exact, Pose2(2.9, 1.1, 0.55), options);
  ASSERT_TRUE(fit.usable) << fit.message;
  EXPECT_NEAR(fit.pose.x(), truth.x(), 1e-9);
  EXPECT_NEAR(fit.pose.y(), truth.y(), 1e-9);
  EXPECT_NEAR(NormalizeAngle(fit.pose.theta() - truth.theta()), 0.0, 1e-10);
  // Gauss-Newton on an exact fit converges quadratically.
  EXPECT_LE(fit.iterations, 8);
  EXPECT_LT(fit.cost, 1e-12);
}

// The minimum FitPose finds is Ceres's, for every loss, with clutter: the
// poses differ by the cost's rounding (its curvature there: 1e-8 rad of a
// heading whose std is 2.4e-4 rad), within 1e-4 of the pose's stds (about
// 1 mm and 2.4e-4 rad here).
class FitPoseAgreesWithCeres : public ::testing::TestWithParam<LossType> {};

TEST_P(FitPoseAgreesWithCeres, OnARoomWithClutter) {
  const LossType loss = GetParam();
  const double scale = loss == LossType::kCauchy ? 2.385 : 1.345;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Pose2 truth(2.5, 1.5, 0.4);
    const std::vector<PoseResidual> residuals =
        RoomResiduals(truth, 0.01, 0.2, seed);
    const Pose2 start(2.6, 1.4, 0.42);
    PoseFitOptions options;
    options.loss = loss;
    options.loss_scale = scale;
    options.max_iterations = 100;
    const PoseFitResult fit = FitPose(residuals, start, options);
    ASSERT_TRUE(fit.usable) << fit.message;
    const Pose2 oracle = CeresFit(residuals, start, loss, scale);
    EXPECT_NEAR(fit.pose.x(), oracle.x(), 1e-6) << LossName(loss) << seed;
    EXPECT_NEAR(fit.pose.y(), oracle.y(), 1e-6) << LossName(loss) << seed;
    EXPECT_NEAR(NormalizeAngle(fit.pose.theta() - oracle.theta()), 0.0, 1e-7)
        << LossName(loss) << seed;
    // Both at the minimum: the costs agree to their rounding.
    PoseFitOptions evaluate_only = options;
    evaluate_only.max_iterations = 0;
    EXPECT_NEAR(fit.cost, FitPose(residuals, oracle, evaluate_only).cost,
                1e-9 * fit.cost);
  }
}

INSTANTIATE_TEST_SUITE_P(Losses, FitPoseAgreesWithCeres,
                         ::testing::Values(LossType::kNone, LossType::kHuber,
                                           LossType::kCauchy),
                         [](const auto& info) {
                           return std::string(LossName(info.param));
                         });

TEST(FitPose, AWeightOfZeroLeavesABeamOut) {
  const Pose2 truth(2.5, 1.5, 0.4);
  std::vector<PoseResidual> residuals = RoomResiduals(truth, 0.01, 0.0, 3);
  const Pose2 inverse = truth.inverse();
  for (PoseResidual& r : residuals) r.point_sensor = inverse * r.target;
  // A beam 3 m off, weightless: the fit is the exact one still.
  residuals[1].point_sensor += Eigen::Vector2d(3.0, 0.0);
  residuals[1].weight = 0.0;
  const PoseFitResult fit = FitPose(residuals, truth, PoseFitOptions());
  EXPECT_NEAR(fit.pose.x(), truth.x(), 1e-9);
  EXPECT_NEAR(fit.pose.y(), truth.y(), 1e-9);
}

TEST(FitPose, ANonFiniteMatchIsNotUsableAndKeepsTheStart) {
  const Pose2 truth(2.5, 1.5, 0.4);
  std::vector<PoseResidual> residuals = RoomResiduals(truth, 0.01, 0.0, 4);
  residuals[7].target.x() = std::numeric_limits<double>::quiet_NaN();
  const PoseFitResult fit = FitPose(residuals, truth, PoseFitOptions());
  EXPECT_FALSE(fit.usable);
  EXPECT_FALSE(fit.message.empty());
  EXPECT_TRUE(std::isfinite(fit.pose.x()) && std::isfinite(fit.pose.y()) &&
              std::isfinite(fit.pose.theta()));
}

}  // namespace
}  // namespace lrfcal
