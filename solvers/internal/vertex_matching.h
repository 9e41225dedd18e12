#ifndef LRFCAL_SOLVERS_INTERNAL_VERTEX_MATCHING_H_
#define LRFCAL_SOLVERS_INTERNAL_VERTEX_MATCHING_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "features/internal/features.h"
#include "solvers/internal/candidates.h"
#include "solvers/internal/icp.h"

namespace lrfcal {

struct VertexMatchingOptions {
  // Feature thresholds tried in turn until the scan yields a vertex (paper
  // §3.5.2: "threshold values ... are changed and the procedure is
  // repeated"). Empty: the paper's simulation, then field presets;
  // Calibrate puts FeatureOptions::FromSensor(model) first.
  std::vector<FeatureOptions> schedule;
  // Map corners must be at least this sharp (and at most pi minus it).
  double min_map_vertex_angle_rad = 20.0 * M_PI / 180.0;
  // Pruning: every hypothesis is first scored on 'prune_beams' beams (a
  // spread-out subsample) in a distance field; only the best
  // 'full_score_hypotheses' are scored on every beam.
  int prune_beams = 24;
  int full_score_hypotheses = 64;
  // Then ICP from the best distinct ones.
  int icp_starts = 16;
  IcpOptions icp = SearchIcpOptions();
  int icp_points = kSearchIcpPoints;
  int max_candidates = 8;
  // "A result whose point to point error is relatively close to the
  // device's standard deviation" (§3.5.2): when the best candidate's score
  // is above (good_fit_sigmas * sigma_m)^2, the extremes method runs too.
  double good_fit_sigmas = 3.0;
  double sigma_m = 0.05;       // the sensor's range std; Calibrate sets it
  double truncation_m = 0.25;  // score cap, see TruncatedErrorStats
  int num_threads = 0;         // 0: every core; results do not depend on it

  bool IsValid(std::string* error) const;
};

struct VertexMatchingResult {
  std::vector<Candidate> candidates;  // best first, not yet refined
  int schedule_step = -1;  // the thresholds that gave vertices, -1: none did
  int scan_vertices = 0;
  int map_vertices = 0;
  int hypotheses = 0;  // vertex and extreme alignments formed
  bool used_extremes = false;
};

// Scenario D's initialiser by features (paper §3.5): scan vertices from
// ExtractFeatures, map vertices from MapVertices; every (map vertex, scan
// vertex) pair gives four hypotheses, one per alignment of their line
// pairs; when no vertex is found, or no hypothesis fits within a few
// sigma, segment end points are matched to map vertices as well (two
// alignments each: the extremes method). 'points_sensor' in scan order.
VertexMatchingResult MatchVertices(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const VertexMatchingOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_VERTEX_MATCHING_H_
