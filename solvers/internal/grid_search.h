#ifndef LRFCAL_SOLVERS_INTERNAL_GRID_SEARCH_H_
#define LRFCAL_SOLVERS_INTERNAL_GRID_SEARCH_H_

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/map.h"
#include "solvers/internal/candidates.h"
#include "solvers/internal/icp.h"

namespace lrfcal {

// Restricts a grid search to what a partial guess allows.
struct SearchWindow {
  std::optional<Eigen::Vector2d> center;  // positions within 'radius_m' of it
  double radius_m = 0.0;
  std::optional<double> heading_rad;  // headings within 'heading_window_rad'
  double heading_window_rad = 0.0;
};

struct GridSearchOptions {
  // The grid of poses: positions 'spacing_m' apart inside the walls, every
  // 'heading_step_rad'.
  double spacing_m = 0.5;
  double heading_step_rad = 1.0 * M_PI / 180.0;
  // Stage 1 scores every grid pose without ICP: each of 'score_beams' beams
  // (evenly subsampled) earns 1 - (d / blur_m)^2 for its distance d to the
  // nearest wall, looked up in a distance field of 'field_resolution_m'
  // cells. The blur lets a grid pose half a step from the truth, whose far
  // beams miss their walls by up to about a metre, still score high.
  double blur_m = 1.0;
  double field_resolution_m = 0.25;
  int score_beams = 64;
  // Stage 2: full ICP from this many of the best distinct grid poses.
  int icp_starts = 32;
  IcpOptions icp = SearchIcpOptions();
  int icp_points = kSearchIcpPoints;
  // As many as Calibrate refines: on a map of look-alike corners, four
  // were too few to keep the true one among them.
  int max_candidates = 8;
  int num_threads = 0;         // 0: every core; results do not depend on it
  double truncation_m = 0.25;  // score cap, see TruncatedMeanSquaredError
  SearchWindow window;
  // Called with the fraction done (0..1); may be empty.
  std::function<void(double)> progress;

  bool IsValid(std::string* error) const;
};

// True when 'point' is enclosed by walls: of 16 rays cast from it, at least
// 3/4 hit a wall (a few may escape through doors). Outside a building,
// about half the rays or fewer hit.
bool InsideWalls(const MapIndex& index, const Eigen::Vector2d& point);

// Grid points 'spacing_m' apart within the map's bounds (and the window),
// inside the walls and at least a quarter spacing from every wall.
std::vector<Eigen::Vector2d> GridStartPositions(const MapIndex& index,
                                                double spacing_m,
                                                const SearchWindow& window);
// The same within 'box' instead of the map's bounds.
std::vector<Eigen::Vector2d> GridStartPositions(const MapIndex& index,
                                                double spacing_m,
                                                const SearchWindow& window,
                                                const Bounds& box);

// The boxes a search scans for positions of a sensor whose beams reach at
// most 'reach_m': MapIndex::SearchRegions, cut to the window's square when
// it has a centre. Each box's rasters span it grown by 'reach_m' only.
std::vector<Bounds> SearchBoxes(const MapIndex& index, double reach_m,
                                const SearchWindow& window);

// The farthest beam of 'points_sensor' (at least a centimetre): how far
// from its position a search's rasters are read.
double BeamReach(const std::vector<Eigen::Vector2d>& points_sensor);

// Scenario D by brute force (paper §6, Figure 10), made fast: every grid
// pose scored in a distance field (stage 1), then ICP on every beam from
// the best distinct ones (stage 2), in parallel; the best distinct
// candidates first.
std::vector<Candidate> GridIcpSearch(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const GridSearchOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_GRID_SEARCH_H_
