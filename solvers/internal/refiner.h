#ifndef LRFCAL_SOLVERS_INTERNAL_REFINER_H_
#define LRFCAL_SOLVERS_INTERNAL_REFINER_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/fit_types.h"
#include "core/internal/map_index.h"
#include "core/pose2.h"
#include "core/sensor_model.h"
#include "solvers/internal/pose_fit.h"

namespace lrfcal {

struct RefinerOptions {
  // Trimmed by measurement: with 5-40% of the beams on unmapped objects it
  // was right most often (Cauchy next, Huber far behind) and as accurate as
  // the others on clean scans (experiments/results/outliers.md).
  LossType loss = LossType::kTrimmed;
  // Scale of the robust loss, in standard deviations of each residual. The
  // defaults give 95% efficiency on Gaussian noise: Huber 1.345, Cauchy
  // 2.385 (Holland and Welsch 1977). 0 picks the default for 'loss'; not
  // used by kTrimmed, whose cut is 'trim_sigmas'.
  double loss_scale_sigmas = 0.0;
  // kTrimmed: a round fits the beams whose whitened residual z (distance
  // over the residual's own std, below) is at most 'trim_sigmas' x s, where
  // s = max(1, 1.4826 x the median z of the last round's inliers) never
  // grows from round to round; a two-dimensional residual (a match at a
  // wall's end) gets the radius of equal coverage, and a cut that would keep
  // fewer than half the beams keeps the best-fitting half (as trimmed ICP).
  // At 3 a Gaussian beam is dropped with probability 0.27%, so the fit loses
  // next to nothing where the map is right, while a beam on an unmapped
  // object or a misplaced wall beyond the cut weighs nothing (Huber still
  // gives it a bounded pull, all of them on one side). s is 1 once the fit
  // explains the inliers, and keeps a start that is not yet there from
  // cutting good beams. With s fixed the rounds minimise sum min(z^2,
  // cut^2) and never raise it, so the inlier set settles; 'max_rounds' caps
  // it anyway.
  double trim_sigmas = 3.0;
  // kTrimmed starts from a Cauchy fit. A hard cut has plateaus: a start slid
  // along a wall, whose few beams on the end walls are cut, fits the rest
  // perfectly and no longer feels the end walls (100 sweeps, a random pose:
  // 0.3 m off). Cauchy's weights never vanish, so it slides back; the cut
  // then removes the pull Cauchy still leaves to a beam a few stds off (at
  // 5 stds, a fifth of its least-squares weight).
  bool trim_from_cauchy = true;
  // Residual of a beam: the distance to the exact closest wall point (its
  // line when the point is inside the wall), or to the nearest sampled map
  // point (the paper's Eq. 1 over its point map).
  Correspondence residual = Correspondence::kSegment;
  // Correspondences are found again after each solve, until the pose moves
  // less than these, or 'max_rounds'.
  int max_rounds = 30;
  double min_step_m = 1e-6;
  double min_step_rad = 1e-7;
  int max_solver_iterations = 20;
  // The angular jitter of the beams as given (SensorModel::angular_std_rad
  // over the square root of the sweeps averaged): with it each
  // point-to-line residual is weighted by its full std. Calibrate sets it.
  double angular_std_rad = 0.0;
  // A point-to-line residual's std is at least this fraction of its beam's
  // range std: a near-grazing beam, whose match is the least sure, does not
  // rule the fit.
  double min_incidence_factor = 0.1;
  // How far the walls may lie from the real ones (NoiseModel::map_m): added
  // in quadrature to every residual's std for its weight and its trimming
  // cut, and in the covariance as an offset shared by the beams on one
  // surface. Calibrate sets it.
  double map_std_m = 0.0;

  bool IsValid(std::string* error) const;
  // The robust loss's scale in stds (kTrimmed: its cut, 'trim_sigmas').
  double LossScale() const;
};

// A beam's angular jitter once 'num_sweeps' sweeps are averaged: shrunk by
// their square root, as its range noise is (RefinerOptions::angular_std_rad).
double AveragedAngularStd(const SensorModel& model, int num_sweeps);

// The std of a beam's distance to its wall's line (unit 'normal'), the beam
// of 'range_m' along unit 'direction' with range std 'range_std_m': the
// range error times cos(incidence) and the angular jitter times range times
// sin(incidence) in quadrature, floored at 'min_incidence_factor' range
// stds (RefinerOptions::min_incidence_factor). The refiner's weights, the
// range model's and the audit's: the Cramer-Rao bound's model.
double ResidualStdAcrossWall(double range_m, double range_std_m,
                             const Eigen::Vector2d& direction,
                             const Eigen::Vector2d& normal,
                             double angular_std_rad,
                             double min_incidence_factor);

// Finishes a pose: minimises Eq. 1 over (x, y, theta) (FitPose), each beam
// weighted by 1/'sigmas_m'[i] and passed through the robust loss (or, with
// kTrimmed, kept or dropped), and alternates correspondence search and
// solve from 'initial' until the pose stops moving (and, trimmed, the
// inlier set stops changing).
RefinerResult Refine(const std::vector<Eigen::Vector2d>& points_sensor,
                     const std::vector<double>& sigmas_m, const MapIndex& index,
                     const Pose2& initial, const RefinerOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_REFINER_H_
