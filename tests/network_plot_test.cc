#include "plot/network_plot.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/simulator.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/network.h"
#include "tests/plot_test_helpers.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::PixelIs;

TEST(PlotNetwork, DrawsEachEstimateInItsColourAndCrossesTheFailedOne) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  const SensorModel model = SensorModel::Sim180();
  std::vector<NetworkSensor> sensors(3);
  const Pose2 truths[] = {Pose2(4, 3, DegToRad(30)),
                          Pose2(8.3, 2.7, DegToRad(140)), Pose2(6, 4, 0)};
  const char* names[] = {"a", "b", "dead"};
  for (int i = 0; i < 3; ++i) {
    sensors[i].name = names[i];
    sensors[i].scans = Simulate(map, truths[i], model, SimulatorOptions());
    sensors[i].model = model;
    sensors[i].guess.x = truths[i].x() + 0.3;
    sensors[i].guess.y = truths[i].y() - 0.2;
  }
  for (double& r : sensors[2].scans->front().ranges_m) {
    r = std::numeric_limits<double>::quiet_NaN();
  }
  NetworkOptions options;
  options.num_threads = 1;
  const NetworkResult result = CalibrateNetwork(index, sensors, options);
  ASSERT_EQ(result.sensors[0].status, SensorStatus::kOk);
  ASSERT_EQ(result.sensors[1].status, SensorStatus::kOk);
  ASSERT_EQ(result.sensors[2].status, SensorStatus::kFailed);

  NetworkPlotContext context;
  context.title = "room network";
  PlotOptions plot_options;
  Plot plot = PlotNetwork(map, result, context, plot_options);
  const std::string path = test::PlotTempDir() + "/network.png";
  plot.Write(path);
  const test::Image image = test::ReadPng(path);
  EXPECT_EQ(image.width, plot_options.width_px);
  EXPECT_EQ(image.height, plot.height_px());
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d at = plot.map_view().ToPixel(
        result.sensors[i].calibration->pose.translation());
    EXPECT_TRUE(PixelIs(image, at, NetworkSensorColour(i))) << names[i];
  }
  const Eigen::Vector2d guess_px = plot.map_view().ToPixel(
      Eigen::Vector2d(*sensors[2].guess.x, *sensors[2].guess.y));
  EXPECT_TRUE(PixelIs(image, guess_px, plot_options.colours.outlier));
  // Distinct colours, and none of them the failures' vermillion.
  for (int i = 0; i < 6; ++i) {
    const Rgb c = NetworkSensorColour(i), f = plot_options.colours.outlier;
    EXPECT_GT(std::abs(c.r - f.r) + std::abs(c.g - f.g) + std::abs(c.b - f.b),
              0.2);
  }
}

}  // namespace
}  // namespace lrfcal
