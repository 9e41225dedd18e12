#ifndef LRFCAL_SOLVERS_ICP_H_
#define LRFCAL_SOLVERS_ICP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/map_index.h"
#include "core/pose2.h"

namespace lrfcal {

struct IcpOptions {
  int max_iterations = 200;
  // How a scan point finds its map point: the paper's nearest sampled point
  // (kd-tree), or the exact closest point on a wall (Besl and McKay's
  // closest point on the model, here on segments; faster with the grid).
  Correspondence correspondence = Correspondence::kSegment;
  // Stop when an iteration moves the pose less than this. ICP only hands
  // the refiner a start: crawling on to 1e-6 m along a wall costs tens of
  // iterations and changes nothing after the refinement.
  double min_step_m = 1e-3;
  double min_step_rad = 1e-4;

  bool IsValid(std::string* error) const;
};

struct IcpResult {
  Pose2 pose;  // T_map_sensor
  int iterations = 0;
  bool converged = false;
  std::string stop_reason;
  double mean_squared_error = 0.0;  // Eq. 1 at 'pose', m^2
  std::vector<Pose2> path;          // the pose after each iteration
};

// The rigid transform T minimising sum ||T * source_i - target_i||^2, in
// closed form by SVD of the cross-covariance (Arun, Huang and Blostein 1987).
// CHECKs equal, non-empty sizes.
Pose2 SolveRigidTransform(const std::vector<Eigen::Vector2d>& source,
                          const std::vector<Eigen::Vector2d>& target);

// Point-to-point ICP (paper §3.2, Eq. 3) of 'points_sensor' against the map
// from 'initial' (T_map_sensor): match, solve in closed form, repeat until
// the associations repeat (sampled points, as the paper), the pose stops
// moving, or 'max_iterations'.
IcpResult AlignIcp(const std::vector<Eigen::Vector2d>& points_sensor,
                   const MapIndex& index, const Pose2& initial,
                   const IcpOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_ICP_H_
