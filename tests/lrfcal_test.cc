// The public header as a caller uses it: lrfcal/lrfcal.h alone (first, so
// that it is self-contained) and the lrfcal::lrfcal target.

#include "lrfcal/lrfcal.h"

#include <gtest/gtest.h>

#include "test_helpers.h"

namespace lrfcal {
namespace {

class LrfcalHeader : public ::testing::Test {
 protected:
  LrfcalHeader()
      : map_(test::RoomMap()),
        truth_(4, 3, DegToRad(30)),
        model_(SensorModelByName("sim180")) {
    SimulatorOptions simulator;
    simulator.num_scans = 10;
    scans_ = Simulate(map_, truth_, model_, simulator);
    guess_.x = 4.5;  // heading unknown: scenario B
    guess_.y = 2.6;
  }

  const Map map_;
  const Pose2 truth_;
  const SensorModel model_;
  Scans scans_;
  InitialGuess guess_;
};

TEST_F(LrfcalHeader, CalibrateFromTheMapFindsThePose) {
  const CalibrationResult r =
      Calibrate(map_, scans_, model_, guess_, CalibrationOptions());
  EXPECT_EQ(r.scenario, Scenario::kB);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_FALSE(r.bad_fit);
  EXPECT_FALSE(r.ambiguous);
  EXPECT_TRUE(r.covariance_valid);
  // 10 sweeps at sigma 50 mm in a 12 x 8 m room: a few mm.
  EXPECT_TRUE(test::PosesNear(truth_, r.pose, 0.01, DegToRad(0.1)));
  ASSERT_FALSE(r.timings.empty());
  EXPECT_EQ(r.timings.front().stage, "map_index");
}

TEST_F(LrfcalHeader, TheOneShotFormIsTheCalibratorsCall) {
  const CalibrationOptions options;
  const Calibrator calibrator(map_, options);
  const CalibrationResult from_calibrator =
      calibrator.Calibrate(scans_, model_, guess_);
  const CalibrationResult one_shot =
      Calibrate(map_, scans_, model_, guess_, options);
  EXPECT_TRUE(test::PosesNear(from_calibrator.pose, one_shot.pose, 1e-9, 1e-9));
  EXPECT_EQ(from_calibrator.method, one_shot.method);
  EXPECT_EQ(from_calibrator.candidates.size(), one_shot.candidates.size());
}

TEST_F(LrfcalHeader, CalibrateNetworkIsPublicToo) {
  NetworkSensor sensor;
  sensor.name = "lrf1";
  sensor.scans = scans_;
  sensor.model = model_;
  sensor.guess = guess_;
  const NetworkResult result =
      CalibrateNetwork(map_, {sensor}, NetworkOptions());
  ASSERT_EQ(result.sensors.size(), 1u);
  EXPECT_EQ(result.sensors[0].status, SensorStatus::kOk)
      << result.sensors[0].reason;
  EXPECT_TRUE(test::PosesNear(truth_, result.sensors[0].calibration->pose, 0.01,
                              DegToRad(0.1)));
}

}  // namespace
}  // namespace lrfcal
