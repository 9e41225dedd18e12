#include "core/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::RoomMap;
using test::SameRange;

Segment Wall(double x1, double y1, double x2, double y2) {
  return Segment{Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)};
}

SimulatorOptions NoiseFree(int num_scans = 1) {
  SimulatorOptions options;
  options.num_scans = num_scans;
  options.add_noise = false;
  return options;
}

// Where beam 'i' of 'scan' ends, in the map frame.
Eigen::Vector2d EndPoint(const Pose2& T_map_sensor, const Scan& scan,
                         size_t i) {
  const double a = scan.angles_rad[i];
  return T_map_sensor * Eigen::Vector2d(scan.ranges_m[i] * std::cos(a),
                                        scan.ranges_m[i] * std::sin(a));
}

TEST(SimulatorOptions, IsValid) {
  SimulatorOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.num_scans = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(error.empty());
  options.num_scans = 1;
  options.wall_reflectivity = 1.5;
  EXPECT_FALSE(options.IsValid(nullptr));
}

TEST(CastRay, HitsTheNearestOfTwoWalls) {
  // The far wall comes first in the list.
  const Map world({Wall(5, -1, 5, 1), Wall(2, -1, 2, 1)});
  const RayHit hit = CastRay(world, {0, 0}, {1, 0});
  EXPECT_EQ(hit.segment, 1);
  EXPECT_NEAR(hit.range_m, 2.0, 1e-12);
  // The list order does not matter.
  const Map reversed({Wall(2, -1, 2, 1), Wall(5, -1, 5, 1)});
  const RayHit first = CastRay(reversed, {0, 0}, {1, 0});
  EXPECT_EQ(first.segment, 0);
  EXPECT_NEAR(first.range_m, 2.0, 1e-12);
  // From between the walls, the far one is in front.
  const RayHit between = CastRay(world, {3, 0}, {1, 0});
  EXPECT_EQ(between.segment, 0);
  EXPECT_NEAR(between.range_m, 2.0, 1e-12);
  // At an angle, range is along the ray.
  const Eigen::Vector2d diagonal = Eigen::Vector2d(1, 1).normalized();
  const RayHit slanted = CastRay(world, {0, -1.5}, diagonal);
  EXPECT_EQ(slanted.segment, 1);
  EXPECT_NEAR(slanted.range_m, 2.0 * std::sqrt(2.0), 1e-12);
}

TEST(CastRay, MissesWallsBehindBesideAndParallel) {
  const Map world({Wall(2, -1, 2, 1)});
  const RayHit behind = CastRay(world, {0, 0}, {-1, 0});
  EXPECT_EQ(behind.segment, -1);
  EXPECT_TRUE(std::isinf(behind.range_m));
  EXPECT_EQ(
      CastRay(world, {0, 0}, Eigen::Vector2d(1, 0.6).normalized()).segment,
      -1);  // passes above the end at y = 1
  EXPECT_EQ(CastRay(world, {0, 0}, {0, 1}).segment, -1);  // parallel
  // Just inside the end point is a hit.
  EXPECT_EQ(
      CastRay(world, {0, 0}, Eigen::Vector2d(1, 0.49).normalized()).segment, 0);
}

TEST(Simulate, NoiseFreeEndPointsLieOnWalls) {
  const Map world = RoomMap();
  const SensorModel model = SensorModel::Sim180();
  for (const Pose2& pose :
       {Pose2(6.0, 4.0, 0.3), Pose2(1.0, 1.0, 2.5), Pose2(10.5, 7.5, -2.0)}) {
    const Scans scans = Simulate(world, pose, model, NoiseFree());
    ASSERT_EQ(scans.size(), 1u);
    const Scan& scan = scans[0];
    ASSERT_EQ(static_cast<int>(scan.size()), model.NumBeams());
    int valid = 0;
    for (size_t i = 0; i < scan.size(); ++i) {
      EXPECT_EQ(scan.angles_rad[i], model.BeamAngle(static_cast<int>(i)));
      if (!Scan::IsValidRange(scan.ranges_m[i])) continue;
      ++valid;
      // Rounding to the linear resolution moves the end point by at most
      // half of it.
      EXPECT_LT(world.FindClosest(EndPoint(pose, scan, i)).distance,
                model.linear_resolution_m)
          << "beam " << i << " from " << pose.ToString();
      // And the range is what the ray caster says, rounded.
      const double a = pose.theta() + scan.angles_rad[i];
      const RayHit hit = CastRay(world, pose.translation(),
                                 Eigen::Vector2d(std::cos(a), std::sin(a)));
      EXPECT_LE(std::abs(scan.ranges_m[i] - hit.range_m),
                0.5 * model.linear_resolution_m + 1e-12);
    }
    // Inside a closed room almost every beam returns: only near-grazing
    // beams may be lost.
    EXPECT_GT(valid, 0.9 * model.NumBeams()) << pose.ToString();
  }
}

TEST(Simulate, IsDeterministicForASeedAndVariesAcrossSeeds) {
  const Map world = RoomMap();
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(6.0, 4.0, 0.3);
  SimulatorOptions options;
  options.num_scans = 3;
  options.seed = 42;
  const Scans a = Simulate(world, pose, model, options);
  const Scans b = Simulate(world, pose, model, options);
  options.seed = 43;
  const Scans c = Simulate(world, pose, model, options);
  ASSERT_EQ(a.size(), 3u);
  int differences = 0, compared = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    for (size_t i = 0; i < a[k].size(); ++i) {
      EXPECT_TRUE(SameRange(a[k].ranges_m[i], b[k].ranges_m[i]))
          << k << "," << i;
      if (Scan::IsValidRange(a[k].ranges_m[i]) &&
          Scan::IsValidRange(c[k].ranges_m[i])) {
        ++compared;
        differences += a[k].ranges_m[i] != c[k].ranges_m[i] ? 1 : 0;
      }
    }
  }
  // Sweeps of one seed differ from each other too.
  int sweep_differences = 0;
  for (size_t i = 0; i < a[0].size(); ++i) {
    sweep_differences += !SameRange(a[0].ranges_m[i], a[1].ranges_m[i]);
  }
  // sigma = 50 mm at 1 mm resolution: equal draws are rare (~1 in 125).
  EXPECT_GT(differences, 0.9 * compared);
  EXPECT_GT(sweep_differences, 0.9 * a[0].size());
}

TEST(Simulate, RangeNoiseHasTheModelsStandardDeviation) {
  // A long wall 5 m in front; the beams within 10 degrees of the axis hit it
  // at 5 / cos(angle). The angular jitter moves those ranges by < 0.2 mm,
  // rounding adds 1 mm / sqrt(12): both negligible against 50 mm.
  const Map world({Wall(5, -50, 5, 50)});
  const SensorModel model = SensorModel::Sim180();
  SimulatorOptions options;
  options.num_scans = 300;
  options.seed = 7;
  const Scans scans = Simulate(world, Pose2(), model, options);
  double sum = 0.0, sum_squares = 0.0;
  int n = 0;
  for (const Scan& scan : scans) {
    for (size_t i = 0; i < scan.size(); ++i) {
      const double a = scan.angles_rad[i];
      if (std::abs(a) > DegToRad(10.1)) continue;
      ASSERT_TRUE(Scan::IsValidRange(scan.ranges_m[i]));
      const double residual = scan.ranges_m[i] - 5.0 / std::cos(a);
      sum += residual;
      sum_squares += residual * residual;
      ++n;
    }
  }
  ASSERT_EQ(n, 300 * 41);
  const double mean = sum / n;
  const double std = std::sqrt((sum_squares - n * mean * mean) / (n - 1));
  // Three standard errors: of the mean sigma / sqrt(n), of the sample std
  // (normal data) sigma / sqrt(2 (n - 1)).
  EXPECT_NEAR(mean, 0.0, 3.0 * model.std_m / std::sqrt(n));
  EXPECT_NEAR(std, model.std_m, 3.0 * model.std_m / std::sqrt(2.0 * (n - 1)));
}

TEST(Simulate, RespectsMaxRange) {
  // URG-04LX (4 m) facing a wall 3 m away: beam i hits at 3 / cos(angle),
  // valid only while that is within 4 m (|angle| <= 41.4 deg).
  const SensorModel model = SensorModel::Urg04lx();
  const Map world({Wall(3, -100, 3, 100)});
  const Scan scan = Simulate(world, Pose2(), model, NoiseFree())[0];
  int valid = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    const double a = scan.angles_rad[i];
    const double truth = std::cos(a) > 0.0 ? 3.0 / std::cos(a) : INFINITY;
    if (std::abs(truth - model.max_range_m) < 0.01) continue;  // the edge
    EXPECT_EQ(Scan::IsValidRange(scan.ranges_m[i]), truth < model.max_range_m)
        << "beam " << i << " at " << RadToDeg(a) << " deg";
    valid += Scan::IsValidRange(scan.ranges_m[i]);
  }
  EXPECT_GT(valid, 200);

  // A wall beyond 100 m is out of reach of sim180 entirely; at 99 m the
  // straight-ahead beam still returns.
  const SensorModel sim = SensorModel::Sim180();
  const Scan far =
      Simulate(Map({Wall(120, -500, 120, 500)}), Pose2(), sim, NoiseFree())[0];
  EXPECT_EQ(far.NumValid(), 0);
  const Scan near =
      Simulate(Map({Wall(99, -1, 99, 1)}), Pose2(), sim, NoiseFree())[0];
  EXPECT_NEAR(near.ranges_m[180], 99.0, 1e-9);
}

TEST(Simulate, NoisyRangesStayWithinMinAndMaxRange) {
  // URG-04LX facing a wall at 3.98 m: noise pushes about a third of the
  // straight-ahead returns past 4 m (P(N(0, 50 mm) > 20 mm) = 0.34); those
  // are invalid, not reported beyond the maximum. Likewise near the minimum.
  const SensorModel model = SensorModel::Urg04lx();
  SimulatorOptions options;
  options.num_scans = 400;
  options.seed = 3;
  for (double distance : {3.98, 0.04}) {
    const Scans scans = Simulate(Map({Wall(distance, -0.1, distance, 0.1)}),
                                 Pose2(), model, options);
    ASSERT_EQ(model.BeamAngle(333), 0.0);
    int valid = 0;
    for (const Scan& scan : scans) {
      for (double r : scan.ranges_m) {
        if (!Scan::IsValidRange(r)) continue;
        EXPECT_LE(r, model.max_range_m);
        EXPECT_GE(r, model.min_range_m);
      }
      valid += Scan::IsValidRange(scan.ranges_m[333]);  // straight ahead
    }
    // 0.66 of the returns fall inside (binomial sd 0.024 at n = 400).
    EXPECT_NEAR(valid / 400.0, 0.66, 0.1) << distance;
  }
}

TEST(Simulate, RespectsMinRange) {
  const SensorModel model = SensorModel::Sim180();  // 20 mm minimum
  const Map world({Wall(0.01, -1, 0.01, 1)});
  const Scan too_close = Simulate(world, Pose2(), model, NoiseFree())[0];
  EXPECT_TRUE(std::isnan(too_close.ranges_m[180]));
  const Scan fine =
      Simulate(world, Pose2(-0.04, 0.0, 0.0), model, NoiseFree())[0];
  EXPECT_NEAR(fine.ranges_m[180], 0.05, 1e-9);
}

TEST(Simulate, ReflectivityCheckDropsNearGrazingBeamOnFarWall) {
  // A wall along y = 10. The beam at 6 degrees meets it at 95.7 m with
  // cos(incidence) = sin(6 deg) = 0.105: at reflectivity 0.8 that returns
  // 0.084 < 0.097 needed at that range (dropped); at 1.0 it returns 0.105
  // (kept). The beam straight up (90 deg, 10 m) returns either way.
  const SensorModel model = SensorModel::Sim180();
  const Map world({Wall(-200, 10, 200, 10)});
  const int grazing = 180 + 12;  // 6 degrees at 0.5 degree steps
  const int up = 360;
  ASSERT_NEAR(model.BeamAngle(grazing), DegToRad(6.0), 1e-12);
  SimulatorOptions options = NoiseFree();
  options.wall_reflectivity = 0.8;
  const Scan dull = Simulate(world, Pose2(), model, options)[0];
  EXPECT_TRUE(std::isnan(dull.ranges_m[grazing]));
  EXPECT_NEAR(dull.ranges_m[up], 10.0, 1e-9);
  options.wall_reflectivity = 1.0;
  const Scan bright = Simulate(world, Pose2(), model, options)[0];
  EXPECT_NEAR(bright.ranges_m[grazing], 10.0 / std::sin(DegToRad(6.0)),
              0.5 * model.linear_resolution_m + 1e-9);
  // A wall as far but met head on is seen at reflectivity 0.8.
  options.wall_reflectivity = 0.8;
  const Scan head_on =
      Simulate(Map({Wall(95.7, -5, 95.7, 5)}), Pose2(), model, options)[0];
  EXPECT_NEAR(head_on.ranges_m[180], 95.7, 1e-9);
}

TEST(Simulate, ReportsNominalAnglesAndAppliesThePose) {
  // Sensor at (1, 2) facing +y: its beam 0 (-90 deg) looks along +x.
  const Map world({Wall(4, -10, 4, 10), Wall(-10, 6, 10, 6)});
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(1.0, 2.0, M_PI / 2.0);
  const Scan scan = Simulate(world, pose, model, NoiseFree())[0];
  EXPECT_NEAR(scan.ranges_m[0], 3.0, 1e-9);     // to x = 4
  EXPECT_NEAR(scan.ranges_m[180], 4.0, 1e-9);   // to y = 6
  EXPECT_TRUE(std::isnan(scan.ranges_m[360]));  // -x: nothing
}

}  // namespace
}  // namespace lrfcal
