#ifndef LRFCAL_SOLVERS_INTERNAL_VOTING_H_
#define LRFCAL_SOLVERS_INTERNAL_VOTING_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "solvers/internal/candidates.h"

namespace lrfcal {

struct VotingOptions {
  // Headings tried: the guess +- this window, at most pi (the paper voted at
  // the guess alone, and missed by 6-9 m when the guess was 10-17 degrees
  // off).
  double heading_window_rad = 20.0 * M_PI / 180.0;
  // Side of an accumulator cell; 0 derives it from the map and the scan.
  double cell_size_m = 0.0;
  // How many distinct candidates to return, best first.
  int max_candidates = 8;
  // Threads for the headings (0: every core). Results do not depend on it.
  int num_threads = 0;
  // Score cap for verification, metres (see TruncatedMeanSquaredError).
  double truncation_m = 0.25;

  bool IsValid(std::string* error) const;
};

// Scenario C's initialiser (paper §3.4): every beam end point, rotated by a
// heading, is back-projected from every sampled map point; each
// back-projection votes for a sensor position; the densest cells, over a
// window of headings around 'heading_guess_rad', become candidates, verified
// by their TruncatedMeanSquaredError on the whole scan. Returns up to
// 'max_candidates' distinct candidates, best first, not yet refined.
std::vector<Candidate> VoteForPose(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    double heading_guess_rad, const VotingOptions& options);

// The coarse accumulator VoteForPose fills at one heading: votes[y * width +
// x] counts the back-projections that fell in the cell [origin + cell_m *
// (x, y), origin + cell_m * (x + 1, y + 1)), map frame.
struct VoteGrid {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell_m = 0.0;
  int width = 0;
  int height = 0;
  double heading_rad = 0.0;
  std::vector<int32_t> votes;
};

// The votes of 'points_sensor' at 'heading_rad' alone, on the grid, beams and
// map samples VoteForPose uses with 'options': for plots, to see why a
// position won (at the true heading the true position is the brightest
// spot). Empty (width 0) for no points.
VoteGrid VotesAtHeading(const std::vector<Eigen::Vector2d>& points_sensor,
                        const MapIndex& index, double heading_rad,
                        const VotingOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_VOTING_H_
