#include "features/internal/features.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "core/internal/cell_key.h"
#include "core/internal/line_fit.h"
#include "core/internal/statistics.h"

namespace lrfcal {

using internal::kMadToStd;
using internal::Median;
namespace {

constexpr double kDegree = M_PI / 180.0;

// Tukey's bisquare tuning constant: 95% efficiency at the normal.
constexpr double kBisquareC = 4.685;
// Floor of the robust scale in the bisquare refit: noise-free (or rounded to
// 1 mm) points have a MAD near zero, and a zero scale would weigh nothing.
constexpr double kMinRobustScaleM = 1e-3;
constexpr int kMaxIrlsIterations = 50;

// DCC's second rule looks this many distances to either side.
constexpr int kJumpWindow = 2;

// Two map end points closer than this are one corner.
constexpr double kMapVertexToleranceM = 1e-3;

// Weighted total least squares over 'n' points from 'p' (weights 'w', or all
// 1 when null): the line through the weighted centroid along the principal
// axis of the weighted scatter.
Line FitWeighted(const Eigen::Vector2d* p, int n, const double* w) {
  double sum_w = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const double wi = w == nullptr ? 1.0 : w[i];
    sum_w += wi;
    centroid += wi * p[i];
  }
  CHECK_GT(sum_w, 0.0);
  centroid /= sum_w;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double wi = w == nullptr ? 1.0 : w[i];
    const Eigen::Vector2d d = p[i] - centroid;
    sxx += wi * d.x() * d.x();
    sxy += wi * d.x() * d.y();
    syy += wi * d.y() * d.y();
  }
  // Principal axis of the 2x2 scatter in closed form; the normal is
  // perpendicular to it.
  const double axis = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  Line line;
  line.normal = Eigen::Vector2d(-std::sin(axis), std::cos(axis));
  line.offset = line.normal.dot(centroid);
  if (line.offset < 0.0) {
    line.normal = -line.normal;
    line.offset = -line.offset;
  }
  return line;
}

// 1.4826 x the median absolute residual of 'line' over 'n' points.
double RobustScale(const Eigen::Vector2d* p, int n, const Line& line) {
  std::vector<double> residuals(n);
  for (int i = 0; i < n; ++i) residuals[i] = std::abs(line.Distance(p[i]));
  return kMadToStd * Median(std::move(residuals));
}

// IRLS with Tukey's bisquare weights from the OLS line, the scale graduated
// from that of the OLS residuals (MAD) down to 'scale_m' (halving each
// step), then iterated to convergence at 'scale_m'.
Line FitBisquare(const Eigen::Vector2d* p, int n, double scale_m) {
  CHECK_GE(n, 2);
  CHECK_GT(scale_m, 0.0);
  Line line = FitWeighted(p, n, nullptr);
  double scale = std::max(scale_m, RobustScale(p, n, line));
  std::vector<double> w(n);
  for (int iteration = 0; iteration < kMaxIrlsIterations; ++iteration) {
    const double c = kBisquareC * scale;
    double sum_w = 0.0;
    int support = 0;
    for (int i = 0; i < n; ++i) {
      const double u = line.Distance(p[i]) / c;
      w[i] = std::abs(u) < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
      sum_w += w[i];
      if (w[i] > 0.0) ++support;
    }
    if (support < 2 || !(sum_w > 0.0)) break;  // keep the last good line
    const Line next = FitWeighted(p, n, w.data());
    const bool at_final_scale = scale <= scale_m;
    const bool converged =
        std::abs(next.normal.dot(line.normal)) > 1.0 - 1e-14 &&
        std::abs(next.offset - line.offset) < 1e-9 * (1.0 + line.offset);
    line = next;
    if (at_final_scale && converged) break;
    scale = std::max(scale_m, 0.5 * scale);
  }
  return line;
}

Eigen::Vector2d Project(const Line& line, const Eigen::Vector2d& p) {
  return p - line.Distance(p) * line.normal;
}

// The angle in [0, pi/2] between two undirected lines.
double AngleBetweenLines(const Line& l1, const Line& l2) {
  const Eigen::Vector2d& n1 = l1.normal;
  const Eigen::Vector2d& n2 = l2.normal;
  return std::atan2(std::abs(n1.x() * n2.y() - n1.y() * n2.x()),
                    std::abs(n1.dot(n2)));
}

struct Piece {
  int first;
  int last;
};

int Size(const Piece& piece) { return piece.last - piece.first + 1; }

// Running sums of the moments of points, for the total least squares cost of
// any range in O(1) (LineMoments::LineCost).
using Moments = internal::LineMoments;

// The split of 'n' points into [0, k] and [k + 1, n - 1] (each side at least
// 2 points when n >= 4) with the least total line cost; returns k.
int BestTwoLineSplit(const Eigen::Vector2d* p, int n) {
  DCHECK_GE(n, 2);
  // Centred on the first point: the sums of squares stay small.
  std::vector<Moments> prefix(n + 1);  // prefix[i]: points [0, i)
  for (int i = 0; i < n; ++i) {
    prefix[i + 1] = prefix[i];
    prefix[i + 1].Add(p[i] - p[0]);
  }
  const int min_side = n >= 4 ? 2 : 1;
  int best_k = min_side - 1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int k = min_side - 1; k <= n - 1 - min_side; ++k) {
    const double cost =
        prefix[k + 1].LineCost() + (prefix[n] - prefix[k + 1]).LineCost();
    if (cost < best_cost) {
      best_cost = cost;
      best_k = k;
    }
  }
  return best_k;
}

// Split phase of split and merge (Nguyen et al. 2007) on the cluster
// [first, last]: appends the pieces, in scan order, that pass the split test.
void Split(const std::vector<Eigen::Vector2d>& points, int first, int last,
           const FeatureOptions& options, std::vector<Piece>* pieces) {
  std::vector<Piece> stack = {{first, last}};
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    const int n = Size(piece);
    if (n < options.min_segment_points) continue;  // dropped
    const Eigen::Vector2d* p = points.data() + piece.first;
    // The paper's test: the farthest point from the least squares line.
    const Line line = FitWeighted(p, n, nullptr);
    double farthest = 0.0;
    for (int i = 0; i < n; ++i) {
      farthest = std::max(farthest, std::abs(line.Distance(p[i])));
    }
    if (farthest <= options.split_threshold_m) {
      pieces->push_back(piece);
      continue;
    }
    // Where to split: the point farthest from the least squares line can
    // be the far end of a short arm, which would peel the arm off one point
    // at a time, and the apex farthest from the chord (iterative end point
    // fit) drifts with the noise near a corner. So: the break that best
    // explains the piece as two lines, least total squared distance.
    const int split = BestTwoLineSplit(p, n);
    const int k = piece.first + split;  // last point of the left piece
    // Right first: the stack pops the left piece next, keeping scan order.
    stack.push_back({k + 1, piece.last});
    stack.push_back({piece.first, k});
  }
}

// The points of the cluster [first, last] that Split dropped with pieces
// too small to keep go back to an adjacent piece whose line they fit (within
// 'threshold_m', and closer to it than to the piece on the other side):
// near a corner the split can cut off a few points of one wall, and they
// carry the segment's end point. Scanning outwards from each piece, the
// first point that does not fit stops it. Lines are those of the pieces as
// split.
void Reclaim(const std::vector<Eigen::Vector2d>& points, int first, int last,
             double threshold_m, std::vector<Piece>* pieces) {
  const int num_pieces = static_cast<int>(pieces->size());
  if (num_pieces == 0) return;
  std::vector<Line> lines;
  lines.reserve(num_pieces);
  for (const Piece& piece : *pieces) {
    lines.push_back(
        FitWeighted(points.data() + piece.first, Size(piece), nullptr));
  }
  auto distance = [&points, &lines](int piece, int i) {
    return std::abs(lines[piece].Distance(points[i]));
  };
  for (int k = 0; k < num_pieces; ++k) {
    Piece& piece = (*pieces)[k];
    // Forward into the gap before the next piece (or the cluster's end).
    const int end = k + 1 < num_pieces ? (*pieces)[k + 1].first - 1 : last;
    while (piece.last < end) {
      const int i = piece.last + 1;
      const double d = distance(k, i);
      if (d > threshold_m || (k + 1 < num_pieces && distance(k + 1, i) < d)) {
        break;
      }
      piece.last = i;
    }
    // Backward into what is left of the gap after the previous piece.
    const int begin = k > 0 ? (*pieces)[k - 1].last + 1 : first;
    while (piece.first > begin) {
      const int i = piece.first - 1;
      const double d = distance(k, i);
      if (d > threshold_m || (k > 0 && distance(k - 1, i) < d)) break;
      piece.first = i;
    }
  }
}

Line RobustFit(const std::vector<Eigen::Vector2d>& points, const Piece& piece) {
  const Eigen::Vector2d* p = points.data() + piece.first;
  const int n = Size(piece);
  const Line ols = FitWeighted(p, n, nullptr);
  return FitBisquare(p, n, std::max(kMinRobustScaleM, RobustScale(p, n, ols)));
}

LineSegment MakeSegment(const std::vector<Eigen::Vector2d>& points,
                        const Piece& piece, const Line& line) {
  LineSegment segment;
  segment.first = piece.first;
  segment.last = piece.last;
  segment.line = line;
  segment.a = Project(line, points[piece.first]);
  segment.b = Project(line, points[piece.last]);
  double sum_squares = 0.0;
  for (int i = piece.first; i <= piece.last; ++i) {
    const double r = line.Distance(points[i]);
    sum_squares += r * r;
  }
  segment.rms_m = std::sqrt(sum_squares / Size(piece));
  return segment;
}

// Merge phase: neighbouring segments (consecutive in scan order, across
// cluster boundaries) with similar directions and close facing end points
// become one, refitted robustly; repeated until nothing merges.
std::vector<LineSegment> Merge(const std::vector<Eigen::Vector2d>& points,
                               std::vector<LineSegment> segments,
                               const FeatureOptions& options) {
  bool merged_any = true;
  while (merged_any && segments.size() > 1) {
    merged_any = false;
    std::vector<LineSegment> out;
    out.push_back(segments.front());
    for (size_t i = 1; i < segments.size(); ++i) {
      LineSegment& current = out.back();
      const LineSegment& next = segments[i];
      if (AngleBetweenLines(current.line, next.line) <
              options.merge_slope_rad &&
          (current.b - next.a).norm() < options.merge_proximity_m) {
        const Piece piece{current.first, next.last};
        current = MakeSegment(points, piece, RobustFit(points, piece));
        merged_any = true;
      } else {
        out.push_back(next);
      }
    }
    segments = std::move(out);
  }
  return segments;
}

// The unit direction of 'line' pointing from 'from' towards 'to'.
Eigen::Vector2d DirectionAlong(const Line& line, const Eigen::Vector2d& from,
                               const Eigen::Vector2d& to) {
  const Eigen::Vector2d tangent(-line.normal.y(), line.normal.x());
  return tangent.dot(to - from) >= 0.0 ? tangent : Eigen::Vector2d(-tangent);
}

}  // namespace

FeatureOptions FeatureOptions::Simulation() {
  FeatureOptions options;
  options.merge_proximity_m = 0.5;
  options.merge_slope_rad = 5.0 * kDegree;
  options.cluster_threshold_m = 1.0;
  options.split_threshold_m = 0.5;
  // "Close enough" extremes (§3.5.1) for a vertex: the proximity threshold.
  options.vertex_max_gap_m = options.merge_proximity_m;
  return options;
}

FeatureOptions FeatureOptions::Field() {
  FeatureOptions options;
  options.merge_proximity_m = 0.1;
  options.merge_slope_rad = 15.0 * kDegree;
  options.cluster_threshold_m = 0.1;
  options.split_threshold_m = 0.05;
  options.vertex_max_gap_m = options.merge_proximity_m;
  return options;
}

FeatureOptions FeatureOptions::FromSensor(const SensorModel& model) {
  std::string error;
  CHECK(model.IsValid(&error)) << error;
  const double sigma = std::max(model.std_m, model.linear_resolution_m);
  FeatureOptions options;
  // DCC: the high-pass response to range noise combines four range errors
  // (1.5, 1.5, 0.5 and 0.5 times each), a std of at most sqrt(5) sigma (at
  // grazing incidence, where the noise runs along the wall): 10 sigma is 4.5
  // of those, with room for the spacing's smooth growth along oblique
  // walls, which the kernel does not cancel exactly. The paper calls this
  // threshold proportional to the sensor's std: sigma = 50 mm gives 0.5 m
  // (the simulation preset: 1 m), 10 mm gives 0.1 m (the field preset).
  options.cluster_threshold_m = 10.0 * sigma;
  // Split: the largest of a few hundred Gaussian residuals is about 3.5
  // sigma, so 5 sigma keeps a straight wall whole: 0.25 m at 50 mm
  // (simulation: 0.5 m), 50 mm at 10 mm (field: 50 mm).
  options.split_threshold_m = 5.0 * sigma;
  // Merge proximity: two pieces of one wall end one beam spacing apart plus
  // the noise, or a dropped piece apart; the same 10 sigma as DCC, whose
  // wrong breaks the merge corrects: 0.5 m at 50 mm, 0.1 m at 10 mm (both
  // presets exactly).
  options.merge_proximity_m = 10.0 * sigma;
  // Merge slope: 3 standard deviations of the angle difference of two pieces
  // of one wall, each a metre long at a typical range (half the maximum
  // range, at most 5 m), with sigma * sqrt(12 / n) / length the angle std of
  // a least squares line through n evenly spread points; bounded by the
  // paper's two presets, [5, 15] deg. Sim180 gives 8.8 deg; the URG at
  // 10 mm gives 0.9 deg, so 5 deg.
  const double typical_range_m = std::min(0.5 * model.max_range_m, 5.0);
  const double spacing_m = typical_range_m * model.angular_resolution_rad;
  const double points_per_metre =
      std::max<double>(options.min_segment_points, 1.0 / spacing_m);
  const double angle_std = sigma * std::sqrt(12.0 / points_per_metre);
  options.merge_slope_rad = std::clamp(3.0 * std::sqrt(2.0) * angle_std,
                                       5.0 * kDegree, 15.0 * kDegree);
  options.vertex_max_gap_m = options.merge_proximity_m;
  return options;
}

bool FeatureOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(cluster_threshold_m > 0.0 && std::isfinite(cluster_threshold_m))) {
    return fail("cluster_threshold_m must be positive and finite");
  }
  if (!(split_threshold_m > 0.0 && std::isfinite(split_threshold_m))) {
    return fail("split_threshold_m must be positive and finite");
  }
  if (!(merge_slope_rad >= 0.0 && merge_slope_rad <= 0.5 * M_PI)) {
    return fail("merge_slope_rad must be in [0, pi/2]");
  }
  if (!(merge_proximity_m >= 0.0 && std::isfinite(merge_proximity_m))) {
    return fail("merge_proximity_m must be >= 0 and finite");
  }
  if (min_segment_points < 2) return fail("min_segment_points must be >= 2");
  if (!(vertex_max_gap_m >= 0.0 && std::isfinite(vertex_max_gap_m))) {
    return fail("vertex_max_gap_m must be >= 0 and finite");
  }
  if (!(min_vertex_angle_rad > 0.0 && min_vertex_angle_rad <= 0.5 * M_PI)) {
    return fail("min_vertex_angle_rad must be in (0, pi/2]");
  }
  return true;
}

Line FitLineOls(const std::vector<Eigen::Vector2d>& points) {
  CHECK_GE(points.size(), 2u);
  return FitWeighted(points.data(), static_cast<int>(points.size()), nullptr);
}

Line FitLineBisquare(const std::vector<Eigen::Vector2d>& points,
                     double scale_m) {
  CHECK_GE(points.size(), 2u);
  return FitBisquare(points.data(), static_cast<int>(points.size()), scale_m);
}

std::vector<int> ClusterStarts(const std::vector<Eigen::Vector2d>& points,
                               double threshold_m) {
  CHECK_GT(threshold_m, 0.0);
  std::vector<int> starts;
  if (points.empty()) return starts;
  starts.push_back(0);
  const int m = static_cast<int>(points.size()) - 1;  // number of distances
  std::vector<double> d(m);
  for (int i = 0; i < m; ++i) d[i] = (points[i + 1] - points[i]).norm();
  std::vector<double> window;
  for (int i = 0; i < m; ++i) {
    // Neighbouring distances; at an end the one neighbour stands for both,
    // and a lone distance has neighbours 0.
    const double left = i > 0 ? d[i - 1] : (i + 1 < m ? d[i + 1] : 0.0);
    const double right = i + 1 < m ? d[i + 1] : left;
    // High-pass kernel [-1, 2, -1] / 2 (Fernandez et al. 2010's DCC): d_i
    // minus the mean of its two neighbours. It is zero on a linear trend, so
    // the spacing that grows smoothly along an oblique wall gives no break,
    // and d_i itself next to an isolated jump.
    const double high_pass = d[i] - 0.5 * (left + right);
    // A jump next to another jump (a lone point between two surfaces) halves
    // that response. Second rule: d_i minus the median of the 2 distances on
    // either side (robust to one more jump among them).
    window.clear();
    for (int j = std::max(0, i - kJumpWindow);
         j <= std::min(m - 1, i + kJumpWindow); ++j) {
      if (j != i) window.push_back(d[j]);
    }
    const bool jump = !window.empty() && d[i] - Median(window) > threshold_m;
    if (high_pass > threshold_m || jump) starts.push_back(i + 1);
  }
  return starts;
}

ScanFeatures ExtractFeatures(const std::vector<Eigen::Vector2d>& points,
                             const FeatureOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  ScanFeatures features;
  features.cluster_starts = ClusterStarts(points, options.cluster_threshold_m);
  const int num_clusters = static_cast<int>(features.cluster_starts.size());

  std::vector<Piece> pieces;
  for (int c = 0; c < num_clusters; ++c) {
    const int first = features.cluster_starts[c];
    const int last = c + 1 < num_clusters ? features.cluster_starts[c + 1] - 1
                                          : static_cast<int>(points.size()) - 1;
    std::vector<Piece> cluster_pieces;
    Split(points, first, last, options, &cluster_pieces);
    Reclaim(points, first, last, options.split_threshold_m, &cluster_pieces);
    pieces.insert(pieces.end(), cluster_pieces.begin(), cluster_pieces.end());
  }

  // The merge starts from least squares lines and refits what it merges
  // with bisquare; at the end every segment gets the bisquare line (a lone
  // segment is a merge of one).
  std::vector<LineSegment> segments;
  segments.reserve(pieces.size());
  for (const Piece& piece : pieces) {
    segments.push_back(MakeSegment(
        points, piece,
        FitWeighted(points.data() + piece.first, Size(piece), nullptr)));
  }
  segments = Merge(points, std::move(segments), options);
  for (LineSegment& segment : segments) {
    const Piece piece{segment.first, segment.last};
    segment = MakeSegment(points, piece, RobustFit(points, piece));
  }
  features.segments = std::move(segments);

  // Vertices: extend consecutive segments to where their lines cross.
  const auto& s = features.segments;
  for (size_t i = 0; i + 1 < s.size(); ++i) {
    const LineSegment& s1 = s[i];
    const LineSegment& s2 = s[i + 1];
    if ((s1.b - s2.a).norm() > options.vertex_max_gap_m) continue;
    if (AngleBetweenLines(s1.line, s2.line) < options.min_vertex_angle_rad) {
      continue;
    }
    // n1 . p = o1, n2 . p = o2 by Cramer's rule; the angle check keeps the
    // determinant (the sine of the angle) away from zero.
    const Eigen::Vector2d& n1 = s1.line.normal;
    const Eigen::Vector2d& n2 = s2.line.normal;
    const double det = n1.x() * n2.y() - n1.y() * n2.x();
    const Eigen::Vector2d point(
        (s1.line.offset * n2.y() - s2.line.offset * n1.y()) / det,
        (n1.x() * s2.line.offset - n2.x() * s1.line.offset) / det);
    if ((point - s1.b).norm() > options.vertex_max_gap_m &&
        (point - s2.a).norm() > options.vertex_max_gap_m) {
      continue;
    }
    Vertex vertex;
    vertex.point = point;
    vertex.direction_a = DirectionAlong(s1.line, s1.b, s1.a);
    vertex.direction_b = DirectionAlong(s2.line, s2.a, s2.b);
    vertex.index_a = static_cast<int>(i);
    vertex.index_b = static_cast<int>(i + 1);
    features.vertices.push_back(vertex);
  }
  return features;
}

namespace {

// (wall, wall, end, end) with the lower wall index first; end 0 is 'a', 1
// is 'b'.
using EndPair = std::tuple<int, int, int, int>;

// Every pair of ends of two different walls within kMapVertexToleranceM of
// each other, sorted.
std::vector<EndPair> CoincidentEnds(const std::vector<Segment>& walls) {
  struct End {
    Eigen::Vector2d point;
    int wall;
    int end;  // 0: 'a', 1: 'b'
  };
  std::vector<End> ends;
  ends.reserve(2 * walls.size());
  for (size_t i = 0; i < walls.size(); ++i) {
    ends.push_back({walls[i].a, static_cast<int>(i), 0});
    ends.push_back({walls[i].b, static_cast<int>(i), 1});
  }
  std::sort(ends.begin(), ends.end(), [](const End& l, const End& r) {
    return std::make_tuple(l.point.x(), l.point.y(), l.wall, l.end) <
           std::make_tuple(r.point.x(), r.point.y(), r.wall, r.end);
  });
  std::vector<EndPair> pairs;
  for (size_t k = 0; k < ends.size(); ++k) {
    for (size_t m = k + 1;
         m < ends.size() &&
         ends[m].point.x() - ends[k].point.x() <= kMapVertexToleranceM;
         ++m) {
      if (ends[m].wall == ends[k].wall) continue;
      if ((ends[m].point - ends[k].point).norm() > kMapVertexToleranceM) {
        continue;
      }
      const End& lo = ends[k].wall < ends[m].wall ? ends[k] : ends[m];
      const End& hi = ends[k].wall < ends[m].wall ? ends[m] : ends[k];
      pairs.emplace_back(lo.wall, hi.wall, lo.end, hi.end);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Whether 'vertex' is a corner: its directions at least 'min_angle_rad' from
// parallel either way.
bool IsCorner(const Vertex& vertex, double min_angle_rad) {
  const double angle = std::acos(
      std::clamp(vertex.direction_a.dot(vertex.direction_b), -1.0, 1.0));
  return !(angle < min_angle_rad || angle > M_PI - min_angle_rad);
}

// The corners where two walls' ends meet ('pairs' from CoincidentEnds), at
// the middle of the two ends.
void AddEndCorners(const std::vector<Segment>& walls,
                   const std::vector<EndPair>& pairs, double min_angle_rad,
                   std::vector<Vertex>* vertices) {
  for (const auto& [wall_a, wall_b, end_a, end_b] : pairs) {
    const Segment& sa = walls[wall_a];
    const Segment& sb = walls[wall_b];
    const Eigen::Vector2d corner_a = end_a == 0 ? sa.a : sa.b;
    const Eigen::Vector2d corner_b = end_b == 0 ? sb.a : sb.b;
    const Eigen::Vector2d far_a = end_a == 0 ? sa.b : sa.a;
    const Eigen::Vector2d far_b = end_b == 0 ? sb.b : sb.a;
    Vertex vertex;
    vertex.point = 0.5 * (corner_a + corner_b);
    vertex.direction_a = (far_a - corner_a).normalized();
    vertex.direction_b = (far_b - corner_b).normalized();
    vertex.index_a = wall_a;
    vertex.index_b = wall_b;
    if (!IsCorner(vertex, min_angle_rad)) continue;
    vertices->push_back(vertex);
  }
}

// Walls are bucketed in cells (sparse: memory follows the walls), so that
// each end meets only the walls near it: over every wall, a million walls
// took hours. A wall passing within the tolerance of an end has a point
// listed in the end's cell or a neighbour (cells at least twice the
// tolerance, listed points at most half a cell apart).
class WallCells {
 public:
  explicit WallCells(const Map& map) : bounds_(map.bounds()) {
    const auto& walls = map.segments();
    const double area = (bounds_.max.x() - bounds_.min.x() + 1.0) *
                        (bounds_.max.y() - bounds_.min.y() + 1.0);
    cell_ = std::max(2.0 * kMapVertexToleranceM,
                     std::sqrt(area / std::max<size_t>(1, walls.size())));
    for (size_t j = 0; j < walls.size(); ++j) {
      const int steps =
          static_cast<int>(std::ceil(2.0 * walls[j].Length() / cell_)) + 1;
      for (int k = 0; k <= steps; ++k) {
        const auto c =
            CellOf(walls[j].a + (walls[j].b - walls[j].a) *
                                    (static_cast<double>(k) / steps));
        std::vector<int>& list =
            walls_in_[internal::CellKey(c.first, c.second)];
        if (list.empty() || list.back() != static_cast<int>(j))
          list.push_back(static_cast<int>(j));
      }
    }
  }

  // The walls listed in the cell of 'p' and its neighbours, into 'near'.
  void WallsNear(const Eigen::Vector2d& p, std::vector<int>* near) const {
    near->clear();
    const auto c = CellOf(p);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const auto it =
            walls_in_.find(internal::CellKey(c.first + dx, c.second + dy));
        if (it != walls_in_.end())
          near->insert(near->end(), it->second.begin(), it->second.end());
      }
    }
    // In wall order, as the scan over every wall had them.
    std::sort(near->begin(), near->end());
    near->erase(std::unique(near->begin(), near->end()), near->end());
  }

 private:
  std::pair<int64_t, int64_t> CellOf(const Eigen::Vector2d& p) const {
    const int64_t x =
        static_cast<int64_t>(std::floor((p.x() - bounds_.min.x()) / cell_));
    const int64_t y =
        static_cast<int64_t>(std::floor((p.y() - bounds_.min.y()) / cell_));
    return std::make_pair(x, y);
  }

  Bounds bounds_;
  double cell_ = 0.0;
  std::unordered_map<uint64_t, std::vector<int>> walls_in_;
};

// The two corners that the end 'corner' of wall i (whose other end is
// 'far') makes on the inside of wall j, one on each side of i; none when
// the end is not on j or is at one of j's ends (AddEndCorners has those).
void AddTJunctionCorners(const std::vector<Segment>& walls, size_t i, size_t j,
                         const Eigen::Vector2d& corner,
                         const Eigen::Vector2d& far, double min_angle_rad,
                         std::vector<Vertex>* vertices) {
  const SegmentPoint on = ClosestPointOnSegment(walls[j], corner);
  const double length = walls[j].Length();
  if ((on.point - corner).norm() > kMapVertexToleranceM ||
      on.t * length <= kMapVertexToleranceM ||
      (1.0 - on.t) * length <= kMapVertexToleranceM) {
    return;  // not on j, or at j's end (handled above)
  }
  const Eigen::Vector2d along = (walls[j].b - walls[j].a) / length;
  for (const Eigen::Vector2d& host : {along, Eigen::Vector2d(-along)}) {
    Vertex vertex;
    vertex.point = corner;
    vertex.direction_a = (far - corner).normalized();
    vertex.direction_b = host;
    vertex.index_a = static_cast<int>(i);
    vertex.index_b = static_cast<int>(j);
    if (!IsCorner(vertex, min_angle_rad)) continue;
    vertices->push_back(vertex);
  }
}

}  // namespace

std::vector<Vertex> MapVertices(const Map& map, double min_angle_rad) {
  CHECK(min_angle_rad >= 0.0 && min_angle_rad <= 0.5 * M_PI);
  const auto& walls = map.segments();
  std::vector<Vertex> vertices;
  AddEndCorners(walls, CoincidentEnds(walls), min_angle_rad, &vertices);
  // T-junctions: a wall ending on the inside of another makes a corner on
  // each side of it (an interior wall meeting an outline wall drawn as one
  // segment). Without them half the corners of a building are missing.
  const WallCells cells(map);
  std::vector<int> near;
  for (size_t i = 0; i < walls.size(); ++i) {
    for (int end = 0; end < 2; ++end) {
      const Eigen::Vector2d corner = end == 0 ? walls[i].a : walls[i].b;
      const Eigen::Vector2d far = end == 0 ? walls[i].b : walls[i].a;
      cells.WallsNear(corner, &near);
      for (const int near_wall : near) {
        const size_t j = static_cast<size_t>(near_wall);
        if (j == i) continue;
        AddTJunctionCorners(walls, i, j, corner, far, min_angle_rad, &vertices);
      }
    }
  }
  return vertices;
}

}  // namespace lrfcal
