#include "features/internal/features.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/internal/preprocess.h"
#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::RoomMap;

Segment Wall(double x1, double y1, double x2, double y2) {
  return Segment{Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)};
}

// RoomMap scaled by 'factor' about the origin.
Map ScaledRoomMap(double factor) {
  std::vector<Segment> walls = RoomMap().segments();
  for (Segment& w : walls) {
    w.a *= factor;
    w.b *= factor;
  }
  return Map(walls);
}

// The URG-04LX with the 10 mm noise of a good indoor sweep (the field
// preset's regime).
SensorModel Urg10mm() {
  SensorModel model = SensorModel::Urg04lx();
  model.std_m = 0.01;
  return model;
}

// One simulated sweep, preprocessed, in the sensor frame, with the wall each
// beam hit (ray cast along the nominal beam from the true pose), that hit
// point in the map frame and the std of the point across the wall (range
// noise times the cosine of the incidence, plus the beam jitter).
struct SimulatedScan {
  std::vector<Eigen::Vector2d> points;
  std::vector<int> wall;
  std::vector<Eigen::Vector2d> truth_map;
  std::vector<double> sigma_across_m;
};

SimulatedScan SimulateSweep(const Map& world, const Pose2& T_map_sensor,
                            const SensorModel& model, bool add_noise = true,
                            uint64_t seed = 1) {
  SimulatorOptions options;
  options.seed = seed;
  options.add_noise = add_noise;
  const PreprocessedScan scan =
      Preprocess(Simulate(world, T_map_sensor, model, options), model,
                 PreprocessOptions());
  SimulatedScan out;
  out.points = scan.Points();
  for (double angle : scan.angles_rad) {
    const double a = T_map_sensor.theta() + angle;
    const Eigen::Vector2d direction(std::cos(a), std::sin(a));
    const RayHit hit = CastRay(world, T_map_sensor.translation(), direction);
    out.wall.push_back(hit.segment);
    if (hit.segment < 0) {  // the jittered beam hit a wall's very end
      out.truth_map.push_back(T_map_sensor * out.points[out.wall.size() - 1]);
      out.sigma_across_m.push_back(model.std_m);
      continue;
    }
    out.truth_map.push_back(T_map_sensor.translation() +
                            hit.range_m * direction);
    const Segment& w = world.segments()[hit.segment];
    const double along = std::abs(direction.dot((w.b - w.a).normalized()));
    const double across = std::sqrt(std::max(0.0, 1.0 - along * along));
    out.sigma_across_m.push_back(std::hypot(
        model.std_m * across, model.angular_std_rad * hit.range_m * along));
  }
  return out;
}

// 'line' given in frame b, in frame a.
Line TransformLine(const Pose2& T_a_b, const Line& line) {
  Line out;
  out.normal = T_a_b.rotation() * line.normal;
  out.offset = line.offset + out.normal.dot(T_a_b.translation());
  return out;
}

// Angle in [0, pi] between two vectors (atan2: exact near 0).
double AngleBetween(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v));
}

// Angle in [0, pi/2] between 'line' and the wall.
double LineWallAngle(const Line& line, const Segment& wall) {
  const Eigen::Vector2d tangent(-line.normal.y(), line.normal.x());
  const double angle = AngleBetween(tangent, wall.b - wall.a);
  return std::min(angle, M_PI - angle);
}

// Perpendicular distance of 'p' from the wall's (infinite) line.
double DistanceToWallLine(const Eigen::Vector2d& p, const Segment& wall) {
  const Eigen::Vector2d d = (wall.b - wall.a).normalized();
  const Eigen::Vector2d r = p - wall.a;
  return std::abs(d.x() * r.y() - d.y() * r.x());
}

// How well a segment (sensor frame) describes a wall (map frame): the angle
// between them and the distance of the segment's midpoint from the wall's
// line.
struct LineError {
  double angle_rad = M_PI;
  double offset_m = 1e9;
};

// The standard errors of the best line through the points 'indices' of
// 'scan' on 'wall' (weighted least squares across the wall, positions along
// it known): of its angle, and of its offset at 'at_map'.
LineError StandardErrors(const SimulatedScan& scan,
                         const std::vector<int>& indices, const Segment& wall,
                         const Eigen::Vector2d& at_map) {
  const Eigen::Vector2d u = (wall.b - wall.a).normalized();
  Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
  for (int i : indices) {
    const Eigen::Vector2d row(1.0, u.dot(scan.truth_map[i] - wall.a));
    information += row * row.transpose() / std::pow(scan.sigma_across_m[i], 2);
  }
  const Eigen::Matrix2d covariance = information.inverse();
  const Eigen::Vector2d at(1.0, u.dot(at_map - wall.a));
  return {std::sqrt(covariance(1, 1)), std::sqrt(at.dot(covariance * at))};
}

// Runs of consecutive points on one wall: [first, last] and the wall.
struct Run {
  int first, last, wall;
};

std::vector<Run> WallRuns(const SimulatedScan& scan) {
  std::vector<Run> runs;
  for (int i = 0; i < static_cast<int>(scan.wall.size()); ++i) {
    if (runs.empty() || runs.back().wall != scan.wall[i]) {
      runs.push_back({i, i, scan.wall[i]});
    } else {
      runs.back().last = i;
    }
  }
  return runs;
}

// Every run of 20 beams or more on one wall has a segment made mostly of the
// run's points and holding most (2/3) of them, within 'kAngleTolerance' and
// 'kOffsetTolerance' of the wall; with noise the tolerances grow to 5
// standard errors of the best line through the same points where those are
// larger (42 beams over 0.8 m at 10 mm: 0.42 deg, so 2.1 deg).
void ExpectWallsRecovered(const Map& world, const Pose2& T_map_sensor,
                          const SensorModel& model,
                          const FeatureOptions& options, bool add_noise) {
  constexpr int kMinBeams = 20;
  constexpr double kAngleTolerance = 0.5 * M_PI / 180.0;
  constexpr double kOffsetTolerance = 0.01;
  const SimulatedScan scan =
      SimulateSweep(world, T_map_sensor, model, add_noise);
  const ScanFeatures features = ExtractFeatures(scan.points, options);
  int runs_checked = 0;
  for (const Run& run : WallRuns(scan)) {
    const int beams = run.last - run.first + 1;
    if (beams < kMinBeams || run.wall < 0) continue;
    ++runs_checked;
    const Segment& wall = world.segments()[run.wall];
    bool matched = false;
    std::string tried;
    for (const LineSegment& s : features.segments) {
      std::vector<int> on_run;
      for (int i = std::max(s.first, run.first);
           i <= std::min(s.last, run.last); ++i) {
        on_run.push_back(i);
      }
      const int size = s.last - s.first + 1;
      const int shared = static_cast<int>(on_run.size());
      if (2 * shared <= size || 3 * shared < 2 * beams) continue;
      const Line line = TransformLine(T_map_sensor, s.line);
      const Eigen::Vector2d mid = T_map_sensor * (0.5 * (s.a + s.b));
      const LineError error{LineWallAngle(line, wall),
                            DistanceToWallLine(mid, wall)};
      LineError tolerance{kAngleTolerance, kOffsetTolerance};
      if (add_noise) {
        const LineError se = StandardErrors(scan, on_run, wall, mid);
        tolerance.angle_rad = std::max(tolerance.angle_rad, 5 * se.angle_rad);
        tolerance.offset_m = std::max(tolerance.offset_m, 5 * se.offset_m);
      }
      tried += " [" + std::to_string(s.first) + ", " + std::to_string(s.last) +
               "]: " + std::to_string(RadToDeg(error.angle_rad)) + " deg (" +
               std::to_string(RadToDeg(tolerance.angle_rad)) + "), " +
               std::to_string(error.offset_m) + " m (" +
               std::to_string(tolerance.offset_m) + ");";
      if (error.angle_rad < tolerance.angle_rad &&
          error.offset_m < tolerance.offset_m) {
        matched = true;
      }
    }
    EXPECT_TRUE(matched) << "wall " << run.wall << " points [" << run.first
                         << ", " << run.last << "]; segments tried:" << tried;
  }
  EXPECT_GE(runs_checked, 5);
}

TEST(FeatureOptions, PresetsHaveThePapersValues) {
  const FeatureOptions sim = FeatureOptions::Simulation();
  EXPECT_DOUBLE_EQ(sim.merge_proximity_m, 0.5);
  EXPECT_DOUBLE_EQ(sim.merge_slope_rad, DegToRad(5.0));
  EXPECT_DOUBLE_EQ(sim.cluster_threshold_m, 1.0);
  EXPECT_DOUBLE_EQ(sim.split_threshold_m, 0.5);
  const FeatureOptions field = FeatureOptions::Field();
  EXPECT_DOUBLE_EQ(field.merge_proximity_m, 0.1);
  EXPECT_DOUBLE_EQ(field.merge_slope_rad, DegToRad(15.0));
  EXPECT_DOUBLE_EQ(field.cluster_threshold_m, 0.1);
  EXPECT_DOUBLE_EQ(field.split_threshold_m, 0.05);
  std::string error;
  EXPECT_TRUE(sim.IsValid(&error)) << error;
  EXPECT_TRUE(field.IsValid(&error)) << error;
  EXPECT_TRUE(FeatureOptions().IsValid(&error)) << error;
}

TEST(FeatureOptions, FromSensorScalesWithTheNoise) {
  const FeatureOptions sim = FeatureOptions::FromSensor(SensorModel::Sim180());
  const FeatureOptions field = FeatureOptions::FromSensor(Urg10mm());
  std::string error;
  EXPECT_TRUE(sim.IsValid(&error)) << error;
  EXPECT_TRUE(field.IsValid(&error)) << error;
  // Within a factor of 2.5 of the paper's preset for that regime.
  auto near = [](double value, double preset) {
    return value >= preset / 2.5 && value <= preset * 2.5;
  };
  const FeatureOptions sim_preset = FeatureOptions::Simulation();
  EXPECT_TRUE(near(sim.cluster_threshold_m, sim_preset.cluster_threshold_m));
  EXPECT_TRUE(near(sim.split_threshold_m, sim_preset.split_threshold_m));
  EXPECT_TRUE(near(sim.merge_proximity_m, sim_preset.merge_proximity_m));
  EXPECT_TRUE(near(sim.merge_slope_rad, sim_preset.merge_slope_rad));
  const FeatureOptions field_preset = FeatureOptions::Field();
  EXPECT_TRUE(
      near(field.cluster_threshold_m, field_preset.cluster_threshold_m));
  EXPECT_TRUE(near(field.split_threshold_m, field_preset.split_threshold_m));
  EXPECT_TRUE(near(field.merge_proximity_m, field_preset.merge_proximity_m));
  // The slope is bounded by the two presets; at 10 mm the noise asks for
  // less than the field preset's 15 deg, which allows for real walls.
  EXPECT_GE(field.merge_slope_rad, DegToRad(5.0) - 1e-12);
  EXPECT_LE(field.merge_slope_rad, DegToRad(15.0) + 1e-12);
  // Proportional to the std (paper §3.5.1).
  EXPECT_NEAR(sim.cluster_threshold_m / field.cluster_threshold_m, 5.0, 1e-9);
  EXPECT_NEAR(sim.split_threshold_m / field.split_threshold_m, 5.0, 1e-9);
}

TEST(FeatureOptions, IsValidRejectsBadOptions) {
  std::string error;
  auto rejects = [&error](void (*spoil)(FeatureOptions*)) {
    FeatureOptions options;
    spoil(&options);
    error.clear();
    return !options.IsValid(&error) && !error.empty();
  };
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->cluster_threshold_m = 0; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->cluster_threshold_m = NAN; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->split_threshold_m = -1; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->merge_slope_rad = -0.1; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->merge_slope_rad = 2.0; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->merge_proximity_m = -1; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->min_segment_points = 1; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->vertex_max_gap_m = -0.1; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->min_vertex_angle_rad = 0; }));
  EXPECT_TRUE(rejects([](FeatureOptions* o) { o->min_vertex_angle_rad = 2; }));
  EXPECT_TRUE(FeatureOptions().IsValid(nullptr));  // a null error is fine
}

// The line y = 0.3 x + 1 sampled over x in [0, 10].
constexpr double kSlope = 0.3;
constexpr double kIntercept = 1.0;

Eigen::Vector2d OnTrueLine(double x) {
  return Eigen::Vector2d(x, kSlope * x + kIntercept);
}

// Angle and offset error of 'line' against the true line; the offset is
// taken in the middle of the data.
LineError ErrorToTrueLine(const Line& line) {
  const Segment truth{OnTrueLine(0.0), OnTrueLine(10.0)};
  return {LineWallAngle(line, truth), std::abs(line.Distance(OnTrueLine(5.0)))};
}

TEST(FitLineOls, RecoversAnExactLine) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 50; ++i) points.push_back(OnTrueLine(0.2 * i));
  const Line line = FitLineOls(points);
  EXPECT_NEAR(line.normal.norm(), 1.0, 1e-12);
  EXPECT_GE(line.offset, 0.0);
  for (const Eigen::Vector2d& p : points)
    EXPECT_NEAR(line.Distance(p), 0, 1e-9);
  const LineError error = ErrorToTrueLine(line);
  EXPECT_LT(error.angle_rad, 1e-9);
  EXPECT_LT(error.offset_m, 1e-9);
}

TEST(FitLineBisquare, ResistsGrossOutliers) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> gross(0.5, 2.0);
  const Eigen::Vector2d normal =
      Eigen::Vector2d(-kSlope, 1.0).normalized();  // the true line's
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.05 * i;
    // Every 5th point (20%) is a gross outlier, all on one side.
    const double off = i % 5 == 0 ? gross(rng) : noise(rng);
    points.push_back(OnTrueLine(x) + off * normal);
  }
  const LineError ols = ErrorToTrueLine(FitLineOls(points));
  const LineError robust = ErrorToTrueLine(FitLineBisquare(points, 0.05));
  EXPECT_LT(robust.angle_rad, DegToRad(0.5));
  EXPECT_LT(robust.offset_m, 0.01);
  // Least squares is dragged a quarter metre towards the outliers.
  EXPECT_GT(ols.offset_m, 0.2);
  EXPECT_GT(ols.offset_m, 10.0 * robust.offset_m);
}

TEST(FitLineBisquare, OutliersOnOneEndDoNotTilt) {
  // Outliers crowded on one end tilt least squares; bisquare stays put.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> gross(0.5, 2.0);
  const Eigen::Vector2d normal = Eigen::Vector2d(-kSlope, 1.0).normalized();
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 200; ++i) {
    const double off = i >= 160 ? gross(rng) : noise(rng);
    points.push_back(OnTrueLine(0.05 * i) + off * normal);
  }
  const LineError ols = ErrorToTrueLine(FitLineOls(points));
  const LineError robust = ErrorToTrueLine(FitLineBisquare(points, 0.05));
  EXPECT_LT(robust.angle_rad, DegToRad(0.5));
  EXPECT_LT(robust.offset_m, 0.01);
  EXPECT_GT(ols.angle_rad, 5.0 * robust.angle_rad);
}

TEST(ClusterStarts, BreaksAtAPillarNotAlongAWall) {
  const SensorModel model = SensorModel::Sim180();
  const double threshold =
      FeatureOptions::FromSensor(model).cluster_threshold_m;
  const Pose2 origin(0, 0, 0);
  // A long wall 5 m ahead: seen up to 76 deg off the axis, where the beam
  // spacing (0.75 m) exceeds the threshold. One cluster.
  const Map wall({Wall(5, -20, 5, 20)});
  const SimulatedScan plain = SimulateSweep(wall, origin, model);
  EXPECT_EQ(ClusterStarts(plain.points, threshold), std::vector<int>{0});

  // A 0.4 m pillar 3 m ahead: the pillar is its own cluster.
  const Map pillar({Wall(5, -20, 5, 20), Wall(2.8, -0.2, 2.8, 0.2),
                    Wall(2.8, 0.2, 3.2, 0.2), Wall(3.2, 0.2, 3.2, -0.2),
                    Wall(3.2, -0.2, 2.8, -0.2)});
  const SimulatedScan scan = SimulateSweep(pillar, origin, model);
  const std::vector<int> starts = ClusterStarts(scan.points, threshold);
  ASSERT_EQ(starts.size(), 3u);
  EXPECT_EQ(starts[0], 0);
  for (int i = 0; i < static_cast<int>(scan.points.size()); ++i) {
    const bool in_pillar_cluster = i >= starts[1] && i < starts[2];
    EXPECT_EQ(in_pillar_cluster, scan.points[i].x() < 4.0) << "point " << i;
  }
}

TEST(ClusterStarts, BreaksAtALonePointAndAcrossGaps) {
  // A wall with a lone point 1 m in front of it: the high-pass response on
  // either side is halved by the neighbouring jump, the jump rule breaks.
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 20; ++i) points.emplace_back(5.0, 0.05 * i);
  points.emplace_back(4.0, 1.0);
  for (int i = 21; i < 40; ++i) points.emplace_back(5.0, 0.05 * i);
  EXPECT_EQ(ClusterStarts(points, 0.5), (std::vector<int>{0, 20, 21}));
  // A gap of 2 m along the same wall (beams dropped) is a break too.
  std::vector<Eigen::Vector2d> gap;
  for (int i = 0; i < 20; ++i) gap.emplace_back(5.0, 0.05 * i);
  for (int i = 0; i < 20; ++i) gap.emplace_back(5.0, 3.0 + 0.05 * i);
  EXPECT_EQ(ClusterStarts(gap, 0.5), (std::vector<int>{0, 20}));
  EXPECT_TRUE(ClusterStarts({}, 0.5).empty());
  EXPECT_EQ(ClusterStarts({Eigen::Vector2d(1, 1)}, 0.5), std::vector<int>{0});
}

// RoomMap at twice its size (24 x 16 m, a 2 m deep notch: the paper's
// simulated maps are larger still), seen from inside by sim180: the notch,
// the diagonal wall and the walls it hides part of.
TEST(ExtractFeatures, RecoversTheWallsAtFiftyMillimetres) {
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(12.0, 6.0, DegToRad(90.0));
  for (const FeatureOptions& options :
       {FeatureOptions::FromSensor(model), FeatureOptions::Simulation()}) {
    for (bool add_noise : {false, true}) {
      SCOPED_TRACE(add_noise ? "sigma 50 mm" : "noise-free");
      ExpectWallsRecovered(ScaledRoomMap(2.0), pose, model, options, add_noise);
    }
  }
}

// RoomMap at 0.4 times its size (4.8 x 3.2 m) for the 4 m URG at 10 mm.
TEST(ExtractFeatures, RecoversTheWallsAtTenMillimetres) {
  const SensorModel model = Urg10mm();
  const Pose2 pose(2.4, 1.2, DegToRad(90.0));
  for (const FeatureOptions& options :
       {FeatureOptions::FromSensor(model), FeatureOptions::Field()}) {
    for (bool add_noise : {false, true}) {
      SCOPED_TRACE(add_noise ? "sigma 10 mm" : "noise-free");
      ExpectWallsRecovered(ScaledRoomMap(0.4), pose, model, options, add_noise);
    }
  }
}

TEST(ExtractFeatures, FindsARoomCorner) {
  // The twice-size room from 7.2 m away, looking at its corner (24, 16):
  // the right wall (seen first, clockwise-most) runs down from it, the top
  // wall left.
  const SensorModel model = SensorModel::Sim180();
  const Pose2 pose(18.0, 8.0, DegToRad(45.0));
  const SimulatedScan scan = SimulateSweep(ScaledRoomMap(2.0), pose, model);
  const ScanFeatures features =
      ExtractFeatures(scan.points, FeatureOptions::FromSensor(model));
  const Eigen::Vector2d corner(24.0, 16.0);
  const Vertex* nearest = nullptr;
  double nearest_distance = 1e9;
  for (const Vertex& v : features.vertices) {
    const double d = (pose * v.point - corner).norm();
    if (d < nearest_distance) {
      nearest_distance = d;
      nearest = &v;
    }
  }
  ASSERT_NE(nearest, nullptr);
  EXPECT_LT(nearest_distance, 0.05);
  const Eigen::Matrix2d R = pose.rotation();
  EXPECT_LT(AngleBetween(R * nearest->direction_a, {0, -1}), DegToRad(1.0));
  EXPECT_LT(AngleBetween(R * nearest->direction_b, {-1, 0}), DegToRad(1.0));
  EXPECT_NEAR(nearest->direction_a.norm(), 1.0, 1e-12);
  EXPECT_NEAR(nearest->direction_b.norm(), 1.0, 1e-12);
  ASSERT_EQ(nearest->index_b, nearest->index_a + 1);
  // The directions point towards the segments that make the vertex.
  const LineSegment& sa = features.segments[nearest->index_a];
  const LineSegment& sb = features.segments[nearest->index_b];
  EXPECT_GT(nearest->direction_a.dot(sa.a - nearest->point), 0.0);
  EXPECT_GT(nearest->direction_b.dot(sb.b - nearest->point), 0.0);
}

TEST(ExtractFeatures, NoCornerNoVertex) {
  const SensorModel model = SensorModel::Sim180();
  const Map wall({Wall(5, -20, 5, 20)});
  const SimulatedScan scan = SimulateSweep(wall, Pose2(0, 0, 0), model);
  for (const FeatureOptions& options :
       {FeatureOptions::FromSensor(model), FeatureOptions::Simulation()}) {
    const ScanFeatures features = ExtractFeatures(scan.points, options);
    ASSERT_FALSE(features.segments.empty());
    EXPECT_TRUE(features.vertices.empty());
    // One wall, one segment over most of the scan.
    EXPECT_EQ(features.segments.size(), 1u);
  }
}

TEST(ExtractFeatures, EmptyAndTinyScans) {
  const FeatureOptions options;
  const ScanFeatures none = ExtractFeatures({}, options);
  EXPECT_TRUE(none.cluster_starts.empty());
  EXPECT_TRUE(none.segments.empty());
  const ScanFeatures few = ExtractFeatures(
      {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 0.1)}, options);
  EXPECT_TRUE(few.segments.empty());
  EXPECT_TRUE(few.vertices.empty());
}

TEST(ExtractFeatures, IsDeterministic) {
  const SensorModel model = SensorModel::Sim180();
  const SimulatedScan scan =
      SimulateSweep(RoomMap(), Pose2(6.0, 3.0, DegToRad(90.0)), model);
  const FeatureOptions options = FeatureOptions::FromSensor(model);
  const ScanFeatures a = ExtractFeatures(scan.points, options);
  const ScanFeatures b = ExtractFeatures(scan.points, options);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].first, b.segments[i].first);
    EXPECT_EQ(a.segments[i].line.offset, b.segments[i].line.offset);
  }
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i].point, b.vertices[i].point);
  }
}

struct ExpectedVertex {
  int index_a, index_b;
  Eigen::Vector2d point, direction_a, direction_b;
};

TEST(MapVertices, RoomMapCorners) {
  // Eight right-angle corners; the free-standing diagonal wall (8) has none.
  const std::vector<ExpectedVertex> expected = {
      {0, 1, {12, 0}, {-1, 0}, {0, 1}},  {0, 7, {0, 0}, {1, 0}, {0, 1}},
      {1, 2, {12, 8}, {0, -1}, {-1, 0}}, {2, 3, {9, 8}, {1, 0}, {0, 1}},
      {3, 4, {9, 9}, {0, -1}, {-1, 0}},  {4, 5, {7, 9}, {1, 0}, {0, -1}},
      {5, 6, {7, 8}, {0, 1}, {-1, 0}},   {6, 7, {0, 8}, {1, 0}, {0, -1}},
  };
  const std::vector<Vertex> vertices = MapVertices(RoomMap(), DegToRad(20.0));
  ASSERT_EQ(vertices.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("vertex " + std::to_string(i));
    EXPECT_EQ(vertices[i].index_a, expected[i].index_a);
    EXPECT_EQ(vertices[i].index_b, expected[i].index_b);
    EXPECT_LT((vertices[i].point - expected[i].point).norm(), 1e-12);
    EXPECT_LT((vertices[i].direction_a - expected[i].direction_a).norm(),
              1e-12);
    EXPECT_LT((vertices[i].direction_b - expected[i].direction_b).norm(),
              1e-12);
  }
}

TEST(MapVertices, AnglesJunctionsAndTolerance) {
  // Three walls from (0, 0): east, north and west. East-north and
  // north-west are corners, east-west is a straight line.
  const Map t({Wall(0, 0, 1, 0), Wall(0, 0, 0, 1), Wall(-1, 0, 0, 0)});
  const std::vector<Vertex> junction = MapVertices(t, DegToRad(20.0));
  ASSERT_EQ(junction.size(), 2u);
  EXPECT_EQ(junction[0].index_a, 0);
  EXPECT_EQ(junction[0].index_b, 1);
  EXPECT_EQ(junction[1].index_a, 1);
  EXPECT_EQ(junction[1].index_b, 2);
  EXPECT_LT((junction[1].direction_b - Eigen::Vector2d(-1, 0)).norm(), 1e-12);
  // A 10 deg wedge is too shallow for 20 deg, fine for 5 deg.
  const double c = std::cos(DegToRad(10.0)), s = std::sin(DegToRad(10.0));
  const Map wedge({Wall(0, 0, 2, 0), Wall(0, 0, 2 * c, 2 * s)});
  EXPECT_TRUE(MapVertices(wedge, DegToRad(20.0)).empty());
  EXPECT_EQ(MapVertices(wedge, DegToRad(5.0)).size(), 1u);
  // End points 0.5 mm apart meet; 2 mm apart they do not, but that end
  // then lies on the other wall's inside: a T-junction, one corner a side.
  EXPECT_EQ(MapVertices(Map({Wall(0, 0, 1, 0), Wall(0.0005, 0, 0, 1)}),
                        DegToRad(20.0))
                .size(),
            1u);
  EXPECT_EQ(
      MapVertices(Map({Wall(0, 0, 1, 0), Wall(0.002, 0, 0, 1)}), DegToRad(20.0))
          .size(),
      2u);
  EXPECT_TRUE(MapVertices(Map(), DegToRad(20.0)).empty());
}

TEST(MapVertices, TJunctionMakesACornerOnEachSide) {
  // A partition ending on the middle of a long wall: two corners at (5, 0),
  // one on each side of the partition.
  const Map map({Segment{{0, 0}, {10, 0}}, Segment{{5, 0}, {5, 4}}});
  const std::vector<Vertex> v = MapVertices(map, DegToRad(20.0));
  ASSERT_EQ(v.size(), 2u);
  for (const Vertex& c : v) {
    EXPECT_NEAR((c.point - Eigen::Vector2d(5, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((c.direction_a - Eigen::Vector2d(0, 1)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(c.direction_b.x()), 1.0, 1e-12);
  }
  EXPECT_NE(v[0].direction_b.x(), v[1].direction_b.x());
  // A wall ending short of another (2 mm) is no junction.
  EXPECT_TRUE(
      MapVertices(Map({Segment{{0, 0}, {10, 0}}, Segment{{5, 0.002}, {5, 4}}}),
                  DegToRad(20.0))
          .empty());
}

}  // namespace
}  // namespace lrfcal
