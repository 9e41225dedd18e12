// Determinism of the reports: the same input, seed and version give the
// same bytes for any thread count, but for the timings.

#include "apps/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "apps/network_report.h"
#include "core/internal/map_dxf.h"
#include "core/internal/map_index.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/network.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

// 'report' without what a clock or the thread count says: every
// 'timings_s' and 'runtime_s', and 'settings' 'threads' and
// 'threads_per_sensor' (the flag echoed, not a result).
nlohmann::json WithoutTimings(nlohmann::json report) {
  if (report.is_object()) {
    report.erase("timings_s");
    report.erase("runtime_s");
    if (report.contains("settings") && report["settings"].is_object()) {
      report["settings"].erase("threads");
      report["settings"].erase("threads_per_sensor");
    }
    for (auto& [key, value] : report.items()) value = WithoutTimings(value);
  } else if (report.is_array()) {
    for (nlohmann::json& value : report) value = WithoutTimings(value);
  }
  return report;
}

class ReportDeterminismTest : public ::testing::Test {
 protected:
  ReportDeterminismTest() {
    SimulatorOptions sim;
    sim.seed = 21;
    scans_ = Simulate(map_, Pose2(8.3, 2.7, DegToRad(140.0)), model_, sim);
  }

  std::string Report(const InitialGuess& guess, int threads) const {
    CalibrationOptions options;
    options.num_threads = threads;
    ReportContext context;
    context.map_path = "room.csv";
    context.scans_path = "scans.csv";
    context.sensor = "sim180";
    context.guess = guess;
    context.options = options;
    const CalibrationResult result =
        Calibrate(index_, scans_, model_, guess, ResolveSettings(options));
    return WithoutTimings(CalibrationReport(result, context)).dump(2);
  }

  const Map map_ = test::RoomMap();
  const MapIndex index_{map_, MapIndexOptions()};
  const SensorModel model_ = SensorModel::Sim180();
  Scans scans_;
};

TEST_F(ReportDeterminismTest, ScenarioDSameBytesForAnyThreadCount) {
  // No guess: the searches run, split over the threads.
  const std::string one = Report(InitialGuess(), 1);
  EXPECT_EQ(one, Report(InitialGuess(), 2));
  EXPECT_EQ(one, Report(InitialGuess(), 3));
  EXPECT_NE(one.find("\"candidates\""), std::string::npos);
}

TEST_F(ReportDeterminismTest, ScenarioBSameBytesForAnyThreadCount) {
  InitialGuess guess;
  guess.x = 8.0;
  guess.y = 3.0;
  EXPECT_EQ(Report(guess, 1), Report(guess, 2));
}

TEST_F(ReportDeterminismTest, NetworkReportSameBytesForAnyThreadCount) {
  NetworkConfig config;
  config.path = "net.yaml";
  config.map_path = "room.csv";
  const Pose2 poses[] = {Pose2(4, 3, DegToRad(30)),
                         Pose2(8.3, 2.7, DegToRad(140)),
                         Pose2(10.5, 6.5, DegToRad(-120))};
  for (int i = 0; i < 3; ++i) {
    NetworkSensor s;
    s.name = "s" + std::to_string(i);
    s.scans_path = s.name + ".csv";
    SimulatorOptions sim;
    sim.num_scans = 2;
    sim.seed = i + 1;
    s.scans = Simulate(map_, poses[i], model_, sim);
    s.model = model_;
    s.model_name = "sim180";
    if (i == 1) s.guess.x = 8.0, s.guess.y = 3.0;
    config.sensors.push_back(s);
  }
  auto report = [&](int threads) {
    NetworkOptions options;
    options.num_threads = threads;
    return WithoutTimings(
               NetworkReport(config,
                             CalibrateNetwork(index_, config.sensors, options)))
        .dump(2);
  };
  const std::string one = report(1);
  EXPECT_EQ(one, report(2));
  EXPECT_EQ(one, report(5));  // more threads than sensors: searches share
}

// Numerical guards: a fit that cannot be trusted says converged: false and
// why, and no number of the report or the summary line is NaN.
class NumericalGuardTest : public ::testing::Test {
 protected:
  // The report of calibrating 'scans' on 'map' from 'guess'.
  nlohmann::json Report(const Map& map, const Scans& scans,
                        const InitialGuess& guess,
                        const CalibrationSettings& options,
                        CalibrationResult* result) const {
    const MapIndex index(map, options.map_index);
    *result = Calibrate(index, scans, model_, guess, options);
    ReportContext context;
    context.map_path = "map.csv";
    context.scans_path = "scans.csv";
    context.sensor = "sim180";
    context.guess = guess;
    return CalibrationReport(*result, context);
  }

  // Every number in 'j' finite (nlohmann writes NaN as null: no pose or
  // e_pp may be null either).
  static void ExpectNoNaN(const nlohmann::json& j, const CalibrationResult& r) {
    const std::string text = j.dump();
    EXPECT_EQ(text.find("nan"), std::string::npos) << text;
    for (const char* key : {"x", "y", "theta_deg"}) {
      EXPECT_TRUE(j["pose"][key].is_number()) << j["pose"].dump();
    }
    EXPECT_TRUE(j["e_pp_mm"].is_number());
    EXPECT_TRUE(std::isfinite(j["e_pp_mm"].get<double>()));
    const std::string line = SummaryLine(r);
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
  }

  static InitialGuess Guess(double x, double y, double theta_rad) {
    InitialGuess g;
    g.x = x;
    g.y = y;
    g.theta_rad = theta_rad;
    return g;
  }

  const SensorModel model_ = SensorModel::Sim180();
  const Map room_ = test::RoomMap();
};

TEST_F(NumericalGuardTest, FewerBeamsThanThePoseNeedsIsNotConverged) {
  Scans scans(1);
  scans[0].angles_rad = {-0.1, 0.0, 0.1};
  scans[0].ranges_m = {2.0, NAN, 2.0};  // two returns for three unknowns
  CalibrationResult r;
  const nlohmann::json j =
      Report(room_, scans, Guess(4, 3, 0.5), CalibrationSettings(), &r);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_NE(j["reason"].get<std::string>().find("usable beams"),
            std::string::npos)
      << j["reason"];
  ExpectNoNaN(j, r);
}

TEST_F(NumericalGuardTest, CeresRoundCapIsNotConverged) {
  const Scans scans =
      Simulate(room_, Pose2(4, 3, 0.5), model_, SimulatorOptions());
  CalibrationSettings options;
  options.method = Method::kIcp;
  options.verify_guess = false;
  options.refiner.max_rounds = 1;
  options.refiner.max_solver_iterations = 1;
  CalibrationResult r;
  const nlohmann::json j =
      Report(room_, scans, Guess(4.5, 2.6, 0.3), options, &r);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_FALSE(j["reason"].get<std::string>().empty());
  ExpectNoNaN(j, r);
}

TEST_F(NumericalGuardTest, IcpIterationCapStillGivesAFinitePose) {
  const Scans scans =
      Simulate(room_, Pose2(4, 3, 0.5), model_, SimulatorOptions());
  CalibrationSettings options;
  options.method = Method::kIcp;
  options.icp.max_iterations = 1;
  options.refiner.max_rounds = 1;
  CalibrationResult r;
  const nlohmann::json j =
      Report(room_, scans, Guess(5.5, 2.0, 0.1), options, &r);
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_FALSE(j["reason"].get<std::string>().empty());
  ExpectNoNaN(j, r);
}

TEST_F(NumericalGuardTest, AllBeamsOnOneWallSaysWhatIsUnknown) {
  // A sensor 3 m from a 2 km wall, facing it: the position along the wall
  // cannot be known.
  const Map wall({Segment{{-1000, 0}, {1000, 0}}});
  const Scans scans =
      Simulate(wall, Pose2(0, 3, -M_PI / 2), model_, SimulatorOptions());
  CalibrationResult r;
  const nlohmann::json j =
      Report(wall, scans, Guess(0.5, 2.8, -1.5), CalibrationSettings(), &r);
  EXPECT_TRUE(j["degenerate"].get<bool>()) << j.dump();
  EXPECT_EQ(j["pose"]["unknown"], nlohmann::json({"x"})) << j["pose"];
  // Not converged, and the reason names what the beams cannot fix.
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_NE(j["reason"].get<std::string>().find("degenerate: the beams do "
                                                "not fix x"),
            std::string::npos)
      << j["reason"];
  ExpectNoNaN(j, r);
}

TEST_F(NumericalGuardTest, ARoundRoomsStdNamesNoHeading) {
  // A 6 m round room (one DXF CIRCLE) seen off its centre: the fit on the
  // chords has a covariance, but neither the report nor the line may give a
  // heading std the drawn wall cannot support.
  std::istringstream dxf(
      "0\nSECTION\n2\nENTITIES\n0\nCIRCLE\n10\n0\n20\n0\n40\n6\n"
      "0\nENDSEC\n0\nEOF\n");
  const Map round = ParseDxfMap(dxf, "round.dxf", DxfOptions(), nullptr);
  SimulatorOptions sim;
  sim.num_scans = 5;
  const Scans scans = Simulate(round, Pose2(2.5, -1.0, 0.6), model_, sim);
  CalibrationResult r;
  const nlohmann::json j =
      Report(round, scans, Guess(2.45, -1.05, 0.62), CalibrationSettings(), &r);
  ASSERT_TRUE(j["degenerate"].get<bool>()) << j["reason"];
  ASSERT_TRUE(r.covariance_valid);
  EXPECT_TRUE(j["std"]["theta_deg"].is_null()) << j["std"];
  EXPECT_TRUE(j["crlb"]["theta_deg"].is_null()) << j["crlb"];
  const std::string line = SummaryLine(r);
  EXPECT_NE(line.find(", unknown; DEGENERATE"), std::string::npos) << line;
  ExpectNoNaN(j, r);
}

}  // namespace
}  // namespace lrfcal
