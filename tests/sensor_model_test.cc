#include "core/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/pose2.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::ThrowsInputError;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SensorModel, Sim180Has361BeamsFromMinus90To90Degrees) {
  const SensorModel m = SensorModel::Sim180();
  EXPECT_EQ(m.name, "sim180");
  ASSERT_EQ(m.NumBeams(), 361);
  EXPECT_NEAR(m.BeamAngle(0), DegToRad(-90.0), 1e-12);
  EXPECT_NEAR(m.BeamAngle(180), 0.0, 1e-15);
  EXPECT_NEAR(m.BeamAngle(360), DegToRad(90.0), 1e-12);
  for (int i = 1; i < m.NumBeams(); ++i) {
    EXPECT_NEAR(m.BeamAngle(i) - m.BeamAngle(i - 1), DegToRad(0.5), 1e-12);
  }
  // The paper's numbers.
  EXPECT_DOUBLE_EQ(m.std_m, 0.05);
  EXPECT_DOUBLE_EQ(m.max_range_m, 100.0);
  EXPECT_DOUBLE_EQ(m.linear_resolution_m, 0.001);
  std::string error;
  EXPECT_TRUE(m.IsValid(&error)) << error;
}

TEST(SensorModel, Urg04lxBeamsAreSymmetricWithin120Degrees) {
  const SensorModel m = SensorModel::Urg04lx();
  EXPECT_EQ(m.name, "urg04lx");
  const int n = m.NumBeams();
  // 240 / 0.36 = 666.7 intervals: 666 fit, hence 667 beams.
  EXPECT_EQ(n, 667);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(m.BeamAngle(i), -m.BeamAngle(n - 1 - i), 1e-12) << i;
    EXPECT_LE(std::abs(m.BeamAngle(i)), DegToRad(120.0)) << i;
    if (i > 0) {
      EXPECT_NEAR(m.BeamAngle(i) - m.BeamAngle(i - 1), DegToRad(0.36), 1e-12);
    }
  }
  // The outermost beams are within one step of the field-of-view edge.
  EXPECT_GT(m.BeamAngle(0), DegToRad(-120.0));
  EXPECT_LT(m.BeamAngle(0), DegToRad(-120.0 + 0.36));
  EXPECT_DOUBLE_EQ(m.max_range_m, 4.0);
  std::string error;
  EXPECT_TRUE(m.IsValid(&error)) << error;
}

TEST(SensorModel, NumBeamsSurvivesRoundingOfExactDivisions) {
  SensorModel m = SensorModel::Sim180();
  m.fov_rad = DegToRad(270.0);
  m.angular_resolution_rad = DegToRad(0.25);
  EXPECT_EQ(m.NumBeams(), 1081);
  m.fov_rad = DegToRad(100.0);
  m.angular_resolution_rad = DegToRad(1.0);
  EXPECT_EQ(m.NumBeams(), 101);
}

struct Breakage {
  const char* name;
  std::function<void(SensorModel*)> apply;
};

TEST(SensorModel, IsValidRejectsBadValues) {
  const std::vector<Breakage> breakages = {
      {"zero fov", [](SensorModel* m) { m->fov_rad = 0.0; }},
      {"fov beyond 360", [](SensorModel* m) { m->fov_rad = 7.0; }},
      {"nan fov", [](SensorModel* m) { m->fov_rad = kNaN; }},
      {"zero std", [](SensorModel* m) { m->std_m = 0.0; }},
      {"negative std", [](SensorModel* m) { m->std_m = -0.01; }},
      {"nan std", [](SensorModel* m) { m->std_m = kNaN; }},
      {"negative min range", [](SensorModel* m) { m->min_range_m = -1.0; }},
      {"min equals max",
       [](SensorModel* m) { m->min_range_m = m->max_range_m; }},
      {"max below min", [](SensorModel* m) { m->max_range_m = 0.01; }},
      {"nan max range", [](SensorModel* m) { m->max_range_m = kNaN; }},
      {"negative linear resolution",
       [](SensorModel* m) { m->linear_resolution_m = -0.001; }},
      {"zero angular resolution",
       [](SensorModel* m) { m->angular_resolution_rad = 0.0; }},
      {"angular resolution beyond fov",
       [](SensorModel* m) { m->angular_resolution_rad = m->fov_rad * 1.5; }},
      {"negative angular std",
       [](SensorModel* m) { m->angular_std_rad = -1e-3; }},
      {"reflectivity curve not increasing",
       [](SensorModel* m) {
         m->reflectivity_curve = {{0.0, 0.1}, {5.0, 0.2}, {5.0, 0.3}};
       }},
  };
  for (const Breakage& b : breakages) {
    SensorModel m = SensorModel::Sim180();
    b.apply(&m);
    std::string error;
    EXPECT_FALSE(m.IsValid(&error)) << b.name;
    EXPECT_FALSE(error.empty()) << b.name;
    EXPECT_FALSE(m.IsValid(nullptr)) << b.name;
  }
  // Legal edge values.
  SensorModel m = SensorModel::Sim180();
  m.fov_rad = 2.0 * M_PI;
  m.linear_resolution_m = 0.0;
  m.angular_std_rad = 0.0;
  m.min_range_m = 0.0;
  m.reflectivity_curve.clear();
  std::string error;
  EXPECT_TRUE(m.IsValid(&error)) << error;
}

TEST(SensorModel, MinReflectivityInterpolatesTheCurve) {
  SensorModel m = SensorModel::Sim180();
  m.reflectivity_curve = {{1.0, 0.1}, {3.0, 0.3}, {5.0, 0.2}};
  EXPECT_DOUBLE_EQ(m.MinReflectivity(0.0), 0.1);  // before: first value
  EXPECT_DOUBLE_EQ(m.MinReflectivity(1.0), 0.1);
  EXPECT_DOUBLE_EQ(m.MinReflectivity(2.0), 0.2);
  EXPECT_DOUBLE_EQ(m.MinReflectivity(3.0), 0.3);
  EXPECT_DOUBLE_EQ(m.MinReflectivity(4.5), 0.225);
  EXPECT_DOUBLE_EQ(m.MinReflectivity(50.0), 0.2);  // after: last value
  m.reflectivity_curve.clear();
  EXPECT_EQ(m.MinReflectivity(10.0), 0.0);

  // The built-in curve detects a 10% target at full range and needs less
  // up close.
  const SensorModel sim = SensorModel::Sim180();
  EXPECT_NEAR(sim.MinReflectivity(sim.max_range_m), 0.10, 1e-12);
  EXPECT_LT(sim.MinReflectivity(1.0), sim.MinReflectivity(50.0));
}

TEST(SensorModelByName, KnowsTheBuiltIns) {
  EXPECT_EQ(SensorModelByName("sim180").NumBeams(), 361);
  EXPECT_EQ(SensorModelByName("urg04lx").name, "urg04lx");
}

TEST(SensorModelByName, UnknownNameIsAnInputError) {
  for (const char* name : {"sim181", "", "URG04LX"}) {
    EXPECT_TRUE(ThrowsInputError([&] { SensorModelByName(name); },
                                 {"unknown sensor model", "sim180, urg04lx"}))
        << "'" << name << "'";
  }
  try {
    SensorModelByName("hokuyo");
    FAIL() << "did not throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hokuyo"), std::string::npos);
  }
}

}  // namespace
}  // namespace lrfcal
