#include "core/internal/map_points.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "core/internal/cell_key.h"
#include "core/internal/line_fit.h"
#include "core/internal/statistics.h"

namespace lrfcal {

using internal::UpperMedian;
namespace {

using internal::FitLine;
using internal::LineFit;
using Moments = internal::LineMoments;

// The points, moved so that their mean is the origin, in a uniform grid of
// square cells (about one point a cell over the points' bounding box) for
// radius and nearest-neighbour queries. Not PCL's kd-tree: its FLANN
// search opens an OpenMP parallel region per query, which took two thirds
// of the time here, and it holds floats.
class PointIndex {
 public:
  explicit PointIndex(const std::vector<Eigen::Vector2d>& points) {
    centre_ = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : points) centre_ += p;
    centre_ /= static_cast<double>(points.size());
    points_.reserve(points.size());
    Eigen::Vector2d lo =
        Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (const Eigen::Vector2d& p : points) {
      points_.push_back(p - centre_);
      lo = lo.cwiseMin(points_.back());
      hi = hi.cwiseMax(points_.back());
    }
    const Eigen::Vector2d extent = hi - lo;
    const double n = static_cast<double>(points_.size());
    diagonal_ = extent.norm();
    // The floor keeps cell indices within 1e7 of 0 (coordinates are
    // within 2e6 m of the centre).
    cell_ = std::max({std::sqrt(extent.x() * extent.y() / n),
                      extent.maxCoeff() / n, 1e-7 * extent.maxCoeff(), 1e-9});
    std::vector<std::pair<uint64_t, int>> keyed(points_.size());
    for (int i = 0; i < size(); ++i) keyed[i] = {KeyOf(point(i)), i};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    for (size_t k = 0; k < keyed.size(); ++k) {
      order_[k] = keyed[k].second;
      if (k == 0 || keyed[k].first != keyed[k - 1].first) {
        cells_[keyed[k].first] = {static_cast<int>(k), static_cast<int>(k)};
      }
      cells_[keyed[k].first].second = static_cast<int>(k) + 1;
    }
  }

  const Eigen::Vector2d& centre() const { return centre_; }
  const Eigen::Vector2d& point(int i) const { return points_[i]; }
  int size() const { return static_cast<int>(points_.size()); }

  // Distance from point 'i' to its nearest other point at a distinct
  // place; 0 when every point lies on it.
  double NearestDistance(int i) const {
    const Eigen::Vector2d& p = point(i);
    for (int ring = 1;; ++ring) {
      const double radius = ring * cell_;
      double best = std::numeric_limits<double>::infinity();
      ForEachNear(p, radius, [&](int j) {
        const double d = (point(j) - p).norm();
        if (d > 0.0 && d < best) best = d;
      });
      // Every point within 'radius' was seen: the nearest is exact once
      // it is that close, or once the search covers every point.
      if (best <= radius) return best;
      if (radius > diagonal_) return std::isfinite(best) ? best : 0.0;
    }
  }

  // The 'k' points nearest to point 'i' (itself among them), nearest
  // first, ties by index.
  const std::vector<int>& Nearest(int i, int k) const {
    const Eigen::Vector2d& p = point(i);
    k = std::min(size(), k);
    for (int ring = 1;; ++ring) {
      const double radius = ring * cell_;
      ranked_.clear();
      ForEachNear(p, radius, [&](int j) {
        ranked_.emplace_back((point(j) - p).squaredNorm(), j);
      });
      if (static_cast<int>(ranked_.size()) < k && radius <= diagonal_) {
        continue;
      }
      std::partial_sort(ranked_.begin(), ranked_.begin() + k, ranked_.end());
      if (ranked_[k - 1].first <= radius * radius || radius > diagonal_) break;
    }
    result_.clear();
    for (int j = 0; j < k; ++j) result_.push_back(ranked_[j].second);
    return result_;
  }

  // The points within 'radius' of 'p' (centred), in cell order.
  const std::vector<int>& Within(const Eigen::Vector2d& p,
                                 double radius) const {
    result_.clear();
    const double r2 = radius * radius;
    ForEachNear(p, radius, [&](int j) {
      if ((point(j) - p).squaredNorm() <= r2) result_.push_back(j);
    });
    return result_;
  }

 private:
  int64_t CellIndex(double v) const {
    return static_cast<int64_t>(std::floor(v / cell_));
  }
  uint64_t KeyOf(const Eigen::Vector2d& p) const {
    return internal::CellKey(CellIndex(p.x()), CellIndex(p.y()));
  }

  // Calls 'f' with every point in the cells the square of half side
  // 'radius' around 'p' touches (every point within 'radius' among them).
  template <typename F>
  void ForEachNear(const Eigen::Vector2d& p, double radius, F f) const {
    const int64_t x0 = CellIndex(p.x() - radius),
                  x1 = CellIndex(p.x() + radius);
    const int64_t y0 = CellIndex(p.y() - radius),
                  y1 = CellIndex(p.y() + radius);
    if (static_cast<double>(x1 - x0 + 1) * static_cast<double>(y1 - y0 + 1) >
        static_cast<double>(cells_.size())) {
      for (int j : order_) f(j);  // fewer cells hold points than the square
      return;
    }
    for (int64_t ix = x0; ix <= x1; ++ix) {
      for (int64_t iy = y0; iy <= y1; ++iy) {
        const auto cell = cells_.find(internal::CellKey(ix, iy));
        if (cell == cells_.end()) continue;
        for (int k = cell->second.first; k < cell->second.second; ++k) {
          f(order_[k]);
        }
      }
    }
  }

  Eigen::Vector2d centre_;
  std::vector<Eigen::Vector2d> points_;
  double cell_ = 1.0;
  double diagonal_ = 0.0;
  std::vector<int> order_;  // point indices by cell
  std::unordered_map<uint64_t, std::pair<int, int>> cells_;  // ranges of order_
  // Scratch of the queries (the index is used by one thread).
  mutable std::vector<int> result_;
  mutable std::vector<std::pair<double, int>> ranked_;
};

// The line through a point's neighbourhood: the points within 2.5
// spacings (5 points of a line), then 5, 10... up to 40 until the
// neighbourhood is straight (its spread
// across at most a tenth of that along, in variance). Not 'straight' at a
// corner, in clutter, or where too few points lie near.
struct LocalFit {
  LineFit line;
  double scatter_m = 0.0;  // RMS distance across, unbiased
  bool straight = false;
};

LocalFit FitNeighbourhood(const PointIndex& index, int i, double spacing_m,
                          int min_points) {
  LocalFit local;
  for (double radius = 2.5 * spacing_m; radius <= 40.0 * spacing_m + 1e-12;
       radius *= 2.0) {
    const std::vector<int>& near = index.Within(index.point(i), radius);
    if (static_cast<int>(near.size()) < std::max(min_points, 3)) continue;
    Moments m;
    for (int j : near) m.Add(index.point(j));
    local.line = FitLine(m);
    // n / (n - 2): a line fitted to n points takes two degrees of freedom.
    local.scatter_m =
        std::sqrt(local.line.across_m2 * m.count / (m.count - 2.0));
    if (local.line.across_m2 <= 0.1 * local.line.along_m2) {
      local.straight = true;
      return local;
    }
  }
  return local;
}

// Where the lines of 'p' and 'q' cross, as parameters along each (from a
// and along b - a); false when they cross at less than 'min_angle_rad'.
bool Crossing(const Segment& p, const Segment& q, double min_angle_rad,
              double* tp, double* tq) {
  const Eigen::Vector2d dp = p.b - p.a, dq = q.b - q.a;
  const double cross = dp.x() * dq.y() - dp.y() * dq.x();
  if (std::abs(cross) < std::sin(min_angle_rad) * dp.norm() * dq.norm()) {
    return false;
  }
  const Eigen::Vector2d w = q.a - p.a;
  *tp = (w.x() * dq.y() - w.y() * dq.x()) / cross;
  *tq = (w.x() * dp.y() - w.y() * dp.x()) / cross;
  return true;
}

// Grows the wall seeded at 'seed' over the unassigned points (wall_of < 0)
// within 'tolerance_m' of its line and gap_m[p] of a point p already on
// it, refitting the line as the wall grows. Then keeps the points within
// the tolerance of the final line, in the longest run without a gap along
// it wider than its two points' gap_m (the chord of a curve crosses it twice:
// only one crossing's points are a wall), and grows again from the refitted
// line, until the points settle. 'stamp' marks the members with 'id'.
std::vector<int> GrowWall(const PointIndex& index, int seed,
                          const LineFit& seed_line, double tolerance_m,
                          const std::vector<double>& gap_m,
                          const std::vector<int>& wall_of, int id,
                          std::vector<int>* stamp, LineFit* line) {
  std::vector<int> members = {seed};
  (*stamp)[seed] = id;
  *line = seed_line;
  // Each round refits the line from more points, so a few suffice; the
  // cap only guards against a wall that keeps trading points.
  for (int round = 0; round < 8; ++round) {
    Moments m;
    for (int i : members) m.Add(index.point(i));
    size_t fitted = members.size();
    const size_t before = members.size();
    for (size_t head = 0; head < members.size(); ++head) {
      // A copy: Within returns the index's scratch list.
      const std::vector<int> near =
          index.Within(index.point(members[head]), gap_m[members[head]]);
      for (int j : near) {
        if (wall_of[j] >= 0 || (*stamp)[j] == id) continue;
        if (std::abs(line->Distance(index.point(j))) > tolerance_m) continue;
        (*stamp)[j] = id;
        members.push_back(j);
        m.Add(index.point(j));
      }
      // Refit as the wall grows by a quarter: a line from a dozen noisy
      // points, extrapolated, would turn the wall's far points away.
      if (4 * members.size() >= 5 * fitted && members.size() >= 3) {
        *line = FitLine(m);
        fitted = members.size();
      }
    }
    if (members.size() >= 2) *line = FitLine(m);
    // The points on the final line, by their place along it.
    std::vector<std::pair<double, int>> along;
    along.reserve(members.size());
    for (int i : members) {
      if (std::abs(line->Distance(index.point(i))) <= tolerance_m) {
        along.emplace_back(line->Along(index.point(i)), i);
      }
    }
    std::sort(along.begin(), along.end());
    size_t best_first = 0, best_last = 0, first = 0;
    for (size_t k = 1; k <= along.size(); ++k) {
      if (k == along.size() ||
          along[k].first - along[k - 1].first >
              std::max(gap_m[along[k].second], gap_m[along[k - 1].second])) {
        if (k - first > best_last - best_first) {
          best_first = first;
          best_last = k;
        }
        first = k;
      }
    }
    for (int i : members) (*stamp)[i] = -1;
    std::vector<int> kept;
    kept.reserve(best_last - best_first);
    for (size_t k = best_first; k < best_last; ++k) {
      kept.push_back(along[k].second);
      (*stamp)[along[k].second] = id;
    }
    const bool settled = kept.size() == members.size() && before == kept.size();
    members = std::move(kept);
    if (members.empty() || settled) break;
  }
  if (members.size() >= 2) {
    Moments m;
    for (int i : members) m.Add(index.point(i));
    *line = FitLine(m);
  }
  return members;
}

// A wall found by GrowWall: its points' moments, its line and its extent
// along the line (centred coordinates).
struct Piece {
  Moments moments;
  LineFit line;
  double t_min = 0.0;
  double t_max = 0.0;
  double gap_m = 0.0;  // the median gap_m of its points
  double Length() const { return t_max - t_min; }
  Eigen::Vector2d End(double t) const {
    return line.centroid + t * line.direction;
  }
};

// Merges pieces of one straight wall that growing left apart (a wall
// whose first line, from a dozen noisy points, turned away from its far
// points; a wall a crossing wall took a band of points from): the shorter
// joins the longer when the gap between them along it is at most the
// larger of their gap_m plus twice the tolerance (the band a crossing
// wall takes), and the two are one line: both ends of the shorter within
// 'tolerance_m' of the longer's line, or, for a piece too short for its
// ends to say (its line is a fit of a few points), its centroid within
// half the tolerance and the merged points' RMS distance from their line
// within half the tolerance (1.5 sigma). Chords of a curve stay apart:
// the next chord's far end leaves the line by several tolerances, and the
// two bulge by more together. Longest first, until none merges.
void MergeCollinear(std::vector<Piece>* pieces, double tolerance_m) {
  bool changed = true;
  while (changed) {
    changed = false;
    std::stable_sort(
        pieces->begin(), pieces->end(),
        [](const Piece& a, const Piece& b) { return a.Length() > b.Length(); });
    std::vector<bool> alive(pieces->size(), true);
    for (size_t i = 0; i < pieces->size(); ++i) {
      if (!alive[i]) continue;
      Piece& large = (*pieces)[i];
      for (size_t j = i + 1; j < pieces->size(); ++j) {
        if (!alive[j]) continue;
        const Piece& small = (*pieces)[j];
        const Eigen::Vector2d a = small.End(small.t_min);
        const Eigen::Vector2d b = small.End(small.t_max);
        const double ta = large.line.Along(a), tb = large.line.Along(b);
        const double gap = std::max(std::min(ta, tb) - large.t_max,
                                    large.t_min - std::max(ta, tb));
        if (gap > std::max(large.gap_m, small.gap_m) + 2.0 * tolerance_m) {
          continue;
        }
        const bool ends_on_line =
            std::abs(large.line.Distance(a)) <= tolerance_m &&
            std::abs(large.line.Distance(b)) <= tolerance_m;
        if (!ends_on_line) {
          Moments merged = large.moments;
          merged += small.moments;
          const Eigen::Vector2d centroid =
              small.moments.sum / small.moments.count;
          if (std::abs(large.line.Distance(centroid)) > 0.5 * tolerance_m ||
              std::sqrt(FitLine(merged).across_m2) > 0.5 * tolerance_m) {
            continue;
          }
        }
        const Eigen::Vector2d ends[4] = {large.End(large.t_min),
                                         large.End(large.t_max), a, b};
        large.gap_m = std::max(large.gap_m, small.gap_m);
        large.moments += small.moments;
        large.line = FitLine(large.moments);
        large.t_min = std::numeric_limits<double>::infinity();
        large.t_max = -large.t_min;
        for (const Eigen::Vector2d& e : ends) {
          large.t_min = std::min(large.t_min, large.line.Along(e));
          large.t_max = std::max(large.t_max, large.line.Along(e));
        }
        alive[j] = false;
        changed = true;
      }
    }
    size_t kept = 0;
    for (size_t i = 0; i < pieces->size(); ++i) {
      if (alive[i]) (*pieces)[kept++] = (*pieces)[i];
    }
    pieces->resize(kept);
  }
}

// JoinCorners with a reach of its own for each wall: a corner joins walls
// i and j within the larger of reach_m[i] and reach_m[j].
int JoinCornersWithin(std::vector<Segment>* walls,
                      const std::vector<double>& reach_m,
                      double min_angle_rad) {
  CHECK_EQ(walls->size(), reach_m.size());
  int joined = 0;
  for (size_t i = 0; i < walls->size(); ++i) {
    for (int end = 0; end < 2; ++end) {
      Segment& s = (*walls)[i];
      const double length = s.Length();
      if (!(length > 0.0)) continue;
      int best = -1;
      double best_distance = std::numeric_limits<double>::infinity();
      double best_tq = 0.0;
      Eigen::Vector2d best_point = Eigen::Vector2d::Zero();
      for (size_t j = 0; j < walls->size(); ++j) {
        if (j == i) continue;
        const Segment& q = (*walls)[j];
        const double q_length = q.Length();
        if (!(q_length > 0.0)) continue;
        double tp = 0.0, tq = 0.0;
        if (!Crossing(s, q, min_angle_rad, &tp, &tq)) continue;
        const double reach = std::max(reach_m[i], reach_m[j]);
        // The crossing must be near this end (not past the other end) and
        // on the other wall or within reach of its ends.
        const double along = (end == 0 ? -tp : tp - 1.0) * length;
        if (std::abs(along) >= std::min(best_distance, reach) ||
            (end == 0 ? tp : 1 - tp) > 0.5) {
          continue;
        }
        if (tq < -reach / q_length || tq > 1.0 + reach / q_length) {
          continue;
        }
        best = static_cast<int>(j);
        best_distance = std::abs(along);
        best_tq = tq;
        best_point = s.a + tp * (s.b - s.a);
      }
      if (best < 0) continue;
      Eigen::Vector2d& moved = end == 0 ? s.a : s.b;
      if ((moved - best_point).norm() > 1e-9) ++joined;
      moved = best_point;
      // The other wall stops short of the corner: extend it there.
      Segment& q = (*walls)[best];
      if (best_tq < 0.0) q.a = best_point;
      if (best_tq > 1.0) q.b = best_point;
    }
  }
  return joined;
}

// The spacing near each point ('spacing') and the gap a wall may bridge
// there ('gap'); sets s->spacing_m and s->max_gap_m. False when every point
// is at one place.
bool MeasureSpacing(const PointIndex& index, const PointMapOptions& options,
                    PointMapStats* s, std::vector<double>* spacing,
                    std::vector<double>* gap) {
  const int n = index.size();
  std::vector<double> nearest_of(n), nearest;
  nearest.reserve(n);
  for (int i = 0; i < n; ++i) {
    nearest_of[i] = index.NearestDistance(i);
    if (nearest_of[i] > 0.0) nearest.push_back(nearest_of[i]);
  }
  if (nearest.empty()) return false;  // every point at one place
  s->spacing_m = UpperMedian(nearest);
  // The spacing near each point: the median nearest-neighbour distance of
  // its 8 nearest points, or the median of all if that is larger. A cloud of
  // many sweeps is dense where the robot went often and sparse on walls it saw
  // from afar; one spacing for all would leave the sparse walls unconnected.
  spacing->assign(n, 0.0);
  gap->assign(n, 0.0);
  std::vector<double> around;
  for (int i = 0; i < n; ++i) {
    around.clear();
    for (int j : index.Nearest(i, 8)) {
      if (nearest_of[j] > 0.0) around.push_back(nearest_of[j]);
    }
    // Never below the median: only sparse places need wider reaches, and
    // a dense place's own estimate would be noisy.
    (*spacing)[i] = around.empty()
                        ? s->spacing_m
                        : std::max(s->spacing_m, UpperMedian(around));
    (*gap)[i] =
        options.max_gap_m > 0.0 ? options.max_gap_m : 4.0 * (*spacing)[i];
  }
  s->max_gap_m = UpperMedian(*gap);
  return true;
}

// Seeds: the straightest neighbourhoods first, so that a wall starts in
// its middle, not at a corner. 'local' holds the fits of every stride-th
// point.
std::vector<int> SeedOrder(const std::vector<LocalFit>& local, int n,
                           int stride) {
  std::vector<int> order;
  for (int i = 0; i < n; i += stride) {
    if (local[i / stride].straight) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return local[a / stride].scatter_m < local[b / stride].scatter_m;
  });
  return order;
}

// Grows a wall from each seed of 'order' that no earlier wall took, and
// keeps those of at least 'min_points' points and some length; adds the
// points they explain to 'explained'.
std::vector<Piece> GrowPieces(const PointIndex& index,
                              const std::vector<int>& order,
                              const std::vector<LocalFit>& local, int stride,
                              const std::vector<double>& gap,
                              double tolerance_m, int min_points,
                              int* explained) {
  const int n = index.size();
  std::vector<int> wall_of(n, -1), stamp(n, -1);
  std::vector<Piece> pieces;
  for (int seed : order) {
    if (wall_of[seed] >= 0) continue;
    Piece piece;
    const std::vector<int> members =
        GrowWall(index, seed, local[seed / stride].line, tolerance_m, gap,
                 wall_of, seed, &stamp, &piece.line);
    if (static_cast<int>(members.size()) < min_points) continue;
    piece.t_min = std::numeric_limits<double>::infinity();
    piece.t_max = -piece.t_min;
    for (int i : members) {
      const double t = piece.line.Along(index.point(i));
      piece.t_min = std::min(piece.t_min, t);
      piece.t_max = std::max(piece.t_max, t);
      piece.moments.Add(index.point(i));
    }
    if (!(piece.t_max > piece.t_min)) continue;
    std::vector<double> gaps;
    for (int i : members) gaps.push_back(gap[i]);
    piece.gap_m = UpperMedian(gaps);
    for (int i : members) wall_of[i] = static_cast<int>(pieces.size());
    *explained += static_cast<int>(members.size());
    pieces.push_back(piece);
  }
  return pieces;
}

// The walls of 'pieces' in the points' own frame, their ends joined at the
// corners within each piece's gap; sets s->joined_corners.
std::vector<Segment> WallsOfPieces(const std::vector<Piece>& pieces,
                                   const PointIndex& index,
                                   const PointMapOptions& options,
                                   PointMapStats* s) {
  std::vector<Segment> walls;
  std::vector<double> reach;
  for (const Piece& p : pieces) {
    reach.push_back(p.gap_m);
    const Eigen::Vector2d origin = index.centre() + p.line.centroid;
    walls.push_back({origin + p.t_min * p.line.direction,
                     origin + p.t_max * p.line.direction});
  }
  s->joined_corners =
      JoinCornersWithin(&walls, reach, options.min_join_angle_rad);
  walls.erase(
      std::remove_if(walls.begin(), walls.end(),
                     [](const Segment& w) { return !(w.Length() > 0); }),
      walls.end());
  return walls;
}

}  // namespace

bool PointMapOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(tolerance_m >= 0.0)) return fail("tolerance_m must be >= 0");
  if (!(max_gap_m >= 0.0)) return fail("max_gap_m must be >= 0");
  if (min_points < 2) return fail("min_points must be >= 2");
  if (neighbours < 3) return fail("neighbours must be >= 3");
  if (!(min_join_angle_rad > 0.0 && min_join_angle_rad <= M_PI / 2)) {
    return fail("min_join_angle_rad must be in (0, pi/2]");
  }
  return true;
}

std::vector<Segment> WallsFromPoints(const std::vector<Eigen::Vector2d>& points,
                                     const PointMapOptions& options,
                                     PointMapStats* stats) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  for (const Eigen::Vector2d& p : points) CHECK(p.allFinite());
  PointMapStats local_stats;
  PointMapStats& s = stats != nullptr ? *stats : local_stats;
  s = PointMapStats();
  s.points = static_cast<int>(points.size());
  s.unexplained_points = s.points;
  std::vector<Segment> walls;
  if (static_cast<int>(points.size()) < options.min_points) return walls;

  const PointIndex index(points);
  const int n = index.size();
  std::vector<double> spacing, gap;
  if (!MeasureSpacing(index, options, &s, &spacing, &gap)) return walls;

  // Local fits of every point up to kMaxSeeds, then of every stride-th:
  // they seed the walls and measure the scatter, and a wall of a dense
  // cloud has many candidate seeds.
  constexpr int kMaxSeeds = 20000;
  const int stride = (n + kMaxSeeds - 1) / kMaxSeeds;
  std::vector<LocalFit> local((n + stride - 1) / stride);  // of i * stride
  std::vector<double> scatter;
  for (int i = 0; i < n; i += stride) {
    LocalFit& fit = local[i / stride];
    fit = FitNeighbourhood(index, i, spacing[i], options.min_points);
    if (fit.straight) scatter.push_back(fit.scatter_m);
  }
  if (scatter.empty()) return walls;  // no straight neighbourhood anywhere
  s.tolerance_m = options.tolerance_m > 0.0
                      ? options.tolerance_m
                      : std::max(3.0 * UpperMedian(scatter), 0.1 * s.spacing_m);

  int explained = 0;
  std::vector<Piece> pieces =
      GrowPieces(index, SeedOrder(local, n, stride), local, stride, gap,
                 s.tolerance_m, options.min_points, &explained);
  MergeCollinear(&pieces, s.tolerance_m);
  walls = WallsOfPieces(pieces, index, options, &s);
  s.walls = static_cast<int>(walls.size());
  s.unexplained_points = n - explained;
  return walls;
}

int JoinCorners(std::vector<Segment>* walls, double reach_m,
                double min_angle_rad) {
  return JoinCornersWithin(walls, std::vector<double>(walls->size(), reach_m),
                           min_angle_rad);
}

}  // namespace lrfcal
