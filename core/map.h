#ifndef LRFCAL_CORE_MAP_H_
#define LRFCAL_CORE_MAP_H_

#include <Eigen/Core>
#include <cmath>
#include <istream>
#include <limits>
#include <string>
#include <vector>

namespace lrfcal {

// A wall: the line segment from 'a' to 'b', in map coordinates (metres).
struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
  double Length() const { return (b - a).norm(); }
};

// The point of 'segment' closest to 'query' and its parameter t in [0, 1]
// along a -> b (0 or 1 when the closest point is an end point).
struct SegmentPoint {
  Eigen::Vector2d point;
  double t = 0.0;
};
SegmentPoint ClosestPointOnSegment(const Segment& segment,
                                   const Eigen::Vector2d& query);

// The closest point of a whole map to a query point.
struct ClosestPoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  int segment = -1;       // index into Map::segments(); -1 if the map is empty
  double distance = 0.0;  // metres
  bool interior = false;  // false when 'point' is an end point of the segment
};

// The closest to 'query' of the walls offered, one at a time: the first
// offered wins a tie (so a search's order decides which of two equally
// near walls it returns).
class ClosestSoFar {
 public:
  explicit ClosestSoFar(const Eigen::Vector2d& query) : query_(query) {}
  void Offer(const Segment& wall, int index) {
    const SegmentPoint p = ClosestPointOnSegment(wall, query_);
    const double d2 = (p.point - query_).squaredNorm();
    if (d2 < squared_) {
      squared_ = d2;
      best_.point = p.point;
      best_.segment = index;
      best_.interior = p.t > 0.0 && p.t < 1.0;
    }
  }
  // The squared distance to the closest so far (infinity before any).
  double squared() const { return squared_; }
  ClosestPoint Result() const {
    ClosestPoint result = best_;
    if (result.segment >= 0) result.distance = std::sqrt(squared_);
    return result;
  }

 private:
  Eigen::Vector2d query_;
  ClosestPoint best_;
  double squared_ = std::numeric_limits<double>::infinity();
};

// The nearest wall hit by the ray from 'origin' along unit 'direction':
// range (infinity when nothing is hit) and the wall's index.
struct RayHit {
  double range_m;
  int segment;
};

// Where the ray from 'origin' along 'direction' meets 'segment': the range
// r > 0 with origin + r * direction on it, or infinity (parallel, behind,
// or past its ends).
double RayRangeToSegment(const Segment& segment, const Eigen::Vector2d& origin,
                         const Eigen::Vector2d& direction);

struct Bounds {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
};

// Map points sampled along the walls (the paper's map representation, §3.2).
struct SampledMap {
  std::vector<Eigen::Vector2d> points;
  std::vector<int> segment;  // the wall each point lies on
};

// The unit tangents, at its two ends, of the curve a wall's segment is a
// chord of (a DXF arc, circle, ellipse, bulge, spline or helix,
// ARCHITECTURE.md "Curved walls"). A chord's own normal is off the drawn wall's
// by up to half the angle the chord spans; the information a pose gets from the
// wall is the drawn wall's (inside a round room the heading is unobservable,
// though the chords' corners would seem to fix it).
struct CurveTangents {
  Eigen::Vector2d at_a;
  Eigen::Vector2d at_b;
};

// Where a wall came from in its map file, as a user finds it there (an
// audit names a wrong wall by it): the line of a CSV file, or of a DXF
// entity (its byte in a binary DXF), 0 when the wall has no line of its own
// (one of an occupancy grid's, a map of points'), and the reader's own
// words for it ("plan.dxf:1234: LWPOLYLINE").
struct WallSource {
  int line = 0;
  std::string where;
};

// The walls of an environment, as line segments in metres.
class Map {
 public:
  Map() = default;
  // CHECKs that every segment has finite end points and positive length.
  explicit Map(std::vector<Segment> segments);
  // Walls some of which are chords of curves: 'tangents' holds one per
  // segment (a straight wall's are its own direction at both ends), or
  // none. CHECKs unit, finite tangents.
  Map(std::vector<Segment> segments, std::vector<CurveTangents> tangents);

  const std::vector<Segment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }
  Bounds bounds() const { return bounds_; }
  double TotalLength() const;
  // How far the walls may lie from the real ones (one std, metres), as the
  // map's own source knows it: an occupancy grid from its cell size, a map
  // of points from their scatter; 0 when the source does not say (a vector
  // drawing), and the calibration's MapStd option decides.
  double std_m() const { return std_m_; }
  void set_std_m(double std_m);
  // The unit normal of the drawn wall at 't' in [0, 1] along segment 'i':
  // the segment's own, or for a chord of a curve the normal interpolated
  // between the curve's at the chord's ends (normalised linear: for a
  // circle's chord, exactly the radial direction through the point).
  Eigen::Vector2d NormalAt(int i, double t) const;
  bool has_curves() const { return !tangents_.empty(); }
  // Where wall 'i' came from; empty for a map made in code.
  WallSource source(int i) const;
  // One per segment, or none; CHECKs the count.
  void set_sources(std::vector<WallSource> sources);
  // The same walls moved by 'offset' (and the same std_m and sources).
  Map Translated(const Eigen::Vector2d& offset) const;
  // The same map without the walls whose 'drop' is true (one per segment):
  // its walls keep their sources; an audit refits a sensor without a
  // suspect wall on it.
  Map Without(const std::vector<bool>& drop) const;

  // Points along every wall, end points included, at most 1/'points_per_metre'
  // apart (the paper converts its maps at 50 points per metre).
  SampledMap Sample(double points_per_metre) const;

  // Exact closest point over all segments, by brute force: the reference the
  // fast MapIndex is tested against.
  ClosestPoint FindClosest(const Eigen::Vector2d& query) const;

 private:
  std::vector<Segment> segments_;
  std::vector<CurveTangents> tangents_;  // empty, or one per segment
  std::vector<WallSource> sources_;      // empty, or one per segment
  Bounds bounds_;
  double std_m_ = 0.0;
};

// How LoadMap reads a CAD drawing (.dxf).
struct DxfOptions {
  // Layers whose entities are walls, compared ignoring case (as CAD
  // programs do); empty: every layer. A layer the drawing lacks is an error.
  std::vector<std::string> layers;
  // Arcs, circles and polyline bulges become chords whose vertices lie on
  // the curve and that stray at most this far (metres) from it.
  double chord_tolerance_m = 0.01;
  // Metres per drawing unit; 0: from the header's $INSUNITS, metres when it
  // is absent or 0 ("unitless").
  double unit_m = 0.0;

  bool IsValid(std::string* error) const;
};

// The metres of a unit named "m", "mm", "cm", "in" or "ft" (how a user
// gives DxfOptions::unit_m); false for any other name.
bool ParseUnitName(const std::string& name, double* metres);

// "WALLS,Doors" -> {"WALLS", "Doors"} (how a user gives DxfOptions::layers);
// false for an empty list or an empty name.
bool ParseLayerNames(const std::string& text, std::vector<std::string>* layers);

struct MapLoadOptions {
  DxfOptions dxf;
  bool IsValid(std::string* error) const { return dxf.IsValid(error); }
};

// Reads a map, choosing the reader by the file's extension (ignoring case):
//   .csv, .txt   the CSV format below (ParseMap);
//   .dxf         an ASCII CAD drawing (core/map_dxf.h);
//   .yaml, .yml  a ROS map_server occupancy grid (core/map_ros.h).
// Every reader skips zero-length and duplicate walls with a note in
// 'warnings' (if given) and throws InputError naming the file, the line (or
// entity) and the problem. CHECKs that 'options' are valid.
Map LoadMap(const std::string& path,
            std::vector<std::string>* warnings = nullptr);
Map LoadMap(const std::string& path, const MapLoadOptions& options,
            std::vector<std::string>* warnings = nullptr);

// Reads a map in the CSV format of README.md ("File formats"): one wall a line,
// "x1,y1,x2,y2" (commas or blanks), an optional header line, '#' comments. Or a
// map of points, one "x,y" a line (a map recorded earlier, a point cloud of the
// walls): the first line with numbers says which, and every line must have
// as many. Points become walls by WallsFromPoints (core/map_points.h); a
// warning says how many walls they made and how many points lie on none.
Map ParseMap(std::istream& in, const std::string& file_name,
             std::vector<std::string>* warnings = nullptr);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_MAP_H_
