#ifndef LRFCAL_SOLVERS_INTERNAL_CANDIDATES_H_
#define LRFCAL_SOLVERS_INTERNAL_CANDIDATES_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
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

// 'max_count' of 'points' at evenly spaced indices (all of them when there
// are no more, or max_count <= 0): a spread-out subsample of a scan.
std::vector<Eigen::Vector2d> Subsample(
    const std::vector<Eigen::Vector2d>& points, int max_count);

// TruncatedMeanSquaredError with its standard error (the spread of the
// per-beam capped squared distances over sqrt(N)): how far apart two poses'
// scores must be before the scan tells them apart. With 'free_space', a
// beam whose ray crosses a mapped wall more than 'truncation_m' before its
// end point costs the cap too: light does not pass through walls, so a pose
// from which the sensor would see through walls is not explained by them,
// however close its end points come to some wall.
// With 'explained_radius_m' (a radius a beam), 'explained' counts the beams
// that end within their radius of a wall and do not cross one: the two
// tests of one beam, which a difference of the two counts is not (a beam
// can end near a wall beyond the one it crosses).
struct TruncatedError {
  double mean = 0.0;  // m^2
  double standard_error = 0.0;
  int through_walls = 0;  // beams crossing a wall (with 'free_space' only)
  int explained = 0;      // with 'explained_radius_m' only
};
TruncatedError TruncatedErrorStats(
    const std::vector<Eigen::Vector2d>& points_sensor,
    const Pose2& T_map_sensor, const MapIndex& index, double truncation_m,
    bool free_space = false,
    const std::vector<double>* explained_radius_m = nullptr);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_CANDIDATES_H_
