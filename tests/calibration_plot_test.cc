#include "plot/calibration_plot.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "core/map.h"
#include "core/pose2.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "tests/plot_test_helpers.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::PixelIs;

const Pose2 kTruth(4.0, 3.0, DegToRad(30.0));

class CalibrationPlotTest : public ::testing::Test {
 protected:
  CalibrationPlotTest() : map_(test::RoomMap()) {
    SimulatorOptions sim;
    sim.num_scans = 10;
    scans_ = Simulate(map_, kTruth, SensorModel::Sim180(), sim);
  }

  CalibrationResult Run(const InitialGuess& guess) const {
    CalibrationSettings options;
    options.num_threads = 1;
    return Calibrate(map_, scans_, SensorModel::Sim180(), guess, options);
  }

  // Writes 'plot' as PNG and reads it back.
  test::Image Png(const Plot& plot, const std::string& name) const {
    const std::string path = test::PlotTempDir() + "/" + name + ".png";
    plot.Write(path);
    return test::ReadPng(path);
  }

  Map map_;
  Scans scans_;
};

TEST_F(CalibrationPlotTest, DrawsGuessEstimateAndTheirUncertaintyInTheInset) {
  InitialGuess guess;
  guess.x = 4.6;
  guess.y = 2.5;
  guess.theta_rad = DegToRad(22.0);
  const CalibrationResult result = Run(guess);
  ASSERT_TRUE(result.converged);
  ASSERT_TRUE(result.covariance_valid);
  CalibrationPlotContext context;
  context.guess = guess;
  context.truth = kTruth;
  context.title = "room";
  const PlotOptions options;
  Plot plot = PlotCalibration(map_, result, context, options);
  const test::Image image = Png(plot, "calibration");
  EXPECT_EQ(image.width, options.width_px);
  EXPECT_EQ(image.height, plot.height_px());

  const PlotColours& colours = options.colours;
  EXPECT_TRUE(PixelIs(image, plot.map_view().ToPixel(result.pose.translation()),
                      colours.estimate));
  EXPECT_TRUE(PixelIs(image, plot.map_view().ToPixel(Eigen::Vector2d(4.6, 2.5)),
                      colours.guess));
  // Millimetres: an inset, centred on the estimate, holds the ellipse.
  ASSERT_NE(plot.inset(), nullptr);
  const PlotView& inset = *plot.inset();
  EXPECT_TRUE(PixelIs(image, inset.ToPixel(result.pose.translation()),
                      colours.estimate));
  const Ellipse e = CovarianceEllipse(result.covariance.topLeftCorner<2, 2>(),
                                      context.confidence_sigmas);
  EXPECT_LT(e.semi_major_m * inset.pixels_per_metre(),
            0.5 * inset.rect().width);
  EXPECT_GT(e.semi_major_m * inset.pixels_per_metre(),
            0.1 * inset.rect().width);
  // On the map, an unseen wall (x = 0 behind the sensor) keeps its colour.
  EXPECT_TRUE(PixelIs(image, plot.map_view().ToPixel(Eigen::Vector2d(0.0, 1.5)),
                      colours.wall));
}

TEST_F(CalibrationPlotTest, APositionGuessIsAMarkerAndALoneCoordinateALine) {
  InitialGuess position;
  position.x = 4.5;
  position.y = 3.5;
  const CalibrationResult b = Run(position);
  CalibrationPlotContext context;
  context.guess = position;
  const PlotOptions options;
  Plot plot = PlotCalibration(map_, b, context, options);
  const test::Image image = Png(plot, "position_guess");
  EXPECT_TRUE(PixelIs(image, plot.map_view().ToPixel(Eigen::Vector2d(4.5, 3.5)),
                      options.colours.guess));

  InitialGuess lone;
  lone.x = 10.0;
  context.guess = lone;
  Plot line = PlotCalibration(map_, Run(lone), context, options);
  const test::Image lined = Png(line, "lone_x");
  const int column = static_cast<int>(
      std::floor(line.map_view().ToPixel(Eigen::Vector2d(10.0, 0.0)).x()));
  // Dashed over the view's height: more than a third of it in guess colour.
  EXPECT_GT(test::PixelsInColumn(lined, column, options.colours.guess),
            line.map_view().rect().height / 3);
}

TEST_F(CalibrationPlotTest, AHeadingGuessAndNoEstimateStillPlot) {
  InitialGuess heading;
  heading.theta_rad = DegToRad(40.0);
  CalibrationPlotContext context;
  context.guess = heading;
  const CalibrationResult c = Run(heading);
  EXPECT_NO_FATAL_FAILURE(
      Png(PlotCalibration(map_, c, context, PlotOptions()), "heading_guess"));

  // A calibration that refined nothing has no estimate to draw.
  CalibrationResult nothing;
  nothing.reason = "only 0 usable beams after preprocessing";
  Plot plot = PlotCalibration(map_, nothing, context, PlotOptions());
  EXPECT_EQ(plot.inset(), nullptr);
  const test::Image image = Png(plot, "nothing");
  EXPECT_TRUE(PixelIs(image, plot.map_view().ToPixel(Eigen::Vector2d(0, 4)),
                      PlotOptions().colours.wall));
}

TEST(DefaultOutlierThreshold, IsThreeMedianBeamStds) {
  CalibrationResult result;
  EXPECT_EQ(DefaultOutlierThreshold(result), 0.0);
  result.preprocessed.range_std_m = {0.01, 0.05, 0.02, 0.5, 0.03};
  EXPECT_DOUBLE_EQ(DefaultOutlierThreshold(result), 0.09);
}

}  // namespace
}  // namespace lrfcal
