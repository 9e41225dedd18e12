#include "core/internal/distance_field.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

namespace lrfcal {

namespace {

Bounds Grown(const Bounds& b, double margin) {
  return {b.min - Eigen::Vector2d::Constant(margin),
          b.max + Eigen::Vector2d::Constant(margin)};
}

}  // namespace

DistanceField::DistanceField(const Map& map, double resolution_m,
                             double truncation_m)
    : DistanceField(map, resolution_m, truncation_m,
                    Grown(map.bounds(), truncation_m)) {}

Bounds DistanceField::Extent(const Map& map, double resolution_m,
                             double truncation_m, const Bounds& box) {
  const Bounds all = Grown(map.bounds(), truncation_m);
  Bounds b{box.min.cwiseMax(all.min), box.max.cwiseMin(all.max)};
  b.max = b.max.cwiseMax(b.min);
  // On the whole map's lattice: cell k's corner at all.min + k resolution.
  const Eigen::Vector2d lo = ((b.min - all.min) / resolution_m).array().floor();
  const Eigen::Vector2d hi = ((b.max - all.min) / resolution_m).array().ceil();
  return {all.min + resolution_m * lo, all.min + resolution_m * hi};
}

DistanceField::DistanceField(const Map& map, double resolution_m,
                             double truncation_m, const Bounds& box)
    : resolution_m_(resolution_m), truncation_m_(truncation_m) {
  CHECK(!map.empty());
  CHECK_GT(resolution_m, 0.0);
  CHECK_GT(truncation_m, 0.0);
  const Bounds b = Extent(map, resolution_m, truncation_m, box);
  origin_ = b.min;
  width_ =
      static_cast<int>(std::lround((b.max.x() - b.min.x()) / resolution_m)) + 1;
  height_ =
      static_cast<int>(std::lround((b.max.y() - b.min.y()) / resolution_m)) + 1;
  // One cell past the box's snapped corner, as the whole map's raster has.
  cells_.assign(static_cast<size_t>(width_) * height_,
                static_cast<float>(truncation_m));
  // Each wall lowers the cells of its bounding box grown by the cap: work in
  // proportion to wall length times the cap, not to the raster's area.
  for (const Segment& s : map.segments()) {
    const Eigen::Vector2d lo =
        s.a.cwiseMin(s.b) - Eigen::Vector2d::Constant(truncation_m);
    const Eigen::Vector2d hi =
        s.a.cwiseMax(s.b) + Eigen::Vector2d::Constant(truncation_m);
    if ((lo.array() >
         (origin_.array() + resolution_m * Eigen::Array2d(width_, height_)))
            .any() ||
        (hi.array() < origin_.array()).any()) {
      continue;
    }
    const int x0 = std::max(
        0, static_cast<int>(std::floor((lo.x() - origin_.x()) / resolution_m)));
    const int y0 = std::max(
        0, static_cast<int>(std::floor((lo.y() - origin_.y()) / resolution_m)));
    const int x1 = std::min(
        width_ - 1,
        static_cast<int>(std::ceil((hi.x() - origin_.x()) / resolution_m)));
    const int y1 = std::min(
        height_ - 1,
        static_cast<int>(std::ceil((hi.y() - origin_.y()) / resolution_m)));
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        const Eigen::Vector2d centre =
            origin_ + resolution_m * Eigen::Vector2d(ix + 0.5, iy + 0.5);
        const double d =
            (ClosestPointOnSegment(s, centre).point - centre).norm();
        float& cell = cells_[static_cast<size_t>(iy) * width_ + ix];
        cell = std::min(cell, static_cast<float>(d));
      }
    }
  }
}

double DistanceField::Distance(const Eigen::Vector2d& point) const {
  const Eigen::Vector2d g = (point - origin_) / resolution_m_;
  return Cell(static_cast<int>(std::floor(g.x())),
              static_cast<int>(std::floor(g.y())));
}

}  // namespace lrfcal
