#ifndef LRFCAL_SOLVERS_INTERNAL_RANGE_MODEL_H_
#define LRFCAL_SOLVERS_INTERNAL_RANGE_MODEL_H_

// The pose with the sensor's own range error: a sensor that reads every
// range as scale x the true range + bias (an offset in its timing, a
// miscalibrated clock), fitted with the pose (issue 18; README, "Range bias
// and scale").

#include <Eigen/Core>
#include <vector>

#include "core/internal/map_index.h"
#include "core/pose2.h"

namespace lrfcal {

struct RangeModelOptions {
  bool scale = false;  // the scale too, not only the bias
  // The walls' own std (NoiseModel::map_m): each residual's std is the
  // beam's and this in quadrature.
  double map_std_m = 0.0;
  // The beams' angular jitter, averaged over the sweeps as the refiner's
  // (RefinerOptions::angular_std_rad): it moves a far beam's end across
  // its wall by range x jitter x sin(incidence).
  double angular_std_rad = 0.0;
  // As RefinerOptions': a residual's std is at least this many range stds
  // (a near-grazing beam's match is the least sure).
  double min_incidence_factor = 0.1;
  // Beams within this many robust stds of their wall's line are fitted (the
  // scale from their median, never under the noise model's).
  double trim_sigmas = 3.0;
  int max_rounds = 30;
};

struct RangeModelFit {
  bool with_scale = false;  // RangeModelOptions::scale: 5 parameters, not 4
  Pose2 pose;               // T_map_sensor
  double bias_m = 0.0;
  double scale = 1.0;
  // Of (x, y, theta, bias[, scale]), from the last round's information
  // (the beams' own noise and the map's, per beam).
  Eigen::MatrixXd covariance;
  bool covariance_valid = false;
  // The information leaves a direction of (x, y, L theta, bias[, L scale])
  // unknown (below kRelativeInformationFloor of the strongest; L the median
  // range): a single corridor cannot tell a bias from a position.
  bool degenerate = false;
  bool converged = false;
  int rounds = 0;
  int fitted = 0;  // beams of the last round
  // As the refiner's: the RMS distance of the fitted beams to their walls,
  // and the share of the beams within 3 of their expected stds of one.
  double inlier_rms_m = 0.0;
  double explained_fraction = 0.0;

  // An estimate to use: of full rank, with a covariance, settled.
  bool Usable() const { return !degenerate && covariance_valid && converged; }
};

// The pose, bias and scale from the beams 'angles_rad' / 'ranges_m' (sensor
// frame) with range stds 'sigmas_m' against 'index', from 'start' with no
// bias: rounds of matching each corrected end point to its wall's line
// (beams past a wall's end are left out), trimming, and a Gauss-Newton
// step with the matches fixed.
RangeModelFit FitRangeModel(const std::vector<double>& angles_rad,
                            const std::vector<double>& ranges_m,
                            const std::vector<double>& sigmas_m,
                            const MapIndex& index, const Pose2& start,
                            const RangeModelOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_RANGE_MODEL_H_
