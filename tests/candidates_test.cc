#include "solvers/internal/candidates.h"

#include <gtest/gtest.h>

#include "core/internal/map_index.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

TEST(SelectDistinct, BestFirstAndNoNearDuplicates) {
  std::vector<Candidate> in = {
      {Pose2(5, 5, 0.0), 3.0, "a"},
      {Pose2(1, 1, 0.0), 1.0, "b"},
      {Pose2(1.2, 1, 0.01), 1.5, "c"},        // 0.2 m from b: the same pose
      {Pose2(1, 1, DegToRad(90)), 2.0, "d"},  // same place, other heading
  };
  const std::vector<Candidate> out = SelectDistinct(in, 10, Separation());
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].method, "b");
  EXPECT_EQ(out[1].method, "d");
  EXPECT_EQ(out[2].method, "a");
  EXPECT_EQ(SelectDistinct(in, 1, Separation()).size(), 1u);
}

TEST(SelectDistinct, OrderDoesNotDependOnInputOrder) {
  std::vector<Candidate> in = {{Pose2(3, 1, 0), 1.0, "x"},
                               {Pose2(1, 3, 0), 1.0, "y"}};
  std::vector<Candidate> reversed(in.rbegin(), in.rend());
  EXPECT_EQ(SelectDistinct(in, 2, Separation())[0].method,
            SelectDistinct(reversed, 2, Separation())[0].method);
}

TEST(Subsample, SpreadsOverTheScanAndKeepsAtMostTheCount) {
  std::vector<Eigen::Vector2d> points(361, Eigen::Vector2d::Zero());
  for (size_t i = 0; i < points.size(); ++i) points[i].x() = i;
  const auto kept = Subsample(points, 90);
  EXPECT_EQ(kept.size(), 90u);
  EXPECT_EQ(kept.front().x(), 0.0);
  EXPECT_GT(kept.back().x(), 350.0);
  EXPECT_EQ(Subsample(points, 0).size(), points.size());
}

class TruncatedErrorTest : public ::testing::Test {
 protected:
  TruncatedErrorTest()
      : map_(test::RoomMap()), index_(map_, MapIndexOptions()) {}
  Map map_;
  MapIndex index_;
};

TEST_F(TruncatedErrorTest, CapsEachBeam) {
  // From (6, 4) facing +x: one beam 1 cm short of the east wall, one ending
  // in the middle of the room, 3 m from any wall.
  const Pose2 pose(6, 4, 0);
  const std::vector<Eigen::Vector2d> points = {{5.99, 0.0}, {0.0, 0.0}};
  const TruncatedError e = TruncatedErrorStats(points, pose, index_, 0.25);
  EXPECT_NEAR(e.mean, (0.01 * 0.01 + 0.25 * 0.25) / 2, 1e-9);
  EXPECT_GT(e.standard_error, 0.0);
}

TEST_F(TruncatedErrorTest, FreeSpaceChargesBeamsThroughWalls) {
  // From (1, 4) facing +x, a beam ending exactly on the east wall at x = 12
  // crosses nothing; from (3, 7) facing down, a beam ending on the south
  // wall crosses the diagonal wall (2, 5)-(4, 6.5) on its way.
  const std::vector<Eigen::Vector2d> east = {{11.0, 0.0}};
  const TruncatedError clear =
      TruncatedErrorStats(east, Pose2(1, 4, 0), index_, 0.25, true);
  EXPECT_EQ(clear.through_walls, 0);
  EXPECT_NEAR(clear.mean, 0.0, 1e-12);
  const std::vector<Eigen::Vector2d> down = {{7.0, 0.0}};
  const Pose2 facing_down(3, 7, DegToRad(-90));
  EXPECT_NEAR(TruncatedErrorStats(down, facing_down, index_, 0.25).mean, 0.0,
              1e-12);
  const TruncatedError crossing =
      TruncatedErrorStats(down, facing_down, index_, 0.25, true);
  EXPECT_EQ(crossing.through_walls, 1);
  EXPECT_NEAR(crossing.mean, 0.25 * 0.25, 1e-12);
}

}  // namespace
}  // namespace lrfcal
