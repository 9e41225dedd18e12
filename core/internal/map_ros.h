#ifndef LRFCAL_CORE_INTERNAL_MAP_ROS_H_
#define LRFCAL_CORE_INTERNAL_MAP_ROS_H_

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"

namespace lrfcal {

// Which cells of an occupancy grid are walls. Row 0 is the bottom row (the
// image's last), column 0 the left; 'origin' is the pose of the bottom-left
// corner of cell (0, 0) in the map frame, as in ROS.
struct OccupancyGrid {
  int width = 0;
  int height = 0;
  double resolution_m = 0.0;  // cell side
  Pose2 origin;
  std::vector<uint8_t> occupied;  // width * height, row by row; 1 occupied

  bool Occupied(int column, int row) const {
    return occupied[static_cast<size_t>(row) * width + column] != 0;
  }
};

// The walls of 'grid'. A wall at an angle other than 0, 45 or 90 degrees
// is a staircase of cells: three or more runs in successive rows (or
// columns) of one face of the cells, each starting where the one before
// ends or just after, whose centres all lie within r/sqrt(2) of one line
// (as every cell a straight line passes through does) become one wall, the
// total least squares line through their cells, from its first cell to its
// last; a wall one or two cells thick gives one such wall, a thicker one a
// wall per face. Of the other cells, every maximal horizontal or vertical
// run of two or more becomes a wall through the centres of its end cells,
// kept when at least one of its cells has no longer run across it (so a
// thick wall gives walls along it, not a wall per cell across it). Cells in
// no such run are joined by 45-degree diagonal runs the same way. A run of
// two cells across a run of three or more is a bump of one cell on a
// wall's face, and no wall. A plan whose walls, longer than a cell, run
// through cell centres at 0, 45 or 90 degrees reads back exactly. Isolated
// occupied cells are skipped with one warning.
// 'file_name' names the image in warnings and errors.
Map WallsFromGrid(const OccupancyGrid& grid, const std::string& file_name,
                  std::vector<std::string>* warnings = nullptr);

// Reads a ROS map_server map: 'yaml' (read from 'yaml_path') has the keys
//   image: room.pgm          # relative to the YAML file's folder
//   resolution: 0.05         # metres per cell
//   origin: [x, y, yaw]      # of the bottom-left corner (yaw in radians)
//   negate: 0                # 0: black is occupied; 1: white is
//   occupied_thresh: 0.65    # occupied when p > occupied_thresh
//   free_thresh: 0.196       # (free below it: no wall either way)
//   mode: trinary            # optional: trinary, scale or raw
// and the image, told by its first bytes, is a PGM (P5 or P2, 8 or 16
// bits) or a PNG (grey, grey and alpha, RGB, RGBA or palette, 1 to 16
// bits, interlaced or not). As nav2's map_server reads them (and ROS1's
// for 8-bit images): the shade s is the mean of the colour channels, each
// over its maximum, in trinary mode with alpha averaged in as one more;
// p = 1 - s (s with negate). Trinary and scale: a wall where p >
// occupied_thresh (scale: and the pixel fully opaque, else unknown). Raw:
// the value round(255 s) is the occupancy in percent (above 100 unknown),
// a wall where value / 100 > occupied_thresh. The walled cells become walls
// by WallsFromGrid; cell (i, j) (column i, row j from the image's bottom)
// has its centre at origin.xy + R(yaw) ((i + 0.5) r, (j + 0.5) r). Errors
// name the file and the line.
Map ParseRosMap(std::istream& yaml, const std::string& yaml_path,
                std::vector<std::string>* warnings = nullptr);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_MAP_ROS_H_
