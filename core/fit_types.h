#ifndef LRFCAL_CORE_FIT_TYPES_H_
#define LRFCAL_CORE_FIT_TYPES_H_

// The vocabulary of a fit that a caller picks or reads: how a beam is matched
// to the map and weighed, how ICP solves, and what a refinement returns. Here,
// apart from the stages that use them (internal), so that the public options
// (solvers/calibrate.h, CalibrationOptions) and result name them.

#include <Eigen/Core>
#include <string>

#include "core/pose2.h"

namespace lrfcal {

// How a scan point is matched to the map.
enum class Correspondence {
  kSampledPoint,  // nearest sampled map point, PCL kd-tree (the paper)
  kSegment,       // exact closest point on a wall, segment grid
};
const char* CorrespondenceName(Correspondence correspondence);
// "segment", "sampled_point"; false, '*correspondence' untouched, otherwise.
bool ParseCorrespondence(const std::string& text,
                         Correspondence* correspondence);
// The names ParseCorrespondence takes, as a message lists them.
std::string CorrespondenceNames();

// How an ICP iteration solves for the pose from its pairs.
enum class IcpMetric {
  // The paper's (Eq. 3): point to point, in closed form by SVD (Arun et al.
  // 1987). Linear convergence along a wall: tens of iterations, each a
  // nearest-wall query per beam.
  kPointToPoint,
  // Point to the matched wall's line (Chen and Medioni 1992), a pair at a
  // wall's end point to point, solved by FitPose: the sliding along walls
  // that point to point crawls through is one step, so it settles in a few
  // iterations. Needs the walls, so kSegment only.
  kPointToLine,
};
const char* IcpMetricName(IcpMetric metric);
// "point_to_point" (alias "svd"), "point_to_line"; false otherwise.
bool ParseIcpMetric(const std::string& text, IcpMetric* metric);
// The names ParseIcpMetric takes, as a message lists them.
std::string IcpMetricNames();

// How the refiner weighs a beam by its residual. kTrimmed is a hard cut:
// each round fits by plain least squares the beams within a chi-square cut
// of their own std, the rest weigh nothing (see RefinerOptions).
enum class LossType { kNone, kHuber, kCauchy, kTrimmed };
const char* LossName(LossType loss);
// "none", "huber", "cauchy", "trimmed"; false for anything else.
bool ParseLoss(const std::string& text, LossType* loss);
// The names ParseLoss takes, as a message lists them ("trimmed, huber, ...").
std::string LossNames();

// How one pose solve ended, as much of a ceres::Solver::Summary as a caller
// reads: the refiner solves its 3x3 problem itself, by Levenberg-Marquardt
// (solvers/internal/pose_fit.h, FitPose; docs/ARCHITECTURE.md, "Speed"), so
// there is no Ceres summary to return.
struct SolveSummary {
  double initial_cost = 0.0;  // 1/2 sum rho(r^2) at the start
  double final_cost = 0.0;    // and at the end
  int iterations = 0;         // steps tried
  // "the step is below the parameter tolerance", "the cost changes within
  // its rounding", "the iteration cap", or why the solve failed.
  std::string termination;
  bool usable = true;  // false when the cost or a step was not finite
};

// What the refiner returns for one pose (solvers/internal/refiner.h, Refine):
// every refined candidate of a calibration carries one.
struct RefinerResult {
  Pose2 pose;  // T_map_sensor
  bool converged = false;
  std::string reason;               // why it stopped
  int rounds = 0;                   // correspondence searches
  int solver_iterations = 0;        // FitPose's steps over all rounds
  double mean_squared_error = 0.0;  // Eq. 1 at 'pose' (unweighted), m^2
  SolveSummary last_solve;          // the last round's pose solve
  // Beams within 3 expected stds (the beam's and the map's in quadrature)
  // of their wall: explained by the map at 'pose'.
  int inliers = 0;
  int trimmed = 0;  // kTrimmed: beams the last round left out
  // RMS distance to the wall of the beams the last round fitted (kTrimmed's
  // inliers; the explained beams otherwise), metres: the noise as measured.
  double inlier_rms_m = 0.0;
  // The same over the expected stds, squared: 1 when the noise model holds.
  double inlier_mean_z2 = 0.0;
  int fitted = 0;  // beams behind inlier_rms_m
  // inlier_mean_z2 exceeds 1 by more than 2.326 of its standard errors
  // (sqrt(2 / fitted), chi-square; one-sided 1%): noise the model lacks.
  bool noise_excess = false;
  // Covariance of (x, y, theta) at 'pose' from the last round's Jacobian:
  // the beams' own noise, plus 'map_std_m' as an offset shared by the beams
  // of one surface (consecutive beams whose end points lie within a few
  // beam spacings), plus the inliers' excess over the expected noise when
  // it is significant (at 1%), counted as shared too. Invalid when the
  // problem is rank deficient (an unobservable direction).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool covariance_valid = false;
};

}  // namespace lrfcal

#endif  // LRFCAL_CORE_FIT_TYPES_H_
