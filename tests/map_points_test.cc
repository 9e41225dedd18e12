#include "core/internal/map_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"
#include "core/sensor_model.h"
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

// The walls of 'map' sampled every 1/'per_metre' (ends included), each
// point moved by N(0, noise_m^2) in x and in y.
std::vector<Eigen::Vector2d> Points(const Map& map, double per_metre,
                                    double noise_m, uint64_t seed) {
  std::vector<Eigen::Vector2d> points = map.Sample(per_metre).points;
  if (noise_m == 0.0) return points;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  for (Eigen::Vector2d& p : points) {
    // x first, then y: the order of two calls in one expression is the
    // compiler's, and the points must be the same under gcc and clang.
    const double dx = noise(rng);
    p += Eigen::Vector2d(dx, noise(rng));
  }
  return points;
}

double DistanceToWalls(const std::vector<Segment>& walls,
                       const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& w : walls) {
    best = std::min(best, (ClosestPointOnSegment(w, p).point - p).norm());
  }
  return best;
}

TEST(WallsFromPoints, ExactSamplesOfAPlanGiveItsWalls) {
  const Map plan = ShippedMap("asymmetric.csv");
  PointMapStats stats;
  const std::vector<Segment> walls =
      WallsFromPoints(Points(plan, 50.0, 0.0, 1), PointMapOptions(), &stats);
  EXPECT_NEAR(stats.spacing_m, 0.02, 0.001);
  EXPECT_EQ(stats.unexplained_points, 0);
  // Exact samples: the ends are samples or corners of fitted lines.
  EXPECT_TRUE(test::SameWalls(plan, Map(walls), 1e-4));
}

TEST(WallsFromPoints, NoisyPointsGiveWallsWithinTheirScatter) {
  const Map plan = ShippedMap("iter_basement.csv");
  const double noise_m = 0.005;
  PointMapStats stats;
  const std::vector<Segment> walls = WallsFromPoints(
      Points(plan, 50.0, noise_m, 2), PointMapOptions(), &stats);
  // The measured scatter is the noise across a wall.
  EXPECT_NEAR(stats.tolerance_m, 3.0 * noise_m, 1.0 * noise_m);
  // Points beyond three sigmas (0.27%) and at corners are left over.
  EXPECT_LT(stats.unexplained_points, 0.01 * stats.points);
  // A corner is where two fitted lines cross (each fit of hundreds of
  // points: far better than a point); a free end is the last point's
  // place along the line, within the spacing plus the noise.
  EXPECT_TRUE(test::SameWalls(plan, Map(walls), 0.02 + 3.0 * noise_m));
  // Both ways: every wall found lies on the plan within one tolerance, and
  // the walls found cover the plan (no slit a beam could pass) within
  // three (a free end: the spacing).
  const Map found(walls);
  for (const Eigen::Vector2d& p : found.Sample(20.0).points) {
    ASSERT_LT(plan.FindClosest(p).distance, stats.tolerance_m) << p.transpose();
  }
  for (const Eigen::Vector2d& p : plan.Sample(20.0).points) {
    ASSERT_LT(found.FindClosest(p).distance, 3.0 * stats.tolerance_m)
        << p.transpose();
  }
}

TEST(WallsFromPoints, ACurveBecomesChordsWithinTheTolerance) {
  std::vector<Eigen::Vector2d> points;
  const double radius = 3.0;
  for (int i = 0; i < 1885; ++i) {  // 1 cm apart
    const double a = 2.0 * M_PI * i / 1885;
    points.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  PointMapStats stats;
  const std::vector<Segment> walls =
      WallsFromPoints(points, PointMapOptions(), &stats);
  ASSERT_GT(stats.walls, 0);
  int off = 0;
  for (const Eigen::Vector2d& p : points) {
    if (DistanceToWalls(walls, p) > 2.0 * stats.tolerance_m) ++off;
  }
  EXPECT_EQ(off, 0);
  // A wall keeps its points within the tolerance t on either side: the arc
  // it spans bulges at most 2 t, so it is at most 2 sqrt(4 r t) long. No
  // fewer walls than that allows, and no wall a far chord across.
  EXPECT_GE(stats.walls,
            2.0 * M_PI * radius /
                (2.0 * std::sqrt(4.0 * radius * stats.tolerance_m)));
  for (const Segment& w : walls) {
    EXPECT_GT(((w.a + w.b) / 2).norm(), radius - 2.0 * stats.tolerance_m);
  }
}

TEST(WallsFromPoints, ADoorwaySplitsAWallAndClutterIsLeftOver) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 200; ++i) points.emplace_back(0.02 * i, 0.0);  // 0-4 m
  for (int i = 0; i <= 200; ++i) points.emplace_back(5.0 + 0.02 * i, 0.0);
  // Isolated points 1 m from the wall and from each other.
  for (int i = 0; i < 8; ++i) points.emplace_back(i, 1.0 + 0.1 * (i % 2));
  PointMapStats stats;
  const std::vector<Segment> walls =
      WallsFromPoints(points, PointMapOptions(), &stats);
  const Map expected({{{0, 0}, {4, 0}}, {{5, 0}, {9, 0}}});
  EXPECT_TRUE(test::SameWalls(expected, Map(walls), 1e-6));
  EXPECT_EQ(stats.unexplained_points, 8);
}

TEST(WallsFromPoints, TooFewOrIdenticalPointsGiveNoWalls) {
  EXPECT_TRUE(WallsFromPoints({{0, 0}, {1, 0}}, PointMapOptions()).empty());
  EXPECT_TRUE(WallsFromPoints(std::vector<Eigen::Vector2d>(10, {1, 1}),
                              PointMapOptions())
                  .empty());
}

TEST(WallsFromPoints, IsDeterministic) {
  const std::vector<Eigen::Vector2d> points =
      Points(ShippedMap("asymmetric.csv"), 50.0, 0.01, 3);
  const std::vector<Segment> a = WallsFromPoints(points, PointMapOptions());
  const std::vector<Segment> b = WallsFromPoints(points, PointMapOptions());
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].a, b[i].a);
    EXPECT_EQ(a[i].b, b[i].b);
  }
}

TEST(JoinCorners, MovesNearEndsToTheCrossingAndExtendsTheOther) {
  // An L whose legs stop 5 cm short of the corner, and a T whose stem
  // stops 5 cm short of the wall across.
  std::vector<Segment> walls = {{{0, 0}, {1.95, 0}},
                                {{2, 0.05}, {2, 2}},
                                {{1, 0.3}, {1, 1.95}},
                                {{0, 2}, {3, 2}}};
  // Two ends move; the leg that stopped short is extended, not counted.
  EXPECT_EQ(JoinCorners(&walls, 0.1, DegToRad(30.0)), 2);
  EXPECT_TRUE(test::SameWalls(Map({{{0, 0}, {2, 0}},
                                   {{2, 0}, {2, 2}},
                                   {{1, 0.3}, {1, 2}},
                                   {{0, 2}, {3, 2}}}),
                              Map(walls), 1e-12));
}

std::string PointCsv(const std::vector<Eigen::Vector2d>& points) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "x,y\n";
  for (const Eigen::Vector2d& p : points) csv << p.x() << "," << p.y() << "\n";
  return csv.str();
}

TEST(ParseMap, ReadsAMapOfPointsAsWalls) {
  const Map plan = ShippedMap("asymmetric.csv");
  std::istringstream in(PointCsv(Points(plan, 50.0, 0.0, 1)));
  std::vector<std::string> warnings;
  const Map map = ParseMap(in, "cloud.csv", &warnings);
  EXPECT_TRUE(test::SameWalls(plan, map, 1e-4));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("cloud.csv: "), std::string::npos);
  EXPECT_NE(warnings[0].find(" points made " +
                             std::to_string(plan.segments().size()) + " walls"),
            std::string::npos)
      << warnings[0];
}

TEST(ParseMap, PointMapErrorsNameTheLine) {
  EXPECT_TRUE(test::ThrowsInputError(
      [] {
        std::istringstream in("x,y\n0,0\n1,0\n2,0,3,0\n");
        ParseMap(in, "cloud.csv");
      },
      {"cloud.csv:4", "expected 2 fields x,y", "as on line 2", "found 4"}));
  EXPECT_TRUE(test::ThrowsInputError(
      [] {
        std::istringstream in("0,0,1\n");
        ParseMap(in, "odd.csv");
      },
      {"odd.csv:1", "2 fields x,y", "found 3"}));
  EXPECT_TRUE(test::ThrowsInputError(
      [] {
        std::istringstream in("0,0\n1,1\n2,nan\n");
        ParseMap(in, "cloud.csv");
      },
      {"cloud.csv:3", "y"}));
  EXPECT_TRUE(test::ThrowsInputError(
      [] {
        std::istringstream in("0,0\n1,1\n0,2\n");  // no 5 points in a line
        ParseMap(in, "sparse.csv");
      },
      {"sparse.csv", "map has no walls", "3 points make no straight wall"}));
}

// A point map serves every scenario, scenario D's corners included: the
// pose comes out as right as from the plan itself.
TEST(PointMap, CalibratesInEveryScenario) {
  const Map plan = ShippedMap("asymmetric.csv");
  const Map map(
      WallsFromPoints(Points(plan, 50.0, 0.005, 4), PointMapOptions()));
  const SensorModel model = SensorModel::Sim180();
  const Pose2 truth(75.0, 0.0, DegToRad(90.0));
  SimulatorOptions sim;
  sim.num_scans = 100;
  const Scans scans = Simulate(plan, truth, model, sim);
  const MapIndex index(map, MapIndexOptions());
  // The noise of 100 sweeps, and the map's walls: each a fit of hundreds
  // of points with 5 mm noise, well under a millimetre off.
  const test::PredictedStd predicted = test::PredictPoseStd(plan, truth, model);
  const double position_m = 5.0 * predicted.position_m / 10.0 + 0.002;
  const double heading_rad =
      5.0 * predicted.heading_rad / 10.0 + DegToRad(0.02);
  InitialGuess a, b, c, d;
  a.x = b.x = 73.55;
  a.y = b.y = -5.28;
  a.theta_rad = c.theta_rad = DegToRad(73.0);
  for (const InitialGuess& guess : {a, b, c, d}) {
    SCOPED_TRACE(ScenarioName(ScenarioOf(guess)));
    const CalibrationResult r =
        Calibrate(index, scans, model, guess, CalibrationSettings());
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(test::PosesNear(truth, r.pose, position_m, heading_rad));
  }
}

}  // namespace
}  // namespace lrfcal
