#include "solvers/internal/grid_search.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/internal/distance_field.h"
#include "core/simulator.h"
#include "solvers/internal/parallel.h"

namespace lrfcal {
namespace {

// A grid pose and its stage-1 score (higher is better).
struct GridPose {
  float score;
  int position;
  int heading;
};

}  // namespace

bool GridSearchOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(spacing_m > 0.0)) return fail("spacing_m must be positive");
  if (!(heading_step_rad > 0.0))
    return fail("heading_step_rad must be positive");
  if (!(blur_m > 0.0)) return fail("blur_m must be positive");
  if (!(field_resolution_m > 0.0))
    return fail("field_resolution_m must be positive");
  if (score_beams < 3) return fail("score_beams must be >= 3");
  if (icp_starts < 1) return fail("icp_starts must be >= 1");
  if (max_candidates < 1) return fail("max_candidates must be >= 1");
  if (num_threads < 0) return fail("num_threads must be >= 0");
  if (!(truncation_m > 0.0)) return fail("truncation_m must be positive");
  if (!(window.radius_m >= 0.0 && window.heading_window_rad >= 0.0)) {
    return fail("window sizes must be >= 0");
  }
  return icp.IsValid(error);
}

bool InsideWalls(const MapIndex& index, const Eigen::Vector2d& point) {
  constexpr int kRays = 16;
  int hits = 0;
  for (int k = 0; k < kRays; ++k) {
    const double a = 2.0 * M_PI * (k + 0.5) / kRays;
    if (index
            .CastRay(point, Eigen::Vector2d(std::cos(a), std::sin(a)),
                     std::numeric_limits<double>::infinity())
            .segment >= 0) {
      ++hits;
    }
  }
  return 4 * hits >= 3 * kRays;
}

std::vector<Eigen::Vector2d> GridStartPositions(const MapIndex& index,
                                                double spacing_m,
                                                const SearchWindow& window) {
  return GridStartPositions(index, spacing_m, window, index.map().bounds());
}

std::vector<Bounds> SearchBoxes(const MapIndex& index, double reach_m,
                                const SearchWindow& window) {
  std::vector<Bounds> boxes;
  for (Bounds b : *index.SearchRegions(reach_m)) {
    if (window.center) {
      const Eigen::Vector2d r = Eigen::Vector2d::Constant(window.radius_m);
      b.min = b.min.cwiseMax(*window.center - r);
      b.max = b.max.cwiseMin(*window.center + r);
      if (b.max.x() < b.min.x() || b.max.y() < b.min.y()) continue;
    }
    boxes.push_back(b);
  }
  return boxes;
}

double BeamReach(const std::vector<Eigen::Vector2d>& points_sensor) {
  double farthest = 0.01;
  for (const Eigen::Vector2d& p : points_sensor)
    farthest = std::max(farthest, p.norm());
  return farthest;
}

std::vector<Eigen::Vector2d> GridStartPositions(const MapIndex& index,
                                                double spacing_m,
                                                const SearchWindow& window,
                                                const Bounds& box) {
  CHECK_GT(spacing_m, 0.0);
  Bounds b = box;
  if (window.center) {
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(window.radius_m);
    b.min = b.min.cwiseMax(*window.center - r);
    b.max = b.max.cwiseMin(*window.center + r);
  }
  std::vector<Eigen::Vector2d> positions;
  const Eigen::Vector2d size = b.max - b.min;
  if (size.x() < 0.0 || size.y() < 0.0) return positions;
  const int nx = static_cast<int>(std::floor(size.x() / spacing_m)) + 1;
  const int ny = static_cast<int>(std::floor(size.y() / spacing_m)) + 1;
  // Centred in the bounds.
  const Eigen::Vector2d origin =
      b.min + 0.5 * (size - Eigen::Vector2d(nx - 1, ny - 1) * spacing_m);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const Eigen::Vector2d p = origin + Eigen::Vector2d(ix, iy) * spacing_m;
      if (window.center && (p - *window.center).norm() > window.radius_m)
        continue;
      if (index.NearestOnSegments(p).distance < 0.25 * spacing_m) continue;
      if (!InsideWalls(index, p)) continue;
      positions.push_back(p);
    }
  }
  return positions;
}

namespace {

// The positions a grid search scores, in blocks: each box where the sensor
// can be, with its own field over what the beams reach from it (the
// rasters follow the walls the sensor may see, not the map's extent).
struct Block {
  std::shared_ptr<const DistanceField> field;
  std::vector<float> cell_score;  // per cell, precomputed
  size_t begin = 0, end = 0;      // its positions
};
struct ScoreGrid {
  std::vector<Block> blocks;
  std::vector<Eigen::Vector2d> positions;
  // Each position as an integer cell of its block's field; a beam then only
  // adds its rotated, discretised offset (Cartographer's DiscretizeScans).
  std::vector<Eigen::Vector2i> position_cells;
};

ScoreGrid BuildScoreGrid(const MapIndex& index, double reach,
                         const GridSearchOptions& options) {
  ScoreGrid grid;
  std::vector<Block>& blocks = grid.blocks;
  std::vector<Eigen::Vector2d>& positions = grid.positions;
  std::vector<Eigen::Vector2i>& position_cells = grid.position_cells;
  for (const Bounds& box : SearchBoxes(index, reach, options.window)) {
    const Eigen::Vector2d grow =
        Eigen::Vector2d::Constant(reach + options.blur_m);
    const Bounds raster{box.min - grow, box.max + grow};
    // Before a position is tried: a box too big to raster is too big to
    // scan (four positions a cell at the defaults).
    index.CheckRaster(
        DistanceField::Extent(index.map(), options.field_resolution_m,
                              options.blur_m, raster),
        options.field_resolution_m, 2 * sizeof(float),
        "grid search's distance field and scores");
    const std::vector<Eigen::Vector2d> in_box =
        GridStartPositions(index, options.spacing_m, options.window, box);
    if (in_box.empty()) continue;
    Block block;
    block.field =
        index.Field(options.field_resolution_m, options.blur_m, raster);
    const DistanceField& field = *block.field;
    block.cell_score.resize(static_cast<size_t>(field.width()) *
                            field.height());
    for (int iy = 0; iy < field.height(); ++iy) {
      for (int ix = 0; ix < field.width(); ++ix) {
        const double d = field.Cell(ix, iy) / options.blur_m;
        block.cell_score[static_cast<size_t>(iy) * field.width() + ix] =
            static_cast<float>(std::max(0.0, 1.0 - d * d));
      }
    }
    block.begin = positions.size();
    for (const Eigen::Vector2d& p : in_box) {
      positions.push_back(p);
      const Eigen::Vector2d g = (p - field.origin()) / field.resolution_m();
      position_cells.emplace_back(static_cast<int>(std::floor(g.x())),
                                  static_cast<int>(std::floor(g.y())));
    }
    block.end = positions.size();
    blocks.push_back(std::move(block));
  }
  return grid;
}

// Every heading of the search: the window's around its heading, or a whole
// turn.
std::vector<double> SearchHeadings(const GridSearchOptions& options) {
  std::vector<double> headings;
  if (options.window.heading_rad) {
    const int half = static_cast<int>(std::floor(
        options.window.heading_window_rad / options.heading_step_rad));
    for (int k = -half; k <= half; ++k) {
      headings.push_back(*options.window.heading_rad +
                         k * options.heading_step_rad);
    }
  } else {
    const int n = std::max(
        1, static_cast<int>(std::round(2 * M_PI / options.heading_step_rad)));
    for (int k = 0; k < n; ++k) headings.push_back(2.0 * M_PI * k / n);
  }
  return headings;
}

// The 'keep' best positions of 'grid' at heading 'headings[h]', best first
// (ties: the lower position).
std::vector<GridPose> ScoreHeading(const ScoreGrid& grid,
                                   const std::vector<Eigen::Vector2d>& beams,
                                   const std::vector<double>& headings, int h,
                                   double resolution, int keep) {
  const std::vector<Block>& blocks = grid.blocks;
  const std::vector<Eigen::Vector2d>& positions = grid.positions;
  const std::vector<Eigen::Vector2i>& position_cells = grid.position_cells;
  const Eigen::Matrix2d rotation = Pose2(0, 0, headings[h]).rotation();
  std::vector<Eigen::Vector2i> offsets;
  for (const Eigen::Vector2d& v : beams) {
    const Eigen::Vector2d r = rotation * v / resolution;
    // Offsets from the position's cell; the half cell is where in its
    // cell a position sits on average.
    offsets.emplace_back(static_cast<int>(std::floor(r.x() + 0.5)),
                         static_cast<int>(std::floor(r.y() + 0.5)));
  }
  std::vector<GridPose> scored;
  scored.reserve(positions.size());
  for (const Block& block : blocks) {
    const DistanceField& field = *block.field;
    for (size_t p = block.begin; p < block.end; ++p) {
      float sum = 0.0f;
      for (const Eigen::Vector2i& o : offsets) {
        const int x = position_cells[p].x() + o.x(),
                  y = position_cells[p].y() + o.y();
        if (x >= 0 && y >= 0 && x < field.width() && y < field.height()) {
          sum += block.cell_score[static_cast<size_t>(y) * field.width() + x];
        }
      }
      scored.push_back({sum, static_cast<int>(p), h});
    }
  }
  const size_t n = std::min<size_t>(keep, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + n, scored.end(),
                    [](const GridPose& a, const GridPose& b) {
                      return a.score > b.score ||
                             (a.score == b.score && a.position < b.position);
                    });
  scored.resize(n);
  return scored;
}

}  // namespace

std::vector<Candidate> GridIcpSearch(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const GridSearchOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  if (points_sensor.empty()) return {};
  const double reach = BeamReach(points_sensor);
  const ScoreGrid grid = BuildScoreGrid(index, reach, options);
  if (grid.positions.empty()) return {};
  const std::vector<double> headings = SearchHeadings(options);
  const std::vector<Eigen::Vector2d> beams =
      Subsample(points_sensor, options.score_beams);
  // Every block's field has the same cells.
  const double resolution = options.field_resolution_m;

  const int keep = options.icp_starts;
  std::vector<std::vector<GridPose>> best_per_heading(headings.size());
  ParallelFor(
      static_cast<int>(headings.size()), options.num_threads, [&](int h) {
        best_per_heading[h] =
            ScoreHeading(grid, beams, headings, h, resolution, keep);
        if (options.progress && h % 16 == 0) {
          options.progress(0.8 * h / static_cast<double>(headings.size()));
        }
      });

  // The best distinct grid poses over all headings.
  std::vector<Candidate> grid_best;
  grid_best.reserve(headings.size() * static_cast<size_t>(keep));
  for (const auto& list : best_per_heading) {
    for (const GridPose& g : list) {
      grid_best.push_back(
          {Pose2(grid.positions[g.position], headings[g.heading]),
           -static_cast<double>(g.score), "grid"});
    }
  }
  grid_best = SelectDistinct(std::move(grid_best), keep, Separation());

  // Stage 2: ICP on every beam.
  std::vector<Pose2> starts;
  for (const Candidate& c : grid_best) starts.push_back(c.pose);
  std::vector<Candidate> fine = AlignIcpFromEach(
      points_sensor, index, starts, options.icp, options.icp_points,
      options.truncation_m, options.num_threads, "grid");
  if (options.progress) options.progress(1.0);
  return SelectDistinct(std::move(fine), options.max_candidates, Separation());
}

}  // namespace lrfcal
