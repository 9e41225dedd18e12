#ifndef LRFCAL_SOLVERS_INTERNAL_ANGLE_SWEEP_H_
#define LRFCAL_SOLVERS_INTERNAL_ANGLE_SWEEP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "solvers/internal/candidates.h"
#include "solvers/internal/icp.h"

namespace lrfcal {

struct AngleSweepOptions {
  // Headings tried, evenly spaced over the full turn: the paper's 13 (27.7
  // degrees apart). Calibrate runs a grid search within the position's
  // uncertainty beside the sweep, which carries scenario B when the given
  // position is metres off; with it, 13 and 24 headings succeeded equally
  // often on the shipped maps (lrfcal_scenario_study --scenarios=B
  // --sweep_headings=13|24: 100% and 96% both), 13 in two thirds the time.
  int num_headings = 13;
  IcpOptions icp = SearchIcpOptions();
  int icp_points = kSearchIcpPoints;
  int max_candidates = 4;
  int num_threads = 0;         // 0: every core; results do not depend on it
  double truncation_m = 0.25;  // score cap, see TruncatedMeanSquaredError

  bool IsValid(std::string* error) const;
};

// Scenario B's initialiser (paper §3.3): ICP from the known 'position' at
// each of 'num_headings' headings; candidates best (lowest score) first.
std::vector<Candidate> SweepHeadings(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const Eigen::Vector2d& position, const AngleSweepOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_ANGLE_SWEEP_H_
