#include "experiments/field_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/internal/map_ros.h"
#include "core/map.h"

namespace lrfcal {
namespace {

// A 4 m square room whose walls run through cell centres of a 5 cm grid
// with its origin at (-1, -1): x and y = 0.025 and 4.025.
constexpr double kLow = 0.025, kHigh = 4.025;

// A sweep of 'beams' over the full circle from 'pose', each range the
// distance to the room's walls.
Scan SweepInRoom(const Pose2& pose, int beams) {
  Scan scan;
  for (int i = 0; i < beams; ++i) {
    const double angle = -M_PI + 2.0 * M_PI * i / beams;
    const double world = pose.theta() + angle;
    const double c = std::cos(world), s = std::sin(world);
    double range = 1e9;
    if (c > 1e-12) range = std::min(range, (kHigh - pose.x()) / c);
    if (c < -1e-12) range = std::min(range, (kLow - pose.x()) / c);
    if (s > 1e-12) range = std::min(range, (kHigh - pose.y()) / s);
    if (s < -1e-12) range = std::min(range, (kLow - pose.y()) / s);
    scan.angles_rad.push_back(angle);
    scan.ranges_m.push_back(range);
  }
  return scan;
}

TEST(FieldGrid, ASquareRoomTracedFromTwoPosesHasItsWallsOccupiedAndIsFree) {
  const FieldGridOptions options;  // 5 cm, 20 m, > 0.25, 1 hit
  HitMissGrid grid(Eigen::Vector2d(-1.0, -1.0), 120, 120, options);
  const std::vector<Pose2> poses = {Pose2(1.0, 1.2, 0.3),
                                    Pose2(3.1, 2.6, -2.0)};
  std::vector<Scan> scans;
  for (const Pose2& p : poses) scans.push_back(SweepInRoom(p, 1440));
  for (size_t j = 0; j < poses.size(); ++j) grid.Trace(scans[j], poses[j], 1);
  const OccupancyGrid occupancy = grid.Occupancy();
  ASSERT_EQ(occupancy.width, 120);
  ASSERT_EQ(occupancy.height, 120);

  // Every cell along each wall (the corners' cells aside) is occupied.
  int wall_cells = 0;
  for (double t = 0.2; t <= 3.85; t += 0.05) {
    for (const Eigen::Vector2d& p :
         {Eigen::Vector2d(kLow, t), Eigen::Vector2d(kHigh, t),
          Eigen::Vector2d(t, kLow), Eigen::Vector2d(t, kHigh)}) {
      const Eigen::Vector2i c = grid.CellOf(p);
      EXPECT_TRUE(occupancy.Occupied(c.x(), c.y()))
          << p.transpose() << " hits " << grid.hits(c.x(), c.y()) << " misses "
          << grid.misses(c.x(), c.y());
      ++wall_cells;
    }
  }
  EXPECT_GT(wall_cells, 250);
  // Inside, a cell from the walls is free and the beams crossed it; outside
  // nothing was seen.
  for (int column = 0; column < occupancy.width; ++column) {
    for (int row = 0; row < occupancy.height; ++row) {
      const Eigen::Vector2d centre(-1.0 + 0.05 * (column + 0.5),
                                   -1.0 + 0.05 * (row + 0.5));
      const bool inside = centre.x() > kLow + 0.1 && centre.x() < kHigh - 0.1 &&
                          centre.y() > kLow + 0.1 && centre.y() < kHigh - 0.1;
      const bool outside = centre.x() < kLow - 0.1 ||
                           centre.x() > kHigh + 0.1 ||
                           centre.y() < kLow - 0.1 || centre.y() > kHigh + 0.1;
      if (inside) {
        EXPECT_FALSE(occupancy.Occupied(column, row)) << centre.transpose();
        EXPECT_EQ(grid.hits(column, row), 0) << centre.transpose();
      }
      if (outside) {
        EXPECT_EQ(grid.hits(column, row) + grid.misses(column, row), 0)
            << centre.transpose();
      }
    }
  }
  // Near each pose, every beam passed.
  for (const Pose2& p : poses) {
    const Eigen::Vector2i c = grid.CellOf(p.translation());
    EXPECT_GE(grid.misses(c.x(), c.y()), 1440);
  }

  // The walls WallsFromGrid makes of it lie on the room's four sides and
  // cover them.
  const Map map = WallsFromGrid(occupancy, "room");
  ASSERT_FALSE(map.segments().empty());
  double covered[4] = {0, 0, 0, 0};  // x low, x high, y low, y high
  for (const Segment& s : map.segments()) {
    for (const Eigen::Vector2d& p : {s.a, s.b}) {
      const double off =
          std::min({std::abs(p.x() - kLow), std::abs(p.x() - kHigh),
                    std::abs(p.y() - kLow), std::abs(p.y() - kHigh)});
      EXPECT_LT(off, 0.06) << p.transpose();
    }
    const Eigen::Vector2d d = s.b - s.a;
    if (std::abs(d.x()) < 1e-9) {
      covered[std::abs(s.a.x() - kLow) < 0.06 ? 0 : 1] += std::abs(d.y());
    } else if (std::abs(d.y()) < 1e-9) {
      covered[std::abs(s.a.y() - kLow) < 0.06 ? 2 : 3] += std::abs(d.x());
    }
  }
  for (double length : covered) EXPECT_GT(length, 3.5);

  // Removing the sweeps undoes them exactly.
  for (size_t j = 0; j < poses.size(); ++j) grid.Trace(scans[j], poses[j], -1);
  for (int column = 0; column < grid.width(); ++column) {
    for (int row = 0; row < grid.height(); ++row) {
      ASSERT_EQ(grid.hits(column, row), 0);
      ASSERT_EQ(grid.misses(column, row), 0);
    }
  }
}

TEST(FieldGrid, CoveringHoldsEveryTracedBeamAndSkipsNoReturnsAndFarOnes) {
  FieldGridOptions options;
  options.max_range_m = 3.0;
  Scan scan;
  scan.angles_rad = {0.0, M_PI / 2, M_PI};
  scan.ranges_m = {2.0, NAN, 5.0};  // traced, no return, beyond 3 m
  const Pose2 pose(10.0, -4.0, 0.0);
  HitMissGrid grid = HitMissGrid::Covering({scan}, {pose}, options);
  grid.Trace(scan, pose, 1);
  const Eigen::Vector2i end = grid.CellOf(Eigen::Vector2d(12.0, -4.0));
  ASSERT_TRUE(end.x() >= 0 && end.x() < grid.width() && end.y() >= 0 &&
              end.y() < grid.height());
  EXPECT_EQ(grid.hits(end.x(), end.y()), 1);
  int hits = 0, misses = 0;
  for (int column = 0; column < grid.width(); ++column) {
    for (int row = 0; row < grid.height(); ++row) {
      hits += grid.hits(column, row);
      misses += grid.misses(column, row);
    }
  }
  EXPECT_EQ(hits, 1);
  // 2 m of 5 cm cells before the end cell, less the last 10 cm.
  EXPECT_EQ(misses, 38);
  // One hit and no miss is a wall; three beams that cross the cell and end
  // farther on make it free (1 / 4 is not over 0.25).
  EXPECT_TRUE(grid.Occupancy().Occupied(end.x(), end.y()));
  Scan longer;
  longer.angles_rad = {0.0};
  longer.ranges_m = {2.9};
  for (int i = 0; i < 3; ++i) grid.Trace(longer, pose, 1);
  EXPECT_EQ(grid.hits(end.x(), end.y()), 1);
  EXPECT_EQ(grid.misses(end.x(), end.y()), 3);
  EXPECT_FALSE(grid.Occupancy().Occupied(end.x(), end.y()));
}

}  // namespace
}  // namespace lrfcal
