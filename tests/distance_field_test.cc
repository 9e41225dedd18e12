#include "core/internal/distance_field.h"

#include <gtest/gtest.h>

#include <random>

#include "test_helpers.h"

namespace lrfcal {
namespace {

TEST(DistanceField, MatchesExactDistanceWithinACell) {
  const Map map = test::RoomMap();
  const double resolution = 0.1, cap = 1.0;
  const DistanceField field(map, resolution, cap);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(-2.0, 14.0), y(-2.0, 11.0);
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector2d p(x(rng), y(rng));
    const double exact = std::min(cap, map.FindClosest(p).distance);
    // A cell holds its centre's distance: off by at most half a diagonal.
    ASSERT_NEAR(field.Distance(p), exact, resolution * std::sqrt(0.5) + 1e-6)
        << p.transpose();
  }
}

TEST(DistanceField, OutsideTheRasterIsTheCap) {
  const DistanceField field(test::RoomMap(), 0.25, 0.8);
  EXPECT_FLOAT_EQ(field.Distance(Eigen::Vector2d(-100, 50)), 0.8f);
  EXPECT_FLOAT_EQ(field.Cell(-1, 0), 0.8f);
}

}  // namespace
}  // namespace lrfcal
