// The scenario B and D initialisers alone: the angle sweep and the grid
// search rank the true pose first on a small room, the same for any thread
// count.

#include <gtest/gtest.h>

#include "core/internal/preprocess.h"
#include "core/simulator.h"
#include "solvers/internal/angle_sweep.h"
#include "solvers/internal/grid_search.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

class SearchTest : public ::testing::Test {
 protected:
  SearchTest()
      : map_(test::RoomMap()),
        index_(map_, MapIndexOptions()),
        truth_(8.3, 2.7, DegToRad(140.0)) {
    SimulatorOptions sim;
    sim.seed = 3;
    const SensorModel model = SensorModel::Sim180();
    points_ = Preprocess(Simulate(map_, truth_, model, sim), model,
                         PreprocessOptions())
                  .Points();
  }

  Map map_;
  MapIndex index_;
  Pose2 truth_;
  std::vector<Eigen::Vector2d> points_;
};

TEST_F(SearchTest, SweepFromTheTruePositionRanksTheTruthFirst) {
  const std::vector<Candidate> c =
      SweepHeadings(points_, index_, truth_.translation(), AngleSweepOptions());
  ASSERT_FALSE(c.empty());
  // ICP on 90 of 361 beams at sigma 50 mm: a few cm before refinement.
  EXPECT_TRUE(test::PosesNear(truth_, c[0].pose, 0.05, DegToRad(0.5)));
  EXPECT_EQ(c[0].method, "sweep");
}

TEST_F(SearchTest, GridWithNoGuessRanksTheTruthFirst) {
  const std::vector<Candidate> c =
      GridIcpSearch(points_, index_, GridSearchOptions());
  ASSERT_FALSE(c.empty());
  EXPECT_TRUE(test::PosesNear(truth_, c[0].pose, 0.05, DegToRad(0.5)));
  for (size_t i = 1; i < c.size(); ++i) EXPECT_GE(c[i].score, c[i - 1].score);
}

TEST_F(SearchTest, GridWindowFindsTheTruthFromAGuessMetresOff) {
  GridSearchOptions options;
  options.window.center = truth_.translation() + Eigen::Vector2d(-2.5, 1.5);
  options.window.radius_m = 4.0;
  const std::vector<Candidate> c = GridIcpSearch(points_, index_, options);
  ASSERT_FALSE(c.empty());
  EXPECT_TRUE(test::PosesNear(truth_, c[0].pose, 0.05, DegToRad(0.5)));
}

TEST_F(SearchTest, SameCandidatesForAnyThreadCount) {
  GridSearchOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const std::vector<Candidate> a = GridIcpSearch(points_, index_, one);
  const std::vector<Candidate> b = GridIcpSearch(points_, index_, two);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.x(), b[i].pose.x());
    EXPECT_EQ(a[i].pose.y(), b[i].pose.y());
    EXPECT_EQ(a[i].pose.theta(), b[i].pose.theta());
    EXPECT_EQ(a[i].score, b[i].score);
  }
}

TEST(GridStartPositions, InsideTheWallsAndClearOfThem) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const std::vector<Eigen::Vector2d> positions =
      GridStartPositions(index, 0.5, SearchWindow());
  // The room is 12 x 8 m: about (12 / 0.5) * (8 / 0.5) points, minus those
  // near the walls.
  EXPECT_GT(positions.size(), 250u);
  for (const Eigen::Vector2d& p : positions) {
    EXPECT_TRUE(p.x() > 0 && p.x() < 12 && p.y() > 0 && p.y() < 9)
        << p.transpose();
    EXPECT_GE(map.FindClosest(p).distance, 0.125);
  }
  const MapIndex walls(map, MapIndexOptions());
  EXPECT_TRUE(InsideWalls(walls, Eigen::Vector2d(6, 4)));
  EXPECT_FALSE(InsideWalls(walls, Eigen::Vector2d(20, 4)));
  EXPECT_FALSE(InsideWalls(walls, Eigen::Vector2d(6, -3)));
}

TEST(GridStartPositions, WindowKeepsOnlyNearbyPositions) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  SearchWindow window;
  window.center = Eigen::Vector2d(3, 3);
  window.radius_m = 1.5;
  const auto positions = GridStartPositions(index, 0.5, window);
  EXPECT_FALSE(positions.empty());
  for (const auto& p : positions) EXPECT_LE((p - *window.center).norm(), 1.5);
}

}  // namespace
}  // namespace lrfcal
