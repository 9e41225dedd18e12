#include "experiments/field_grid.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace lrfcal {

bool FieldGridOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (!(resolution_m > 0.0)) return fail("resolution_m must be > 0");
  if (!(max_range_m > 0.0)) return fail("max_range_m must be > 0");
  if (!(occupied_ratio >= 0.0 && occupied_ratio < 1.0)) {
    return fail("occupied_ratio must be in [0, 1)");
  }
  if (min_hits < 1) return fail("min_hits must be >= 1");
  if (!(margin_m >= 0.0)) return fail("margin_m must be >= 0");
  if (!(free_margin_m >= 0.0)) return fail("free_margin_m must be >= 0");
  return true;
}

namespace {

// Calls miss(column, row) for each cell the segment from 'a' to 'b' (in
// cell units) crosses before the cell of 'b' and enters before the
// fraction 'free_until' of the way, then hit(column, row) for the end cell:
// a grid walk (Amanatides and Woo) that takes exactly |dcolumn| + |drow|
// steps, so it always ends in the end cell.
template <typename Miss, typename Hit>
void WalkCells(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
               double free_until, Miss miss, Hit hit) {
  int x = static_cast<int>(std::floor(a.x()));
  int y = static_cast<int>(std::floor(a.y()));
  const int end_x = static_cast<int>(std::floor(b.x()));
  const int end_y = static_cast<int>(std::floor(b.y()));
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const int step_x = dx > 0.0 ? 1 : -1, step_y = dy > 0.0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double delta_x = dx != 0.0 ? 1.0 / std::abs(dx) : kInf;
  const double delta_y = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
  double next_x =
      dx != 0.0 ? (step_x > 0 ? x + 1 - a.x() : a.x() - x) * delta_x : kInf;
  double next_y =
      dy != 0.0 ? (step_y > 0 ? y + 1 - a.y() : a.y() - y) * delta_y : kInf;
  int steps = std::abs(end_x - x) + std::abs(end_y - y);
  double entered = 0.0;  // where the walk entered the cell (x, y)
  for (; steps > 0; --steps) {
    if (entered < free_until) miss(x, y);
    const bool along_x =
        y == end_y || (x != end_x && next_x < next_y);  // never overshoot
    if (along_x) {
      x += step_x;
      entered = next_x;
      next_x += delta_x;
    } else {
      y += step_y;
      entered = next_y;
      next_y += delta_y;
    }
  }
  hit(end_x, end_y);
}

bool Traced(double range_m, const FieldGridOptions& options) {
  return Scan::IsValidRange(range_m) && std::isfinite(range_m) &&
         range_m <= options.max_range_m;
}

}  // namespace

HitMissGrid::HitMissGrid(const Eigen::Vector2d& origin, int width, int height,
                         const FieldGridOptions& options)
    : options_(options), origin_(origin), width_(width), height_(height) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(width > 0 && height > 0) << width << " x " << height;
  hits_.assign(static_cast<size_t>(width) * height, 0);
  misses_.assign(hits_.size(), 0);
}

HitMissGrid HitMissGrid::Covering(const Scans& scans,
                                  const std::vector<Pose2>& T_world_laser,
                                  const FieldGridOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK_EQ(scans.size(), T_world_laser.size());
  CHECK(!scans.empty());
  Eigen::Vector2d low = T_world_laser[0].translation(), high = low;
  for (size_t j = 0; j < scans.size(); ++j) {
    const Scan& scan = scans[j];
    low = low.cwiseMin(T_world_laser[j].translation());
    high = high.cwiseMax(T_world_laser[j].translation());
    for (size_t i = 0; i < scan.size(); ++i) {
      const double r = scan.ranges_m[i];
      if (!Traced(r, options)) continue;
      const Eigen::Vector2d p =
          T_world_laser[j] * Eigen::Vector2d(r * std::cos(scan.angles_rad[i]),
                                             r * std::sin(scan.angles_rad[i]));
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
  }
  const Eigen::Vector2d origin =
      low - Eigen::Vector2d::Constant(options.margin_m);
  const Eigen::Vector2d extent =
      high - low + Eigen::Vector2d::Constant(2.0 * options.margin_m);
  const int width =
      static_cast<int>(std::ceil(extent.x() / options.resolution_m)) + 1;
  const int height =
      static_cast<int>(std::ceil(extent.y() / options.resolution_m)) + 1;
  return HitMissGrid(origin, width, height, options);
}

Eigen::Vector2d HitMissGrid::InCells(const Eigen::Vector2d& p) const {
  return (p - origin_) * (1.0 / options_.resolution_m);
}

Eigen::Vector2i HitMissGrid::CellOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d c = InCells(p);
  return Eigen::Vector2i(static_cast<int>(std::floor(c.x())),
                         static_cast<int>(std::floor(c.y())));
}

void HitMissGrid::Trace(const Scan& scan, const Pose2& T_world_laser,
                        int weight) {
  const double inverse = 1.0 / options_.resolution_m;
  const Eigen::Vector2d from =
      (T_world_laser.translation() - origin_) * inverse;
  auto miss = [&](int x, int y) {
    if (Inside(x, y)) misses_[Index(x, y)] += weight;
  };
  auto hit = [&](int x, int y) {
    if (Inside(x, y)) hits_[Index(x, y)] += weight;
  };
  for (size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!Traced(r, options_)) continue;
    const Eigen::Vector2d end = InCells(
        T_world_laser * Eigen::Vector2d(r * std::cos(scan.angles_rad[i]),
                                        r * std::sin(scan.angles_rad[i])));
    WalkCells(from, end, 1.0 - options_.free_margin_m / r, miss, hit);
  }
}

OccupancyGrid HitMissGrid::Occupancy() const {
  OccupancyGrid grid;
  grid.width = width_;
  grid.height = height_;
  grid.resolution_m = options_.resolution_m;
  grid.origin = Pose2(origin_.x(), origin_.y(), 0.0);
  grid.occupied.assign(hits_.size(), 0);
  for (size_t c = 0; c < hits_.size(); ++c) {
    const int32_t h = hits_[c], m = misses_[c];
    DCHECK(h >= 0 && m >= 0) << "removed a sweep that was never added";
    grid.occupied[c] =
        h >= options_.min_hits && h > options_.occupied_ratio * (h + m);
  }
  return grid;
}

}  // namespace lrfcal
