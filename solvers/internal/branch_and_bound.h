#ifndef LRFCAL_SOLVERS_INTERNAL_BRANCH_AND_BOUND_H_
#define LRFCAL_SOLVERS_INTERNAL_BRANCH_AND_BOUND_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "solvers/internal/candidates.h"
#include "solvers/internal/grid_search.h"
#include "solvers/internal/icp.h"

namespace lrfcal {

struct BranchAndBoundOptions {
  // Side of the finest cells; 0 derives it from the map (its extent / 400,
  // within 5-25 cm).
  double resolution_m = 0.0;
  // A beam scores 1 - (d / blur)^2 for its distance d to a wall, blur =
  // this many cells: the finest grid pose is up to half a cell and half a
  // heading step from the truth.
  double blur_cells = 3.0;
  // Beams searched: at most 'max_beams', evenly subsampled over the sweep.
  // All ranges: an earlier cap at twice the median range, to keep the
  // heading step coarse, threw away the far walls that tell one place from
  // another (success 91% -> 97% on the asymmetric map without it), and the
  // pruning margin below kept the time.
  int max_beams = 64;
  // Distinct peaks kept during the search (the bound prunes against the
  // worst of them, and against the best less a margin no grid pose near
  // the truth can fall below), then refined by ICP.
  int peaks = 16;
  IcpOptions icp = SearchIcpOptions();
  int icp_points = kSearchIcpPoints;
  int max_candidates = 8;
  double truncation_m = 0.25;  // score cap of the ICP'd candidates
  int num_threads = 0;         // for the ICP; the search itself is serial
  SearchWindow window;         // a partial guess restricts the search
  // The most nodes whose bound is evaluated (under a microsecond each)
  // before the search stops with the peaks it has: on a map of clutter (a
  // million walls of a centimetre) the bound prunes nothing and the search
  // would visit every pose of the grid. 5 million: 17 times the most a
  // global search took on six poses of the ITER basement (289,000), 60
  // times the asymmetric hall's (82,000), 8 times a 400 x 300 m campus's
  // (609,000; data/maps/make_campus.py).
  int64_t max_nodes = 5000000;

  bool IsValid(std::string* error) const;
};

// Scenario C and D by branch and bound (Olson 2009, "Real-time correlative
// scan matching"): a pyramid of max-pooled score grids bounds the score of
// every pose of a square of cells and an interval of headings at once (each
// beam's best over the cells its end point can reach from them); depth
// first from the coarsest squares and intervals, best bound first, a node
// is split (its headings while they spread the median beam over as many
// cells as its square is wide, else its square) only while its bound beats
// the worst of the best 'peaks' distinct poses found so far. Exact at its
// resolution: no pose of the grid scores higher than the best one
// returned. Positions outside the walls are skipped; the peaks are
// finished by ICP.
// What a search did, as ceres::Solver::Summary says what a solve did.
struct BranchAndBoundSummary {
  int64_t nodes = 0;     // bounds evaluated
  bool stopped = false;  // at options.max_nodes: the peaks are the best of
                         // the squares visited, and a better pose may lie in
                         // one it never reached
};
std::vector<Candidate> BranchAndBoundSearch(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const BranchAndBoundOptions& options,
    BranchAndBoundSummary* summary = nullptr);

// The search's raw peaks, best first: grid poses and their scores (the
// number of beams' worth of 1 - (d / blur)^2), before ICP.
struct GridPeak {
  Pose2 pose;
  double score = 0.0;
};
std::vector<GridPeak> BranchAndBoundPeaks(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const BranchAndBoundOptions& options,
    BranchAndBoundSummary* summary = nullptr);

// For tests: the best grid pose's score by the same scoring, found by
// visiting every pose of the grid (slow).
double ExhaustiveBestScore(const std::vector<Eigen::Vector2d>& points_sensor,
                           const MapIndex& index,
                           const BranchAndBoundOptions& options,
                           Pose2* best_pose);

// For tests: the largest amount by which any pose of 'samples' random nodes
// of the search (squares of up to 8 x 8 cells, intervals of up to 16
// headings, all at pyramid levels the search uses) scores above its node's
// bound. At most 0 when the bound is admissible, as exactness needs.
double WorstBoundExcess(const std::vector<Eigen::Vector2d>& points_sensor,
                        const MapIndex& index,
                        const BranchAndBoundOptions& options, int samples,
                        uint64_t seed);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_BRANCH_AND_BOUND_H_
