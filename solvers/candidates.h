#ifndef LRFCAL_SOLVERS_CANDIDATES_H_
#define LRFCAL_SOLVERS_CANDIDATES_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/map_index.h"
#include "core/pose2.h"

namespace lrfcal {

// A pose an initialiser proposes, with its score on the whole scan.
struct Candidate {
  Pose2 pose;  // T_map_sensor
  // TruncatedMeanSquaredError of the scan at 'pose', m^2: lower is better.
  double score = 0.0;
  std::string method;  // the initialiser that proposed it
};

// Where a candidate counts as another pose rather than the same one.
struct Separation {
  double position_m = 0.5;
  double heading_rad = 5.0 * M_PI / 180.0;
};

// Sorts best (lowest score) first, ties broken by pose so that the order
// does not depend on how the candidates were computed, and keeps at most
// 'max_count', dropping any within 'separation' of a better one.
std::vector<Candidate> SelectDistinct(std::vector<Candidate> candidates,
                                      int max_count,
                                      const Separation& separation);

// Eq. 1 with each squared distance capped at 'truncation_m'^2: the mean of
// min(d_i^2, truncation^2) over the points moved by 'T_map_sensor'. A beam
// on an unmapped object costs the cap rather than pulling the ranking, so
// poses compare by how many beams they explain, then by how well.
double TruncatedMeanSquaredError(
    const std::vector<Eigen::Vector2d>& points_sensor,
    const Pose2& T_map_sensor, const MapIndex& index, double truncation_m);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_CANDIDATES_H_
