#include "core/observability.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.h"

namespace lrfcal {
namespace {

// A sensor seeing all around, without angular jitter.
SensorModel AllAround() {
  SensorModel model = SensorModel::Sim180();
  model.fov_rad = DegToRad(359.5);
  model.angular_std_rad = 0.0;
  return model;
}

Map Circle(double radius, int sides) {
  std::vector<Segment> walls;
  for (int k = 0; k < sides; ++k) {
    const double a0 = 2 * M_PI * k / sides, a1 = 2 * M_PI * (k + 1) / sides;
    walls.push_back({{radius * std::cos(a0), radius * std::sin(a0)},
                     {radius * std::cos(a1), radius * std::sin(a1)}});
  }
  return Map(walls);
}

// The same chords as Circle, knowing the circle's tangents at their ends
// (as a DXF CIRCLE reads), when 'curve'.
Map CircleChords(double radius, int sides, bool curve) {
  const Map chords = Circle(radius, sides);
  if (!curve) return chords;
  std::vector<CurveTangents> tangents;
  for (int k = 0; k < sides; ++k) {
    const double a0 = 2 * M_PI * k / sides, a1 = 2 * M_PI * (k + 1) / sides;
    tangents.push_back(
        {{-std::sin(a0), std::cos(a0)}, {-std::sin(a1), std::cos(a1)}});
  }
  return Map(chords.segments(), tangents);
}

TEST(ObservabilityAt, OffCentreInARoundRoomTheTurnAboutItsCentreIsUnknown) {
  // A 5 m round room drawn as a CAD program's circle, 158 chords within
  // 1 cm of it, seen from 3 m off its centre: a turn about the centre
  // changes no range of the drawn wall, whatever the chords' corners say.
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(3.0, 0.0, DegToRad(100));
  const Observability drawn =
      ObservabilityAt(CircleChords(5.0, 158, true), pose, model, 10);
  EXPECT_TRUE(drawn.degenerate);
  // The turn about the centre (0, 0): d(x, y) = (-y, x) dtheta, in (x, y,
  // L theta) units.
  const Eigen::Vector3d turn =
      Eigen::Vector3d(0.0, 3.0, drawn.length_m).normalized();
  EXPECT_NEAR(std::abs(drawn.weakest.dot(turn)), 1.0, 1e-6);
  EXPECT_TRUE(std::isinf(drawn.bound_std.y_m) &&
              std::isinf(drawn.bound_std.theta_rad));
  // The chords alone (a map of lines) seem to fix it: their corners.
  EXPECT_FALSE(ObservabilityAt(CircleChords(5.0, 158, false), pose, model, 10)
                   .degenerate);
  // A straight wall in view (a D-shaped room: the half circle x >= 0 and
  // its diameter) fixes the turn.
  const Map round = CircleChords(5.0, 158, true);
  std::vector<Segment> walls;
  std::vector<CurveTangents> tangents;
  for (size_t i = 0; i < round.segments().size(); ++i) {
    const Segment& s = round.segments()[i];
    if (s.a.x() < 0.0 || s.b.x() < 0.0) continue;
    walls.push_back(s);
    const Eigen::Vector2d n0 = round.NormalAt(static_cast<int>(i), 0.0);
    const Eigen::Vector2d n1 = round.NormalAt(static_cast<int>(i), 1.0);
    tangents.push_back({{n0.y(), -n0.x()}, {n1.y(), -n1.x()}});
  }
  walls.push_back({{0, -5}, {0, 5}});
  tangents.push_back({{0, 1}, {0, 1}});
  EXPECT_FALSE(
      ObservabilityAt(Map(walls, tangents), Pose2(3.0, 0.0, M_PI), model, 10)
          .degenerate);
}

TEST(RangeFisherInformation, CentreOfACircularRoomMatchesTheClosedForm) {
  // Every beam meets the wall head on: dr/dt = -u, so the information is
  // sum u u^T / sigma^2 = N / (2 sigma^2) I, and the bound sigma sqrt(2/N)
  // per axis; a turn about the centre changes no range at all.
  const SensorModel model = AllAround();
  const Map circle = Circle(5.0, 3600);
  const Eigen::Matrix3d info =
      RangeFisherInformation(circle, Pose2(0, 0, 0.3), model, 1);
  const int n = model.NumBeams();
  EXPECT_NEAR(info(0, 0), n / (2 * model.std_m * model.std_m),
              0.01 * info(0, 0));
  EXPECT_NEAR(info(1, 1), n / (2 * model.std_m * model.std_m),
              0.01 * info(1, 1));
  const Observability o = AnalyseInformation(info, 5.0);
  EXPECT_NEAR(o.bound_std.x_m, model.std_m * std::sqrt(2.0 / n),
              0.01 * o.bound_std.x_m);
  EXPECT_NEAR(o.bound_std.y_m, model.std_m * std::sqrt(2.0 / n),
              0.01 * o.bound_std.y_m);
  EXPECT_TRUE(o.degenerate);
  EXPECT_NEAR(std::abs(o.weakest(2)), 1.0, 1e-3);
  EXPECT_TRUE(std::isinf(o.bound_std.theta_rad));
  // K averaged sweeps divide the bound by sqrt(K).
  const Observability o100 = AnalyseInformation(
      RangeFisherInformation(circle, Pose2(0, 0, 0.3), model, 100), 5.0);
  EXPECT_NEAR(o100.bound_std.x_m, o.bound_std.x_m / 10, 1e-3 * o.bound_std.x_m);
}

TEST(AnalyseInformation, CorridorIsDegenerateAlongItsAxisOnly) {
  // Two parallel walls 2 m apart, their ends 1 km away: along the corridor
  // nothing can be known; across it and in heading, well.
  const Map corridor(
      {Segment{{-1000, -1}, {1000, -1}}, Segment{{-1000, 1}, {1000, 1}}});
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(0.0, 0.2, DegToRad(10.0));
  const Observability o =
      AnalyseInformation(RangeFisherInformation(corridor, pose, model, 1), 5.0);
  EXPECT_TRUE(o.degenerate);
  EXPECT_NEAR(std::abs(o.weakest(0)), 1.0, 1e-6);
  EXPECT_TRUE(std::isinf(o.bound_std.x_m));
  EXPECT_TRUE(std::isfinite(o.bound_std.y_m));
  EXPECT_TRUE(std::isfinite(o.bound_std.theta_rad));
  EXPECT_LT(o.bound_std.y_m, 0.01);
}

TEST(AnalyseInformation, AnAsymmetricRoomIsFullyObservable) {
  const Observability o = AnalyseInformation(
      RangeFisherInformation(test::RoomMap(), Pose2(8.3, 2.7, DegToRad(140)),
                             SensorModel::Sim180(), 1),
      4.0);
  EXPECT_FALSE(o.degenerate);
  EXPECT_TRUE(std::isfinite(o.bound_std.x_m) &&
              std::isfinite(o.bound_std.y_m) &&
              std::isfinite(o.bound_std.theta_rad));
  EXPECT_LT(o.bound_std.x_m, 0.02);
}

TEST(ObservabilityOfBeams, AllTheModelsBeamsGiveThePlanningBound) {
  // A small room: every beam is detected, so the measured beams, all of
  // them averaged over 10 sweeps, bound the pose as the plan does.
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(8.3, 2.7, DegToRad(140));
  std::vector<double> angles;
  std::vector<int> returns;
  for (int i = 0; i < model.NumBeams(); ++i) {
    angles.push_back(model.BeamAngle(i));
    returns.push_back(10);
  }
  const Observability planned =
      ObservabilityAt(test::RoomMap(), pose, model, 10);
  const Observability measured =
      ObservabilityOfBeams(test::RoomMap(), pose, model, angles, returns);
  EXPECT_NEAR(measured.bound_std.x_m, planned.bound_std.x_m, 1e-12);
  EXPECT_NEAR(measured.bound_std.theta_rad, planned.bound_std.theta_rad, 1e-15);
  EXPECT_EQ(measured.beams_on_walls, planned.beams_on_walls);
  // Half the beams dropped (every other one): a bound sqrt(2) wider.
  std::vector<double> half_angles;
  std::vector<int> half_returns;
  for (size_t i = 0; i < angles.size(); i += 2) {
    half_angles.push_back(angles[i]);
    half_returns.push_back(returns[i]);
  }
  const Observability half = ObservabilityOfBeams(test::RoomMap(), pose, model,
                                                  half_angles, half_returns);
  EXPECT_NEAR(half.bound_std.x_m / measured.bound_std.x_m, std::sqrt(2.0), 0.1);
}

TEST(ObservabilityAt, BeamsTheSensorWouldNotDetectCarryNothing) {
  // A long corridor seen from one end: its far side walls are hit near
  // grazing, too faintly for a dark wall to return.
  const Map corridor({{{0, -1}, {80, -1}},
                      {{0, 1}, {80, 1}},
                      {{80, -1}, {80, 1}},
                      {{0, -1}, {0, 1}}});
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(0.5, 0.0, 0.0);
  const Observability bright = ObservabilityAt(corridor, pose, model, 1, 1.0);
  const Observability dark = ObservabilityAt(corridor, pose, model, 1, 0.15);
  EXPECT_LT(dark.beams_on_walls, bright.beams_on_walls);
  EXPECT_GT(dark.bound_std.theta_rad, bright.bound_std.theta_rad);
}

}  // namespace
}  // namespace lrfcal
