#ifndef LRFCAL_CORE_INTERNAL_DISTANCE_FIELD_H_
#define LRFCAL_CORE_INTERNAL_DISTANCE_FIELD_H_

#include <Eigen/Core>
#include <vector>

#include "core/map.h"

namespace lrfcal {

// Distance to the nearest wall on a raster, capped at 'truncation_m': what
// a global search looks up millions of times, at one memory read each
// (Olson 2009's likelihood field, as a distance). Each cell holds the exact
// distance from its centre; cells farther than the cap from every wall, and
// points outside the raster, read as the cap.
class DistanceField {
 public:
  // The raster covers the map's bounds plus 'truncation_m' on every side.
  // No memory cap here: MapIndex::Field checks the raster's size first.
  // CHECKs a non-empty map and positive sizes.
  DistanceField(const Map& map, double resolution_m, double truncation_m);
  // The same raster's cells inside 'box' only (the same cells, bit for bit:
  // on the same lattice), for a search that needs the distances near where
  // the sensor can be, not over a map of 900 km.
  DistanceField(const Map& map, double resolution_m, double truncation_m,
                const Bounds& box);
  // What that raster covers: 'box' within the map's bounds plus
  // 'truncation_m', snapped outward to the cells.
  static Bounds Extent(const Map& map, double resolution_m, double truncation_m,
                       const Bounds& box);

  double resolution_m() const { return resolution_m_; }
  double truncation_m() const { return truncation_m_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Vector2d& origin() const {
    return origin_;
  }  // corner of cell (0, 0)

  double Distance(const Eigen::Vector2d& point) const;
  // The cell value at integer cell (ix, iy); the cap outside the raster.
  float Cell(int ix, int iy) const {
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) {
      return static_cast<float>(truncation_m_);
    }
    return cells_[static_cast<size_t>(iy) * width_ + ix];
  }

 private:
  double resolution_m_;
  double truncation_m_;
  Eigen::Vector2d origin_;
  int width_ = 0;
  int height_ = 0;
  std::vector<float> cells_;
};

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_DISTANCE_FIELD_H_
