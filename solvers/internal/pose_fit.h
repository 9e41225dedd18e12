#ifndef LRFCAL_SOLVERS_INTERNAL_POSE_FIT_H_
#define LRFCAL_SOLVERS_INTERNAL_POSE_FIT_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/fit_types.h"
#include "core/map.h"
#include "core/pose2.h"

namespace lrfcal {

// One beam end point with its match held fixed for a solve: the distance
// of the moved point to the line through 'target' along 'normal'
// (point-to-line, one residual), or to 'target' itself (two), times
// 'weight' (1 / the residual's std; 0 leaves the beam out).
struct PoseResidual {
  Eigen::Vector2d point_sensor = Eigen::Vector2d::Zero();
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();  // unit
  bool point_to_line = false;
  double weight = 1.0;
};

// Beam end 'point_sensor' against 'closest', the wall point of 'map' closest
// to it as the current pose moves it: to the line of that wall (its own
// segment's, along which the point may slide) when 'closest' lies inside
// the wall, else to that end point. Weight 1. ICP's point to line and the
// refiner's rounds both match this way.
PoseResidual ResidualToWall(const Map& map, const Eigen::Vector2d& point_sensor,
                            const ClosestPoint& closest);

struct PoseFitOptions {
  // kTrimmed and kNone are plain least squares (the cut is the caller's).
  LossType loss = LossType::kNone;
  double loss_scale = 1.0;  // in whitened units (stds)
  int max_iterations = 20;
};

struct PoseFitResult {
  Pose2 pose;
  int iterations = 0;  // Levenberg-Marquardt steps tried
  // 1/2 sum rho(r^2) at 'pose' (Ceres's cost for the same problem).
  double cost = 0.0;
  double initial_cost = 0.0;  // the same at 'initial'
  // False, with 'message', when the cost or the pose is not finite: the
  // pose is then the last finite one.
  bool usable = true;
  std::string message;
  // Why the solve stopped (SolveSummary::termination's words).
  std::string termination = "the iteration cap";
};

// Minimises 1/2 sum rho(|r_i|^2) over (x, y, theta) from 'initial' with the
// matches fixed, by Levenberg-Marquardt on the 3x3 normal equations with
// analytic Jacobians, the robust loss by iterative reweighting (its
// stationary points are the loss's: the gradient sum rho'(s_i) J_i^T r_i is
// the same), Ceres's own trust-region and tolerance choices where they
// matter. Allocation-free: the work is a pass over the residuals a step.
// With it scenario A's refine stage took 1.8 ms where a Ceres Solve a
// round took 3.7 ms, and the pose fit 7% of the local fit's samples where
// Ceres took 17% (issue 16's note; docs/ARCHITECTURE.md, "Speed").
PoseFitResult FitPose(const std::vector<PoseResidual>& residuals,
                      const Pose2& initial, const PoseFitOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_POSE_FIT_H_
