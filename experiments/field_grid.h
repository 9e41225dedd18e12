#ifndef LRFCAL_EXPERIMENTS_FIELD_GRID_H_
#define LRFCAL_EXPERIMENTS_FIELD_GRID_H_

// ROS-style occupancy grids made from a robot's own sweeps at their
// recorded poses, as gmapping's or map_server's users would have them: each
// sweep ray traced into hit and miss counts per cell, a cell occupied when
// most beams that reached it ended there. The field study
// (experiments/field_study.cc) traces every sweep of a log once and, per
// test sweep, subtracts the sweeps its map must not hold (its own visit),
// so it never keeps a list of cells per sweep.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/internal/map_ros.h"
#include "core/pose2.h"
#include "core/scan.h"

namespace lrfcal {

struct FieldGridOptions {
  double resolution_m = 0.05;  // cell side, as the classic maps' 5 cm
  // A return is traced when its range is valid and at most this: the end
  // cell gets a hit, the cells the beam crossed before it a miss each
  // (but see free_margin_m). A beam with no return, or a longer one, is
  // not traced at all (no hit, no miss): a far return's heading error
  // moves it most, and "no echo" may be glass as well as open space.
  double max_range_m = 20.0;
  // Cells the beam enters within this distance of its end point get no
  // miss: a beam that grazes a wall crosses the wall's own cells before
  // the one it ends in, and would erase the wall.
  double free_margin_m = 0.1;
  // A cell is occupied when hits / (hits + misses) > 'occupied_ratio' and
  // it has at least 'min_hits' hits. 0.25 is slam_gmapping's occ_thresh,
  // the rule it publishes ROS maps by from the same counts (hits over
  // visits); map_server's occupied_thresh, 0.65, applies to the saved
  // image, whose occupied cells are already decided. 0.65 on the counts
  // erases walls seen at grazing angles down a corridor, whose cells the
  // beams ending farther along cross too: on 6 sweeps a log of seed 7 the
  // maps explained a median 59% of the beams at 0.65 against 87% at 0.25.
  // One hit suffices: a place one pass saw from afar gets few beams a
  // cell, and a stray hit in free space is outvoted by the misses of the
  // beams that cross it.
  double occupied_ratio = 0.25;
  int min_hits = 1;
  // Free cells around the traced extent.
  double margin_m = 1.0;

  bool IsValid(std::string* error) const;
};

// Hit and miss counts per cell of an axis-aligned grid; cell (column, row)
// covers [origin + (column, row) * resolution, + resolution).
class HitMissGrid {
 public:
  // A grid covering every sweep's traced beams (see FieldGridOptions), all
  // counts zero. CHECKs 'options' and that the sizes match.
  static HitMissGrid Covering(const Scans& scans,
                              const std::vector<Pose2>& T_world_laser,
                              const FieldGridOptions& options);
  HitMissGrid(const Eigen::Vector2d& origin, int width, int height,
              const FieldGridOptions& options);

  // Adds (weight +1) or removes (-1) the hits and misses of 'scan' taken
  // from 'T_world_laser'. Removing exactly undoes adding: the same cells
  // in the same order. Beam cells outside the grid are not counted.
  void Trace(const Scan& scan, const Pose2& T_world_laser, int weight);

  // The occupied cells (FieldGridOptions' rule) as WallsFromGrid reads
  // them.
  OccupancyGrid Occupancy() const;

  int width() const { return width_; }
  int height() const { return height_; }
  int32_t hits(int column, int row) const { return hits_[Index(column, row)]; }
  int32_t misses(int column, int row) const {
    return misses_[Index(column, row)];
  }
  // The cell holding world point 'p' (may be outside the grid).
  Eigen::Vector2i CellOf(const Eigen::Vector2d& p) const;

 private:
  // 'p' in cell units from the origin (the one conversion Trace and
  // CellOf share, so that they agree on boundaries).
  Eigen::Vector2d InCells(const Eigen::Vector2d& p) const;

  size_t Index(int column, int row) const {
    return static_cast<size_t>(row) * width_ + column;
  }
  bool Inside(int column, int row) const {
    return column >= 0 && row >= 0 && column < width_ && row < height_;
  }

  FieldGridOptions options_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0;
  int height_ = 0;
  std::vector<int32_t> hits_;
  std::vector<int32_t> misses_;
};

}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_FIELD_GRID_H_
