#ifndef LRFCAL_SOLVERS_ICP_H_
#define LRFCAL_SOLVERS_ICP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/map_index.h"
#include "core/pose2.h"
#include "solvers/candidates.h"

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

// ICP for the many starts of a search: at most 50 iterations, on at most
// kSearchIcpPoints beams (see AlignIcpFromEach). A start in the right basin
// is there by then; the refiner finishes every candidate on all beams.
IcpOptions SearchIcpOptions();
constexpr int kSearchIcpPoints = 90;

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

// AlignIcp from each of 'starts', in parallel on up to 'num_threads'
// (0: every core), on a subsample of at most 'max_icp_points' beams (all
// when <= 0: a search only needs the basin, the refiner finishes); each
// result scored on every beam by TruncatedErrorStats with 'truncation_m'
// and free space checked (a look-alike place seen through a wall ranks
// below a consistent one), and labelled 'method'. One candidate per start, in
// the order of 'starts' whatever the thread count.
std::vector<Candidate> AlignIcpFromEach(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const std::vector<Pose2>& starts, const IcpOptions& options,
    int max_icp_points, double truncation_m, int num_threads,
    const std::string& method);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_ICP_H_
