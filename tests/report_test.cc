// Determinism of the reports: the same input, seed and version give the
// same bytes for any thread count, but for the timings.

#include "apps/report.h"

#include <gtest/gtest.h>

#include <string>

#include "apps/network_report.h"
#include "core/simulator.h"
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
        Calibrate(index_, scans_, model_, guess, options);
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

}  // namespace
}  // namespace lrfcal
