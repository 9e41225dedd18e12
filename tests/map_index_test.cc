#include "core/internal/map_index.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/internal/distance_field.h"
#include "core/internal/preprocess.h"
#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::RoomMap;

// The room plus walls that stress the grid: a long diagonal crossing many
// cells at a shallow angle, a wall shorter than any cell, and one outside
// the room.
Map GridStressMap() {
  std::vector<Segment> walls = RoomMap().segments();
  walls.push_back({{0.5, 0.3}, {11.5, 2.1}});
  walls.push_back({{6.02, 6.01}, {6.05, 6.03}});
  walls.push_back({{15.0, -3.0}, {18.0, 11.0}});
  return Map(walls);
}

// Dense clutter: many random walls crossing each other in a 10 m square,
// so that a wall missing from a cell's list would lose to a farther one.
Map ClutterMap() {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> coordinate(0.0, 10.0),
      length(0.05, 3.0), angle(-M_PI, M_PI);
  std::vector<Segment> walls;
  for (int i = 0; i < 80; ++i) {
    const Eigen::Vector2d a(coordinate(rng), coordinate(rng));
    const double l = length(rng), t = angle(rng);
    walls.push_back({a, a + l * Eigen::Vector2d(std::cos(t), std::sin(t))});
  }
  return Map(walls);
}

std::vector<Eigen::Vector2d> RandomQueries(const Map& map, double margin, int n,
                                           uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Bounds b = map.bounds();
  std::uniform_real_distribution<double> x(b.min.x() - margin,
                                           b.max.x() + margin);
  std::uniform_real_distribution<double> y(b.min.y() - margin,
                                           b.max.y() + margin);
  std::vector<Eigen::Vector2d> queries(n);
  for (Eigen::Vector2d& q : queries) q = Eigen::Vector2d(x(rng), y(rng));
  return queries;
}

bool Inside(const Bounds& b, const Eigen::Vector2d& q) {
  return q.x() >= b.min.x() && q.y() >= b.min.y() && q.x() <= b.max.x() &&
         q.y() <= b.max.y();
}

TEST(MapIndexOptions, IsValid) {
  MapIndexOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.points_per_metre = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(error.empty());
  options = MapIndexOptions();
  options.cell_size_m = -1.0;
  EXPECT_FALSE(options.IsValid(nullptr));
}

TEST(CorrespondenceName, NamesBoth) {
  EXPECT_STREQ(CorrespondenceName(Correspondence::kSampledPoint),
               "sampled_point");
  EXPECT_STREQ(CorrespondenceName(Correspondence::kSegment), "segment");
}

class NearestOnSegmentsTest : public ::testing::TestWithParam<double> {};

TEST_P(NearestOnSegmentsTest, EqualsBruteForce) {
  for (const Map& map : {GridStressMap(), ClutterMap()}) {
    MapIndexOptions options;
    options.cell_size_m = GetParam();
    const MapIndex index(map, options);
    if (GetParam() > 0.0) {
      EXPECT_EQ(index.cell_size_m(), GetParam());
    } else {
      EXPECT_GT(index.cell_size_m(), 0.0);
    }
    // Queries inside the bounds, outside them but within the grid's margin
    // cell, and far outside the grid.
    int inside = 0, outside = 0;
    for (const Eigen::Vector2d& q : RandomQueries(map, 8.0, 5000, 17)) {
      const ClosestPoint expected = map.FindClosest(q);
      const ClosestPoint found = index.NearestOnSegments(q);
      ASSERT_GE(found.segment, 0);
      EXPECT_NEAR(found.distance, expected.distance, 1e-12) << q.transpose();
      EXPECT_NEAR((found.point - expected.point).norm(), 0.0, 1e-9)
          << q.transpose();
      // Equal distance to two walls happens at shared corners; then both
      // answers are that corner. Otherwise the same wall and flag.
      if (found.segment != expected.segment) {
        EXPECT_FALSE(found.interior);
        EXPECT_FALSE(expected.interior);
      } else {
        EXPECT_EQ(found.interior, expected.interior);
      }
      (Inside(map.bounds(), q) ? inside : outside)++;
    }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 1000);
  }
}

TEST_P(NearestOnSegmentsTest, CastRayEqualsBruteForce) {
  // Rays from inside and outside the map in every direction: the grid walk
  // finds the wall every-wall ray casting finds, within the range asked.
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::uniform_real_distribution<double> range(0.0, 30.0);
  for (const Map& map : {GridStressMap(), ClutterMap()}) {
    MapIndexOptions options;
    options.cell_size_m = GetParam();
    const MapIndex index(map, options);
    int hits = 0;
    for (const Eigen::Vector2d& origin : RandomQueries(map, 8.0, 2000, 23)) {
      const double a = angle(random);
      const Eigen::Vector2d direction(std::cos(a), std::sin(a));
      const double max_range = range(random);
      const RayHit expected = CastRay(map, origin, direction);
      const RayHit found = index.CastRay(origin, direction, max_range);
      if (expected.range_m <= max_range) {
        ASSERT_EQ(found.segment >= 0, true) << origin.transpose();
        EXPECT_NEAR(found.range_m, expected.range_m, 1e-9)
            << origin.transpose() << " along " << direction.transpose();
        ++hits;
      } else {
        EXPECT_TRUE(found.segment < 0 || found.range_m > max_range);
      }
      // Unbounded, it is the brute force's answer.
      const RayHit all = index.CastRay(origin, direction,
                                       std::numeric_limits<double>::infinity());
      EXPECT_EQ(all.segment >= 0, expected.segment >= 0);
      if (expected.segment >= 0) {
        EXPECT_NEAR(all.range_m, expected.range_m, 1e-9);
      }
    }
    EXPECT_GT(hits, 200);
  }
}

TEST_P(NearestOnSegmentsTest, CastRayJumpsOverOpenFloorExactly) {
  // A 40 m hall with a few short walls at every angle in it: the rays jump
  // over the open floor by the cells' distance to the nearest listed cell,
  // and must still meet the first wall in their way, including a short
  // wall that only clips the corner of a cell.
  std::vector<Segment> walls = {{{0, 0}, {40, 0}},
                                {{40, 0}, {40, 40}},
                                {{40, 40}, {0, 40}},
                                {{0, 40}, {0, 0}}};
  std::mt19937_64 random(41);
  std::uniform_real_distribution<double> coordinate(2.0, 38.0),
      length(0.01, 1.5), angle(-M_PI, M_PI);
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector2d a(coordinate(random), coordinate(random));
    const double l = length(random), t = angle(random);
    walls.push_back({a, a + l * Eigen::Vector2d(std::cos(t), std::sin(t))});
  }
  const Map map(walls);
  MapIndexOptions options;
  options.cell_size_m = GetParam();
  const MapIndex index(map, options);
  int short_walls_hit = 0;
  for (const Eigen::Vector2d& origin : RandomQueries(map, -1.0, 4000, 43)) {
    const double a = angle(random);
    const Eigen::Vector2d direction(std::cos(a), std::sin(a));
    const RayHit expected = CastRay(map, origin, direction);
    const RayHit found = index.CastRay(origin, direction,
                                       std::numeric_limits<double>::infinity());
    ASSERT_GE(expected.segment, 0);
    ASSERT_GE(found.segment, 0) << origin.transpose();
    EXPECT_NEAR(found.range_m, expected.range_m, 1e-9)
        << origin.transpose() << " along " << direction.transpose();
    if (expected.segment >= 4) ++short_walls_hit;
  }
  EXPECT_GT(short_walls_hit, 100);
}

TEST_P(NearestOnSegmentsTest, ExactOnAndNearWalls) {
  // Points on the walls and a hair off them, where cell boundaries matter,
  // and up to two cells off, where the cells list the walls that can be
  // nearest (MapIndex::BuildNearLists) instead of walking rings: a wall
  // missing from a list would lose to a farther one here.
  for (const Map& map : {GridStressMap(), ClutterMap()}) {
    MapIndexOptions options;
    options.cell_size_m = GetParam();
    const MapIndex index(map, options);
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> t(0.0, 1.0), hair(-0.02, 0.02);
    std::uniform_real_distribution<double> cells(-2.0 * index.cell_size_m(),
                                                 2.0 * index.cell_size_m());
    for (int n = 0; n < 6000; ++n) {
      const Segment& s =
          map.segments()[static_cast<size_t>(n) % map.segments().size()];
      const Eigen::Vector2d off = n % 2 == 0
                                      ? Eigen::Vector2d(hair(rng), hair(rng))
                                      : Eigen::Vector2d(cells(rng), cells(rng));
      const Eigen::Vector2d q = s.a + t(rng) * (s.b - s.a) + off;
      const ClosestPoint expected = map.FindClosest(q);
      const ClosestPoint found = index.NearestOnSegments(q);
      EXPECT_NEAR(found.distance, expected.distance, 1e-12) << q.transpose();
      EXPECT_NEAR((found.point - expected.point).norm(), 0.0, 1e-9)
          << q.transpose();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    CellSizes, NearestOnSegmentsTest, ::testing::Values(0.0, 0.07, 0.5, 3.0),
    [](const ::testing::TestParamInfo<double>& info) {
      return info.param == 0.0
                 ? std::string("Automatic")
                 : "Cell" + std::to_string(static_cast<int>(info.param * 100)) +
                       "cm";
    });

TEST(MapIndex, NearestNeighborEqualsBruteForceOverSampledPoints) {
  const Map map = GridStressMap();
  MapIndexOptions options;
  options.points_per_metre = 20.0;
  const MapIndex index(map, options);
  const std::vector<Eigen::Vector2d>& points = index.sampled().points;
  ASSERT_FALSE(points.empty());
  for (const Eigen::Vector2d& q : RandomQueries(map, 5.0, 2000, 29)) {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : points) {
      best = std::min(best, (p - q).squaredNorm());
    }
    int found = -1;
    double squared_distance = -1.0;
    ASSERT_TRUE(index.NearestNeighbor(q, &found, &squared_distance));
    ASSERT_GE(found, 0);
    ASSERT_LT(found, static_cast<int>(points.size()));
    EXPECT_DOUBLE_EQ(squared_distance, (points[found] - q).squaredNorm());
    // The tree works in float (~1e-6 m at these coordinates): a near tie may
    // pick the other point, no farther than that.
    EXPECT_NEAR(std::sqrt(squared_distance), std::sqrt(best), 1e-5)
        << q.transpose();
  }
}

TEST(MapIndex, MatchUsesTheChosenCorrespondence) {
  const Map map = RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Eigen::Vector2d q(3.013, 0.4);  // above the bottom wall
  const Eigen::Vector2d on_segment = index.Match(q, Correspondence::kSegment);
  EXPECT_NEAR((on_segment - Eigen::Vector2d(3.013, 0.0)).norm(), 0.0, 1e-12);
  const Eigen::Vector2d sampled = index.Match(q, Correspondence::kSampledPoint);
  // At 50 points per metre the nearest sample is x = 3.00 or 3.02.
  EXPECT_NEAR(sampled.y(), 0.0, 1e-12);
  EXPECT_NEAR(sampled.x(), 3.02, 1e-9);
}

class MeanSquaredErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // A noise-free sweep from inside the room, as sensor-frame points.
    SimulatorOptions simulator;
    simulator.add_noise = false;
    const Scans scans = Simulate(map_, pose_, model_, simulator);
    points_ = Preprocess(scans, model_, PreprocessOptions()).Points();
    ASSERT_GT(points_.size(), 300u);
  }

  const Map map_ = RoomMap();
  const SensorModel model_ = SensorModel::Sim180();
  const Pose2 pose_{5.5, 3.0, 0.7};
  const MapIndex index_{map_, MapIndexOptions()};
  std::vector<Eigen::Vector2d> points_;
};

TEST_F(MeanSquaredErrorTest, PerfectlyPlacedPointsHaveNoSegmentError) {
  // Only the rounding to the 1 mm resolution remains: < (0.5 mm)^2.
  const double half_resolution = 0.5 * model_.linear_resolution_m;
  EXPECT_LT(MeanSquaredError(points_, pose_, index_, Correspondence::kSegment),
            half_resolution * half_resolution + 1e-12);
  // Against the sampled points the error is the sampling's: a point is at
  // most half a spacing (1 cm at 50 per metre) from a sample, plus rounding.
  const double half_spacing = 0.5 / 50.0 + half_resolution;
  EXPECT_LT(
      MeanSquaredError(points_, pose_, index_, Correspondence::kSampledPoint),
      half_spacing * half_spacing);
}

TEST_F(MeanSquaredErrorTest, GrowsWhenThePoseIsWrong) {
  const double at_truth =
      MeanSquaredError(points_, pose_, index_, Correspondence::kSegment);
  const Pose2 shifted(pose_.x() + 0.1, pose_.y(), pose_.theta());
  const Pose2 turned(pose_.x(), pose_.y(), pose_.theta() + DegToRad(1.0));
  for (const Pose2& wrong : {shifted, turned}) {
    const double error =
        MeanSquaredError(points_, wrong, index_, Correspondence::kSegment);
    EXPECT_GT(error, 100.0 * at_truth) << wrong.ToString();
    EXPECT_GT(error, 1e-4) << wrong.ToString();
  }
  // A pure shift by d moves every point by d: the error is at most
  // (d + rounding)^2.
  const double bound = 0.1 + 0.5 * model_.linear_resolution_m;
  EXPECT_LE(
      MeanSquaredError(points_, shifted, index_, Correspondence::kSegment),
      bound * bound);
}

TEST_F(MeanSquaredErrorTest, EmptyPointSetHasNoError) {
  EXPECT_EQ(MeanSquaredError({}, pose_, index_, Correspondence::kSegment), 0.0);
}

TEST(MapIndex, FieldIsMadeOnceAndSharedAcrossThreads) {
  const MapIndex index(RoomMap(), MapIndexOptions());
  // Two threads asking for the same field at once get one raster.
  std::shared_ptr<const DistanceField> a, b;
  std::thread t1([&] { a = index.Field(0.1, 0.3); });
  std::thread t2([&] { b = index.Field(0.1, 0.3); });
  t1.join();
  t2.join();
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(index.Field(0.1, 0.3).get(), a.get());
  // Another resolution or cap is another raster, with those values.
  const auto coarse = index.Field(0.2, 0.3);
  const auto wide = index.Field(0.1, 0.5);
  EXPECT_NE(coarse.get(), a.get());
  EXPECT_NE(wide.get(), a.get());
  EXPECT_DOUBLE_EQ(coarse->resolution_m(), 0.2);
  EXPECT_DOUBLE_EQ(wide->truncation_m(), 0.5);
  // What it holds is the map's distance field.
  const DistanceField direct(index.map(), 0.1, 0.3);
  const Eigen::Vector2d p(1.03, 0.07);
  EXPECT_EQ(a->Distance(p), direct.Distance(p));
}

TEST(MapIndex, CachedKeepsAnyDerivedValueByKey) {
  const MapIndex index(RoomMap(), MapIndexOptions());
  int made = 0;
  auto make = [&] {
    ++made;
    return std::make_shared<const int>(42);
  };
  const auto first = index.Cached<int>("answer", make);
  const auto second = index.Cached<int>("answer", make);
  EXPECT_EQ(made, 1);
  EXPECT_EQ(first.get(), second.get());
  EXPECT_EQ(*second, 42);
  index.Cached<int>("another", make);
  EXPECT_EQ(made, 2);
}

}  // namespace
}  // namespace lrfcal
