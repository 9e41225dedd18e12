#include "solvers/branch_and_bound.h"

#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "core/distance_field.h"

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
    levels_.assign(
        depth_ + 1,
        std::vector<float>(static_cast<size_t>(padded_width_) * padded_height_,
                           0.f));
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        const double d = field.Cell(x, y) / blur;
        levels_[0][Index(x, y)] =
            static_cast<float>(std::max(0.0, 1.0 - d * d));
      }
    }
    // Level h at (x, y): the max of level 0 over [x, x + 2^h) x [y, y + 2^h),
    // from the four squares of level h - 1 that tile it.
    for (int h = 1; h <= depth_; ++h) {
      const int s = 1 << (h - 1);
      for (int y = -pad_; y < height_; ++y) {
        for (int x = -pad_; x < width_; ++x) {
          levels_[h][Index(x, y)] =
              std::max(std::max(At(h - 1, x, y), At(h - 1, x + s, y)),
                       std::max(At(h - 1, x, y + s), At(h - 1, x + s, y + s)));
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
    index.CheckRaster(b, resolution, sizeof(float) * (depth + 2),
                      "branch and bound's score pyramid");
  }
  // Whether CheckSize would pass.
  static bool Fits(const MapIndex& index, double resolution, double blur_cells,
                   const Bounds& raster) {
    int depth = 0;
    const Bounds b = Padded(index, resolution, blur_cells, raster, &depth);
    return MapIndex::RasterFits(b, resolution, sizeof(float) * (depth + 2));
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
    return levels_[level][Index(x, y)];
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

  double resolution_;
  Eigen::Vector2d origin_;
  int width_, height_, depth_, pad_, padded_width_, padded_height_;
  std::vector<std::vector<float>> levels_;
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
// outside.
struct InsideMask {
  InsideMask(const MapIndex& index, const Bounds& b) {
    origin = b.min.array().floor();
    width = static_cast<int>(std::ceil(b.max.x() - origin.x())) + 1;
    height = static_cast<int>(std::ceil(b.max.y() - origin.y())) + 1;
    inside.resize(static_cast<size_t>(width) * height);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const bool in =
            InsideWalls(index, origin + Eigen::Vector2d(x + 0.5, y + 0.5));
        inside[static_cast<size_t>(y) * width + x] = in;
        any = any || in;
      }
    }
  }

  bool Inside(const Eigen::Vector2d& p) const {
    const int x = static_cast<int>(std::floor(p.x() - origin.x()));
    const int y = static_cast<int>(std::floor(p.y() - origin.y()));
    if (x < 0 || y < 0 || x >= width || y >= height) return false;
    return inside[static_cast<size_t>(y) * width + x] != 0;
  }

  std::vector<char> inside;
  Eigen::Vector2d origin;
  int width = 0, height = 0;
  bool any = false;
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

SearchSetup Setup(const std::vector<Eigen::Vector2d>& points,
                  const MapIndex& index, const BranchAndBoundOptions& options) {
  SearchSetup setup;
  setup.beams = Subsample(points, options.max_beams);
  setup.resolution = Resolution(index, options);
  double farthest = 0.0;
  for (const Eigen::Vector2d& p : setup.beams)
    farthest = std::max(farthest, p.norm());
  // A heading step that moves the farthest searched beam by one cell.
  const double step = setup.resolution / std::max(farthest, setup.resolution);
  if (options.window.heading_rad) {
    const int half =
        static_cast<int>(std::ceil(options.window.heading_window_rad / step));
    for (int k = -half; k <= half; ++k) {
      setup.headings.push_back(*options.window.heading_rad + k * step);
    }
  } else {
    const int n = static_cast<int>(std::ceil(2.0 * M_PI / step));
    for (int k = 0; k < n; ++k) setup.headings.push_back(2.0 * M_PI * k / n);
  }
  // Only where the sensor can be: each region's raster reaches as far as
  // the beams from it (and a region with no position inside its walls, a
  // stray wall, needs none).
  const double reach = BeamReach(points);
  const double blur = options.blur_cells * setup.resolution;
  // Rasters span a region whole whatever the window, grown by the reach
  // rounded up to kReachQuantumM: one pyramid and one mask per region then
  // serve every search on the map (each sensor's verification around its
  // guess, and the global search), built once and kept by the index. A
  // region too big to raster whole is rastered over the window only.
  const double grow_m =
      kReachQuantumM * std::ceil((reach + blur) / kReachQuantumM);
  const Eigen::Vector2d grow = Eigen::Vector2d::Constant(grow_m);
  for (const Bounds& whole : *index.SearchRegions(reach)) {
    Bounds box = whole;  // where the sensor is searched
    if (options.window.center) {
      const Eigen::Vector2d r =
          Eigen::Vector2d::Constant(options.window.radius_m);
      box.min = box.min.cwiseMax(*options.window.center - r);
      box.max = box.max.cwiseMin(*options.window.center + r);
      if (box.max.x() < box.min.x() || box.max.y() < box.min.y()) continue;
    }
    Bounds rastered = whole;
    if (!ScoreGrids::Fits(index, setup.resolution, options.blur_cells,
                          {whole.min - grow, whole.max + grow})) {
      rastered = box;
    }
    const Bounds raster{rastered.min - grow, rastered.max + grow};
    ScoreGrids::CheckSize(index, setup.resolution, options.blur_cells, raster);
    RegionSetup region;
    char key[200];
    std::snprintf(key, sizeof(key), "bnb::InsideMask %.17g %.17g %.17g %.17g",
                  rastered.min.x(), rastered.min.y(), rastered.max.x(),
                  rastered.max.y());
    region.inside = index.Cached<InsideMask>(key, [&] {
      return std::make_shared<const InsideMask>(index, rastered);
    });
    if (!region.inside->any) continue;
    region.grids = Grids(index, options, raster);
    const ScoreGrids& grids = *region.grids;
    // The cells of the box grown by the blur (the whole raster of a map of
    // one region), and of the window.
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(blur);
    const Eigen::Vector2i lo = grids.CellOf(box.min - margin);
    const Eigen::Vector2i hi = grids.CellOf(box.max + margin);
    region.x0 = std::max(0, lo.x());
    region.y0 = std::max(0, lo.y());
    region.x1 = std::min(grids.width(), hi.x() + 1);
    region.y1 = std::min(grids.height(), hi.y() + 1);
    if (options.window.center) {
      const Eigen::Vector2d r =
          Eigen::Vector2d::Constant(options.window.radius_m);
      const Eigen::Vector2i wlo = grids.CellOf(*options.window.center - r);
      const Eigen::Vector2i whi = grids.CellOf(*options.window.center + r);
      region.x0 = std::max(region.x0, wlo.x());
      region.y0 = std::max(region.y0, wlo.y());
      region.x1 = std::min(region.x1, whi.x() + 1);
      region.y1 = std::min(region.y1, whi.y() + 1);
    }
    if (region.x0 >= region.x1 || region.y0 >= region.y1) continue;
    setup.regions.push_back(std::move(region));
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
  const auto offsets = Offsets(setup);

  // The best distinct leaves so far; a leaf near a kept one replaces it
  // only when better, so the list holds separate peaks.
  std::vector<GridPeak> peaks;
  const Separation separation;
  // A peak far below the best is no use: the grid pose nearest the true
  // pose loses at most (1 / blur_cells)^2 a beam to the grid (each beam
  // moves at most a cell), so one scoring 'margin' below the best cannot be
  // it. Twice that bound, for the noise.
  const double margin =
      2.0 * setup.beams.size() / (options.blur_cells * options.blur_cells);
  auto threshold = [&] {
    if (peaks.empty()) return -1.0;
    const double kth = static_cast<int>(peaks.size()) < options.peaks
                           ? -1.0
                           : peaks.back().score;
    return std::max(kth, peaks.front().score - margin);
  };
  auto insert = [&](const GridPeak& leaf) {
    for (GridPeak& p : peaks) {
      const PoseError e = ComparePoses(p.pose, leaf.pose);
      if (e.position_m < separation.position_m &&
          e.heading_rad < separation.heading_rad) {
        if (leaf.score > p.score) p = leaf;
        std::sort(peaks.begin(), peaks.end(),
                  [](const GridPeak& a, const GridPeak& b) {
                    return a.score > b.score;
                  });
        return;
      }
    }
    peaks.push_back(leaf);
    std::sort(
        peaks.begin(), peaks.end(),
        [](const GridPeak& a, const GridPeak& b) { return a.score > b.score; });
    if (static_cast<int>(peaks.size()) > options.peaks) peaks.pop_back();
  };

  struct Node {
    int region, heading, level, x, y;
    float bound;
  };
  // Bounds evaluated: past the budget the search stops, its peaks the best
  // of what it visited (best bound first, so the likeliest places).
  int64_t nodes = 0;
  bool stopped = false;
  // Depth first, best bound first: a node's children on the stack (no
  // allocation per node; the depth is the pyramid's, at most 10).
  auto search = [&](const Node& node, auto& self) -> void {
    if (node.bound <= threshold() || stopped) return;
    const RegionSetup& region = setup.regions[node.region];
    const ScoreGrids& grids = *region.grids;
    if (node.level == 0) {
      if (node.x < region.x0 || node.y < region.y0 || node.x >= region.x1 ||
          node.y >= region.y1) {
        return;
      }
      const Eigen::Vector2d p = grids.CellCentre(node.x, node.y);
      if (!region.Inside(p)) return;
      insert({Pose2(p, setup.headings[node.heading]), node.bound});
      return;
    }
    const int half = 1 << (node.level - 1);
    std::array<Node, 4> children;
    int count = 0;
    for (int dy : {0, half}) {
      for (int dx : {0, half}) {
        const int x = node.x + dx, y = node.y + dy;
        // Squares wholly outside the searched positions hold nothing.
        if (x >= region.x1 || y >= region.y1 || x + half <= region.x0 ||
            y + half <= region.y0) {
          continue;
        }
        if (++nodes > options.max_nodes) {
          stopped = true;
          return;
        }
        children[count++] = {
            node.region,
            node.heading,
            node.level - 1,
            x,
            y,
            Bound(grids, node.level - 1, x, y, offsets[node.heading])};
      }
    }
    // Best bound first, by insertion (at most 4; equal bounds keep their
    // order, as a stable sort would).
    for (int i = 1; i < count; ++i) {
      for (int j = i; j > 0 && children[j].bound > children[j - 1].bound; --j) {
        std::swap(children[j], children[j - 1]);
      }
    }
    for (int i = 0; i < count; ++i) self(children[i], self);
  };

  // The roots: every heading's coarsest squares, best bound first, so that
  // good peaks are found early and prune the rest.
  std::vector<Node> roots;
  for (size_t r = 0; r < setup.regions.size(); ++r) {
    const RegionSetup& region = setup.regions[r];
    const ScoreGrids& grids = *region.grids;
    const int top = grids.depth(), size = 1 << top;
    for (size_t h = 0; h < setup.headings.size(); ++h) {
      for (int y = region.y0; y < region.y1; y += size) {
        for (int x = region.x0; x < region.x1; x += size) {
          roots.push_back({static_cast<int>(r), static_cast<int>(h), top, x, y,
                           Bound(grids, top, x, y, offsets[h])});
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
  for (const Node& root : roots) search(root, search);
  if (stopped) {
    LOG(WARNING) << "branch and bound stopped after " << options.max_nodes
                 << " squares (BranchAndBoundOptions::max_nodes): the map's "
                    "clutter left its bound nothing to prune; its peaks are "
                    "the best of the squares it visited";
  }
  VLOG(1) << "branch and bound: " << nodes << " squares";
  if (summary != nullptr) {
    summary->nodes = std::min(nodes, options.max_nodes);
    summary->stopped = stopped;
  }
  // Peaks kept before the best was found may lie below the final margin.
  while (!peaks.empty() && peaks.back().score < threshold()) peaks.pop_back();
  return peaks;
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

}  // namespace lrfcal
