// Scenario D on occupancy-grid maps: a room that is exactly point-symmetric
// looks the same from a pose and from its point mirror (180 degrees about
// the room's centre), so the calibration must either find the pose or say
// it is ambiguous with both poses among its candidates; never the mirror
// with status ok. A small asymmetry (one pillar more on one side) makes
// the answer unique: it must then be right and ok.
//
// The regression: on a public ROS map with central symmetry, scenario D's
// vertex matching took the mirror pose (0.7 m and 180 degrees off) without
// a flag and the global search never ran.

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/internal/map_ros.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"

namespace lrfcal {
namespace {

constexpr double kCell = 0.05;  // m, as the ROS maps of nav2

// A rectangular room of 'width' x 'height' cells (walls one cell thick on
// the border) with square pillars of 'side' cells whose bottom-left cell
// is at each of 'pillars' (column, row).
struct Pillar {
  int column, row, side;
};
OccupancyGrid Room(int width, int height, const std::vector<Pillar>& pillars) {
  OccupancyGrid grid;
  grid.width = width;
  grid.height = height;
  grid.resolution_m = kCell;
  grid.occupied.assign(static_cast<size_t>(width) * height, 0);
  auto set = [&](int c, int r) {
    grid.occupied[static_cast<size_t>(r) * width + c] = 1;
  };
  for (int c = 0; c < width; ++c) {
    set(c, 0);
    set(c, height - 1);
  }
  for (int r = 0; r < height; ++r) {
    set(0, r);
    set(width - 1, r);
  }
  for (const Pillar& p : pillars) {
    for (int dc = 0; dc < p.side; ++dc) {
      for (int dr = 0; dr < p.side; ++dr) set(p.column + dc, p.row + dr);
    }
  }
  return grid;
}

// The pillar that cell (c, r) -> (width-1-c, height-1-r) makes of 'p'.
Pillar Mirrored(const Pillar& p, int width, int height) {
  return {width - p.column - p.side, height - p.row - p.side, p.side};
}

// An 8 m x 5 m room (not square: only the half turn maps it onto itself)
// with two notches cut into its long walls and two pillars, each pair at
// point-symmetric places: a room whose only symmetry is the half turn
// about its centre.
constexpr int kWidth = 160, kHeight = 100;
std::vector<Pillar> SymmetricPillars() {
  // Notches: blocks standing on the bottom wall and hanging from the top
  // one; pillars: free-standing squares.
  const std::vector<Pillar> one_side = {{40, 1, 12}, {100, 30, 8}};
  std::vector<Pillar> all = one_side;
  for (const Pillar& p : one_side) all.push_back(Mirrored(p, kWidth, kHeight));
  return all;
}

// The point mirror of 'pose' about the room's centre.
Pose2 MirrorPose(const Pose2& pose) {
  const double cx = kWidth * kCell / 2.0, cy = kHeight * kCell / 2.0;
  return Pose2(2.0 * cx - pose.x(), 2.0 * cy - pose.y(), pose.theta() + M_PI);
}

// How far a right pose may be off, from the noise the result reports: 5
// of its stds plus a cell (the walls lie on the cells' centres, up to half
// a cell from the real ones either way) and, for the heading, a cell's
// shift seen across 2 m, the room's typical range.
struct Tolerance {
  double position_m;
  double heading_rad;
};
Tolerance ToleranceOf(const CalibrationResult& r) {
  EXPECT_TRUE(r.covariance_valid);
  return {5.0 * std::hypot(r.std.x_m, r.std.y_m) + kCell,
          5.0 * r.std.theta_rad + std::atan2(kCell, 2.0)};
}
bool Near(const Pose2& truth, const Pose2& pose, const Tolerance& t) {
  const PoseError e = ComparePoses(truth, pose);
  return e.position_m < t.position_m && e.heading_rad < t.heading_rad;
}

std::string Describe(const CalibrationResult& r, const Pose2& truth) {
  std::string text = std::string("status ") + StatusName(r.status) + " (" +
                     r.reason + "), method " + r.method + "; truth (" +
                     std::to_string(truth.x()) + ", " +
                     std::to_string(truth.y()) + ", " +
                     std::to_string(RadToDeg(truth.theta())) + " deg)";
  for (const RefinedCandidate& c : r.candidates) {
    const PoseError e = ComparePoses(truth, c.pose);
    text += "\n  candidate " + c.method + " (" + std::to_string(c.pose.x()) +
            ", " + std::to_string(c.pose.y()) + ", " +
            std::to_string(RadToDeg(c.pose.theta())) +
            " deg): " + std::to_string(e.position_m * 1e3) + " mm, " +
            std::to_string(RadToDeg(e.heading_rad)) + " deg off, rms " +
            std::to_string(c.rms_error_m * 1e3) + " mm, score " +
            std::to_string(c.score) + " +- " +
            std::to_string(c.score_standard_error);
  }
  for (const std::string& note : r.notes) text += "\n  note: " + note;
  return text;
}

// Scenario D (no guess) from 'sweeps' sim180 sweeps at 'truth' simulated
// on the grid's own walls.
CalibrationResult CalibrateD(const Map& map, const Pose2& truth, int sweeps,
                             uint64_t seed) {
  SimulatorOptions sim;
  sim.num_scans = sweeps;
  sim.seed = seed;
  const SensorModel model = SensorModel::Sim180();
  const Scans scans = Simulate(map, truth, model, sim);
  const MapIndex index(map, CalibrationSettings().map_index);
  return Calibrate(index, scans, model, InitialGuess(), CalibrationSettings());
}

// Poses off the centre, looking at both kinds of feature or at one.
const Pose2 kPoses[] = {
    Pose2(2.1, 1.3, DegToRad(30.0)),
    Pose2(6.0, 2.9, DegToRad(-100.0)),
    Pose2(1.4, 3.9, DegToRad(170.0)),
};

TEST(CalibrateGrid, ThePointSymmetricRoomReallyIsPointSymmetric) {
  const Map map =
      WallsFromGrid(Room(kWidth, kHeight, SymmetricPillars()), "room.pgm");
  EXPECT_NEAR(map.std_m(), kCell / std::sqrt(3.0), 1e-12);
  // Every wall's mirror is a wall.
  for (const Segment& s : map.segments()) {
    const Pose2 a = MirrorPose(Pose2(s.a, 0.0)), b = MirrorPose(Pose2(s.b, 0));
    bool found = false;
    for (const Segment& t : map.segments()) {
      found |= ((t.a - a.translation()).norm() < 1e-9 &&
                (t.b - b.translation()).norm() < 1e-9) ||
               ((t.a - b.translation()).norm() < 1e-9 &&
                (t.b - a.translation()).norm() < 1e-9);
    }
    EXPECT_TRUE(found) << "(" << s.a.transpose() << ") - (" << s.b.transpose()
                       << ")";
  }
}

// Right, or ambiguous with the truth among the candidates; never the
// mirror (or any wrong pose) with status ok.
class PointSymmetricGrid : public ::testing::TestWithParam<int> {};

TEST_P(PointSymmetricGrid, ScenarioDIsRightOrAmbiguousWithTheTruth) {
  const Map map =
      WallsFromGrid(Room(kWidth, kHeight, SymmetricPillars()), "room.pgm");
  const int sweeps = GetParam();
  for (size_t i = 0; i < std::size(kPoses); ++i) {
    const Pose2& truth = kPoses[i];
    const CalibrationResult r = CalibrateD(map, truth, sweeps, 1 + i);
    SCOPED_TRACE("pose " + std::to_string(i) + ": " + Describe(r, truth));
    const Tolerance tolerance = ToleranceOf(r);
    if (r.status == CalibrationStatus::kAmbiguous) {
      bool truth_listed = false, mirror_listed = false;
      for (const RefinedCandidate& c : r.candidates) {
        truth_listed |= Near(truth, c.pose, tolerance);
        mirror_listed |= Near(MirrorPose(truth), c.pose, tolerance);
      }
      EXPECT_TRUE(truth_listed);
      EXPECT_TRUE(mirror_listed);
    } else {
      // Not flagged: it must be the truth (and usable).
      EXPECT_EQ(r.status, CalibrationStatus::kOk);
      EXPECT_TRUE(Near(truth, r.pose, tolerance));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sweeps, PointSymmetricGrid, ::testing::Values(1, 10),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "Sweeps";
                         });

// Nearly point-symmetric, as a real ROS map of a symmetric building is: the
// free-standing pillar's mirror sits 'shift' cells off its mirror place,
// so the mirror pose fits somewhat worse than the truth but not badly.
// The answer: right (and ok or ambiguous), or ambiguous with the truth
// among the candidates; never a wrong pose with status ok.
class NearlySymmetricGrid : public ::testing::TestWithParam<int> {};

TEST_P(NearlySymmetricGrid, ScenarioDIsNeverSilentlyTheMirror) {
  const std::vector<Pillar> one_side = {{40, 1, 12}, {100, 30, 8}};
  std::vector<Pillar> pillars = one_side;
  pillars.push_back(Mirrored(one_side[0], kWidth, kHeight));
  Pillar shifted = Mirrored(one_side[1], kWidth, kHeight);
  shifted.column += GetParam();
  pillars.push_back(shifted);
  const Map map = WallsFromGrid(Room(kWidth, kHeight, pillars), "room.pgm");
  for (size_t i = 0; i < std::size(kPoses); ++i) {
    const Pose2& truth = kPoses[i];
    const CalibrationResult r = CalibrateD(map, truth, 1, 1 + i);
    SCOPED_TRACE("pose " + std::to_string(i) + ": " + Describe(r, truth));
    const Tolerance tolerance = ToleranceOf(r);
    if (r.status == CalibrationStatus::kAmbiguous) {
      bool truth_listed = false;
      for (const RefinedCandidate& c : r.candidates) {
        truth_listed |= Near(truth, c.pose, tolerance);
      }
      EXPECT_TRUE(truth_listed);
    } else {
      EXPECT_EQ(r.status, CalibrationStatus::kOk);
      EXPECT_TRUE(Near(truth, r.pose, tolerance));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PillarShift, NearlySymmetricGrid,
                         ::testing::Values(2, 6),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "Cells";
                         });

// How many beams of a noise-free sim180 sweep differ by over 10 cm between
// 'a' and 'b' on 'map': what tells the two poses apart.
int BeamsThatDiffer(const Map& map, const Pose2& a, const Pose2& b) {
  SimulatorOptions exact;
  exact.add_noise = false;
  const SensorModel model = SensorModel::Sim180();
  const Scan sa = Simulate(map, a, model, exact)[0];
  const Scan sb = Simulate(map, b, model, exact)[0];
  int differ = 0;
  for (size_t k = 0; k < sa.size(); ++k) {
    const bool va = Scan::IsValidRange(sa.ranges_m[k]),
               vb = Scan::IsValidRange(sb.ranges_m[k]);
    differ +=
        va != vb || (va && std::abs(sa.ranges_m[k] - sb.ranges_m[k]) > 0.1);
  }
  return differ;
}

// One pillar more, on one side only: where the sweep at the truth or at
// its mirror sees it, the mirror no longer fits, so the answer is the
// truth and ok. (A sweep that sees neither the pillar nor the place its
// mirror would be is the same from both poses, and ambiguous is then the
// right answer: the poses are chosen so that one of them sees it.)
TEST(CalibrateGrid, ScenarioDIsRightAndOkWhenOnePillarBreaksTheSymmetry) {
  std::vector<Pillar> pillars = SymmetricPillars();
  pillars.push_back({130, 70, 10});  // x 6.5..7.0, y 3.5..4.0
  const Map map = WallsFromGrid(Room(kWidth, kHeight, pillars), "room.pgm");
  const Pose2 poses[] = {
      kPoses[0],                         // sees the pillar
      kPoses[1],                         // its mirror sees the pillar
      Pose2(1.4, 3.9, DegToRad(-10.0)),  // sees it; its mirror the gap
  };
  for (size_t i = 0; i < std::size(poses); ++i) {
    const Pose2& truth = poses[i];
    ASSERT_GE(BeamsThatDiffer(map, truth, MirrorPose(truth)), 10) << i;
    const CalibrationResult r = CalibrateD(map, truth, 1, 1 + i);
    SCOPED_TRACE("pose " + std::to_string(i) + ": " + Describe(r, truth));
    EXPECT_EQ(r.status, CalibrationStatus::kOk);
    EXPECT_TRUE(Near(truth, r.pose, ToleranceOf(r)));
  }
}

}  // namespace
}  // namespace lrfcal
