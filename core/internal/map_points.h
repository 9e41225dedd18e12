#ifndef LRFCAL_CORE_INTERNAL_MAP_POINTS_H_
#define LRFCAL_CORE_INTERNAL_MAP_POINTS_H_

// Walls from a map of points: a map recorded earlier, or a point cloud of
// the walls (CSV "x,y"). Every method of lrfcal works on walls (the exact
// point-to-wall distance of the refinement, the corners of vertex matching,
// the ray casting of the free-space check), so a point map becomes walls by
// line extraction once, when it is read: region growing over the points'
// neighbours, a total least squares line per wall, pieces of one wall
// merged, and the ends of walls that nearly meet joined into corners.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "core/map.h"

namespace lrfcal {

struct PointMapOptions {
  // A point belongs to a wall when it lies within this of the wall's line.
  // 0: three times the points' scatter, the median over the points of the
  // RMS distance of a point's neighbourhood from its line (neighbourhoods
  // grown until they are straight, so that a dense band of noisy points,
  // such as many sweeps of one wall, is measured across, not as a blob),
  // and at least a tenth of the spacing (for exact samples of a plan).
  double tolerance_m = 0.0;
  // Neighbouring points of one wall are at most this far apart; a wider
  // gap (a doorway) ends the wall. 0: four times the spacing near the
  // point (the median, over its 8 nearest points, of their distances to
  // their nearest neighbours; at least the median over all points): a
  // cloud of many sweeps is sparse on walls seen from afar.
  double max_gap_m = 0.0;
  // A wall needs this many points.
  int min_points = 5;
  // Neighbours of a point in its local line fit, which seeds the walls.
  int neighbours = 12;
  // Two walls join (their ends move to where their lines cross) when they
  // cross at least at this angle within 'max_gap_m' of their ends: the
  // corners of a room, and the chords of a curved wall, which would
  // otherwise leave slits between them that beams pass through.
  double min_join_angle_rad = 1.0 * M_PI / 180.0;

  bool IsValid(std::string* error) const;
};

struct PointMapStats {
  int points = 0;
  int walls = 0;
  int unexplained_points = 0;  // on no wall: clutter, or too few to make one
  int joined_corners = 0;
  double spacing_m = 0.0;  // median nearest-neighbour distance
  double tolerance_m = 0.0;
  double max_gap_m = 0.0;  // the median over the points
};

// The walls through 'points' (see the file comment), in the order they were
// found (the straightest neighbourhoods first): deterministic for the same
// points in the same order. Empty when no wall has 'min_points' points.
// CHECKs finite points and valid 'options'.
std::vector<Segment> WallsFromPoints(const std::vector<Eigen::Vector2d>& points,
                                     const PointMapOptions& options,
                                     PointMapStats* stats = nullptr);

// Moves wall ends to the corners their lines make with other walls: an end
// moves to the crossing of its line with another wall's line (at an angle
// of at least 'min_angle_rad') when the crossing lies within 'reach_m' of
// the end and of the other wall, which is extended to it when it stops
// short; the nearest crossing first for each end. Returns how many ends
// moved. Walls may come out of zero length (both ends at one corner).
int JoinCorners(std::vector<Segment>* walls, double reach_m,
                double min_angle_rad);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_MAP_POINTS_H_
