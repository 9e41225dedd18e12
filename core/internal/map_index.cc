#include "core/internal/map_index.h"

#include <glog/logging.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "core/internal/cell_key.h"
#include "core/internal/enum_names.h"
#include "core/internal/limits.h"
#include "core/internal/statistics.h"

namespace lrfcal {

struct MapIndex::KdTree {
  pcl::KdTreeFLANN<pcl::PointXY> tree;
};

struct MapIndex::RasterCache {
  // A handful of rasters at most: each search asks for one or two.
  static constexpr size_t kCapacity = 16;
  std::recursive_mutex mutex;  // a make() may ask for another raster
  std::vector<std::pair<std::string, std::shared_ptr<const void>>>
      entries;  // oldest first
};

bool MapIndexOptions::IsValid(std::string* error) const {
  if (!(points_per_metre > 0.0 &&
        points_per_metre <= internal::kMaxPointsPerMetre)) {
    if (error != nullptr) {
      *error = "points_per_metre must be in (0, " +
               std::to_string(static_cast<int>(internal::kMaxPointsPerMetre)) +
               "] (1000: a point a millimetre)";
    }
    return false;
  }
  if (!(cell_size_m >= 0.0)) {
    if (error != nullptr) *error = "cell_size_m must be >= 0";
    return false;
  }
  return true;
}

constexpr internal::NamedValue<Correspondence> kCorrespondenceNames[] = {
    {Correspondence::kSegment, "segment"},
    {Correspondence::kSampledPoint, "sampled_point"}};

const char* CorrespondenceName(Correspondence correspondence) {
  return internal::NameIn(kCorrespondenceNames, correspondence);
}

bool ParseCorrespondence(const std::string& text,
                         Correspondence* correspondence) {
  return internal::ValueIn(kCorrespondenceNames, text, correspondence);
}

std::string CorrespondenceNames() {
  return internal::NamesIn(kCorrespondenceNames);
}

namespace {

// The points Map::Sample makes at 'points_per_metre', counted before a
// point is made: its intervals, and its end points.
double SampleCount(const Map& map, double points_per_metre) {
  double points = 0.0;
  for (const Segment& s : map.segments()) {
    points += std::max(1.0, std::ceil(s.Length() * points_per_metre)) + 1.0;
  }
  return points;
}

// The index's origin for 'map' (MapIndex's frame): the walls' median
// midpoint (each coordinate's), to the kilometre, when it lies beyond
// kLocalFrameM, else zero. The median, not the bounds' centre: one stray
// wall 900 km off must not move the frame away from the building.
Eigen::Vector2d LocalOrigin(const Map& map) {
  std::vector<double> xs, ys;
  for (const Segment& s : map.segments()) {
    xs.push_back(0.5 * (s.a.x() + s.b.x()));
    ys.push_back(0.5 * (s.a.y() + s.b.y()));
  }
  const Eigen::Vector2d median(internal::UpperMedian(std::move(xs)),
                               internal::UpperMedian(std::move(ys)));
  if (median.cwiseAbs().maxCoeff() <= MapIndex::kLocalFrameM) {
    return Eigen::Vector2d::Zero();
  }
  return (median / 1e3).array().round().matrix() * 1e3;
}

}  // namespace

MapIndex::MapIndex(const Map& map_given, const MapIndexOptions& options)
    : map_name_(options.map_name),
      origin_(map_given.empty() ? Eigen::Vector2d::Zero()
                                : LocalOrigin(map_given)),
      map_(origin_.isZero() ? map_given : map_given.Translated(-origin_)) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(!map_given.empty()) << "MapIndex of an empty map";
  const Map& map = map_;
  points_per_metre_ = options.points_per_metre;
  const double asked = SampleCount(map, options.points_per_metre);
  double points = asked;
  if (points > internal::kMaxSampledPoints && options.thin_to_fit) {
    // The densest sampling within the cap: Map::Sample makes at most
    // length * density + 2 points a wall, so this density fits but for
    // rounding, which the loop takes off.
    const double walls = static_cast<double>(map.segments().size());
    points_per_metre_ = (internal::kMaxSampledPoints - 2.0 * walls) /
                        std::max(map.TotalLength(), 1e-9);
    points = SampleCount(map, points_per_metre_);
    while (points_per_metre_ > 0.0 && points > internal::kMaxSampledPoints) {
      points_per_metre_ *= 0.99;
      points = SampleCount(map, points_per_metre_);
    }
  }
  if (!(points_per_metre_ > 0.0) || points > internal::kMaxSampledPoints) {
    char text[400];
    std::snprintf(text, sizeof(text),
                  "%.0f km of walls (%zu walls) sampled at %g points per metre "
                  "make %.3g points, over the %.0f million the map index "
                  "holds: a map in the wrong unit (millimetres?), a huge arc "
                  "or circle, or lower --points_per_metre",
                  map.TotalLength() / 1e3, map.segments().size(),
                  options.points_per_metre, asked,
                  internal::kMaxSampledPoints / 1e6);
    throw InputError(map_name_, 0, text);
  }
  sampled_ = map.Sample(points_per_metre_);
  // Map::Sample's spacing on a wall is at most 1 / points_per_metre, so
  // every point of a wall lies within half that of a sample.
  sample_spacing_m_ = 0.5 / points_per_metre_;

  pcl::PointCloud<pcl::PointXY>::Ptr cloud(new pcl::PointCloud<pcl::PointXY>);
  cloud->points.reserve(sampled_.points.size());
  for (const Eigen::Vector2d& p : sampled_.points) {
    pcl::PointXY q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    cloud->points.push_back(q);
  }
  cloud->width = static_cast<uint32_t>(cloud->points.size());
  cloud->height = 1;
  rasters_ = std::make_unique<RasterCache>();
  kdtree_ = std::make_unique<KdTree>();
  kdtree_->tree.setInputCloud(cloud);

  cell_size_m_ = options.cell_size_m;
  if (cell_size_m_ == 0.0) {
    // Cells about as large as the typical wall spacing make a near-wall
    // query touch one or two walls; the cap keeps the grid near a million
    // cells on a large site.
    const Bounds b = map.bounds();
    const double area = std::max(
        1e-6, (b.max.x() - b.min.x() + 1.0) * (b.max.y() - b.min.y() + 1.0));
    cell_size_m_ = std::max(0.5, std::sqrt(area / 1e6));
  }
  BuildGrid();
}

MapIndex::~MapIndex() = default;

Pose2 MapIndex::ToMap(const Pose2& local) const {
  return Pose2(local.translation() + origin_, local.theta());
}

std::shared_ptr<const DistanceField> MapIndex::Field(
    double resolution_m, double truncation_m) const {
  char key[96];
  std::snprintf(key, sizeof(key), "DistanceField %.17g %.17g", resolution_m,
                truncation_m);
  return Cached<DistanceField>(key, [&] {
    const Bounds b = map_.bounds();
    CheckRaster({b.min - Eigen::Vector2d::Constant(truncation_m),
                 b.max + Eigen::Vector2d::Constant(truncation_m)},
                resolution_m, sizeof(float), "distance field");
    return std::make_shared<const DistanceField>(map_, resolution_m,
                                                 truncation_m);
  });
}

std::shared_ptr<const DistanceField> MapIndex::Field(double resolution_m,
                                                     double truncation_m,
                                                     const Bounds& box) const {
  char key[200];
  std::snprintf(key, sizeof(key),
                "DistanceField %.17g %.17g box %.17g %.17g %.17g %.17g",
                resolution_m, truncation_m, box.min.x(), box.min.y(),
                box.max.x(), box.max.y());
  return Cached<DistanceField>(key, [&] {
    CheckRaster(DistanceField::Extent(map_, resolution_m, truncation_m, box),
                resolution_m, sizeof(float), "distance field");
    return std::make_shared<const DistanceField>(map_, resolution_m,
                                                 truncation_m, box);
  });
}

namespace {

double RasterCells(const Bounds& box, double resolution_m) {
  const Eigen::Vector2d size = (box.max - box.min) / resolution_m;
  return (std::ceil(std::max(0.0, size.x())) + 1) *
         (std::ceil(std::max(0.0, size.y())) + 1);
}

}  // namespace

bool MapIndex::RasterFits(const Bounds& box, double resolution_m,
                          double bytes_per_cell) {
  return RasterCells(box, resolution_m) * bytes_per_cell <=
         internal::kMaxRasterBytes;
}

void MapIndex::CheckRaster(const Bounds& box, double resolution_m,
                           double bytes_per_cell,
                           const std::string& what) const {
  if (RasterFits(box, resolution_m, bytes_per_cell)) return;
  const double cells = RasterCells(box, resolution_m);
  const Bounds b = map_.bounds();
  char text[500];
  std::snprintf(
      text, sizeof(text),
      "the %s over %.3g m x %.3g m (where the sensor can be and what its "
      "beams reach, in a map of %.3g m x %.3g m) at %g m cells is %.3g "
      "cells, %.0f MiB, over the %.0f MiB a raster may take: a map in the "
      "wrong unit (millimetres as metres, a ROS map's resolution), or a "
      "site too big to search whole (a guessed x and y narrow the search)",
      what.c_str(), box.max.x() - box.min.x(), box.max.y() - box.min.y(),
      b.max.x() - b.min.x(), b.max.y() - b.min.y(), resolution_m, cells,
      cells * bytes_per_cell / (1 << 20),
      internal::kMaxRasterBytes / (1 << 20));
  throw InputError(map_name_, 0, text);
}

std::shared_ptr<const std::vector<Bounds>> MapIndex::SearchRegions(
    double reach_m) const {
  CHECK_GT(reach_m, 0.0);
  char key[96];
  std::snprintf(key, sizeof(key), "SearchRegions %.17g", reach_m);
  return Cached<std::vector<Bounds>>(key, [&] {
    // Cells of side 2 reach, each holding the walls that cross it: walls
    // less than 2 reach apart lie in the same or neighbouring cells, so the
    // groups are the 8-connected groups of occupied cells (joining a few
    // walls up to 4.2 reach apart too, which only merges boxes). Sparse, so
    // that memory follows the walls, not the extent.
    const double cell = 2.0 * reach_m;
    const Eigen::Vector2d origin = map_.bounds().min;
    const auto key_of = internal::CellKey;
    std::unordered_map<uint64_t, int> group_of;  // occupied cell -> group
    std::vector<std::pair<int64_t, int64_t>> cells;
    const auto& segments = map_.segments();
    std::vector<std::vector<int>> walls_of_cell;
    for (size_t s = 0; s < segments.size(); ++s) {
      const int steps =
          static_cast<int>(std::ceil(2.0 * segments[s].Length() / cell)) + 1;
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d p = (segments[s].a +
                                   (segments[s].b - segments[s].a) *
                                       (static_cast<double>(k) / steps) -
                                   origin) /
                                  cell;
        const int64_t x = static_cast<int64_t>(std::floor(p.x()));
        const int64_t y = static_cast<int64_t>(std::floor(p.y()));
        const auto inserted =
            group_of.emplace(key_of(x, y), static_cast<int>(cells.size()));
        if (inserted.second) {
          cells.emplace_back(x, y);
          walls_of_cell.emplace_back();
        }
        std::vector<int>& walls = walls_of_cell[inserted.first->second];
        if (walls.empty() || walls.back() != static_cast<int>(s))
          walls.push_back(static_cast<int>(s));
      }
    }
    // Flood fill over the occupied cells.
    std::vector<int> group(cells.size(), -1);
    std::vector<Bounds> regions;
    std::vector<int> stack;
    for (size_t start = 0; start < cells.size(); ++start) {
      if (group[start] >= 0) continue;
      const int g = static_cast<int>(regions.size());
      Bounds box;
      bool first = true;
      group[start] = g;
      stack.assign(1, static_cast<int>(start));
      while (!stack.empty()) {
        const int c = stack.back();
        stack.pop_back();
        for (int s : walls_of_cell[c]) {
          const Eigen::Vector2d lo = segments[s].a.cwiseMin(segments[s].b);
          const Eigen::Vector2d hi = segments[s].a.cwiseMax(segments[s].b);
          box.min = first ? lo : box.min.cwiseMin(lo);
          box.max = first ? hi : box.max.cwiseMax(hi);
          first = false;
        }
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const auto it = group_of.find(
                key_of(cells[c].first + dx, cells[c].second + dy));
            if (it == group_of.end() || group[it->second] >= 0) continue;
            group[it->second] = g;
            stack.push_back(it->second);
          }
        }
      }
      regions.push_back(box);
    }
    return std::make_shared<const std::vector<Bounds>>(std::move(regions));
  });
}

std::shared_ptr<const void> MapIndex::CachedImpl(
    const std::string& key,
    const std::function<std::shared_ptr<const void>()>& make) const {
  // Held while a new raster is made: a second thread wanting the same one
  // waits for it rather than building it twice.
  std::lock_guard<std::recursive_mutex> lock(rasters_->mutex);
  for (const auto& entry : rasters_->entries) {
    if (entry.first == key) return entry.second;
  }
  std::shared_ptr<const void> value = make();
  if (rasters_->entries.size() == RasterCache::kCapacity) {
    rasters_->entries.erase(rasters_->entries.begin());
  }
  rasters_->entries.emplace_back(key, value);
  return value;
}

bool MapIndex::StepCrossesCell(const Eigen::Vector2d& a,
                               const Eigen::Vector2d& b, int x, int y) const {
  // Liang-Barsky: clip the step to the cell grown by a rounding margin.
  const double margin = 1e-9 * cell_size_m_;
  const Eigen::Vector2d lo = grid_origin_ +
                             cell_size_m_ * Eigen::Vector2d(x, y) -
                             Eigen::Vector2d::Constant(margin);
  const Eigen::Vector2d hi =
      lo + Eigen::Vector2d::Constant(cell_size_m_ + 2.0 * margin);
  const Eigen::Vector2d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    if (d(axis) == 0.0) {
      if (a(axis) < lo(axis) || a(axis) > hi(axis)) return false;
      continue;
    }
    double ta = (lo(axis) - a(axis)) / d(axis);
    double tb = (hi(axis) - a(axis)) / d(axis);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

void MapIndex::BuildGrid() {
  const Bounds b = map_.bounds();
  // One cell of margin so that walls on the border are inside the grid.
  grid_origin_ = b.min - Eigen::Vector2d::Constant(cell_size_m_);
  grid_width_ =
      static_cast<int>(std::ceil((b.max.x() - b.min.x()) / cell_size_m_)) + 3;
  grid_height_ =
      static_cast<int>(std::ceil((b.max.y() - b.min.y()) / cell_size_m_)) + 3;
  const size_t num_cells = static_cast<size_t>(grid_width_) * grid_height_;

  // Walk each wall in steps shorter than a quarter cell, listing the cells
  // of the box each step spans: a step lies in its box, and its box in
  // those cells, so every cell a wall crosses lists it (a wall that clips a
  // cell's corner between two steps included), which the rays' walk and
  // its jumps over empty cells rely on.
  std::vector<std::vector<int>> walls_of(num_cells);
  const auto& segments = map_.segments();
  for (size_t s = 0; s < segments.size(); ++s) {
    const int steps =
        static_cast<int>(std::ceil(4.0 * segments[s].Length() / cell_size_m_)) +
        1;
    int last_x = 0, last_y = 0;
    Eigen::Vector2d previous = segments[s].a;
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p =
          segments[s].a +
          (segments[s].b - segments[s].a) * (static_cast<double>(k) / steps);
      int ix, iy;
      CHECK(CellOf(p, &ix, &iy));
      if (k == 0) last_x = ix, last_y = iy;
      for (int y = std::min(iy, last_y); y <= std::max(iy, last_y); ++y) {
        for (int x = std::min(ix, last_x); x <= std::max(ix, last_x); ++x) {
          // Of a diagonal step's four cells, the ones it does cross.
          if ((x != ix || y != iy) && (x != last_x || y != last_y) &&
              !StepCrossesCell(previous, p, x, y)) {
            continue;
          }
          std::vector<int>& list =
              walls_of[static_cast<size_t>(y) * grid_width_ + x];
          if (list.empty() || list.back() != static_cast<int>(s))
            list.push_back(static_cast<int>(s));
        }
      }
      last_x = ix, last_y = iy;
      previous = p;
    }
  }
  cell_start_.assign(num_cells + 1, 0);
  for (size_t c = 0; c < num_cells; ++c) {
    std::vector<int>& list = walls_of[c];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    cell_start_[c + 1] = cell_start_[c] + static_cast<int>(list.size());
  }
  cell_walls_.reserve(cell_start_.back());
  for (const auto& list : walls_of)
    cell_walls_.insert(cell_walls_.end(), list.begin(), list.end());
  BuildFreeRings();
  BuildNearLists();
}

void MapIndex::BuildFreeRings() {
  // The Chebyshev distance, in cells, to the nearest cell that lists a
  // wall: two passes of the 8-neighbour chamfer, exact for this metric.
  const size_t num_cells = static_cast<size_t>(grid_width_) * grid_height_;
  constexpr uint16_t kFar = std::numeric_limits<uint16_t>::max();
  free_rings_.assign(num_cells, kFar);
  auto at = [&](int x, int y) -> uint16_t& {
    return free_rings_[static_cast<size_t>(y) * grid_width_ + x];
  };
  auto relax = [&](uint16_t& k, int x, int y) {
    if (x < 0 || y < 0 || x >= grid_width_ || y >= grid_height_) return;
    const uint16_t n = at(x, y);
    if (n != kFar && n + 1 < k) k = static_cast<uint16_t>(n + 1);
  };
  for (int y = 0; y < grid_height_; ++y) {
    for (int x = 0; x < grid_width_; ++x) {
      const size_t c = static_cast<size_t>(y) * grid_width_ + x;
      uint16_t& k = at(x, y);
      if (cell_start_[c] != cell_start_[c + 1]) k = 0;
      relax(k, x - 1, y - 1);
      relax(k, x, y - 1);
      relax(k, x + 1, y - 1);
      relax(k, x - 1, y);
    }
  }
  for (int y = grid_height_ - 1; y >= 0; --y) {
    for (int x = grid_width_ - 1; x >= 0; --x) {
      uint16_t& k = at(x, y);
      relax(k, x + 1, y + 1);
      relax(k, x, y + 1);
      relax(k, x - 1, y + 1);
      relax(k, x + 1, y);
    }
  }
}

bool MapIndex::CellOf(const Eigen::Vector2d& p, int* ix, int* iy) const {
  const Eigen::Vector2d g = (p - grid_origin_) / cell_size_m_;
  if (!(g.x() >= 0.0 && g.y() >= 0.0 && g.x() < grid_width_ &&
        g.y() < grid_height_)) {
    return false;
  }
  *ix = static_cast<int>(g.x());
  *iy = static_cast<int>(g.y());
  return true;
}

RayHit MapIndex::CastRay(const Eigen::Vector2d& origin,
                         const Eigen::Vector2d& direction,
                         double max_range_m) const {
  RayHit best{std::numeric_limits<double>::infinity(), -1};
  if (grid_width_ == 0) return best;
  // The part of the ray inside the grid: [t0, t1].
  const Eigen::Vector2d size(grid_width_ * cell_size_m_,
                             grid_height_ * cell_size_m_);
  double t0 = 0.0, t1 = max_range_m;
  for (int a = 0; a < 2; ++a) {
    const double lo = grid_origin_(a), hi = lo + size(a);
    if (std::abs(direction(a)) < 1e-15) {
      if (origin(a) < lo || origin(a) >= hi) return best;
      continue;
    }
    double ta = (lo - origin(a)) / direction(a);
    double tb = (hi - origin(a)) / direction(a);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 <= t1)) return best;
  const int limit[2] = {grid_width_, grid_height_};
  int cell[2], step[2];
  double next[2], delta[2];  // ray parameter of the next boundary, per cell
  // Starts the walk at ray parameter t (inside the grid's part of the ray).
  auto enter = [&](double t) {
    const Eigen::Vector2d g =
        (origin + t * direction - grid_origin_) / cell_size_m_;
    cell[0] = std::clamp(static_cast<int>(std::floor(g.x())), 0, limit[0] - 1);
    cell[1] = std::clamp(static_cast<int>(std::floor(g.y())), 0, limit[1] - 1);
    for (int a = 0; a < 2; ++a) {
      if (std::abs(direction(a)) < 1e-15) {
        step[a] = 0;
        next[a] = delta[a] = std::numeric_limits<double>::infinity();
        continue;
      }
      step[a] = direction(a) > 0.0 ? 1 : -1;
      const double boundary =
          grid_origin_(a) + (cell[a] + (step[a] > 0 ? 1 : 0)) * cell_size_m_;
      next[a] = (boundary - origin(a)) / direction(a);
      delta[a] = cell_size_m_ / std::abs(direction(a));
    }
  };
  enter(t0);
  double t_entered = t0;  // where the walk entered the current cell
  const auto& segments = map_.segments();
  while (true) {
    const size_t c = static_cast<size_t>(cell[1]) * grid_width_ + cell[0];
    // A cell k rings from the nearest listed cell is at least k - 1 cells
    // from every wall, and so is the ray within that of where it entered:
    // jump there (a hall's open floor in one step, not cell by cell).
    if (free_rings_[c] >= 3) {
      const double t =
          t_entered + (free_rings_[c] - 1) * cell_size_m_ * (1.0 - 1e-9);
      if (t > t1) break;
      enter(t);
      t_entered = t;
      continue;
    }
    for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const int s = cell_walls_[k];
      const double r = RayRangeToSegment(segments[s], origin, direction);
      if (r < best.range_m) best = {r, s};
    }
    const double exit = std::min(next[0], next[1]);
    // A wall listed in a later cell meets the ray beyond this cell's exit.
    if (best.range_m <= exit || exit > t1) break;
    const int a = next[0] < next[1] ? 0 : 1;
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= limit[a]) break;
    t_entered = next[a];
    next[a] += delta[a];
  }
  return best;
}

bool MapIndex::NearestNeighbor(const Eigen::Vector2d& query, int* index,
                               double* squared_distance) const {
  pcl::PointXY q;
  q.x = static_cast<float>(query.x());
  q.y = static_cast<float>(query.y());
  std::vector<int> indices(1);
  std::vector<float> distances(1);
  if (kdtree_->tree.nearestKSearch(q, 1, indices, distances) < 1) return false;
  *index = indices[0];
  // Recomputed in double: the tree works in float.
  *squared_distance = (sampled_.points[indices[0]] - query).squaredNorm();
  return true;
}

int MapIndex::MaxRing() const {
  // Far from every wall the rings grow (8 r cells in ring r), and a wrong
  // pose in a search puts many points there: past a few rings (at most
  // (2 kMaxRing + 1)^2 cells) a few walls are checked by brute force, and
  // many by the kd-tree, in logarithmic time. (Brute force over a million
  // walls, a query at a time, took a search over 20 minutes.)
  constexpr int kMaxRing = 8;
  return std::max(
      2, std::min({std::max(grid_width_, grid_height_),
                   static_cast<int>(map_.segments().size() / 8), kMaxRing}));
}

template <typename Visit>
void MapIndex::ForEachWallInRing(int cx, int cy, int ring,
                                 const Visit& visit) const {
  auto cell = [&](int ix, int iy) {
    const size_t c = static_cast<size_t>(iy) * grid_width_ + ix;
    for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
      visit(cell_walls_[k]);
  };
  const int x0 = cx - ring, x1 = cx + ring, y0 = cy - ring, y1 = cy + ring;
  for (int ix = std::max(0, x0); ix <= std::min(grid_width_ - 1, x1); ++ix) {
    if (y0 >= 0) cell(ix, y0);
    if (ring > 0 && y1 < grid_height_) cell(ix, y1);
  }
  for (int iy = std::max(0, y0 + 1); iy <= std::min(grid_height_ - 1, y1 - 1);
       ++iy) {
    if (x0 >= 0) cell(x0, iy);
    if (ring > 0 && x1 < grid_width_) cell(x1, iy);
  }
}

ClosestPoint MapIndex::NearestOnSegments(const Eigen::Vector2d& query) const {
  int cx, cy;
  // Outside the grid no wall is near.
  if (!CellOf(query, &cx, &cy)) return NearestBeyondRings(query);
  const size_t c = static_cast<size_t>(cy) * grid_width_ + cx;
  if (near_start_[c] == near_start_[c + 1]) {
    return NearestByRings(query, cx, cy);
  }
  // The walls that can be nearest anywhere in this cell, in the order the
  // rings visit them: the rings' answer, ties included, in a few checks.
  const auto& segments = map_.segments();
  ClosestSoFar best(query);
  for (int k = near_start_[c]; k < near_start_[c + 1]; ++k) {
    best.Offer(segments[near_walls_[k]], near_walls_[k]);
  }
  return best.Result();
}

ClosestPoint MapIndex::NearestByRings(const Eigen::Vector2d& query, int cx,
                                      int cy) const {
  const auto& segments = map_.segments();
  ClosestSoFar best(query);
  auto consider = [&](int s) { best.Offer(segments[s], s); };
  const int max_ring = MaxRing();
  for (int ring = 0; ring <= max_ring; ++ring) {
    // Every point of a cell in ring r is at least (r - 1) cells from the
    // query (it lies somewhere inside its own cell): once the best wall is
    // closer than that, no later ring can hold a closer one.
    if (ring >= 1 && best.squared() <= std::pow((ring - 1) * cell_size_m_, 2))
      break;
    ForEachWallInRing(cx, cy, ring, consider);
  }
  // Rings ran out before they proved the best one closest.
  if (best.squared() > std::pow(max_ring * cell_size_m_, 2)) {
    return NearestBeyondRings(query);
  }
  return best.Result();
}

void MapIndex::BuildNearLists() {
  // For a cell of centre m and half diagonal h whose nearest wall is d0
  // from m, every query q in it has a wall within d0 + h, so its nearest
  // wall w has |m - w| <= |q - w| + h <= d0 + 2 h: the cell lists the walls
  // within that radius of m (and a rounding margin), in the order the rings
  // from the cell first visit them. The rings then return the first of the
  // nearest walls in that order, and so does the list: the same answer,
  // ties included.
  //
  // Only cells within kListedRing cells of a cell that lists a wall
  // (free_rings_) have a list: a beam of a pose near the truth ends there,
  // and the lists then cost a few cells of work per cell along the walls,
  // not per cell of the map's extent (most of a sparse drawing's). Other
  // cells keep the rings (an empty list), as does a cell whose d0 + h
  // reaches the rings' end, where a query's answer may come from beyond
  // them (the kd-tree, with its own tie order). A listed cell's list holds
  // at least its centre's nearest wall.
  constexpr int kListedRing = 2;
  const size_t num_cells = static_cast<size_t>(grid_width_) * grid_height_;
  const auto& segments = map_.segments();
  const double half_diagonal = 0.5 * std::sqrt(2.0) * cell_size_m_;
  const Bounds b = map_.bounds();
  const double margin =
      1e-9 * (cell_size_m_ + std::max(b.min.cwiseAbs().maxCoeff(),
                                      b.max.cwiseAbs().maxCoeff()));
  const double ring_end = MaxRing() * cell_size_m_;
  // Compressed rows, as cell_start_: cell c's list is
  // near_walls_[near_start_[c] .. near_start_[c + 1]).
  near_start_.assign(num_cells + 1, 0);
  near_walls_.clear();
  std::vector<size_t> seen_at(segments.size(), num_cells);
  for (int cy = 0; cy < grid_height_; ++cy) {
    for (int cx = 0; cx < grid_width_; ++cx) {
      const size_t c = static_cast<size_t>(cy) * grid_width_ + cx;
      near_start_[c] = static_cast<int>(near_walls_.size());
      if (free_rings_[c] > kListedRing) continue;
      const Eigen::Vector2d m =
          grid_origin_ + cell_size_m_ * Eigen::Vector2d(cx + 0.5, cy + 0.5);
      const ClosestPoint nearest = NearestByRings(m, cx, cy);
      if (nearest.segment < 0 ||
          !(nearest.distance + half_diagonal + margin < ring_end)) {
        continue;
      }
      const double radius = nearest.distance + 2.0 * half_diagonal + margin;
      // A point within 'radius' of m lies in a cell at most this many
      // cells from m's along each axis.
      const int rings = static_cast<int>(std::ceil(radius / cell_size_m_));
      for (int ring = 0; ring <= rings; ++ring) {
        ForEachWallInRing(cx, cy, ring, [&](int s) {
          if (seen_at[s] == c) return;
          seen_at[s] = c;
          const SegmentPoint p = ClosestPointOnSegment(segments[s], m);
          if ((p.point - m).norm() <= radius) near_walls_.push_back(s);
        });
      }
    }
  }
  near_start_[num_cells] = static_cast<int>(near_walls_.size());
}

ClosestPoint MapIndex::NearestBeyondRings(const Eigen::Vector2d& query) const {
  // As many walls as the rings' cells cost about what the kd-tree does.
  constexpr size_t kBruteForceWalls = 256;
  if (map_.segments().size() <= kBruteForceWalls)
    return map_.FindClosest(query);
  return NearestByKdTree(query);
}

ClosestPoint MapIndex::NearestByKdTree(const Eigen::Vector2d& query) const {
  // The nearest sample's wall is at some distance d0 >= the nearest wall's
  // d; the nearest wall has a sample within d + h <= d0 + h (h: half the
  // sample spacing), so the walls of the samples within that radius (twice
  // h here, for margin) hold it. They lie in a thin shell about d: a
  // handful. The tree works in float:
  // the radius is widened by its rounding, a few ulps of the coordinates.
  const auto& segments = map_.segments();
  int nearest = 0;
  double unused = 0.0;
  CHECK(NearestNeighbor(query, &nearest, &unused));
  ClosestPoint best;
  double best_squared = std::numeric_limits<double>::infinity();
  auto consider = [&](int s) {
    const SegmentPoint p = ClosestPointOnSegment(segments[s], query);
    const double d2 = (p.point - query).squaredNorm();
    if (d2 < best_squared || (d2 == best_squared && s < best.segment)) {
      best_squared = d2;
      best.point = p.point;
      best.segment = s;
      best.interior = p.t > 0.0 && p.t < 1.0;
    }
  };
  consider(sampled_.segment[nearest]);
  const Bounds b = map_.bounds();
  const double magnitude =
      std::max({b.min.cwiseAbs().maxCoeff(), b.max.cwiseAbs().maxCoeff(),
                query.cwiseAbs().maxCoeff()});
  const double radius = std::sqrt(best_squared) + 2.0 * sample_spacing_m_ +
                        8.0 * magnitude * std::numeric_limits<float>::epsilon();
  pcl::PointXY q;
  q.x = static_cast<float>(query.x());
  q.y = static_cast<float>(query.y());
  std::vector<int> indices;
  std::vector<float> distances;
  kdtree_->tree.radiusSearch(q, radius, indices, distances);
  for (int i : indices) consider(sampled_.segment[i]);
  best.distance = std::sqrt(best_squared);
  return best;
}

Eigen::Vector2d MapIndex::Match(const Eigen::Vector2d& query,
                                Correspondence correspondence) const {
  if (correspondence == Correspondence::kSegment) {
    return NearestOnSegments(query).point;
  }
  int index = 0;
  double squared_distance = 0.0;
  CHECK(NearestNeighbor(query, &index, &squared_distance));
  return sampled_.points[index];
}

double MeanSquaredError(const std::vector<Eigen::Vector2d>& points_sensor,
                        const Pose2& T_map_sensor, const MapIndex& index,
                        Correspondence correspondence) {
  if (points_sensor.empty()) return 0.0;
  const Eigen::Matrix2d rotation = T_map_sensor.rotation();
  const Eigen::Vector2d& translation = T_map_sensor.translation();
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points_sensor) {
    const Eigen::Vector2d q = rotation * p + translation;
    sum += (index.Match(q, correspondence) - q).squaredNorm();
  }
  return sum / points_sensor.size();
}

}  // namespace lrfcal
