#ifndef LRFCAL_FEATURES_INTERNAL_FEATURES_H_
#define LRFCAL_FEATURES_INTERNAL_FEATURES_H_

// Geometric features of a scan and of a map (paper §3.5.1): clusters, line
// segments, vertices and segment end points, for scenario D's matching.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/sensor_model.h"

namespace lrfcal {

// Thresholds of the feature extraction (paper §3.5.1 and §4.2 / §5.1).
struct FeatureOptions {
  // DCC (Fernandez et al. 2010): a break between consecutive points where
  // the high-pass filtered distance between them exceeds this.
  double cluster_threshold_m = 0.5;
  // Split and merge (Nguyen et al. 2007): split a cluster when its farthest
  // point from the fitted line is farther than this (at the break that best
  // fits two lines; points of pieces too small to keep rejoin a neighbour
  // whose line they fit within this)...
  double split_threshold_m = 0.25;
  // ...and merge neighbouring segments whose directions differ by less than
  // 'merge_slope_rad' and whose facing end points are closer than
  // 'merge_proximity_m'.
  double merge_slope_rad = 5.0 * M_PI / 180.0;
  double merge_proximity_m = 0.5;
  // A segment needs this many points.
  int min_segment_points = 5;
  // Two consecutive segments make a vertex when their facing end points are
  // closer than 'vertex_max_gap_m', their lines cross at an angle of at
  // least 'min_vertex_angle_rad' (and at most pi minus it), and the crossing
  // lies within 'vertex_max_gap_m' of one of the facing end points.
  double vertex_max_gap_m = 0.5;
  double min_vertex_angle_rad = 20.0 * M_PI / 180.0;

  // The paper's presets: simulation (proximity 0.5 m, slope 5 deg, cluster
  // 1 m, split 0.5 m) and field (0.1 m, 15 deg, 0.1 m, 50 mm); both take
  // the proximity for 'vertex_max_gap_m'.
  static FeatureOptions Simulation();
  static FeatureOptions Field();
  // Derived from the sensor's noise and resolution (the default): cluster
  // and proximity 10 sigma, split 5 sigma, slope from the angle noise of a
  // metre of wall, within [5, 15] deg. See features.cc.
  static FeatureOptions FromSensor(const SensorModel& model);

  bool IsValid(std::string* error) const;
};

// A line in the plane: normal . p = offset, |normal| = 1. The fits return
// offset >= 0: the normal points away from the origin (for a scan, away from
// the sensor).
struct Line {
  Eigen::Vector2d normal = Eigen::Vector2d(0, 1);
  double offset = 0.0;
  double Distance(const Eigen::Vector2d& p) const {
    return normal.dot(p) - offset;
  }
};

// Ordinary least squares (total least squares: perpendicular distances)
// line through 'points'; CHECKs at least two points.
Line FitLineOls(const std::vector<Eigen::Vector2d>& points);
// The same with an M-estimator, Tukey's bisquare weights by IRLS, starting
// from the OLS line; 'scale_m' is the residual std (the tuning constant
// 4.685 multiplies it). The first iterations use a larger scale (that of the
// OLS residuals, halved each step down to 'scale_m') so that gross outliers
// that pull the OLS line off do not trap the estimate.
Line FitLineBisquare(const std::vector<Eigen::Vector2d>& points,
                     double scale_m);

// A straight piece of the scan: points [first, last] of the input, the
// robust line through them, and its end points (the first and last points
// projected onto the line).
struct LineSegment {
  int first = 0;
  int last = 0;
  Line line;
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // end at 'first'
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  // end at 'last'
  double rms_m = 0.0;  // of the points' distances to 'line'
};

// A corner: where two lines meet, and the unit directions from it along
// each of them (towards the segment or wall that makes it). For a scan, 'a'
// is the earlier segment in scan order and 'b' the next one; for a map, 'a'
// is the wall with the lower index.
struct Vertex {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction_a = Eigen::Vector2d(1, 0);
  Eigen::Vector2d direction_b = Eigen::Vector2d(0, 1);
  // Indices of the two segments (ScanFeatures::segments) or walls
  // (Map::segments()) along 'direction_a' and 'direction_b'.
  int index_a = -1;
  int index_b = -1;
};

struct ScanFeatures {
  std::vector<int> cluster_starts;  // index of each cluster's first point
  std::vector<LineSegment> segments;
  std::vector<Vertex> vertices;
};

// DCC breaks of 'points' (in scan order): the indices where a new cluster
// starts (0 always first; empty for no points). Distances, not indices, so
// gaps left by dropped beams are fine.
std::vector<int> ClusterStarts(const std::vector<Eigen::Vector2d>& points,
                               double threshold_m);

// Paper §3.5.1 on one scan, 'points' in scan (angle) order, sensor frame:
// DCC clustering, split and merge (neighbouring segments merge across
// cluster boundaries too: the merge corrects wrong DCC breaks), bisquare
// refit of every segment after merging, then vertices of consecutive
// segments. Segments and vertices come in scan order. CHECKs 'options'.
ScanFeatures ExtractFeatures(const std::vector<Eigen::Vector2d>& points,
                             const FeatureOptions& options);

// Corners of the map: end points shared by two walls (within 1 mm) that
// meet at an angle in [min_angle, pi - min_angle]; a point where 3+ walls
// meet gives one vertex per qualifying pair. Sorted by (index_a, index_b).
// Then T-junctions, a wall ending inside another (within 1 mm): one vertex
// for each side of the host wall at a qualifying angle, in wall order.
std::vector<Vertex> MapVertices(const Map& map, double min_angle_rad);

}  // namespace lrfcal

#endif  // LRFCAL_FEATURES_INTERNAL_FEATURES_H_
