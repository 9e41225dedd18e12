#include "core/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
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

// Success when every field of 'a' and 'b' is exactly equal.
::testing::AssertionResult SameModel(const SensorModel& a,
                                     const SensorModel& b) {
  if (a.name == b.name && a.fov_rad == b.fov_rad && a.std_m == b.std_m &&
      a.max_range_m == b.max_range_m && a.min_range_m == b.min_range_m &&
      a.linear_resolution_m == b.linear_resolution_m &&
      a.angular_resolution_rad == b.angular_resolution_rad &&
      a.angular_std_rad == b.angular_std_rad &&
      a.reflectivity_curve == b.reflectivity_curve) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "models '" << a.name << "' and '" << b.name << "' differ";
}

constexpr char kYamlFile[] = "lrf.yaml";

SensorModel ParseYaml(const std::string& text) {
  std::istringstream in(text);
  return ParseSensorModel(in, kYamlFile);
}

// Every key, one a line: line 1 is name, line 2 fov_deg, and so on.
const char kFullYaml[] =
    "name: my_lms\n"
    "fov_deg: 270\n"
    "std_m: 0.03\n"
    "max_range_m: 30\n"
    "min_range_m: 0.05\n"
    "linear_resolution_m: 0.001\n"
    "angular_resolution_deg: 0.25\n"
    "angular_std_deg: 0.02\n"
    "reflectivity: [[0, 0.01], [10, 0.05], [30, 0.1]]\n";

TEST(ParseSensorModel, ReadsEveryKey) {
  const SensorModel m = ParseYaml(kFullYaml);
  EXPECT_EQ(m.name, "my_lms");
  EXPECT_EQ(m.fov_rad, DegToRad(270.0));
  EXPECT_EQ(m.std_m, 0.03);
  EXPECT_EQ(m.max_range_m, 30.0);
  EXPECT_EQ(m.min_range_m, 0.05);
  EXPECT_EQ(m.linear_resolution_m, 0.001);
  EXPECT_EQ(m.angular_resolution_rad, DegToRad(0.25));
  EXPECT_EQ(m.angular_std_rad, DegToRad(0.02));
  ASSERT_EQ(m.reflectivity_curve.size(), 3u);
  EXPECT_EQ(m.reflectivity_curve[1], std::make_pair(10.0, 0.05));
  EXPECT_EQ(m.NumBeams(), 1081);
}

TEST(ParseSensorModel, OptionalKeysHaveDefaults) {
  const SensorModel m = ParseYaml(
      "# comment\n"
      "fov_deg: 180\nstd_m: 0.05\nmax_range_m: 80\nmin_range_m: 0\n"
      "linear_resolution_m: 0.01\nangular_resolution_deg: 1\n");
  EXPECT_EQ(m.name, "lrf");  // the file name's stem
  EXPECT_EQ(m.angular_std_rad, 0.0);
  EXPECT_TRUE(m.reflectivity_curve.empty());
}

// A change to kFullYaml and what the error must say.
struct BadYaml {
  const char* name;
  const char* from;  // replaced in kFullYaml ...
  const char* to;    // ... by this
  const char* where;
  const char* problem;
};

void PrintTo(const BadYaml& bad, std::ostream* os) { *os << bad.name; }

class ParseSensorModelBadInput : public ::testing::TestWithParam<BadYaml> {};

TEST_P(ParseSensorModelBadInput, ThrowsNamingFileLineAndProblem) {
  std::string text = kFullYaml;
  const size_t at = text.find(GetParam().from);
  ASSERT_NE(at, std::string::npos) << GetParam().from;
  text.replace(at, std::string(GetParam().from).size(), GetParam().to);
  EXPECT_TRUE(ThrowsInputError([&] { ParseYaml(text); },
                               {GetParam().where, GetParam().problem}));
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, ParseSensorModelBadInput,
    ::testing::Values(
        BadYaml{"MissingKey", "std_m: 0.03\n", "",
                "lrf.yaml:", "missing key 'std_m'"},
        BadYaml{"UnknownKey", "angular_std_deg", "angular_sigma_deg",
                "lrf.yaml:8:", "unknown key 'angular_sigma_deg' (known:"},
        BadYaml{"RepeatedKey", "min_range_m: 0.05", "std_m: 0.05",
                "lrf.yaml:5:", "key 'std_m' given twice"},
        BadYaml{"NonNumeric", "std_m: 0.03", "std_m: 3cm",
                "lrf.yaml:3:", "std_m '3cm' is not a number"},
        BadYaml{"NaN", "std_m: 0.03", "std_m: nan",
                "lrf.yaml:3:", "std_m is nan"},
        BadYaml{"YamlInf", "max_range_m: 30", "max_range_m: .inf",
                "lrf.yaml:4:", "'.inf' is not a number"},
        BadYaml{"Inf", "max_range_m: 30", "max_range_m: inf",
                "lrf.yaml:4:", "max_range_m is inf"},
        BadYaml{"NoValue", "std_m: 0.03",
                "std_m:", "lrf.yaml:3:", "std_m: has no value"},
        BadYaml{"ListForNumber", "std_m: 0.03", "std_m: [1, 2]",
                "lrf.yaml:3:", "must be a number"},
        BadYaml{"ZeroFov", "fov_deg: 270", "fov_deg: 0",
                "lrf.yaml:2:", "fov_deg: must be in [0.001, 360]"},
        BadYaml{"FovBeyond360", "fov_deg: 270", "fov_deg: 400",
                "lrf.yaml:2:", "must be in [0.001, 360]"},
        BadYaml{"NegativeStd", "std_m: 0.03", "std_m: -0.03",
                "lrf.yaml:3:", "std_m: must be in (0, 10]"},
        BadYaml{"MinAboveMax", "min_range_m: 0.05", "min_range_m: 31",
                "lrf.yaml:5:", "must be below max_range_m"},
        BadYaml{"TinyResolution", "angular_resolution_deg: 0.25",
                "angular_resolution_deg: 1e-9",
                "lrf.yaml:7:", "must be in [0.001, 270]"},
        BadYaml{"ResolutionBeyondFov", "angular_resolution_deg: 0.25",
                "angular_resolution_deg: 300",
                "lrf.yaml:7:", "must be in [0.001, 270]"},
        BadYaml{"NegativeAngularStd", "angular_std_deg: 0.02",
                "angular_std_deg: -1", "lrf.yaml:8:", "must be in [0, 10]"},
        BadYaml{"CurveNotIncreasing", "[10, 0.05]", "[0, 0.05]",
                "lrf.yaml:9:", "entry 1 does not increase in range"},
        BadYaml{"CurveReflectivityAbove1", "[10, 0.05]", "[10, 5]",
                "lrf.yaml:9:", "entry 1 has reflectivity outside [0, 1]"},
        BadYaml{"CurveNotPairs", "[10, 0.05]", "[10, 0.05, 1]",
                "lrf.yaml:9:", "reflectivity[1] must be a pair"},
        BadYaml{"CurveNonNumeric", "[10, 0.05]", "[ten, 0.05]",
                "lrf.yaml:9:", "reflectivity[1][0] 'ten' is not a number"},
        BadYaml{"CurveNotAList", "[[0, 0.01], [10, 0.05], [30, 0.1]]", "0.1",
                "lrf.yaml:9:", "must be a list of [a, b] pairs"},
        BadYaml{"EmptyName", "name: my_lms", "name: ''",
                "lrf.yaml:1:", "name: is empty"},
        BadYaml{"SyntaxError", "std_m: 0.03", "std_m: [0.03",
                "lrf.yaml:", "YAML:"},
        BadYaml{"TabIndent", "std_m: 0.03\n", "std_m: 0.03\n\t x: 1\n",
                "lrf.yaml:", "YAML:"}),
    [](const ::testing::TestParamInfo<BadYaml>& info) {
      return std::string(info.param.name);
    });

TEST(ParseSensorModel, EmptyOrNotAMappingIsAnError) {
  for (const char* text : {"", "# nothing\n", "---\n"}) {
    EXPECT_TRUE(ThrowsInputError([&] { ParseYaml(text); },
                                 {"lrf.yaml", "empty YAML file"}))
        << "'" << text << "'";
  }
  EXPECT_TRUE(ThrowsInputError([] { ParseYaml("- 1\n- 2\n"); },
                               {"lrf.yaml:1:", "'key: value' lines"}));
  EXPECT_TRUE(ThrowsInputError([] { ParseYaml("just text\n"); },
                               {"lrf.yaml:1:", "'key: value' lines"}));
  EXPECT_TRUE(ThrowsInputError(
      [] { ParseYaml(std::string("std_m: 1\nfov_deg: 1\0\x01\n", 21)); },
      {"lrf.yaml:2:", "binary"}));
}

TEST(LoadSensorModel, ShippedFilesEqualTheBuiltIns) {
  const std::string dir = std::string(LRFCAL_SOURCE_DIR) + "/data/sensors/";
  EXPECT_TRUE(
      SameModel(LoadSensorModel(dir + "sim180.yaml"), SensorModel::Sim180()));
  EXPECT_TRUE(
      SameModel(LoadSensorModel(dir + "urg04lx.yaml"), SensorModel::Urg04lx()));
}

TEST(LoadSensorModel, TakesABuiltInNameOrAFile) {
  EXPECT_TRUE(SameModel(LoadSensorModel("sim180"), SensorModel::Sim180()));
  EXPECT_TRUE(SameModel(LoadSensorModel("urg04lx"), SensorModel::Urg04lx()));
  const std::string path = ::testing::TempDir() + "lrfcal_lms.yml";
  {
    std::ofstream out(path);
    out << kFullYaml;
  }
  EXPECT_EQ(LoadSensorModel(path).name, "my_lms");
}

TEST(LoadSensorModel, UnknownNameOrMissingFileIsAnInputError) {
  EXPECT_TRUE(ThrowsInputError(
      [] { LoadSensorModel("lms200"); },
      {"lms200", "unknown sensor model", "sim180, urg04lx", ".yaml"}));
  const std::string missing = ::testing::TempDir() + "lrfcal_no_such.yaml";
  EXPECT_TRUE(ThrowsInputError([&] { LoadSensorModel(missing); },
                               {missing, "cannot open sensor model file"}));
}

}  // namespace
}  // namespace lrfcal
