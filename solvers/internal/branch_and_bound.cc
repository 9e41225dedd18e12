#include "solvers/internal/branch_and_bound.h"

#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>

#include "core/internal/distance_field.h"
#include "core/internal/statistics.h"

namespace lrfcal {
namespace {

// The score grids of one search: the finest one and its max-pooled
// pyramid, all over the same padded extent so that a square hanging over
// the edge still bounds every pose in it.
class ScoreGrids {
 public:
  // Over 'raster' (within the map's bounds plus the blur). Throws
  // InputError (MapIndex::CheckRaster) before it allocates when the pyramid
  // would be too big.
  ScoreGrids(const MapIndex& index, double resolution, double blur_cells,
             const Bounds& raster) {
    resolution_ = resolution;
    const double blur = blur_cells * resolution_;
    CheckSize(index, resolution, blur_cells, raster);
    const std::shared_ptr<const DistanceField> field_ptr =
        index.Field(resolution_, blur, raster);
    const DistanceField& field = *field_ptr;
    origin_ = field.origin();
    width_ = field.width();
    height_ = field.height();
    depth_ = Depth(width_, height_);
    pad_ = (1 << depth_) - 1;
    padded_width_ = width_ + pad_;
    padded_height_ = height_ + pad_;
    const size_t cells = static_cast<size_t>(padded_width_) * padded_height_;
    finest_.assign(cells, 0.f);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        const double d = field.Cell(x, y) / blur;
        finest_[Index(x, y)] = static_cast<float>(std::max(0.0, 1.0 - d * d));
      }
    }
    // Level h at (x, y): the max of level 0 over [x, x + 2^h) x [y, y + 2^h),
    // from the four squares of level h - 1 that tile it; in 255ths rounded
    // up (a bound may only be high: at most 64 beams x 1/255 = 0.25 of a
    // beam high, against a prune margin of 14), a quarter of the floats'
    // memory, which the search's scattered reads hit less often in cache.
    coarse_.assign(depth_ + 1, std::vector<uint8_t>());
    for (int h = 1; h <= depth_; ++h) {
      coarse_[h].assign(cells, 0);
      const int s = 1 << (h - 1);
      for (int y = -pad_; y < height_; ++y) {
        for (int x = -pad_; x < width_; ++x) {
          uint8_t& q = coarse_[h][Index(x, y)];
          if (h == 1) {
            const float m =
                std::max(std::max(At(0, x, y), At(0, x + s, y)),
                         std::max(At(0, x, y + s), At(0, x + s, y + s)));
            // Rounded up, and up again where float rounding of q / 255
            // would read below m.
            int r = static_cast<int>(std::ceil(m * 255.0));
            if (r < 255 && static_cast<float>(r) * (1.f / 255.f) < m) ++r;
            q = static_cast<uint8_t>(std::min(r, 255));
          } else {
            q = std::max(
                std::max(Quantum(h - 1, x, y), Quantum(h - 1, x + s, y)),
                std::max(Quantum(h - 1, x, y + s),
                         Quantum(h - 1, x + s, y + s)));
          }
        }
      }
    }
  }

  // Depth: the coarsest squares a quarter of the raster's extent.
  static int Depth(int width, int height) {
    return std::clamp(
        static_cast<int>(std::ceil(std::log2(std::max(width, height) / 4.0))),
        1, 10);
  }

  // The pyramid's levels, padded, with the field they come from: throws
  // InputError when over MapIndex's raster cap.
  static void CheckSize(const MapIndex& index, double resolution,
                        double blur_cells, const Bounds& raster) {
    int depth = 0;
    const Bounds b = Padded(index, resolution, blur_cells, raster, &depth);
    index.CheckRaster(b, resolution, BytesPerCell(depth),
                      "branch and bound's score pyramid");
  }
  // Whether CheckSize would pass.
  static bool Fits(const MapIndex& index, double resolution, double blur_cells,
                   const Bounds& raster) {
    int depth = 0;
    const Bounds b = Padded(index, resolution, blur_cells, raster, &depth);
    return MapIndex::RasterFits(b, resolution, BytesPerCell(depth));
  }

  // The distance field's float and the finest level's, and a byte a level
  // above it.
  static double BytesPerCell(int depth) {
    return 2.0 * sizeof(float) + depth * sizeof(uint8_t);
  }

  // The padded extent of the pyramid over 'raster', and its depth.
  static Bounds Padded(const MapIndex& index, double resolution,
                       double blur_cells, const Bounds& raster, int* depth) {
    const Bounds b = DistanceField::Extent(index.map(), resolution,
                                           blur_cells * resolution, raster);
    const Eigen::Vector2d cells = (b.max - b.min) / resolution;
    *depth = Depth(static_cast<int>(std::min(cells.x() + 1, 1e9)),
                   static_cast<int>(std::min(cells.y() + 1, 1e9)));
    const Eigen::Vector2d pad =
        Eigen::Vector2d::Constant(resolution * ((1 << *depth) - 1));
    return {b.min, b.max + pad};
  }

  float At(int level, int x, int y) const {
    if (x < -pad_ || y < -pad_ || x >= width_ || y >= height_) return 0.f;
    if (level == 0) return finest_[Index(x, y)];
    return coarse_[level][Index(x, y)] * (1.f / 255.f);
  }

  double resolution() const { return resolution_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int depth() const { return depth_; }
  Eigen::Vector2d CellCentre(int x, int y) const {
    return origin_ + resolution_ * Eigen::Vector2d(x + 0.5, y + 0.5);
  }
  Eigen::Vector2i CellOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d g = (p - origin_) / resolution_;
    return {static_cast<int>(std::floor(g.x())),
            static_cast<int>(std::floor(g.y()))};
  }

 private:
  size_t Index(int x, int y) const {
    return static_cast<size_t>(y + pad_) * padded_width_ + (x + pad_);
  }

  // Level 'level' >= 1 in 255ths.
  uint8_t Quantum(int level, int x, int y) const {
    if (x < -pad_ || y < -pad_ || x >= width_ || y >= height_) return 0;
    return coarse_[level][Index(x, y)];
  }

  double resolution_;
  Eigen::Vector2d origin_;
  int width_, height_, depth_, pad_, padded_width_, padded_height_;
  std::vector<float> finest_;                 // level 0
  std::vector<std::vector<uint8_t>> coarse_;  // levels 1.. (0 unused)
};

// The rasters' growth beyond a region is the beams' reach rounded up to
// this: sensors whose farthest beams differ by less share a pyramid, at the
// price of at most this much raster a side (a tenth of a 40 m reach).
constexpr double kReachQuantumM = 4.0;

double Resolution(const MapIndex& index, const BranchAndBoundOptions& options) {
  if (options.resolution_m > 0.0) return options.resolution_m;
  const Bounds b = index.map().bounds();
  const Eigen::Vector2d size = b.max - b.min;
  return std::clamp(std::max(size.x(), size.y()) / 400.0, 0.05, 0.25);
}

// The grids depend on the map, two options and the box only: made once per
// map and box.
std::shared_ptr<const ScoreGrids> Grids(const MapIndex& index,
                                        const BranchAndBoundOptions& options,
                                        const Bounds& raster) {
  const double resolution = Resolution(index, options);
  char key[200];
  std::snprintf(key, sizeof(key),
                "bnb::ScoreGrids %.17g %.17g box %.17g %.17g %.17g %.17g",
                resolution, options.blur_cells, raster.min.x(), raster.min.y(),
                raster.max.x(), raster.max.y());
  return index.Cached<ScoreGrids>(key, [&] {
    return std::make_shared<const ScoreGrids>(index, resolution,
                                              options.blur_cells, raster);
  });
}

// 1 m cells of 'b' inside the walls (InsideWalls), to skip positions
// outside. Each cell is tested when first asked (16 rays of unbounded
// range: 0.9 s for the 173,000 cells of a 480 x 360 m site, of which a
// search reaches a few thousand), and kept: the mask is shared by every
// search on the map, on any thread, so a cell is an atomic (two threads
// that test it at once store the same answer).
class InsideMask {
 public:
  InsideMask(const MapIndex& index, const Bounds& b) : index_(index) {
    origin_ = b.min.array().floor();
    width_ = static_cast<int>(std::ceil(b.max.x() - origin_.x())) + 1;
    height_ = static_cast<int>(std::ceil(b.max.y() - origin_.y())) + 1;
    cells_ = std::make_unique<std::atomic<int8_t>[]>(
        static_cast<size_t>(width_) * height_);
    // Whether any cell is inside: the first one found ends the scan (at
    // once on a map that encloses its extent).
    for (int y = 0; y < height_ && !any_; ++y) {
      for (int x = 0; x < width_ && !any_; ++x) any_ = CellInside(x, y);
    }
  }

  bool Inside(const Eigen::Vector2d& p) const {
    const int x = static_cast<int>(std::floor(p.x() - origin_.x()));
    const int y = static_cast<int>(std::floor(p.y() - origin_.y()));
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return false;
    return CellInside(x, y);
  }
  bool any() const { return any_; }

 private:
  bool CellInside(int x, int y) const {
    std::atomic<int8_t>& cell = cells_[static_cast<size_t>(y) * width_ + x];
    const int8_t known = cell.load(std::memory_order_relaxed);
    if (known != kUnknown) return known == kIn;
    const bool in =
        InsideWalls(index_, origin_ + Eigen::Vector2d(x + 0.5, y + 0.5));
    cell.store(in ? kIn : kOut, std::memory_order_relaxed);
    return in;
  }

  static constexpr int8_t kUnknown = 0, kIn = 1, kOut = 2;
  const MapIndex& index_;
  Eigen::Vector2d origin_;
  int width_ = 0, height_ = 0;
  std::unique_ptr<std::atomic<int8_t>[]> cells_;  // zero: kUnknown
  bool any_ = false;
};

// One box of SearchBoxes: its grids, the position cells searched there,
// [x0, x1) x [y0, y1) of its finest grid, and where inside the walls.
struct RegionSetup {
  std::shared_ptr<const ScoreGrids> grids;
  int x0, x1, y0, y1;
  std::shared_ptr<const InsideMask> inside;

  bool Inside(const Eigen::Vector2d& p) const { return inside->Inside(p); }
};

// The beams searched, the headings and the regions, shared by the
// exhaustive oracle.
struct SearchSetup {
  std::vector<Eigen::Vector2d> beams;
  std::vector<double> headings;
  double resolution = 0.0;
  std::vector<RegionSetup> regions;
};

// The headings searched: a step that moves the farthest searched beam by one
// cell, over the window's arc or the whole turn.
std::vector<double> Headings(const SearchSetup& setup,
                             const BranchAndBoundOptions& options) {
  double farthest = 0.0;
  for (const Eigen::Vector2d& p : setup.beams)
    farthest = std::max(farthest, p.norm());
  const double step = setup.resolution / std::max(farthest, setup.resolution);
  std::vector<double> headings;
  if (options.window.heading_rad) {
    const int half =
        static_cast<int>(std::ceil(options.window.heading_window_rad / step));
    for (int k = -half; k <= half; ++k) {
      headings.push_back(*options.window.heading_rad + k * step);
    }
  } else {
    const int n = static_cast<int>(std::ceil(2.0 * M_PI / step));
    for (int k = 0; k < n; ++k) headings.push_back(2.0 * M_PI * k / n);
  }
  return headings;
}

// The position cells [x0, x1) x [y0, y1) of 'grids' searched in 'box' (the
// region within the window): the box grown by the blur (the whole raster
// of a map of one region), within the window.
void SearchedCells(const ScoreGrids& grids, const Bounds& box, double blur,
                   const BranchAndBoundOptions& options, RegionSetup* region) {
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(blur);
  const Eigen::Vector2i lo = grids.CellOf(box.min - margin);
  const Eigen::Vector2i hi = grids.CellOf(box.max + margin);
  region->x0 = std::max(0, lo.x());
  region->y0 = std::max(0, lo.y());
  region->x1 = std::min(grids.width(), hi.x() + 1);
  region->y1 = std::min(grids.height(), hi.y() + 1);
  if (options.window.center) {
    const Eigen::Vector2d r =
        Eigen::Vector2d::Constant(options.window.radius_m);
    const Eigen::Vector2i wlo = grids.CellOf(*options.window.center - r);
    const Eigen::Vector2i whi = grids.CellOf(*options.window.center + r);
    region->x0 = std::max(region->x0, wlo.x());
    region->y0 = std::max(region->y0, wlo.y());
    region->x1 = std::min(region->x1, whi.x() + 1);
    region->y1 = std::min(region->y1, whi.y() + 1);
  }
}

// One search region, 'whole', set up: false when the sensor cannot be in it
// (outside the window, or no position inside its walls).
//
// Rasters span a region whole whatever the window, grown by 'grow_m' (the
// reach rounded up to kReachQuantumM): one pyramid and one mask per region
// then serve every search on the map (each sensor's verification around
// its guess, and the global search), built once and kept by the index. A
// region too big to raster whole is rastered over the window only.
bool SetUpRegion(const MapIndex& index, const BranchAndBoundOptions& options,
                 const Bounds& whole, double resolution, double grow_m,
                 RegionSetup* region) {
  const double blur = options.blur_cells * resolution;
  const Eigen::Vector2d grow = Eigen::Vector2d::Constant(grow_m);
  Bounds box = whole;  // where the sensor is searched
  if (options.window.center) {
    const Eigen::Vector2d r =
        Eigen::Vector2d::Constant(options.window.radius_m);
    box.min = box.min.cwiseMax(*options.window.center - r);
    box.max = box.max.cwiseMin(*options.window.center + r);
    if (box.max.x() < box.min.x() || box.max.y() < box.min.y()) return false;
  }
  Bounds rastered = whole;
  if (!ScoreGrids::Fits(index, resolution, options.blur_cells,
                        {whole.min - grow, whole.max + grow})) {
    rastered = box;
  }
  const Bounds raster{rastered.min - grow, rastered.max + grow};
  ScoreGrids::CheckSize(index, resolution, options.blur_cells, raster);
  char key[200];
  std::snprintf(key, sizeof(key), "bnb::InsideMask %.17g %.17g %.17g %.17g",
                rastered.min.x(), rastered.min.y(), rastered.max.x(),
                rastered.max.y());
  region->inside = index.Cached<InsideMask>(
      key, [&] { return std::make_shared<const InsideMask>(index, rastered); });
  if (!region->inside->any()) return false;
  region->grids = Grids(index, options, raster);
  SearchedCells(*region->grids, box, blur, options, region);
  return region->x0 < region->x1 && region->y0 < region->y1;
}

SearchSetup Setup(const std::vector<Eigen::Vector2d>& points,
                  const MapIndex& index, const BranchAndBoundOptions& options) {
  SearchSetup setup;
  setup.beams = Subsample(points, options.max_beams);
  setup.resolution = Resolution(index, options);
  setup.headings = Headings(setup, options);
  // Only where the sensor can be: each region's raster reaches as far as
  // the beams from it (and a region with no position inside its walls, a
  // stray wall, needs none).
  const double reach = BeamReach(points);
  const double blur = options.blur_cells * setup.resolution;
  const double grow_m =
      kReachQuantumM * std::ceil((reach + blur) / kReachQuantumM);
  for (const Bounds& whole : *index.SearchRegions(reach)) {
    RegionSetup region;
    if (SetUpRegion(index, options, whole, setup.resolution, grow_m, &region)) {
      setup.regions.push_back(std::move(region));
    }
  }
  return setup;
}

// Beam offsets, in cells, of every heading.
std::vector<std::vector<Eigen::Vector2i>> Offsets(const SearchSetup& setup) {
  std::vector<std::vector<Eigen::Vector2i>> offsets(setup.headings.size());
  for (size_t h = 0; h < setup.headings.size(); ++h) {
    const Eigen::Matrix2d r = Pose2(0, 0, setup.headings[h]).rotation();
    for (const Eigen::Vector2d& v : setup.beams) {
      const Eigen::Vector2d c = r * v / setup.resolution;
      offsets[h].emplace_back(static_cast<int>(std::floor(c.x() + 0.5)),
                              static_cast<int>(std::floor(c.y() + 0.5)));
    }
  }
  return offsets;
}

float Bound(const ScoreGrids& grids, int level, int x, int y,
            const std::vector<Eigen::Vector2i>& offsets) {
  float sum = 0.f;
  for (const Eigen::Vector2i& o : offsets)
    sum += grids.At(level, x + o.x(), y + o.y());
  return sum;
}

// The smallest k with 2^k >= w (w >= 1).
int CeilLog2(int w) { return w <= 1 ? 0 : 32 - __builtin_clz(w - 1); }

// The headings as a binary tree of intervals: at level l, interval j holds
// the headings [j 2^l, (j + 1) 2^l) (the last one fewer), and for each beam
// the box of the cells its end point falls in, offset from the sensor's
// cell, over those headings. A square of positions and an interval of
// headings then bound their score together: each beam scores at most the
// best of the finest grid over its box widened by the square
// (IntervalBound), so the search splits the headings as it splits the
// positions, instead of searching every heading's squares from the
// coarsest (on a 400 x 300 m campus, 754 headings' coarse squares, all
// with a wall somewhere in reach of every beam, took the whole budget).
class HeadingTree {
 public:
  struct Box {
    int x0, y0, x1, y1;  // inclusive
  };

  explicit HeadingTree(const std::vector<std::vector<Eigen::Vector2i>>& offsets)
      : beams_(offsets.empty() ? 0 : static_cast<int>(offsets[0].size())) {
    std::vector<Box> level;
    for (const auto& heading : offsets) {
      for (const Eigen::Vector2i& o : heading)
        level.push_back({o.x(), o.y(), o.x(), o.y()});
    }
    counts_.push_back(static_cast<int>(offsets.size()));
    boxes_.push_back(std::move(level));
    while (counts_.back() > 1) {
      const int below = counts_.back(), count = (below + 1) / 2;
      const std::vector<Box>& fine = boxes_.back();
      std::vector<Box> coarse(static_cast<size_t>(count) * beams_);
      for (int j = 0; j < count; ++j) {
        for (int i = 0; i < beams_; ++i) {
          Box b = fine[static_cast<size_t>(2 * j) * beams_ + i];
          if (2 * j + 1 < below) {
            const Box& c = fine[static_cast<size_t>(2 * j + 1) * beams_ + i];
            b = {std::min(b.x0, c.x0), std::min(b.y0, c.y0),
                 std::max(b.x1, c.x1), std::max(b.y1, c.y1)};
          }
          coarse[static_cast<size_t>(j) * beams_ + i] = b;
        }
      }
      counts_.push_back(count);
      boxes_.push_back(std::move(coarse));
    }
    std::vector<int> sides(beams_);
    for (size_t l = 0; l < boxes_.size(); ++l) {
      std::vector<int> spread(counts_[l], 0), widest(counts_[l], 0);
      for (int j = 0; j < counts_[l]; ++j) {
        for (int i = 0; i < beams_; ++i) {
          const Box& b = boxes_[l][static_cast<size_t>(j) * beams_ + i];
          sides[i] = std::max(b.x1 - b.x0, b.y1 - b.y0);
          widest[j] = std::max(widest[j], sides[i]);
        }
        if (beams_ > 0) {
          spread[j] = internal::UpperMedianInPlace(&sides);
        }
      }
      spreads_.push_back(std::move(spread));
      widest_.push_back(std::move(widest));
    }
  }

  int levels() const { return static_cast<int>(counts_.size()); }
  int count(int level) const { return counts_[level]; }
  // The median and the widest side of the beams' boxes of interval j at
  // 'level', in cells.
  int spread(int level, int j) const { return spreads_[level][j]; }
  int widest(int level, int j) const { return widest_[level][j]; }
  const Box* boxes(int level, int j) const {
    return boxes_[level].data() + static_cast<size_t>(j) * beams_;
  }
  int beams() const { return beams_; }

 private:
  int beams_;
  std::vector<int> counts_;
  std::vector<std::vector<Box>> boxes_;    // [level][j * beams + beam]
  std::vector<std::vector<int>> spreads_;  // [level][j]
  std::vector<std::vector<int>> widest_;   // [level][j]
};

// The most that any pose of the square [x, x + 2^level)^2 with a heading
// of the interval whose beam boxes are 'boxes' can score: each beam's best
// over its box grown by the square, a w x w window, read from the pyramid
// as the four cells of side 2^(k-1) (2^k >= w) at its corners (one cell of
// side 2^k bounds it too, at up to four times the area; past the pyramid's
// top a beam's most, 1). With one heading (boxes of a cell) it is Bound's
// sum, to the bit.
float IntervalBound(const ScoreGrids& grids, int level, int x, int y,
                    const HeadingTree::Box* boxes, int beams) {
  const int side = 1 << level;
  float sum = 0.f;
  for (int i = 0; i < beams; ++i) {
    const HeadingTree::Box& b = boxes[i];
    const int wx = b.x1 - b.x0 + side, wy = b.y1 - b.y0 + side;
    const int k = CeilLog2(std::max(wx, wy));
    const int ax = x + b.x0, ay = y + b.y0;
    if (k == level) {  // the square's own cell (level <= the top)
      sum += grids.At(k, ax, ay);
      continue;
    }
    if (k - 1 > grids.depth()) {
      sum += 1.f;
      continue;
    }
    // Cells of side c at each end of the window along each axis.
    const int c = 1 << (k - 1);
    float best = grids.At(k - 1, ax, ay);
    const bool two_x = wx > c, two_y = wy > c;
    const int bx = ax + wx - c, by = ay + wy - c;
    if (two_x) best = std::max(best, grids.At(k - 1, bx, ay));
    if (two_y) {
      best = std::max(best, grids.At(k - 1, ax, by));
      if (two_x) best = std::max(best, grids.At(k - 1, bx, by));
    }
    sum += best;
  }
  return sum;
}

// The best distinct leaves so far; a leaf near a kept one replaces it
// only when better, so the list holds separate peaks: the search prunes
// against it. Which leaf a peak ends as depends on the order the search
// meets them, so the peaks returned are chosen afresh at the end from
// 'pool_', every leaf that beat the threshold when met (each leaf above the
// final threshold among them, whatever the order: the threshold only
// rises).
class PeakList {
 public:
  // A peak far below the best is no use: the grid pose nearest the true
  // pose loses at most (1 / blur_cells)^2 a beam to the grid (each beam
  // moves at most a cell), so one scoring 'margin_' below the best cannot
  // be it. Twice that bound, for the noise.
  PeakList(const BranchAndBoundOptions& options, size_t beams)
      : peaks_wanted_(options.peaks),
        margin_(2.0 * beams / (options.blur_cells * options.blur_cells)) {}

  // The score a node's bound must beat to hold a peak worth returning.
  double threshold() const {
    if (peaks_.empty()) return -1.0;
    const double kth = static_cast<int>(peaks_.size()) < peaks_wanted_
                           ? -1.0
                           : peaks_.back().score;
    return std::max(kth, peaks_.front().score - margin_);
  }

  void Insert(const GridPeak& leaf) {
    pool_.push_back(leaf);
    // Leaves at or below the threshold now can never be returned.
    if (pool_.size() >= std::max<size_t>(1 << 16, 2 * compacted_)) {
      const double below = threshold();
      pool_.erase(
          std::remove_if(pool_.begin(), pool_.end(),
                         [&](const GridPeak& p) { return p.score <= below; }),
          pool_.end());
      compacted_ = pool_.size();
    }
    for (GridPeak& p : peaks_) {
      const PoseError e = ComparePoses(p.pose, leaf.pose);
      if (e.position_m < separation_.position_m &&
          e.heading_rad < separation_.heading_rad) {
        if (leaf.score > p.score) p = leaf;
        SortBestFirst();
        return;
      }
    }
    peaks_.push_back(leaf);
    SortBestFirst();
    if (static_cast<int>(peaks_.size()) > peaks_wanted_) peaks_.pop_back();
  }

  // The best distinct leaves, by the final threshold, best first
  // (SelectDistinct's greedy non-maximum suppression, ties in pose order,
  // not the search's).
  std::vector<GridPeak> Distinct() const {
    const double kept = threshold();
    std::vector<Candidate> leaves;
    for (const GridPeak& p : pool_) {
      if (p.score >= kept) leaves.push_back({p.pose, -p.score, "bnb"});
    }
    std::vector<GridPeak> distinct;
    for (const Candidate& c :
         SelectDistinct(std::move(leaves), peaks_wanted_, separation_)) {
      distinct.push_back({c.pose, -c.score});
    }
    return distinct;
  }

 private:
  void SortBestFirst() {
    std::sort(
        peaks_.begin(), peaks_.end(),
        [](const GridPeak& a, const GridPeak& b) { return a.score > b.score; });
  }

  const int peaks_wanted_;
  const double margin_;
  const Separation separation_;
  std::vector<GridPeak> peaks_, pool_;
  size_t compacted_ = 0;  // pool_'s size after its last compaction
};

// The search over one setup's regions, positions and headings.
//
// Depth first, best bound first: a node's children on the stack (no
// allocation per node; the depth is the pyramid's and the heading tree's,
// at most 10 and 13). A node splits its headings while their beams' boxes
// are as wide as its square (the headings, not the positions, then keep
// the bound loose), else its square. Bounds evaluated are counted: past
// options.max_nodes the search stops, its peaks the best of what it
// visited (best bound first, so the likeliest places).
class Searcher {
 public:
  Searcher(const SearchSetup& setup, const BranchAndBoundOptions& options)
      : setup_(setup),
        options_(options),
        offsets_(Offsets(setup)),
        tree_(offsets_),
        peaks_(options, setup.beams.size()) {}

  void Run() {
    for (const Node& root : Roots()) Search(root);
  }

  const PeakList& peaks() const { return peaks_; }
  int64_t nodes() const { return nodes_; }
  bool stopped() const { return stopped_; }

 private:
  // A node: a square of positions of 'level' at (x, y) of a region's
  // grid, and an interval of headings ('arc': its level in the heading
  // tree, 'heading': its index there).
  struct Node {
    int region, arc, heading, level, x, y;
    float bound;
  };
  // A cell with at most 2^kEnumeratedArc headings scores them each.
  static constexpr int kEnumeratedArc = 2;

  float BoundOf(const ScoreGrids& grids, int level, int arc, int heading, int x,
                int y) const {
    // One heading: a lookup a beam (IntervalBound's sum, faster).
    if (arc == 0) return Bound(grids, level, x, y, offsets_[heading]);
    return IntervalBound(grids, level, x, y, tree_.boxes(arc, heading),
                         tree_.beams());
  }

  // Counts a bound evaluated; false, and the search stopped, past the
  // budget.
  bool Spend() {
    if (++nodes_ > options_.max_nodes) {
      stopped_ = true;
      return false;
    }
    return true;
  }

  void Search(const Node& node) {
    if (node.bound <= peaks_.threshold() || stopped_) return;
    if (node.level == 0 && node.arc <= kEnumeratedArc) {
      ScoreCell(node);
      return;
    }
    std::array<Node, 4> children;
    const bool split_headings =
        node.arc > 0 &&
        (node.level == 0 ||
         tree_.spread(node.arc, node.heading) >= 1 << node.level);
    const int count = split_headings ? SplitHeadings(node, &children)
                                     : SplitSquare(node, &children);
    if (stopped_) return;
    // Best bound first, by insertion (at most 4; equal bounds keep their
    // order, as a stable sort would).
    for (int i = 1; i < count; ++i) {
      for (int j = i; j > 0 && children[j].bound > children[j - 1].bound; --j) {
        std::swap(children[j], children[j - 1]);
      }
    }
    for (int i = 0; i < count; ++i) Search(children[i]);
  }

  // A leaf cell: its pose with each of the node's few headings, kept when
  // above the threshold.
  void ScoreCell(const Node& node) {
    const RegionSetup& region = setup_.regions[node.region];
    const ScoreGrids& grids = *region.grids;
    if (node.x < region.x0 || node.y < region.y0 || node.x >= region.x1 ||
        node.y >= region.y1) {
      return;
    }
    const Eigen::Vector2d p = grids.CellCentre(node.x, node.y);
    if (!region.Inside(p)) return;
    if (node.arc == 0) {
      peaks_.Insert({Pose2(p, setup_.headings[node.heading]), node.bound});
      return;
    }
    // A bound costs up to four lookups a beam, a pose one: a cell's few
    // headings are scored each rather than bounded in halves.
    std::array<GridPeak, 1 << kEnumeratedArc> leaves;
    int count = 0;
    const int first = node.heading << node.arc;
    const int last = std::min<int>(first + (1 << node.arc),
                                   static_cast<int>(setup_.headings.size()));
    for (int h = first; h < last; ++h) {
      if (!Spend()) return;
      leaves[count++] = {Pose2(p, setup_.headings[h]),
                         Bound(grids, 0, node.x, node.y, offsets_[h])};
    }
    std::stable_sort(
        leaves.begin(), leaves.begin() + count,
        [](const GridPeak& a, const GridPeak& b) { return a.score > b.score; });
    for (int i = 0; i < count; ++i) {
      if (leaves[i].score > peaks_.threshold()) peaks_.Insert(leaves[i]);
    }
  }

  // The node's square with each half of its headings.
  int SplitHeadings(const Node& node, std::array<Node, 4>* children) {
    const ScoreGrids& grids = *setup_.regions[node.region].grids;
    const int arc = node.arc - 1;
    int count = 0;
    for (int heading : {2 * node.heading, 2 * node.heading + 1}) {
      if (heading >= tree_.count(arc)) continue;
      if (!Spend()) return count;
      (*children)[count++] = {
          node.region,
          arc,
          heading,
          node.level,
          node.x,
          node.y,
          BoundOf(grids, node.level, arc, heading, node.x, node.y)};
    }
    return count;
  }

  // The node's headings with each quarter of its square that holds a
  // searched position.
  int SplitSquare(const Node& node, std::array<Node, 4>* children) {
    const RegionSetup& region = setup_.regions[node.region];
    const ScoreGrids& grids = *region.grids;
    const int half = 1 << (node.level - 1);
    int count = 0;
    for (int dy : {0, half}) {
      for (int dx : {0, half}) {
        const int x = node.x + dx, y = node.y + dy;
        // Squares wholly outside the searched positions hold nothing.
        if (x >= region.x1 || y >= region.y1 || x + half <= region.x0 ||
            y + half <= region.y0) {
          continue;
        }
        if (!Spend()) return count;
        (*children)[count++] = {
            node.region,
            node.arc,
            node.heading,
            node.level - 1,
            x,
            y,
            BoundOf(grids, node.level - 1, node.arc, node.heading, x, y)};
      }
    }
    return count;
  }

  // The roots: every region's coarsest squares, each with the widest
  // intervals of headings whose beams' boxes are no wider than the squares,
  // best bound first, so that good peaks are found early and prune the
  // rest.
  std::vector<Node> Roots() const {
    std::vector<Node> roots;
    for (size_t r = 0; r < setup_.regions.size(); ++r) {
      const RegionSetup& region = setup_.regions[r];
      const ScoreGrids& grids = *region.grids;
      const int top = grids.depth(), size = 1 << top;
      int arc = 0;
      while (arc + 1 < tree_.levels()) {
        int widest = 0;
        for (int j = 0; j < tree_.count(arc + 1); ++j)
          widest = std::max(widest, tree_.widest(arc + 1, j));
        if (widest > size) break;
        ++arc;
      }
      for (int h = 0; h < tree_.count(arc); ++h) {
        for (int y = region.y0; y < region.y1; y += size) {
          for (int x = region.x0; x < region.x1; x += size) {
            roots.push_back({static_cast<int>(r), arc, h, top, x, y,
                             BoundOf(grids, top, arc, h, x, y)});
          }
        }
      }
    }
    std::sort(roots.begin(), roots.end(), [](const Node& a, const Node& b) {
      return a.bound > b.bound ||
             (a.bound == b.bound &&
              (a.heading < b.heading ||
               (a.heading == b.heading && a.region < b.region)));
    });
    return roots;
  }

  const SearchSetup& setup_;
  const BranchAndBoundOptions& options_;
  const std::vector<std::vector<Eigen::Vector2i>> offsets_;
  const HeadingTree tree_;
  PeakList peaks_;
  int64_t nodes_ = 0;
  bool stopped_ = false;
};

}  // namespace

bool BranchAndBoundOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(resolution_m >= 0.0)) return fail("resolution_m must be >= 0");
  if (!(blur_cells > 0.0)) return fail("blur_cells must be positive");
  if (max_beams < 3) return fail("max_beams must be >= 3");
  if (peaks < 1) return fail("peaks must be >= 1");
  if (max_candidates < 1) return fail("max_candidates must be >= 1");
  if (!(truncation_m > 0.0)) return fail("truncation_m must be positive");
  if (num_threads < 0) return fail("num_threads must be >= 0");
  if (max_nodes < 1) return fail("max_nodes must be >= 1");
  return icp.IsValid(error);
}

std::vector<GridPeak> BranchAndBoundPeaks(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const BranchAndBoundOptions& options, BranchAndBoundSummary* summary) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  if (points_sensor.empty()) return {};
  const SearchSetup setup = Setup(points_sensor, index, options);
  Searcher searcher(setup, options);
  searcher.Run();
  if (searcher.stopped()) {
    LOG(WARNING) << "branch and bound stopped after " << options.max_nodes
                 << " nodes (BranchAndBoundOptions::max_nodes): the map's "
                    "clutter left its bound nothing to prune; its peaks are "
                    "the best of the nodes it visited";
  }
  VLOG(1) << "branch and bound: " << searcher.nodes() << " nodes";
  if (summary != nullptr) {
    summary->nodes = std::min(searcher.nodes(), options.max_nodes);
    summary->stopped = searcher.stopped();
  }
  return searcher.peaks().Distinct();
}

std::vector<Candidate> BranchAndBoundSearch(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const BranchAndBoundOptions& options, BranchAndBoundSummary* summary) {
  const std::vector<GridPeak> peaks =
      BranchAndBoundPeaks(points_sensor, index, options, summary);
  std::vector<Pose2> starts;
  for (const GridPeak& p : peaks) starts.push_back(p.pose);
  return SelectDistinct(
      AlignIcpFromEach(points_sensor, index, starts, options.icp,
                       options.icp_points, options.truncation_m,
                       options.num_threads, "bnb"),
      options.max_candidates, Separation());
}

double ExhaustiveBestScore(const std::vector<Eigen::Vector2d>& points_sensor,
                           const MapIndex& index,
                           const BranchAndBoundOptions& options,
                           Pose2* best_pose) {
  const SearchSetup setup = Setup(points_sensor, index, options);
  const auto offsets = Offsets(setup);
  double best = -1.0;
  for (const RegionSetup& region : setup.regions) {
    const ScoreGrids& grids = *region.grids;
    for (size_t h = 0; h < setup.headings.size(); ++h) {
      for (int y = region.y0; y < region.y1; ++y) {
        for (int x = region.x0; x < region.x1; ++x) {
          const Eigen::Vector2d p = grids.CellCentre(x, y);
          if (!region.Inside(p)) continue;
          const double score = Bound(grids, 0, x, y, offsets[h]);
          if (score > best) {
            best = score;
            if (best_pose != nullptr) *best_pose = Pose2(p, setup.headings[h]);
          }
        }
      }
    }
  }
  return best;
}

double WorstBoundExcess(const std::vector<Eigen::Vector2d>& points_sensor,
                        const MapIndex& index,
                        const BranchAndBoundOptions& options, int samples,
                        uint64_t seed) {
  const SearchSetup setup = Setup(points_sensor, index, options);
  const auto offsets = Offsets(setup);
  const HeadingTree tree(offsets);
  std::mt19937_64 rng(seed);
  double worst = -std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples && !setup.regions.empty(); ++s) {
    const RegionSetup& region =
        setup.regions[std::uniform_int_distribution<size_t>(
            0, setup.regions.size() - 1)(rng)];
    const ScoreGrids& grids = *region.grids;
    const int level =
        std::uniform_int_distribution<int>(0, std::min(3, grids.depth()))(rng);
    const int arc = std::uniform_int_distribution<int>(
        0, std::min(4, tree.levels() - 1))(rng);
    const int heading =
        std::uniform_int_distribution<int>(0, tree.count(arc) - 1)(rng);
    const int x =
        std::uniform_int_distribution<int>(region.x0, region.x1 - 1)(rng);
    const int y =
        std::uniform_int_distribution<int>(region.y0, region.y1 - 1)(rng);
    const double bound = IntervalBound(grids, level, x, y,
                                       tree.boxes(arc, heading), tree.beams());
    const int first = heading << arc;
    const int last = std::min<int>(first + (1 << arc),
                                   static_cast<int>(setup.headings.size()));
    for (int h = first; h < last; ++h) {
      for (int dy = 0; dy < 1 << level; ++dy) {
        for (int dx = 0; dx < 1 << level; ++dx) {
          const double score = Bound(grids, 0, x + dx, y + dy, offsets[h]);
          worst = std::max(worst, score - bound);
        }
      }
    }
  }
  return worst;
}

}  // namespace lrfcal
