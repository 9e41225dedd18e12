#include "solvers/internal/voting.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/internal/preprocess.h"
#include "core/simulator.h"
#include "solvers/internal/icp.h"
#include "solvers/internal/refiner.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

// One noisy sim180 sweep at 'truth', preprocessed.
PreprocessedScan Sweep(const Map& map, const Pose2& truth, uint64_t seed) {
  SimulatorOptions sim;
  sim.seed = seed;
  const SensorModel model = SensorModel::Sim180();
  return Preprocess(Simulate(map, truth, model, sim), model,
                    PreprocessOptions());
}

double Farthest(const std::vector<Eigen::Vector2d>& points) {
  double farthest = 0.0;
  for (const Eigen::Vector2d& p : points) {
    farthest = std::max(farthest, p.norm());
  }
  return farthest;
}

TEST(VotingOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(VotingOptions().IsValid(&error)) << error;
  EXPECT_TRUE(VotingOptions().IsValid(nullptr));
}

TEST(VotingOptions, RejectsBadValues) {
  std::vector<VotingOptions> bad(8);
  bad[0].heading_window_rad = -0.1;
  bad[1].heading_window_rad = 4.0;  // beyond pi
  bad[2].cell_size_m = -1.0;
  bad[3].cell_size_m = std::nan("");
  bad[4].max_candidates = 0;
  bad[5].num_threads = -1;
  bad[6].truncation_m = 0.0;
  bad[7].truncation_m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < bad.size(); ++i) {
    std::string error;
    EXPECT_FALSE(bad[i].IsValid(&error)) << "case " << i;
    EXPECT_FALSE(error.empty()) << "case " << i;
    EXPECT_FALSE(bad[i].IsValid(nullptr)) << "case " << i;
  }
}

class VotingRoomTest : public ::testing::Test {
 protected:
  VotingRoomTest() : map_(test::RoomMap()), index_(map_, MapIndexOptions()) {}

  Map map_;
  MapIndex index_;
};

TEST_F(VotingRoomTest, EmptyScanHasNoCandidates) {
  EXPECT_TRUE(VoteForPose({}, index_, 0.0, VotingOptions()).empty());
}

TEST_F(VotingRoomTest, RanksTheTruePoseFirstForHeadingGuessesOff) {
  // An explicit cell, so that "within a cell and a heading step" is known
  // here: the step is 2 cells over the farthest beam.
  VotingOptions options;
  options.cell_size_m = 0.15;
  const Pose2 truths[] = {
      Pose2(3.0, 2.0, DegToRad(0.0)), Pose2(9.0, 6.0, DegToRad(120.0)),
      Pose2(5.5, 4.0, DegToRad(-100.0)), Pose2(10.5, 1.5, DegToRad(200.0))};
  const double offsets_deg[] = {0.0, 10.0, -10.0, 15.0, -15.0};
  uint64_t seed = 1;
  for (const Pose2& truth : truths) {
    const std::vector<Eigen::Vector2d> points =
        Sweep(map_, truth, seed++).Points();
    const double step = 2.0 * options.cell_size_m / Farthest(points);
    for (double offset : offsets_deg) {
      const std::vector<Candidate> candidates = VoteForPose(
          points, index_, truth.theta() + DegToRad(offset), options);
      ASSERT_FALSE(candidates.empty());
      EXPECT_TRUE(test::PosesNear(truth, candidates.front().pose,
                                  options.cell_size_m, step))
          << "guess off by " << offset << " deg";
      EXPECT_EQ(candidates.front().method, "voting");
    }
  }
}

TEST_F(VotingRoomTest, VotesAtTheTrueHeadingPeakAtTheTruePosition) {
  VotingOptions options;
  options.cell_size_m = 0.15;
  const Pose2 truth(9.0, 6.0, DegToRad(120.0));
  const std::vector<Eigen::Vector2d> points = Sweep(map_, truth, 5).Points();
  const VoteGrid grid = VotesAtHeading(points, index_, truth.theta(), options);
  ASSERT_GT(grid.width, 0);
  ASSERT_EQ(grid.votes.size(), static_cast<size_t>(grid.width) * grid.height);
  EXPECT_DOUBLE_EQ(grid.cell_m, options.cell_size_m);
  const auto best = std::max_element(grid.votes.begin(), grid.votes.end());
  const int cell = static_cast<int>(best - grid.votes.begin());
  const Eigen::Vector2d center =
      grid.origin + grid.cell_m * Eigen::Vector2d(cell % grid.width + 0.5,
                                                  cell / grid.width + 0.5);
  // The densest cell holds the truth, or touches it across a cell border.
  EXPECT_LT((center - truth.translation()).norm(), 1.5 * options.cell_size_m);
  EXPECT_EQ(VotesAtHeading({}, index_, 0.0, options).width, 0);
}

TEST_F(VotingRoomTest, AutomaticCellFindsThePose) {
  const Pose2 truth(8.0, 3.0, DegToRad(60.0));
  const std::vector<Eigen::Vector2d> points = Sweep(map_, truth, 7).Points();
  const std::vector<Candidate> candidates = VoteForPose(
      points, index_, truth.theta() + DegToRad(12.0), VotingOptions());
  ASSERT_FALSE(candidates.empty());
  // The automatic cell is a fraction of the wall spacing (metres here).
  EXPECT_TRUE(
      test::PosesNear(truth, candidates.front().pose, 0.2, DegToRad(1.0)));
}

TEST_F(VotingRoomTest, CandidatesAreDistinctSortedAndScoredOnTheWholeScan) {
  const Pose2 truth(4.0, 5.0, DegToRad(-30.0));
  const std::vector<Eigen::Vector2d> points = Sweep(map_, truth, 3).Points();
  VotingOptions options;
  options.max_candidates = 5;
  const std::vector<Candidate> candidates =
      VoteForPose(points, index_, truth.theta() - DegToRad(8.0), options);
  ASSERT_FALSE(candidates.empty());
  EXPECT_LE(candidates.size(), 5u);
  const Separation separation;
  for (size_t i = 0; i < candidates.size(); ++i) {
    EXPECT_DOUBLE_EQ(candidates[i].score,
                     TruncatedMeanSquaredError(points, candidates[i].pose,
                                               index_, options.truncation_m));
    if (i > 0) {
      EXPECT_LE(candidates[i - 1].score, candidates[i].score);
    }
    for (size_t j = 0; j < i; ++j) {
      const PoseError e = ComparePoses(candidates[j].pose, candidates[i].pose);
      EXPECT_FALSE(e.position_m < separation.position_m &&
                   e.heading_rad < separation.heading_rad)
          << i << " duplicates " << j;
    }
  }
}

TEST_F(VotingRoomTest, SameCandidatesForAnyThreadCount) {
  const Pose2 truth(6.0, 2.5, DegToRad(75.0));
  const std::vector<Eigen::Vector2d> points = Sweep(map_, truth, 5).Points();
  VotingOptions options;
  options.num_threads = 1;
  const std::vector<Candidate> one =
      VoteForPose(points, index_, truth.theta() + DegToRad(5.0), options);
  for (int threads : {2, 3}) {
    options.num_threads = threads;
    const std::vector<Candidate> many =
        VoteForPose(points, index_, truth.theta() + DegToRad(5.0), options);
    ASSERT_EQ(one.size(), many.size()) << threads << " threads";
    for (size_t i = 0; i < one.size(); ++i) {
      EXPECT_EQ(one[i].pose.x(), many[i].pose.x());
      EXPECT_EQ(one[i].pose.y(), many[i].pose.y());
      EXPECT_EQ(one[i].pose.theta(), many[i].pose.theta());
      EXPECT_EQ(one[i].score, many[i].score);
    }
  }
}

// Scenario C on the shipped maps at the paper's Table 1 poses and guesses,
// where the paper's voting missed by 6-9 m: the best candidate, after ICP
// and the refiner, is the true pose.
struct ShippedCase {
  const char* map;
  Pose2 truth;
  double heading_guess_deg;
};

void PrintTo(const ShippedCase& c, std::ostream* os) { *os << c.map; }

class VotingShippedMapTest : public ::testing::TestWithParam<ShippedCase> {};

TEST_P(VotingShippedMapTest, BestCandidateRefinesToTheTruePose) {
  const Map map =
      LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/" + GetParam().map);
  const MapIndex index(map, MapIndexOptions());
  const Pose2& truth = GetParam().truth;
  const PreprocessedScan scan = Sweep(map, truth, 11);
  const std::vector<Eigen::Vector2d> points = scan.Points();
  const std::vector<Candidate> candidates = VoteForPose(
      points, index, DegToRad(GetParam().heading_guess_deg), VotingOptions());
  ASSERT_FALSE(candidates.empty());
  const IcpResult icp =
      AlignIcp(points, index, candidates.front().pose, IcpOptions());
  const RefinerResult refined =
      Refine(points, scan.range_std_m, index, icp.pose, RefinerOptions());
  EXPECT_TRUE(refined.converged) << refined.reason;
  EXPECT_TRUE(test::PosesNear(truth, refined.pose, 0.020, DegToRad(0.2)))
      << "voted " << candidates.front().pose.ToString();
}

INSTANTIATE_TEST_SUITE_P(
    Maps, VotingShippedMapTest,
    ::testing::Values(ShippedCase{"asymmetric.csv",
                                  Pose2(75.0, 0.0, DegToRad(90.0)), 73.0},
                      ShippedCase{"iter_basement.csv",
                                  Pose2(33.75, 1.0, DegToRad(90.0)), 80.0}),
    [](const ::testing::TestParamInfo<ShippedCase>& info) {
      std::string name = info.param.map;
      return name.substr(0, name.find('.'));
    });

}  // namespace
}  // namespace lrfcal
