#ifndef LRFCAL_SOLVERS_INTERNAL_ICP_H_
#define LRFCAL_SOLVERS_INTERNAL_ICP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/fit_types.h"
#include "core/internal/map_index.h"
#include "core/pose2.h"
#include "solvers/internal/candidates.h"

namespace lrfcal {

struct IcpOptions {
  int max_iterations = 200;
  // How a scan point finds its map point: the paper's nearest sampled point
  // (kd-tree), or the exact closest point on a wall (Besl and McKay's
  // closest point on the model, here on segments; faster with the grid).
  Correspondence correspondence = Correspondence::kSegment;
  // kSampledPoint always solves point to point (a sampled point has no
  // wall), as the paper does. Point to point by measurement: point to line
  // took a fifth of the iterations, but on the field study's real sweeps
  // (experiments/results/field.md) it ended in another basin often enough
  // to cost scenario A 2 right answers of 300 and add 2 silent wrong ones
  // (30-40 mm further off on ACES's rough grid walls), so it is the
  // option (calibrate --icp=point_to_line), not the default.
  IcpMetric metric = IcpMetric::kPointToPoint;
  // Stop when an iteration moves the pose less than this. ICP only hands
  // the refiner a start: crawling on to 1e-6 m along a wall costs tens of
  // iterations and changes nothing after the refinement.
  double min_step_m = 1e-3;
  double min_step_rad = 1e-4;
  // Trimmed ICP: an iteration solves on the pairs at most 'trim_sigmas'
  // times 'scale' apart, 'scale' = max('sigma_m', 1.4826 x the median
  // distance of the pairs kept the iteration before; all at the first). The
  // median is a residual std that beams on unmapped objects do not inflate
  // (MAD; it holds below half outliers, and a cut that would keep fewer
  // than half the pairs keeps the closest half): far from the fit it is
  // large and nearly every pair counts, as in the paper; near it the cut
  // shrinks to 'trim_sigmas' sensor stds, beyond which an inlier lies with
  // probability 0.27% at 3. 0: every pair counts (the paper's ICP, §3.2).
  double trim_sigmas = 3.0;
  // The beams' range std (m), the floor of the cut's scale: a fit that is
  // better than the noise does not cut into the noise. Calibrate sets it.
  double sigma_m = 0.0;

  bool IsValid(std::string* error) const;
};

// ICP for the many starts of a search: at most 50 iterations, on at most
// kSearchIcpPoints beams (see AlignIcpFromEach), untrimmed, not
// extrapolated. A start in the right basin is there by then; the searches
// rank by a truncated score and the refiner finishes every candidate on all
// beams. Never extrapolated (Besl and McKay's acceleration, measured
// and removed: docs/ARCHITECTURE.md, "Speed"): that moves where a capped ICP
// ends, and so which starts end as distinct candidates; with it,
// vertex matching on a point-symmetric held-out drawing kept one twin
// alone, and D took it (a silent wrong pose where the crawl had left
// look-alikes for the global search).
IcpOptions SearchIcpOptions();
constexpr int kSearchIcpPoints = 90;

struct IcpResult {
  Pose2 pose;  // T_map_sensor
  int iterations = 0;
  bool converged = false;
  std::string stop_reason;
  double mean_squared_error = 0.0;  // Eq. 1 at 'pose', m^2 (every point)
  int inliers = 0;  // pairs the last iteration solved on (all untrimmed)
  std::vector<Pose2> path;  // the pose after each iteration
};

// The rigid transform T minimising sum ||T * source_i - target_i||^2, in
// closed form by SVD of the cross-covariance (Arun, Huang and Blostein 1987).
// CHECKs equal, non-empty sizes.
Pose2 SolveRigidTransform(const std::vector<Eigen::Vector2d>& source,
                          const std::vector<Eigen::Vector2d>& target);

// Point-to-point ICP (paper §3.2, Eq. 3) of 'points_sensor' against the map
// from 'initial' (T_map_sensor): match, drop the pairs beyond the trimming
// cut (options.trim_sigmas), solve in closed form, repeat until the
// associations and kept pairs repeat (sampled points, as the paper), the
// pose stops moving, or 'max_iterations'.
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

#endif  // LRFCAL_SOLVERS_INTERNAL_ICP_H_
