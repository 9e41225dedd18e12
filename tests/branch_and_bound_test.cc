#include "solvers/internal/branch_and_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/internal/preprocess.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

TEST(BranchAndBound, FindsTheExhaustiveSearchsBestGridPose) {
  // Exact at its resolution: pruning by the max-pooled bounds over squares
  // of positions and intervals of headings never loses the best pose of the
  // grid (an inadmissible bound would), over all headings or a window of
  // them (a partial guess: fewer headings, so other intervals).
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  BranchAndBoundOptions global;
  global.resolution_m = 0.1;
  global.max_beams = 24;  // keeps the exhaustive oracle quick
  BranchAndBoundOptions windowed = global;
  windowed.window.heading_rad = DegToRad(120.0);
  windowed.window.heading_window_rad = DegToRad(35.0);
  for (const auto& [options, truth] :
       {std::pair{global, Pose2(8.3, 2.7, DegToRad(140.0))},
        std::pair{global, Pose2(3.0, 6.0, 0.3)},
        std::pair{windowed, Pose2(8.3, 2.7, DegToRad(140.0))},
        std::pair{windowed, Pose2(3.0, 6.0, DegToRad(100.0))}}) {
    const std::vector<Eigen::Vector2d> points =
        test::SweepPoints(map, truth, 3);
    Pose2 exhaustive_pose;
    const double exhaustive =
        ExhaustiveBestScore(points, index, options, &exhaustive_pose);
    const std::vector<GridPeak> peaks =
        BranchAndBoundPeaks(points, index, options);
    ASSERT_FALSE(peaks.empty());
    EXPECT_FLOAT_EQ(peaks[0].score, exhaustive);
    for (size_t i = 1; i < peaks.size(); ++i)
      EXPECT_LE(peaks[i].score, peaks[i - 1].score);
    // Peaks further below the best than the grid can cost the truth (a
    // cell a beam, (1 / blur_cells)^2 each, twice over) are not kept.
    const double margin =
        2.0 * options.max_beams / (options.blur_cells * options.blur_cells);
    EXPECT_GE(peaks.back().score, peaks[0].score - margin);
  }
}

TEST(BranchAndBound, NoPoseOfANodeScoresAboveItsBound) {
  // The property exactness rests on, node by node: every pose of a square
  // of positions and an interval of headings scores at most the node's
  // bound (a test of the best pose alone can miss a bound that is too low
  // where the best pose is not). Float sums of the same terms in another
  // order differ by a few ulps.
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  BranchAndBoundOptions options;
  options.resolution_m = 0.1;
  for (const Pose2& truth :
       {Pose2(8.3, 2.7, DegToRad(140.0)), Pose2(3.0, 6.0, 0.3)}) {
    EXPECT_LE(WorstBoundExcess(test::SweepPoints(map, truth, 3), index, options,
                               3000, 7),
              1e-4);
  }
}

TEST(BranchAndBound, RanksTheTruePoseFirstInARoom) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  for (const Pose2& truth :
       {Pose2(8.3, 2.7, DegToRad(140.0)), Pose2(3.0, 6.0, 0.3)}) {
    const std::vector<Candidate> c = BranchAndBoundSearch(
        test::SweepPoints(map, truth, 3), index, BranchAndBoundOptions());
    ASSERT_FALSE(c.empty());
    // A start for the refiner: ICP on 90 beams, at most 50 iterations.
    EXPECT_TRUE(test::PosesNear(truth, c[0].pose, 0.05, DegToRad(1.0)));
  }
}

// The search's summary says how many bounds it evaluated, and whether it
// stopped at its budget; Calibrate then says so in the result's notes (the
// CLI turns the log off, and a search cut short may miss the truth: on a
// 400 x 300 m campus (data/maps/make_campus.py), before the search
// split headings as well as positions, 5 million squares missed it where
// 100 million found it).
TEST(BranchAndBound, ASearchCutShortSaysSoAndCalibrateNotesIt) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Pose2 truth(8.3, 2.7, DegToRad(140.0));
  const std::vector<Eigen::Vector2d> points = test::SweepPoints(map, truth, 3);
  BranchAndBoundSummary whole;
  BranchAndBoundSearch(points, index, BranchAndBoundOptions(), &whole);
  EXPECT_FALSE(whole.stopped);
  EXPECT_GT(whole.nodes, 100);
  BranchAndBoundOptions tight;
  tight.max_nodes = whole.nodes / 10;
  BranchAndBoundSummary cut;
  BranchAndBoundSearch(points, index, tight, &cut);
  EXPECT_TRUE(cut.stopped);
  EXPECT_EQ(cut.nodes, tight.max_nodes);

  CalibrationSettings options;
  options.method = Method::kBnb;
  options.bnb.max_nodes = tight.max_nodes;
  const Scans scans =
      Simulate(map, truth, SensorModel::Sim180(), SimulatorOptions());
  const CalibrationResult result =
      Calibrate(index, scans, SensorModel::Sim180(), InitialGuess(), options);
  const bool noted = std::any_of(
      result.notes.begin(), result.notes.end(), [](const std::string& note) {
        return note.find("stopped at its budget") != std::string::npos;
      });
  EXPECT_TRUE(noted);
  options.bnb.max_nodes = BranchAndBoundOptions().max_nodes;
  const CalibrationResult full =
      Calibrate(index, scans, SensorModel::Sim180(), InitialGuess(), options);
  for (const std::string& note : full.notes)
    EXPECT_EQ(note.find("stopped at its budget"), std::string::npos) << note;
}

TEST(BranchAndBound, WindowsOfAPartialGuessAreHonoured) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Pose2 truth(8.3, 2.7, DegToRad(140.0));
  BranchAndBoundOptions options;
  options.window.center = Eigen::Vector2d(7.0, 3.5);
  options.window.radius_m = 2.0;
  options.window.heading_rad = DegToRad(130.0);
  options.window.heading_window_rad = DegToRad(20.0);
  const std::vector<GridPeak> peaks =
      BranchAndBoundPeaks(test::SweepPoints(map, truth, 4), index, options);
  ASSERT_FALSE(peaks.empty());
  for (const GridPeak& p : peaks) {
    EXPECT_LE(std::abs(p.pose.x() - 7.0), 2.1);
    EXPECT_LE(std::abs(p.pose.y() - 3.5), 2.1);
    EXPECT_LE(std::abs(NormalizeAngle(p.pose.theta() - DegToRad(130.0))),
              DegToRad(20.5));
  }
  const std::vector<Candidate> c =
      BranchAndBoundSearch(test::SweepPoints(map, truth, 4), index, options);
  ASSERT_FALSE(c.empty());
  EXPECT_TRUE(test::PosesNear(truth, c[0].pose, 0.05, DegToRad(0.5)));
}

TEST(BranchAndBound, RectangleGivesBothHalfTurnTwins) {
  const Map rectangle({Segment{{0, 0}, {10, 0}}, Segment{{10, 0}, {10, 6}},
                       Segment{{10, 6}, {0, 6}}, Segment{{0, 6}, {0, 0}}});
  const MapIndex index(rectangle, MapIndexOptions());
  const Pose2 truth(3.0, 2.0, DegToRad(30.0));
  const Pose2 twin(7.0, 4.0, DegToRad(210.0));
  const std::vector<Candidate> c = BranchAndBoundSearch(
      test::SweepPoints(rectangle, truth, 5), index, BranchAndBoundOptions());
  bool truth_found = false, twin_found = false;
  for (const Candidate& k : c) {
    truth_found |= test::PosesNear(truth, k.pose, 0.05, DegToRad(0.5));
    twin_found |= test::PosesNear(twin, k.pose, 0.05, DegToRad(0.5));
  }
  EXPECT_TRUE(truth_found);
  EXPECT_TRUE(twin_found);
}

}  // namespace
}  // namespace lrfcal
