#include "solvers/internal/vertex_matching.h"

#include <gtest/gtest.h>

#include <string>

#include "core/internal/preprocess.h"
#include "core/simulator.h"
#include "solvers/internal/refiner.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

VertexMatchingOptions Options() {
  VertexMatchingOptions options;
  options.schedule = {FeatureOptions::FromSensor(SensorModel::Sim180()),
                      FeatureOptions::Simulation(), FeatureOptions::Field()};
  return options;
}

TEST(MatchVertices, RanksTheTruePoseFirstInARoom) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const Pose2 truth(8.3, 2.7, DegToRad(140.0));
  const VertexMatchingResult r =
      MatchVertices(test::SweepPoints(map, truth, 4), index, Options());
  EXPECT_GT(r.scan_vertices, 0);
  EXPECT_EQ(r.schedule_step, 0);
  ASSERT_FALSE(r.candidates.empty());
  // Before refinement: ICP on 90 beams from the corner alignment.
  EXPECT_TRUE(
      test::PosesNear(truth, r.candidates[0].pose, 0.05, DegToRad(0.5)));
  EXPECT_EQ(r.candidates[0].method, "vertex");
}

TEST(MatchVertices, NoCornerInViewFallsThroughToExtremes) {
  // A long straight wall, its corners out of range: the scan has a segment
  // but no vertex. (Not the field preset: its 50 mm split threshold cuts a
  // wall seen at sigma 50 mm into pieces with made-up corners.)
  const Map map({Segment{{-20, 0}, {20, 0}}, Segment{{-20, 0}, {-20, 5}},
                 Segment{{20, 0}, {20, 5}}});
  const MapIndex index(map, MapIndexOptions());
  SensorModel model = SensorModel::Sim180();
  model.max_range_m = 6.0;
  const Pose2 truth(0.0, 3.0, DegToRad(-90.0));
  const std::vector<Eigen::Vector2d> points =
      Preprocess(Simulate(map, truth, model, SimulatorOptions()), model,
                 PreprocessOptions())
          .Points();
  ASSERT_FALSE(points.empty());
  VertexMatchingOptions options;
  options.schedule = {FeatureOptions::FromSensor(model),
                      FeatureOptions::Simulation()};
  const VertexMatchingResult r = MatchVertices(points, index, options);
  EXPECT_EQ(r.scan_vertices, 0);
  EXPECT_EQ(r.schedule_step, -1);
  EXPECT_TRUE(r.used_extremes);
  EXPECT_GT(r.hypotheses, 0);
  // Along the wall the position is unobservable, and the wall looks the
  // same from either side: the extremes give a pose 3 m from the wall's
  // line, facing it, that explains the scan.
  ASSERT_FALSE(r.candidates.empty());
  const Pose2& best = r.candidates[0].pose;
  EXPECT_EQ(r.candidates[0].method, "extremes");
  EXPECT_NEAR(std::abs(best.y()), 3.0, 0.05);
  EXPECT_NEAR(std::abs(NormalizeAngle(2.0 * (best.theta() - truth.theta()))),
              0.0, DegToRad(2.0));
  EXPECT_LT(r.candidates[0].score, std::pow(3.0 * model.std_m, 2));
}

TEST(MatchVertices, SameCandidatesForAnyThreadCount) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const std::vector<Eigen::Vector2d> points =
      test::SweepPoints(map, Pose2(3, 6, 0.3), 8);
  VertexMatchingOptions one = Options(), two = Options();
  one.num_threads = 1;
  two.num_threads = 2;
  const auto a = MatchVertices(points, index, one).candidates;
  const auto b = MatchVertices(points, index, two).candidates;
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.x(), b[i].pose.x());
    EXPECT_EQ(a[i].pose.theta(), b[i].pose.theta());
    EXPECT_EQ(a[i].score, b[i].score);
  }
}

struct ShippedCase {
  const char* map;
  Pose2 truth;
};
void PrintTo(const ShippedCase& c, std::ostream* os) { *os << c.map; }

class VertexShippedMapTest : public ::testing::TestWithParam<ShippedCase> {};

TEST_P(VertexShippedMapTest, BestCandidateRefinesToTheTruePose) {
  const Map map =
      LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/" + GetParam().map);
  const MapIndex index(map, MapIndexOptions());
  const Pose2& truth = GetParam().truth;
  SimulatorOptions sim;
  sim.seed = 12;
  const SensorModel model = SensorModel::Sim180();
  const PreprocessedScan scan =
      Preprocess(Simulate(map, truth, model, sim), model, PreprocessOptions());
  const VertexMatchingResult r = MatchVertices(scan.Points(), index, Options());
  ASSERT_FALSE(r.candidates.empty());
  const RefinerResult refined = Refine(scan.Points(), scan.range_std_m, index,
                                       r.candidates[0].pose, RefinerOptions());
  EXPECT_TRUE(test::PosesNear(truth, refined.pose, 0.02, DegToRad(0.2)));
}

INSTANTIATE_TEST_SUITE_P(
    Maps, VertexShippedMapTest,
    ::testing::Values(
        ShippedCase{"asymmetric.csv", Pose2(75.0, 0.0, DegToRad(90.0))},
        ShippedCase{"iter_basement.csv", Pose2(33.75, 1.0, DegToRad(90.0))}),
    [](const ::testing::TestParamInfo<ShippedCase>& info) {
      std::string name = info.param.map;
      return name.substr(0, name.find('.'));
    });

}  // namespace
}  // namespace lrfcal
