#include "solvers/network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "solvers/internal/calibration_settings.h"
#include "test_helpers.h"

namespace lrfcal {
namespace {

InitialGuess Guess(std::optional<double> x, std::optional<double> y,
                   std::optional<double> theta_deg) {
  InitialGuess g;
  g.x = x;
  g.y = y;
  if (theta_deg) g.theta_rad = DegToRad(*theta_deg);
  return g;
}

// Three sensors of the notched room with a guess of each kind, and a dead
// one whose sweeps returned nothing at all.
class NetworkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SimulatorOptions sim;
    sim.num_scans = 3;
    const SensorModel model = SensorModel::Sim180();
    auto add = [&](const std::string& name, const Pose2& truth,
                   const InitialGuess& guess) {
      NetworkSensor s;
      s.name = name;
      s.scans_path = name + ".csv";
      sim.seed = sensors_.size() + 1;
      s.scans = Simulate(map_, truth, model, sim);
      s.model = model;
      s.guess = guess;
      sensors_.push_back(s);
      truths_.push_back(truth);
    };
    add("full", Pose2(4, 3, DegToRad(30)), Guess(4.4, 2.7, 24));
    add("position", Pose2(8.3, 2.7, DegToRad(140)), Guess(8.0, 3.0, {}));
    add("dead", Pose2(6, 4, 0), Guess(6, 4, {}));
    add("none", Pose2(10.5, 6.5, DegToRad(-120)), Guess({}, {}, {}));
    for (Scan& scan : *sensors_[2].scans) {
      for (double& r : scan.ranges_m) {
        r = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }

  const Map map_ = test::RoomMap();
  const MapIndex index_{map_, MapIndexOptions()};
  std::vector<NetworkSensor> sensors_;
  std::vector<Pose2> truths_;
};

TEST_F(NetworkTest, DeadSensorFailsWithAReasonAndTheOthersFindTheirPoses) {
  NetworkOptions options;
  options.num_threads = 2;
  const NetworkResult result = CalibrateNetwork(index_, sensors_, options);
  ASSERT_EQ(result.sensors.size(), sensors_.size());
  for (size_t i = 0; i < sensors_.size(); ++i) {
    const NetworkSensorResult& s = result.sensors[i];
    EXPECT_EQ(s.name, sensors_[i].name);
    if (s.name == "dead") {
      EXPECT_EQ(s.status, SensorStatus::kFailed);
      EXPECT_NE(s.reason.find("dead.csv"), std::string::npos) << s.reason;
      EXPECT_NE(s.reason.find("valid return"), std::string::npos) << s.reason;
      EXPECT_FALSE(s.calibration);
      continue;
    }
    EXPECT_EQ(s.status, SensorStatus::kOk) << s.name << ": " << s.reason;
    EXPECT_TRUE(s.reason.empty()) << s.reason;
    ASSERT_TRUE(s.calibration) << s.name;
    // Three sweeps at sigma 50 mm in a 12 x 8 m room: millimetres.
    EXPECT_TRUE(
        test::PosesNear(truths_[i], s.calibration->pose, 0.02, DegToRad(0.2)))
        << s.name;
  }
  EXPECT_EQ(result.Count(SensorStatus::kOk), 3);
  EXPECT_EQ(result.Count(SensorStatus::kFailed), 1);
  EXPECT_EQ(result.sensors[0].calibration->scenario, Scenario::kA);
  EXPECT_EQ(result.sensors[1].calibration->scenario, Scenario::kB);
  EXPECT_EQ(result.sensors[3].calibration->scenario, Scenario::kD);
}

TEST_F(NetworkTest, SameResultForAnyThreadCount) {
  NetworkOptions one;
  one.num_threads = 1;
  NetworkOptions two;
  two.num_threads = 2;
  NetworkOptions many;
  many.num_threads = 7;  // more than sensors: the rest go to the searches
  const NetworkResult a = CalibrateNetwork(index_, sensors_, one);
  const NetworkResult b = CalibrateNetwork(index_, sensors_, two);
  const NetworkResult c = CalibrateNetwork(index_, sensors_, many);
  EXPECT_EQ(a.threads_per_sensor, 1);
  EXPECT_EQ(b.threads_per_sensor, 1);
  EXPECT_EQ(c.threads_per_sensor, 1);  // 7 threads over 4 sensors
  for (size_t i = 0; i < sensors_.size(); ++i) {
    EXPECT_EQ(a.sensors[i].status, b.sensors[i].status);
    EXPECT_EQ(a.sensors[i].status, c.sensors[i].status);
    EXPECT_EQ(a.sensors[i].reason, b.sensors[i].reason);
    if (!a.sensors[i].calibration) continue;
    ASSERT_TRUE(b.sensors[i].calibration);
    ASSERT_TRUE(c.sensors[i].calibration);
    for (const NetworkResult* other : {&b, &c}) {
      const Pose2& p = a.sensors[i].calibration->pose;
      const Pose2& q = other->sensors[i].calibration->pose;
      // Bit for bit: the same work in the same order per sensor.
      EXPECT_EQ(p.x(), q.x()) << sensors_[i].name;
      EXPECT_EQ(p.y(), q.y()) << sensors_[i].name;
      EXPECT_EQ(p.theta(), q.theta()) << sensors_[i].name;
    }
  }
}

TEST_F(NetworkTest, CancelledStartsNoFurtherSensorAndSkippedOnesDoNotRun) {
  NetworkOptions options;
  options.num_threads = 1;
  int finished = 0;
  options.finished = [&](int, const NetworkSensorResult&) { ++finished; };
  options.cancelled = [&] { return finished >= 1; };
  const NetworkResult stopped = CalibrateNetwork(index_, sensors_, options);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.sensors[0].status, SensorStatus::kOk);
  for (size_t i = 1; i < sensors_.size(); ++i) {
    EXPECT_EQ(stopped.sensors[i].status, SensorStatus::kNotRun);
    EXPECT_EQ(stopped.sensors[i].reason, "interrupted");
    EXPECT_EQ(stopped.sensors[i].name, sensors_[i].name);
    EXPECT_FALSE(stopped.sensors[i].calibration);
  }
  EXPECT_EQ(stopped.Count(SensorStatus::kNotRun), 3);

  NetworkOptions skip;
  skip.num_threads = 2;
  skip.skip = {true, false, true, true};
  const NetworkResult one = CalibrateNetwork(index_, sensors_, skip);
  EXPECT_FALSE(one.interrupted);
  EXPECT_EQ(one.sensors[0].status, SensorStatus::kNotRun);
  EXPECT_EQ(one.sensors[0].reason, "skipped");
  EXPECT_EQ(one.sensors[1].status, SensorStatus::kOk);
  // Threads shared as over all four sensors, as a run of them all.
  EXPECT_EQ(one.threads_per_sensor, ThreadsPerSensor(2, 4));
  EXPECT_STREQ(SensorStatusName(SensorStatus::kNotRun), "not_run");
}

TEST_F(NetworkTest, ThreadsLeftOverGoToEachSensorsSearches) {
  std::vector<NetworkSensor> two(sensors_.begin(), sensors_.begin() + 2);
  NetworkOptions options;
  options.num_threads = 5;
  const NetworkResult result = CalibrateNetwork(index_, two, options);
  EXPECT_EQ(result.num_threads, 5);
  EXPECT_EQ(result.threads_per_sensor, 2);
}

TEST_F(NetworkTest, UnreadableFilesFailOnlyTheirSensor) {
  const std::string dir = ::testing::TempDir();
  const std::string malformed = dir + "/network_test_malformed.csv";
  std::ofstream(malformed) << "scan,angle_deg,range_m\n0,0,1\n0,zero,2\n";
  std::vector<NetworkSensor> sensors = {sensors_[0], sensors_[0], sensors_[0],
                                        sensors_[1]};
  sensors[0].name = "missing";
  sensors[0].scans.reset();
  sensors[0].scans_path = dir + "/no_such_scans.csv";
  sensors[1].name = "malformed";
  sensors[1].scans.reset();
  sensors[1].scans_path = malformed;
  sensors[2].name = "bad_model";
  sensors[2].model.reset();
  sensors[2].model_name = dir + "/no_such_model.yaml";
  const NetworkResult result =
      CalibrateNetwork(index_, sensors, NetworkOptions());
  ASSERT_EQ(result.sensors.size(), 4u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(result.sensors[i].status, SensorStatus::kFailed)
        << result.sensors[i].name;
  }
  EXPECT_NE(result.sensors[0].reason.find("no_such_scans.csv"),
            std::string::npos)
      << result.sensors[0].reason;
  EXPECT_NE(result.sensors[1].reason.find("network_test_malformed.csv:3:"),
            std::string::npos)
      << result.sensors[1].reason;
  EXPECT_NE(result.sensors[2].reason.find("no_such_model.yaml"),
            std::string::npos)
      << result.sensors[2].reason;
  EXPECT_FALSE(result.sensors[2].model);
  EXPECT_EQ(result.sensors[3].status, SensorStatus::kOk)
      << result.sensors[3].reason;
}

// A sensor mounted upside down says so in its own entry (mirrored): its
// beams run clockwise, and only so do they fit; the other sensors are not.
TEST_F(NetworkTest, AMirroredSensorIsCalibratedMirrored) {
  NetworkSensor upside_down = sensors_[0];
  upside_down.name = "upside_down";
  for (Scan& scan : *upside_down.scans) {
    std::reverse(scan.ranges_m.begin(), scan.ranges_m.end());
  }
  upside_down.mirrored = true;
  NetworkSensor unsaid = upside_down;
  unsaid.name = "unsaid";
  unsaid.mirrored = false;
  const NetworkResult result = CalibrateNetwork(
      index_, {sensors_[0], upside_down, unsaid}, NetworkOptions());
  ASSERT_EQ(result.sensors.size(), 3u);
  for (int i : {0, 1}) {
    const NetworkSensorResult& s = result.sensors[i];
    ASSERT_TRUE(s.calibration) << s.reason;
    EXPECT_EQ(s.status, SensorStatus::kOk) << s.name << ": " << s.reason;
    EXPECT_TRUE(
        test::PosesNear(truths_[0], s.calibration->pose, 0.05, DegToRad(1.0)))
        << s.name;
  }
  EXPECT_NE(result.sensors[2].status, SensorStatus::kOk);
}

TEST(NetworkStatus, AFitThatFailedIsFailedWithTheFitsReason) {
  // Scans of the room against a map of one wall, 3 m behind the guessed
  // pose: no wall in view (a guess farther off would be bad input).
  const Map room = test::RoomMap();
  const Map far(
      {Segment{Eigen::Vector2d(500, 500), Eigen::Vector2d(501, 500)}});
  NetworkSensor s;
  s.name = "lost";
  s.scans =
      Simulate(room, Pose2(3, 2, 0), SensorModel::Sim180(), SimulatorOptions());
  s.model = SensorModel::Sim180();
  s.guess = Guess(500.5, 503, M_PI / 2);
  const MapIndex index(far, MapIndexOptions());
  const NetworkResult result = CalibrateNetwork(index, {s}, NetworkOptions());
  ASSERT_EQ(result.sensors.size(), 1u);
  EXPECT_EQ(result.sensors[0].status, SensorStatus::kFailed);
  EXPECT_TRUE(result.sensors[0].calibration);
  EXPECT_FALSE(result.sensors[0].reason.empty());
}

TEST(NetworkStatus, IsAViewOfTheCalibrationStatus) {
  CalibrationResult r;
  std::string reason;
  r.status = CalibrationStatus::kOk;
  EXPECT_EQ(StatusOf(r, &reason), SensorStatus::kOk);
  r.status = CalibrationStatus::kAmbiguous;
  EXPECT_EQ(StatusOf(r, &reason), SensorStatus::kAmbiguous);
  r.status = CalibrationStatus::kDegenerate;
  EXPECT_EQ(StatusOf(r, &reason), SensorStatus::kDegenerate);
  EXPECT_TRUE(reason.empty());
  // A fit with no pose to use fails, with the calibration's reason.
  r.status = CalibrationStatus::kBadFit;
  r.reason = "bad fit: 20% of the beams end within 3 expected stds";
  EXPECT_EQ(StatusOf(r, &reason), SensorStatus::kFailed);
  EXPECT_NE(reason.find("bad fit"), std::string::npos) << reason;
  r.status = CalibrationStatus::kNotConverged;
  r.reason = "not converged: round cap reached";
  EXPECT_EQ(StatusOf(r, &reason), SensorStatus::kFailed);
  EXPECT_NE(reason.find("round cap reached"), std::string::npos);
  r.status = CalibrationStatus::kNoWallsInView;
  EXPECT_EQ(StatusOf(r, &reason), SensorStatus::kFailed);
  EXPECT_NE(reason.find("no walls in view"), std::string::npos);
  EXPECT_STREQ(SensorStatusName(SensorStatus::kDegenerate), "degenerate");
}

}  // namespace
}  // namespace lrfcal
