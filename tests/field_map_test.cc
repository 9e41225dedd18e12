#include "experiments/field_map.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/internal/carmen_log.h"
#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "features/internal/features.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

Segment Wall(double x1, double y1, double x2, double y2) {
  return Segment{Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)};
}

// A 10 m x 6 m room with a 3 m partition from the south wall, and a pillar.
Map Room() {
  return Map({Wall(0, 0, 10, 0), Wall(10, 0, 10, 6), Wall(10, 6, 0, 6),
              Wall(0, 6, 0, 0), Wall(4, 0, 4, 3), Wall(7, 4, 7.6, 4),
              Wall(7.6, 4, 7.6, 4.6), Wall(7.6, 4.6, 7, 4.6),
              Wall(7, 4.6, 7, 4)});
}

// The SICK LMS of the CARMEN logs, 1 cm noise.
SensorModel Sick() {
  SensorModel model;
  model.name = "sick";
  model.fov_rad = M_PI;
  model.std_m = 0.01;
  model.max_range_m = 30.0;
  model.min_range_m = 0.0;
  model.linear_resolution_m = 0.01;
  model.angular_resolution_rad = M_PI / 180.0;
  return model;
}

// A robot's walk around the partition: sweeps every ~0.7 m, turning.
std::vector<Pose2> Walk() {
  std::vector<Pose2> poses;
  for (int i = 0; i < 8; ++i) {
    poses.emplace_back(1.0 + 0.5 * (i % 2), 0.8 + 0.65 * i,
                       DegToRad(90.0 - 25.0 * i));  // up the west side
  }
  for (int i = 0; i < 8; ++i) {
    poses.emplace_back(1.5 + 0.9 * i, 5.2, DegToRad(-20.0 * i));  // east
  }
  for (int i = 0; i < 8; ++i) {
    poses.emplace_back(8.8, 4.8 - 0.55 * i, DegToRad(-90.0 - 30.0 * i));
  }
  for (int i = 0; i < 6; ++i) {
    poses.emplace_back(8.5 - 0.7 * i, 1.0, DegToRad(180.0 + 35.0 * i));
  }
  return poses;
}

double DistanceToMap(const Map& map, const Eigen::Vector2d& p) {
  return map.FindClosest(p).distance;
}

class FieldMapRoom : public ::testing::Test {
 protected:
  void SetUp() override {
    const SensorModel model = Sick();
    poses_ = Walk();
    for (size_t i = 0; i < poses_.size(); ++i) {
      SimulatorOptions sim;
      sim.seed = 100 + i;
      scans_.push_back(Simulate(room_, poses_[i], model, sim)[0]);
    }
    map_ = MakeFieldMap(scans_, poses_, {}, FieldMapOptions(), &stats_);
  }

  const Map room_ = Room();
  std::vector<Pose2> poses_;
  Scans scans_;
  Map map_;
  FieldMapStats stats_;
};

TEST_F(FieldMapRoom, EveryWallMadeLiesOnARoomWall) {
  ASSERT_FALSE(map_.empty());
  for (const Segment& s : map_.segments()) {
    for (double t = 0.0; t <= 1.0; t += 0.1) {
      const Eigen::Vector2d p = s.a + t * (s.b - s.a);
      EXPECT_LT(DistanceToMap(room_, p), 0.03)
          << "wall (" << s.a.transpose() << ") - (" << s.b.transpose()
          << ") at t " << t;
    }
  }
}

TEST_F(FieldMapRoom, TheRoomWallsAreCoveredByFewMergedWalls) {
  // Points every 5 cm along the room's walls.
  int covered = 0, total = 0;
  for (const Segment& w : room_.segments()) {
    const int steps = static_cast<int>(w.Length() / 0.05);
    for (int k = 1; k < steps; ++k) {
      const Eigen::Vector2d p = w.a + (w.b - w.a) * (double(k) / steps);
      ++total;
      covered += DistanceToMap(map_, p) < 0.03;
    }
  }
  EXPECT_GT(covered, 0.95 * total);
  // Thirty sweeps of ten walls (the partition's two faces are two):
  // merged, not a wall a piece.
  EXPECT_GT(stats_.pieces, 100);
  EXPECT_LE(map_.segments().size(), 12u);
}

TEST_F(FieldMapRoom, TheRoomCornersBecomeMapVertices) {
  const std::vector<Vertex> vertices = MapVertices(map_, DegToRad(30.0));
  for (const Eigen::Vector2d& corner :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(10, 6),
        Eigen::Vector2d(0, 6)}) {
    double nearest = INFINITY;
    for (const Vertex& v : vertices) {
      nearest = std::min(nearest, (v.point - corner).norm());
    }
    EXPECT_LT(nearest, 0.05) << "corner " << corner.transpose();
  }
  EXPECT_GT(stats_.joined_corners, 0);
}

TEST_F(FieldMapRoom, WallsSeenByTooFewSweepsAreDropped) {
  // A person in front of the first sweep only.
  Scans scans = scans_;
  std::vector<Pose2> poses = poses_;
  const Map person({Wall(1.6, 2.5, 2.2, 2.5)});
  std::vector<Segment> with_person = room_.segments();
  with_person.push_back(person.segments()[0]);
  SimulatorOptions sim;
  scans.push_back(
      Simulate(Map(with_person), Pose2(1.9, 1.0, M_PI / 2), Sick(), sim)[0]);
  poses.emplace_back(1.9, 1.0, M_PI / 2);
  const Map map = MakeFieldMap(scans, poses, {}, FieldMapOptions());
  for (const Segment& s : map.segments()) {
    EXPECT_GT(DistanceToMap(person, 0.5 * (s.a + s.b)), 0.1);
  }
}

TEST_F(FieldMapRoom, UseSelectsTheSweeps) {
  std::vector<bool> use(scans_.size(), false);
  const Map none = MakeFieldMap(scans_, poses_, use, FieldMapOptions());
  EXPECT_TRUE(none.empty());
}

TEST(ExtractWallPieces, AWallAheadIsOnePieceInTheWorldFrame) {
  const Map wall({Wall(3, -5, 3, 5)});
  const Pose2 pose(1.0, 2.0, 0.3);
  SimulatorOptions sim;
  sim.add_noise = false;
  const Scan scan = Simulate(wall, Pose2(), Sick(), sim)[0];
  const std::vector<WallPiece> pieces =
      ExtractWallPieces(scan, pose, 7, FieldMapOptions());
  ASSERT_EQ(pieces.size(), 1u);
  const WallPiece& p = pieces[0];
  EXPECT_EQ(p.sweep, 7);
  EXPECT_TRUE(p.viewpoint.isApprox(pose.translation()));
  // The wall x = 3 of the sensor frame, moved by 'pose'; beams beyond 75
  // degrees of incidence (|y| > 3 tan 75 = 11 m) are none here, so it spans
  // the wall within the 1 cm rounding.
  for (const Eigen::Vector2d& end : {p.a, p.b}) {
    const Eigen::Vector2d local = pose.inverse() * end;
    EXPECT_NEAR(local.x(), 3.0, 0.01);
    EXPECT_NEAR(std::abs(local.y()), 5.0, 0.25);  // beams 0.2 m apart
  }
  EXPECT_GT(p.moments.count, 100);
  const Eigen::Vector2d centroid = p.moments.Centroid();
  EXPECT_NEAR((pose.inverse() * centroid).x(), 3.0, 0.01);
}

TEST(ExtractWallPieces, GrazingAndFarBeamsAreNotMapped) {
  // A long wall along the sensor's x axis, 1 m to the left: seen at
  // incidences over 75 degrees beyond 3.7 m.
  const Map wall({Wall(0.5, 1, 40, 1)});
  SimulatorOptions sim;
  sim.add_noise = false;
  const Scan scan = Simulate(wall, Pose2(), Sick(), sim)[0];
  const std::vector<WallPiece> pieces =
      ExtractWallPieces(scan, Pose2(), 0, FieldMapOptions());
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_LT(std::max(pieces[0].a.x(), pieces[0].b.x()),
            1.0 / std::tan(DegToRad(90.0 - 75.0)) + 0.2);
}

TEST(MergeWallPieces, ThePiecesOfTwoFacesOfAPartitionStayTwo) {
  auto piece = [](double x, double y0, double y1, double viewpoint_x,
                  int sweep) {
    WallPiece p;
    p.a = Eigen::Vector2d(x, y0);
    p.b = Eigen::Vector2d(x, y1);
    p.viewpoint = Eigen::Vector2d(viewpoint_x, 0.5 * (y0 + y1));
    p.sweep = sweep;
    for (double y = y0; y <= y1; y += 0.05) {
      const Eigen::Vector2d q(x, y);
      p.moments.Add(q);
    }
    return p;
  };
  std::vector<WallPiece> pieces;
  for (int s = 0; s < 3; ++s) {
    pieces.push_back(piece(2.0, 0.2 * s, 2.0 + 0.2 * s, 0.0, s));  // west
    pieces.push_back(piece(2.0, 0.1 * s, 1.5 + 0.1 * s, 4.0, 10 + s));
  }
  FieldMapStats stats;
  const Map map = MergeWallPieces(pieces, FieldMapOptions(), &stats);
  EXPECT_EQ(stats.pieces, 6);
  ASSERT_EQ(map.segments().size(), 2u);
  // Each face spans the union of its pieces.
  std::vector<double> lengths;
  for (const Segment& s : map.segments()) lengths.push_back(s.Length());
  std::sort(lengths.begin(), lengths.end());
  EXPECT_NEAR(lengths[0], 1.7, 1e-6);
  EXPECT_NEAR(lengths[1], 2.4, 1e-6);
}

TEST(MergeWallPieces, ThreeSweepsAreNeededForAWall) {
  WallPiece p;
  p.a = Eigen::Vector2d(0, 0);
  p.b = Eigen::Vector2d(1, 0);
  p.viewpoint = Eigen::Vector2d(0.5, -1);
  p.moments.Add(p.a);
  p.moments.Add(p.b);
  std::vector<WallPiece> pieces = {p, p};
  pieces[1].sweep = 1;
  EXPECT_TRUE(MergeWallPieces(pieces, FieldMapOptions()).empty());
  pieces.push_back(p);
  pieces[2].sweep = 2;
  EXPECT_EQ(MergeWallPieces(pieces, FieldMapOptions()).segments().size(), 1u);
}

TEST(FieldMapOptions, RejectsNonsense) {
  std::string error;
  EXPECT_TRUE(FieldMapOptions().IsValid(&error)) << error;
  FieldMapOptions o;
  o.min_sweeps = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_sweeps"), std::string::npos);
  o = FieldMapOptions();
  o.merge_offset_m = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  o = FieldMapOptions();
  o.features.min_segment_points = 1;
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(RevisitSweeps, LeavesOutTheVisitAndTheMinuteAroundIt) {
  // Sweeps 0-4 near the origin (0-40 s), 5-9 driving away to 50 m
  // (50-90 s), 10-11 back at the origin (200-210 s): a revisit.
  std::vector<double> t = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 200, 210};
  std::vector<Pose2> poses;
  for (int i = 0; i < 5; ++i) poses.emplace_back(0.5 * i, 0, 0);
  for (int i = 5; i < 10; ++i) poses.emplace_back(10.0 * (i - 4), 0, 0);
  poses.emplace_back(0.2, 0.1, 1);
  poses.emplace_back(0.4, 0.1, 1);
  const std::vector<bool> use = RevisitSweeps(t, poses, 2, RevisitOptions());
  // Within 60 s of sweep 2 (20 s): 0-8; its visit (within 10 m): 0-5.
  const std::vector<bool> expected = {false, false, false, false, false, false,
                                      false, false, false, true,  true,  true};
  EXPECT_EQ(use, expected);
  // A robot parked for minutes: its whole stay is the visit.
  std::vector<double> slow = {0, 100, 200, 300, 400};
  std::vector<Pose2> parked(5, Pose2(1, 1, 0));
  parked[4] = Pose2(30, 1, 0);
  EXPECT_EQ(RevisitSweeps(slow, parked, 0, RevisitOptions()),
            std::vector<bool>({false, false, false, false, true}));
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/field_map_test_" + name;
}

TEST(OdometryBeforeSweeps, TheLastOdomBeforeEachSweep) {
  const std::string path = TempPath("odom.log");
  {
    std::ofstream out(path);
    out << "# a log\n"
           "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
           "ODOM 1 2 0.1 0 0 0 1.0 h 1.0\n"
           "ODOM 1.5 2 0.2 0 0 0 1.5 h 1.5\n"
           "FLASER 3 1 2 3 1.4 2 0.2 1.4 2 0.2 2.0 h 2.0\n"
           "FLASER 3 1 2 3 1.6 2 0.2 1.6 2 0.2 3.0 h 3.0\n"
           "ODOM 1.7 2.1 0.3 0 0 0 3.5 h 3.5\n"
           "NEFF 12\n"
           "FLASER 3 1 2 3 1.8 2 0.3 1.8 2 0.3 4.0 h 4.0\n";
  }
  const CarmenLog log = LoadCarmenLog(path);
  const std::vector<std::optional<Pose2>> odometry =
      OdometryBeforeSweeps(path, log);
  ASSERT_EQ(odometry.size(), 3u);
  ASSERT_TRUE(odometry[0].has_value());
  EXPECT_TRUE(test::PosesNear(*odometry[0], Pose2(1.5, 2, 0.2), 1e-12, 1e-12));
  EXPECT_FALSE(odometry[1].has_value());  // no ODOM since the last sweep
  ASSERT_TRUE(odometry[2].has_value());
  EXPECT_TRUE(
      test::PosesNear(*odometry[2], Pose2(1.7, 2.1, 0.3), 1e-12, 1e-12));
  std::remove(path.c_str());
}

TEST(OdometryBeforeSweeps, ABadOdomLineNamesItsLine) {
  const std::string path = TempPath("bad_odom.log");
  {
    std::ofstream out(path);
    out << "ODOM 1 x 0.1 0 0 0 1.0 h 1.0\n"
           "FLASER 3 1 2 3 1.4 2 0.2 1.4 2 0.2 2.0 h 2.0\n";
  }
  const CarmenLog log = LoadCarmenLog(path);
  EXPECT_TRUE(test::ThrowsInputError([&] { OdometryBeforeSweeps(path, log); },
                                     {path, ":1:", "ODOM"}));
  std::remove(path.c_str());
}

TEST(MapCsv, LoadMapReadsItBack) {
  const Map room = Room();
  const std::string csv = MapCsv(room, "made by a test\nsecond line");
  EXPECT_EQ(csv.rfind("# made by a test\n# second line\nx1,y1,x2,y2\n", 0), 0u);
  std::istringstream in(csv);
  EXPECT_TRUE(test::SameWalls(room, ParseMap(in, "room.csv"), 1e-3));
}

}  // namespace
}  // namespace lrfcal
