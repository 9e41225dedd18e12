#include "experiments/field_map.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/error.h"
#include "core/internal/map_points.h"
#include "experiments/experiment.h"

namespace lrfcal {
namespace {

// A wall being merged: the moments of all its points, the end points of its
// pieces (its extent is their span along the refitted line), the side it
// was seen from and by which sweeps.
struct Wall {
  internal::LineMoments moments;
  std::vector<Eigen::Vector2d> ends;
  std::vector<int> sweeps;                              // sorted, distinct
  Eigen::Vector2d viewpoint = Eigen::Vector2d::Zero();  // of its first piece
  // Refitted by Refit():
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d(1, 0);
  double t_min = 0.0;  // extent along 'direction' from 'centroid'
  double t_max = 0.0;
  bool alive = true;

  Eigen::Vector2d Normal() const {
    return Eigen::Vector2d(-direction.y(), direction.x());
  }
  Eigen::Vector2d A() const { return centroid + t_min * direction; }
  Eigen::Vector2d B() const { return centroid + t_max * direction; }
  double Length() const { return t_max - t_min; }
  double Offset(const Eigen::Vector2d& p) const {
    return std::abs(Normal().dot(p - centroid));
  }
  // Which side of the wall 'p' is on: +1 or -1 (0 on it).
  int Side(const Eigen::Vector2d& p) const {
    const double s = Normal().dot(p - centroid);
    return (s > 0.0) - (s < 0.0);
  }
};

// Total least squares line of the moments: the principal axis of the
// scatter, through the centroid; the extent spans the pieces' ends.
void Refit(Wall* w) {
  w->centroid = w->moments.Centroid();
  const Eigen::Matrix2d scatter = w->moments.Covariance();
  const double axis =
      0.5 * std::atan2(2.0 * scatter(0, 1), scatter(0, 0) - scatter(1, 1));
  w->direction = Eigen::Vector2d(std::cos(axis), std::sin(axis));
  w->t_min = std::numeric_limits<double>::infinity();
  w->t_max = -w->t_min;
  for (const Eigen::Vector2d& e : w->ends) {
    const double t = w->direction.dot(e - w->centroid);
    w->t_min = std::min(w->t_min, t);
    w->t_max = std::max(w->t_max, t);
  }
}

Wall WallOf(const WallPiece& piece) {
  Wall w;
  w.moments = piece.moments;
  w.ends = {piece.a, piece.b};
  w.sweeps = {piece.sweep};
  w.viewpoint = piece.viewpoint;
  Refit(&w);
  return w;
}

// Whether 'small' may join 'large' (the longer): FieldMapOptions' merge
// test.
bool Mergeable(const Wall& large, const Wall& small,
               const FieldMapOptions& options) {
  const double cos_angle = std::abs(large.direction.dot(small.direction));
  if (cos_angle < std::cos(options.merge_angle_rad)) return false;
  const Eigen::Vector2d a = small.A(), b = small.B();
  if (std::max(large.Offset(a), large.Offset(b)) > options.merge_offset_m) {
    return false;
  }
  const double ta = large.direction.dot(a - large.centroid);
  const double tb = large.direction.dot(b - large.centroid);
  const double gap =
      std::max(std::min(ta, tb) - large.t_max, large.t_min - std::max(ta, tb));
  if (gap > options.merge_gap_m) return false;
  // Seen from the same side: the two faces of a thin partition stay two.
  return large.Side(large.viewpoint) * large.Side(small.viewpoint) > 0;
}

void Absorb(Wall* into, Wall* from) {
  into->moments += from->moments;
  into->ends.insert(into->ends.end(), from->ends.begin(), from->ends.end());
  std::vector<int> sweeps;
  std::set_union(into->sweeps.begin(), into->sweeps.end(), from->sweeps.begin(),
                 from->sweeps.end(), std::back_inserter(sweeps));
  into->sweeps = std::move(sweeps);
  Refit(into);
  from->alive = false;
}

// Greedy merging of every pair of walls that qualifies, the longer
// absorbing the shorter, until none does. Walls are visited longest first
// so that short pieces join the well-fitted long walls.
void MergeWalls(std::vector<Wall>* walls, const FieldMapOptions& options) {
  bool changed = true;
  while (changed) {
    changed = false;
    std::vector<int> order(walls->size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int i, int j) {
      return (*walls)[i].Length() > (*walls)[j].Length();
    });
    for (size_t oi = 0; oi < order.size(); ++oi) {
      Wall& large = (*walls)[order[oi]];
      if (!large.alive) continue;
      // Merging grows 'large': keep absorbing until nothing more fits.
      bool grew = true;
      while (grew) {
        grew = false;
        const double reach = options.merge_gap_m + options.merge_offset_m;
        const Eigen::Vector2d lo =
            large.A().cwiseMin(large.B()) - Eigen::Vector2d::Constant(reach);
        const Eigen::Vector2d hi =
            large.A().cwiseMax(large.B()) + Eigen::Vector2d::Constant(reach);
        for (size_t oj = oi + 1; oj < order.size(); ++oj) {
          Wall& small = (*walls)[order[oj]];
          if (!small.alive) continue;
          const Eigen::Vector2d sa = small.A(), sb = small.B();
          if (sa.cwiseMax(sb).x() < lo.x() || sa.cwiseMin(sb).x() > hi.x() ||
              sa.cwiseMax(sb).y() < lo.y() || sa.cwiseMin(sb).y() > hi.y()) {
            continue;
          }
          if (!Mergeable(large, small, options)) continue;
          Absorb(&large, &small);
          grew = changed = true;
        }
      }
    }
    walls->erase(std::remove_if(walls->begin(), walls->end(),
                                [](const Wall& w) { return !w.alive; }),
                 walls->end());
  }
}

}  // namespace

FeatureOptions FieldMapOptions::MapFeatureOptions() {
  FeatureOptions features = FeatureOptions::Field();
  features.merge_slope_rad = 3.0 * M_PI / 180.0;
  return features;
}

bool FieldMapOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!features.IsValid(error)) return false;
  if (!(max_range_m > 0.0)) return fail("max_range_m must be positive");
  if (!(max_incidence_rad > 0.0 && max_incidence_rad <= M_PI / 2)) {
    return fail("max_incidence_rad must be in (0, pi/2]");
  }
  if (!(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0)) {
    return fail("min_inlier_fraction must be in [0, 1]");
  }
  if (!(min_piece_length_m >= 0.0)) {
    return fail("min_piece_length_m must be >= 0");
  }
  if (!(merge_angle_rad > 0.0 && merge_angle_rad < M_PI / 2)) {
    return fail("merge_angle_rad must be in (0, pi/2)");
  }
  if (!(merge_offset_m > 0.0)) return fail("merge_offset_m must be positive");
  if (!(merge_gap_m >= 0.0)) return fail("merge_gap_m must be >= 0");
  if (min_sweeps < 1) return fail("min_sweeps must be >= 1");
  if (!(min_wall_length_m >= 0.0)) {
    return fail("min_wall_length_m must be >= 0");
  }
  if (!(corner_join_m >= 0.0)) return fail("corner_join_m must be >= 0");
  if (!(min_corner_angle_rad > 0.0 && min_corner_angle_rad <= M_PI / 2)) {
    return fail("min_corner_angle_rad must be in (0, pi/2]");
  }
  return true;
}

std::vector<WallPiece> ExtractWallPieces(const Scan& scan,
                                         const Pose2& T_world_laser, int sweep,
                                         const FieldMapOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!Scan::IsValidRange(r) || !(r <= options.max_range_m)) continue;
    points.emplace_back(r * std::cos(scan.angles_rad[i]),
                        r * std::sin(scan.angles_rad[i]));
  }
  std::vector<WallPiece> pieces;
  if (points.size() < 2) return pieces;
  const ScanFeatures features = ExtractFeatures(points, options.features);
  const double inlier_m = options.features.split_threshold_m;
  const double min_cos_incidence = std::cos(options.max_incidence_rad);
  for (const LineSegment& s : features.segments) {
    // Sensor frame: the line's normal points away from the sensor, so a
    // point's incidence is the angle between its beam and that normal.
    const Eigen::Vector2d direction(-s.line.normal.y(), s.line.normal.x());
    int seen = 0, kept = 0;  // within the incidence; and near the line
    double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
    WallPiece piece;
    for (int k = s.first; k <= s.last; ++k) {
      const Eigen::Vector2d& p = points[k];
      if (s.line.normal.dot(p) < min_cos_incidence * p.norm()) continue;
      ++seen;
      if (std::abs(s.line.Distance(p)) > inlier_m) continue;
      ++kept;
      const double t = direction.dot(p);
      t_min = std::min(t_min, t);
      t_max = std::max(t_max, t);
      const Eigen::Vector2d q = T_world_laser * p;
      piece.moments.Add(q);
    }
    if (kept < options.features.min_segment_points ||
        kept < options.min_inlier_fraction * seen ||
        t_max - t_min < options.min_piece_length_m) {
      continue;
    }
    // The ends: the kept points' span, on the line.
    const Eigen::Vector2d foot = s.line.offset * s.line.normal;
    piece.a = T_world_laser * (foot + t_min * direction);
    piece.b = T_world_laser * (foot + t_max * direction);
    piece.viewpoint = T_world_laser.translation();
    piece.sweep = sweep;
    pieces.push_back(piece);
  }
  return pieces;
}

Map MergeWallPieces(const std::vector<WallPiece>& pieces,
                    const FieldMapOptions& options, FieldMapStats* stats) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  std::vector<Wall> walls;
  walls.reserve(pieces.size());
  for (const WallPiece& p : pieces) walls.push_back(WallOf(p));
  MergeWalls(&walls, options);
  std::vector<Segment> segments;
  int dropped = 0;
  for (const Wall& w : walls) {
    if (static_cast<int>(w.sweeps.size()) < options.min_sweeps ||
        w.Length() < options.min_wall_length_m) {
      ++dropped;
      continue;
    }
    segments.push_back({w.A(), w.B()});
  }
  const int joined = JoinCorners(&segments, options.corner_join_m,
                                 options.min_corner_angle_rad);
  // Joining may leave a wall of zero length (both ends at one corner).
  segments.erase(
      std::remove_if(segments.begin(), segments.end(),
                     [](const Segment& s) { return !(s.Length() > 1e-6); }),
      segments.end());
  if (stats != nullptr) {
    stats->pieces = static_cast<int>(pieces.size());
    stats->merged_walls = static_cast<int>(walls.size());
    stats->dropped_walls = dropped;
    stats->joined_corners = joined;
  }
  return Map(std::move(segments));
}

Map MakeFieldMap(const Scans& scans, const std::vector<Pose2>& T_world_laser,
                 const std::vector<bool>& use, const FieldMapOptions& options,
                 FieldMapStats* stats) {
  CHECK_EQ(scans.size(), T_world_laser.size());
  CHECK(use.empty() || use.size() == scans.size());
  std::vector<WallPiece> pieces;
  for (size_t i = 0; i < scans.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const std::vector<WallPiece> p = ExtractWallPieces(
        scans[i], T_world_laser[i], static_cast<int>(i), options);
    pieces.insert(pieces.end(), p.begin(), p.end());
  }
  return MergeWallPieces(pieces, options, stats);
}

std::vector<bool> RevisitSweeps(const std::vector<double>& timestamps_s,
                                const std::vector<Pose2>& poses, int test,
                                const RevisitOptions& options) {
  const int n = static_cast<int>(poses.size());
  CHECK_EQ(timestamps_s.size(), poses.size());
  CHECK(test >= 0 && test < n) << "test sweep " << test;
  std::vector<bool> use(n);
  for (int j = 0; j < n; ++j) {
    use[j] = std::abs(timestamps_s[j] - timestamps_s[test]) >
             options.min_separation_s;
  }
  const Eigen::Vector2d at = poses[test].translation();
  auto near = [&](int j) {
    return (poses[j].translation() - at).norm() <= options.visit_radius_m;
  };
  for (int j = test; j >= 0 && near(j); --j) use[j] = false;
  for (int j = test; j < n && near(j); ++j) use[j] = false;
  return use;
}

std::vector<std::optional<Pose2>> OdometryBeforeSweeps(const std::string& path,
                                                       const CarmenLog& log) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open CARMEN log");
  std::vector<std::optional<Pose2>> guesses(log.lines.size());
  std::optional<Pose2> last;
  size_t next = 0;  // the next sweep, by its line
  std::string text;
  for (int line = 1; std::getline(in, text) && next < log.lines.size();
       ++line) {
    if (line == log.lines[next]) {
      guesses[next++] = last;
      last.reset();
      continue;
    }
    if (text.compare(0, 5, "ODOM ") != 0) continue;
    std::istringstream fields(text.substr(5));
    double x = 0.0, y = 0.0, theta = 0.0;
    if (!(fields >> x >> y >> theta) || !std::isfinite(x) ||
        !std::isfinite(y) || !std::isfinite(theta)) {
      throw InputError(path, line, "ODOM needs a finite x, y and theta");
    }
    last = Pose2(x, y, theta);
  }
  return guesses;
}

double ExplainedFraction(const Scan& scan, const Pose2& pose,
                         const MapIndex& index, double within_m) {
  int valid = 0, explained = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!Scan::IsValidRange(r) || !std::isfinite(r)) continue;
    ++valid;
    const Eigen::Vector2d p =
        pose * Eigen::Vector2d(r * std::cos(scan.angles_rad[i]),
                               r * std::sin(scan.angles_rad[i]));
    explained += index.NearestOnSegments(p).distance <= within_m;
  }
  return valid > 0 ? static_cast<double>(explained) / valid : 0.0;
}

std::string Optional(const std::optional<double>& v, double scale) {
  return v ? Format("%.4f", *v * scale) : std::string();
}

std::string MapCsv(const Map& map, const std::string& comment) {
  std::string text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) {
    text += "# " + line + "\n";
  }
  text += "x1,y1,x2,y2\n";
  char row[128];
  for (const Segment& s : map.segments()) {
    std::snprintf(row, sizeof(row), "%.3f,%.3f,%.3f,%.3f\n", s.a.x(), s.a.y(),
                  s.b.x(), s.b.y());
    text += row;
  }
  return text;
}

}  // namespace lrfcal
