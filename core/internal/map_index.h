#ifndef LRFCAL_CORE_INTERNAL_MAP_INDEX_H_
#define LRFCAL_CORE_INTERNAL_MAP_INDEX_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/fit_types.h"
#include "core/internal/distance_field.h"
#include "core/map.h"
#include "core/pose2.h"

namespace lrfcal {

struct MapIndexOptions {
  // Density of the sampled map points (the paper's default: 50 per metre),
  // at most internal::kMaxPointsPerMetre.
  double points_per_metre = 50.0;
  // Side of the cells of the segment grid; 0 picks it from the map.
  double cell_size_m = 0.0;
  // The map as its errors name it (its file, on the command line).
  std::string map_name = "map";
  // When 'points_per_metre' would make more than internal::kMaxSampledPoints
  // points (over 100 km of walls at 50 a metre): sample as densely as the
  // cap allows instead of refusing the map. Exact for the segment
  // correspondence, which reads the samples only far from every wall to
  // find the walls near the nearest one (within twice the spacing); off for
  // the paper's sampled-point correspondence, whose matches are the samples
  // and whose accuracy is their spacing. points_per_metre() says what was
  // used.
  bool thin_to_fit = true;

  bool IsValid(std::string* error) const;
};

// The map's two nearest-wall structures, built once per map and read-only
// after (safe to query from several threads), and the rasters the global
// searches derive from the map, built on first use and kept:
// - the paper's: the walls sampled to points, in a PCL kd-tree;
// - ours: a uniform grid whose cells list the walls crossing them, and,
//   near the walls, the few walls that can be nearest anywhere in the cell;
//   a query checks those, or elsewhere scans rings of cells outward until no
//   closer wall can exist, and returns the exact closest point on a wall;
// - distance fields, one per resolution and cap asked for.
//
// The index works in its own frame: map coordinates minus origin(). The
// origin is zero unless the map lies beyond kLocalFrameM of the map's own
// origin (a drawing in a national grid's survey coordinates, millions of
// metres out): then it is the walls' median midpoint to a kilometre, and
// map(), every query and every solver given the index (Icp, Refine, the
// searches) are in that frame. Calibrate takes and returns map
// coordinates, and converts.
class MapIndex {
 public:
  // Beyond this distance from the origin the kd-tree's float coordinates
  // are a millimetre apart (float's 2^-24 relative spacing x 1.6e4 m), a
  // tenth of a typical LRF's range std, and Ceres's parameter tolerance
  // (1e-8 relative to |x|) passes steps of 0.2 mm: closer in, both are
  // negligible and the index keeps map coordinates.
  static constexpr double kLocalFrameM = 1.6e4;

  // Throws InputError naming options.map_name when sampling the walls would
  // make over internal::kMaxSampledPoints points (and thinning them, when
  // allowed, cannot bring them under: some 2.5 million walls).
  MapIndex(const Map& map, const MapIndexOptions& options);
  ~MapIndex();
  MapIndex(const MapIndex&) = delete;
  MapIndex& operator=(const MapIndex&) = delete;

  // The map in the index's frame.
  const Map& map() const { return map_; }
  // Where the index's frame's origin lies in map coordinates.
  const Eigen::Vector2d& origin() const { return origin_; }
  // A pose in the index's frame, in map coordinates.
  Pose2 ToMap(const Pose2& local) const;
  const SampledMap& sampled() const { return sampled_; }
  double cell_size_m() const { return cell_size_m_; }
  // The density the walls were sampled at: options.points_per_metre, or
  // less when thinned to fit (MapIndexOptions::thin_to_fit).
  double points_per_metre() const { return points_per_metre_; }

  // Nearest sampled map point to 'query': its index into sampled().points
  // and the squared distance. False only for an empty map.
  bool NearestNeighbor(const Eigen::Vector2d& query, int* index,
                       double* squared_distance) const;

  // Exact closest point on any wall. Same answer as Map::FindClosest, in
  // bounded work: the cell's list of the walls that can be nearest in it
  // (about 20 ns against 60 for the rings: bench NearestWall), rings of
  // grid cells farther out, and far from the walls
  // (or outside the grid) the kd-tree's nearest sample, then the walls of
  // the samples in the thin shell where a closer wall could still lie.
  ClosestPoint NearestOnSegments(const Eigen::Vector2d& query) const;
  // The first wall the ray from 'origin' along unit 'direction' meets, by
  // walking the segment grid's cells along it (Amanatides and Woo 1987),
  // jumping over open floor (cells far from every wall), and stopping at the
  // first cell past which no nearer hit can lie, or beyond 'max_range_m' (a hit
  // past it may or may not be returned). Same answer as CastRay(map, ...)
  // (core/simulator.h) within 'max_range_m'.
  RayHit CastRay(const Eigen::Vector2d& origin,
                 const Eigen::Vector2d& direction, double max_range_m) const;

  // The map's distance field at 'resolution_m', capped at 'truncation_m':
  // rasterised on the first call with these values and shared by every
  // later one, so the searches of all the sensors on a map (and of all the
  // scenarios one calibration tries) pay for it once. Thread-safe.
  std::shared_ptr<const DistanceField> Field(double resolution_m,
                                             double truncation_m) const;
  // The same over 'box' only (DistanceField's constructor), cached by box.
  std::shared_ptr<const DistanceField> Field(double resolution_m,
                                             double truncation_m,
                                             const Bounds& box) const;

  // Throws InputError naming the map when a raster of 'what' over 'box' at
  // 'resolution_m', 'bytes_per_cell' a cell, would exceed
  // internal::kMaxRasterBytes; every raster over the map checks this before
  // it allocates.
  void CheckRaster(const Bounds& box, double resolution_m,
                   double bytes_per_cell, const std::string& what) const;
  // Whether that raster is within the cap (CheckRaster would pass).
  static bool RasterFits(const Bounds& box, double resolution_m,
                         double bytes_per_cell);

  // Where a sensor whose beams reach at most 'reach_m' can be: the bounding
  // boxes of the groups of walls, walls less than 2 'reach_m' apart in one
  // group (two walls one sensor sees are). A search scans these boxes, and
  // rasters them grown by 'reach_m', rather than the map's whole extent: a
  // stray wall 900 km away is a box of its own, and adds nothing but itself.
  // Cached per 'reach_m'.
  std::shared_ptr<const std::vector<Bounds>> SearchRegions(
      double reach_m) const;

  // Any other raster a search derives from the map alone, by the same
  // rule: 'make()' runs on the first call with 'key' (which must name the
  // type and every parameter), and its result is kept and shared.
  template <typename T, typename Make>
  std::shared_ptr<const T> Cached(const std::string& key,
                                  const Make& make) const {
    return std::static_pointer_cast<const T>(CachedImpl(
        key, [&]() -> std::shared_ptr<const void> { return make(); }));
  }

  // The map point matched to 'query' under 'correspondence'.
  Eigen::Vector2d Match(const Eigen::Vector2d& query,
                        Correspondence correspondence) const;

 private:
  struct KdTree;  // hides PCL from every other header
  struct RasterCache;

  void BuildGrid();
  // Whether the step from a to b meets cell (x, y) of the grid.
  bool StepCrossesCell(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       int x, int y) const;
  std::shared_ptr<const void> CachedImpl(
      const std::string& key,
      const std::function<std::shared_ptr<const void>()>& make) const;
  bool CellOf(const Eigen::Vector2d& p, int* ix, int* iy) const;

  // The rings' search from the query's cell (cx, cy), and what
  // NearestOnSegments answers from it where the cell has no near list.
  ClosestPoint NearestByRings(const Eigen::Vector2d& query, int cx,
                              int cy) const;
  int MaxRing() const;
  // Calls visit(wall) for the walls listed in the cells of ring 'ring'
  // about (cx, cy), in the one order every ring walk uses.
  template <typename Visit>
  void ForEachWallInRing(int cx, int cy, int ring, const Visit& visit) const;
  void BuildNearLists();
  void BuildFreeRings();
  ClosestPoint NearestBeyondRings(const Eigen::Vector2d& query) const;
  ClosestPoint NearestByKdTree(const Eigen::Vector2d& query) const;

  std::string map_name_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  Map map_;
  SampledMap sampled_;
  double points_per_metre_ = 0.0;
  double sample_spacing_m_ = 0.0;  // no wall point farther from a sample
  std::unique_ptr<KdTree> kdtree_;
  std::unique_ptr<RasterCache> rasters_;

  double cell_size_m_ = 0.0;
  Eigen::Vector2d grid_origin_ = Eigen::Vector2d::Zero();
  int grid_width_ = 0;
  int grid_height_ = 0;
  // Compressed rows: walls of cell c are cell_walls_[cell_start_[c] ..
  // cell_start_[c + 1]).
  std::vector<int> cell_start_;
  std::vector<int> cell_walls_;
  // Per cell, the walls that can be nearest to a query in it
  // (BuildNearLists), compressed as cell_start_; empty: the rings answer.
  std::vector<int> near_start_;
  std::vector<int> near_walls_;
  // Per cell, how many cells from the nearest cell that lists a wall
  // (Chebyshev, capped at 65535): the rays jump over open floor by it.
  std::vector<uint16_t> free_rings_;
};

// Eq. 1: the mean over 'points_sensor' of the squared distance between each
// point, moved by 'T_map_sensor', and its map match. Square metres.
double MeanSquaredError(const std::vector<Eigen::Vector2d>& points_sensor,
                        const Pose2& T_map_sensor, const MapIndex& index,
                        Correspondence correspondence);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_MAP_INDEX_H_
