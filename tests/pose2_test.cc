#include "core/pose2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::PosesNear;

constexpr double kTight = 1e-12;

std::vector<Pose2> RandomPoses(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> position(-50.0, 50.0);
  std::uniform_real_distribution<double> angle(-10.0, 10.0);
  std::vector<Pose2> poses;
  for (int i = 0; i < n; ++i) {
    poses.emplace_back(position(rng), position(rng), angle(rng));
  }
  return poses;
}

// Circular distance between two angles, in [0, pi].
double AngleDistance(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * M_PI));
}

TEST(Pose2, DefaultIsIdentity) {
  const Pose2 identity;
  EXPECT_EQ(identity.x(), 0.0);
  EXPECT_EQ(identity.y(), 0.0);
  EXPECT_EQ(identity.theta(), 0.0);
  const Eigen::Vector2d p(3.5, -2.0);
  EXPECT_EQ(identity * p, p);
}

TEST(Pose2, ConstructorNormalisesTheta) {
  EXPECT_NEAR(Pose2(1.0, 2.0, 2.0 * M_PI + 0.25).theta(), 0.25, kTight);
  EXPECT_NEAR(Pose2(Eigen::Vector2d(1.0, 2.0), -2.0 * M_PI - 0.25).theta(),
              -0.25, kTight);
  EXPECT_EQ(Pose2(0.0, 0.0, -M_PI).theta(), M_PI);
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  for (const Pose2& p : RandomPoses(200, 1)) {
    EXPECT_TRUE(PosesNear(Pose2(), p * p.inverse(), 1e-12, kTight));
    EXPECT_TRUE(PosesNear(Pose2(), p.inverse() * p, 1e-12, kTight));
    EXPECT_TRUE(PosesNear(p, p.inverse().inverse(), 1e-12, kTight));
  }
}

TEST(Pose2, CompositionIsAssociative) {
  const std::vector<Pose2> poses = RandomPoses(90, 2);
  for (size_t i = 0; i + 2 < poses.size(); i += 3) {
    const Pose2& a = poses[i];
    const Pose2& b = poses[i + 1];
    const Pose2& c = poses[i + 2];
    EXPECT_TRUE(PosesNear((a * b) * c, a * (b * c), 1e-11, kTight));
  }
}

TEST(Pose2, ActsOnPointsAsRotationThenTranslation) {
  // A quarter turn then (1, 2): x axis to y axis.
  const Pose2 quarter(1.0, 2.0, M_PI / 2.0);
  const Eigen::Vector2d moved = quarter * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(moved.x(), 1.0, kTight);
  EXPECT_NEAR(moved.y(), 3.0, kTight);

  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coordinate(-20.0, 20.0);
  for (const Pose2& p : RandomPoses(100, 4)) {
    const Eigen::Vector2d q(coordinate(rng), coordinate(rng));
    const double c = std::cos(p.theta()), s = std::sin(p.theta());
    const Eigen::Vector2d expected(c * q.x() - s * q.y() + p.x(),
                                   s * q.x() + c * q.y() + p.y());
    EXPECT_NEAR((p * q - expected).norm(), 0.0, 1e-12);
    // The inverse undoes the action.
    EXPECT_NEAR((p.inverse() * (p * q) - q).norm(), 0.0, 1e-11);
  }
}

TEST(Pose2, ComposedActionIsActionOfComposition) {
  const std::vector<Pose2> poses = RandomPoses(100, 5);
  const Eigen::Vector2d q(0.7, -4.2);
  for (size_t i = 0; i + 1 < poses.size(); i += 2) {
    const Pose2& a = poses[i];
    const Pose2& b = poses[i + 1];
    EXPECT_NEAR(((a * b) * q - a * (b * q)).norm(), 0.0, 1e-11);
  }
}

TEST(Pose2, RotationIsOrthonormal) {
  for (const Pose2& p : RandomPoses(50, 6)) {
    const Eigen::Matrix2d r = p.rotation();
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix2d::Identity()).norm(), 0.0,
                kTight);
    EXPECT_NEAR(r(0, 0) * r(1, 1) - r(0, 1) * r(1, 0), 1.0, kTight);
    EXPECT_NEAR(std::atan2(r(1, 0), r(0, 0)), p.theta(), kTight);
  }
}

TEST(Pose2, ToStringUsesDegrees) {
  EXPECT_EQ(Pose2(1.0, -2.5, M_PI / 2.0).ToString(),
            "(1.000, -2.500, 90.000 deg)");
}

TEST(NormalizeAngle, BoundaryMapsToPlusPi) {
  EXPECT_EQ(NormalizeAngle(M_PI), M_PI);
  EXPECT_EQ(NormalizeAngle(-M_PI), M_PI);
  EXPECT_EQ(NormalizeAngle(3.0 * M_PI), M_PI);
  EXPECT_EQ(NormalizeAngle(-3.0 * M_PI), M_PI);
  EXPECT_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_EQ(NormalizeAngle(2.0 * M_PI), 0.0);
  EXPECT_EQ(NormalizeAngle(-2.0 * M_PI), 0.0);
  // Just inside the interval stays put.
  EXPECT_EQ(NormalizeAngle(-M_PI + 1e-9), -M_PI + 1e-9);
  EXPECT_EQ(NormalizeAngle(M_PI - 1e-9), M_PI - 1e-9);
}

TEST(NormalizeAngle, LargeMultiplesStayInHalfOpenInterval) {
  for (double k : {1.0, 7.0, 1001.0, 123456.0, 1e6}) {
    for (double offset : {0.0, 0.3, -0.3, M_PI, -M_PI, 3.0}) {
      for (double sign : {1.0, -1.0}) {
        const double angle = sign * 2.0 * M_PI * k + offset;
        const double a = NormalizeAngle(angle);
        EXPECT_GT(a, -M_PI) << angle;
        EXPECT_LE(a, M_PI) << angle;
        // The input itself is rounded: k * 2 pi carries ~k ulps of pi.
        EXPECT_LT(AngleDistance(a, offset), 1e-15 * k * 16 + 1e-15) << angle;
      }
    }
  }
}

TEST(NormalizeAngle, KeepsDirectionOnAnySweep) {
  for (double angle = -100.0; angle <= 100.0; angle += 0.37) {
    const double a = NormalizeAngle(angle);
    EXPECT_GT(a, -M_PI);
    EXPECT_LE(a, M_PI);
    EXPECT_NEAR(std::cos(a), std::cos(angle), 1e-12);
    EXPECT_NEAR(std::sin(a), std::sin(angle), 1e-12);
  }
}

TEST(AngleUnits, DegreesRadiansRoundTrip) {
  EXPECT_DOUBLE_EQ(DegToRad(180.0), M_PI);
  EXPECT_DOUBLE_EQ(RadToDeg(M_PI / 2.0), 90.0);
  EXPECT_NEAR(RadToDeg(DegToRad(-123.456)), -123.456, 1e-12);
}

TEST(ComparePoses, PositionIsEuclideanAndHeadingWraps) {
  const PoseError error = ComparePoses(Pose2(1.0, 1.0, DegToRad(179.0)),
                                       Pose2(4.0, 5.0, DegToRad(-179.0)));
  EXPECT_NEAR(error.position_m, 5.0, kTight);
  EXPECT_NEAR(error.heading_rad, DegToRad(2.0), kTight);

  const PoseError same =
      ComparePoses(Pose2(2.0, 3.0, 1.0), Pose2(2.0, 3.0, 1.0 + 2.0 * M_PI));
  EXPECT_NEAR(same.position_m, 0.0, kTight);
  EXPECT_NEAR(same.heading_rad, 0.0, kTight);

  // Symmetric, and the heading error is absolute.
  const PoseError forward = ComparePoses(Pose2(0, 0, 0.5), Pose2(1, 0, -0.2));
  const PoseError backward = ComparePoses(Pose2(1, 0, -0.2), Pose2(0, 0, 0.5));
  EXPECT_NEAR(forward.heading_rad, 0.7, kTight);
  EXPECT_NEAR(backward.heading_rad, 0.7, kTight);
  EXPECT_NEAR(forward.position_m, backward.position_m, kTight);
}

TEST(PosesNear, ReportsBothPosesOnFailure) {
  const ::testing::AssertionResult result =
      PosesNear(Pose2(0, 0, 0), Pose2(0.1, 0, 0), 0.01, 0.01);
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("0.100"), std::string::npos);
  EXPECT_TRUE(PosesNear(Pose2(0, 0, 0), Pose2(0.001, 0, 0.001), 0.01, 0.01));
}

}  // namespace
}  // namespace lrfcal
