#ifndef LRFCAL_SOLVERS_VOTING_H_
#define LRFCAL_SOLVERS_VOTING_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/map_index.h"
#include "solvers/candidates.h"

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

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_VOTING_H_
