#ifndef LRFCAL_PLOT_CALIBRATION_PLOT_H_
#define LRFCAL_PLOT_CALIBRATION_PLOT_H_

#include <optional>
#include <string>

#include "core/map.h"
#include "core/pose2.h"
#include "plot/plot.h"
#include "solvers/calibrate.h"

namespace lrfcal {

// What the plot of a calibration says beyond the result itself.
struct CalibrationPlotContext {
  InitialGuess guess;          // drawn with whichever parts it has
  std::optional<Pose2> truth;  // simulated data: the pose the scans came from
  std::string title;
  // Beams whose end points, at the estimate, lie farther than this from
  // every wall are drawn as outliers; 0 picks 3 times the median std of the
  // preprocessed ranges (the refiner's inlier test for a typical beam).
  double outlier_threshold_m = 0.0;
  // Mahalanobis radius of the uncertainty ellipses, stated in the legend.
  double confidence_sigmas = 3.0;
};

// The outlier threshold of a 0 'outlier_threshold_m' for 'result'.
double DefaultOutlierThreshold(const CalibrationResult& result);

// The plot `lrfcal calibrate --plot` writes. The map view shows the walls,
// the beams at the estimate (inliers and outliers), the guess (a pose, a
// position, a heading drawn at the estimate, or the line of a lone
// coordinate), the ICP path from the guess, the other candidates, the truth
// and the estimate. A position std of millimetres is invisible on a map of
// tens of metres, so the uncertainty is drawn in an inset: a square around
// the estimate at a round scale (scale bar, zoom factor in its title) with
// the estimate's ellipse, the Cramer-Rao bound's (dashed) and the truth when
// it is near. The main view draws the ellipse too when it spans a few
// pixels. The legend gives the poses, e_pp, the stds and the beam counts.
Plot PlotCalibration(const Map& map, const CalibrationResult& result,
                     const CalibrationPlotContext& context,
                     const PlotOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_PLOT_CALIBRATION_PLOT_H_
