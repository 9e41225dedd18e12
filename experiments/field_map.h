#ifndef LRFCAL_EXPERIMENTS_FIELD_MAP_H_
#define LRFCAL_EXPERIMENTS_FIELD_MAP_H_

// Wall maps made from a robot's own sweeps and their recorded poses, to test
// lrfcal on real scans (the field half of the paper's Table 1, issue 6): each
// sweep's straight pieces (paper §3.5.1's split and merge) moved into the
// world by the sweep's logged pose, collinear overlapping pieces seen from
// the same side merged into walls (a total least squares line through all
// their points), walls seen by too few sweeps dropped (people, doors that
// moved), and the ends of walls that nearly meet joined into corners, so
// that scenario D's vertex matching finds them.

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/internal/carmen_log.h"
#include "core/internal/line_fit.h"
#include "core/internal/map_index.h"
#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "features/internal/features.h"

namespace lrfcal {

struct FieldMapOptions {
  // Line extraction per sweep: the paper's field thresholds (§5.1: cluster
  // 0.1 m, split 50 mm, proximity 0.1 m) but a merge slope of 3 degrees, not
  // 15: the Intel Lab has curved walls, and 15 degrees merges their chords
  // into one that cuts across the corridor.
  FeatureOptions features = MapFeatureOptions();
  // Beams beyond this range are not mapped: a far wall's points are sparse
  // (1 degree beams: 35 cm apart at 20 m) and a pose's heading error moves
  // them most.
  double max_range_m = 20.0;
  // Points seen at more than this angle between the beam and the wall's
  // normal are not mapped: a heading error of the pose moves them across
  // the wall by range x error, and a grazing beam's spot is long.
  double max_incidence_rad = 75.0 * M_PI / 180.0;
  // A piece keeps the points within the split threshold of its line; it
  // needs this fraction of its points within the incidence to be such
  // (fewer: the chord of a curve, or clutter) and this length (shorter:
  // chair legs, people).
  double min_inlier_fraction = 0.8;
  double min_piece_length_m = 0.3;
  // A piece joins a wall when their directions differ by less than
  // 'merge_angle_rad', both ends of the shorter lie within 'merge_offset_m'
  // of the longer's line, they overlap or leave a gap along it shorter than
  // 'merge_gap_m' (a doorway is wider), and both were seen from the same
  // side. 10 cm, not less: passes of the robot disagree by that much at
  // times, and two copies of a wall a few centimetres apart make the beams
  // that graze it look as if they passed through a wall.
  double merge_angle_rad = 3.0 * M_PI / 180.0;
  double merge_offset_m = 0.1;
  double merge_gap_m = 0.3;
  // A wall is kept when pieces of this many distinct sweeps make it and it
  // is this long.
  int min_sweeps = 3;
  double min_wall_length_m = 0.3;
  // The end of a wall moves to where its line crosses another wall's (at an
  // angle of at least 'min_corner_angle_rad') when that crossing is within
  // 'corner_join_m' of the end and of the other wall (which is extended to
  // it when it stops short): an L or a T corner, as a plan draws it.
  double corner_join_m = 0.3;
  double min_corner_angle_rad = 30.0 * M_PI / 180.0;

  // The paper's field preset with a merge slope of 3 degrees.
  static FeatureOptions MapFeatureOptions();

  bool IsValid(std::string* error) const;
};

// A straight piece of one sweep, in the world frame: its end points, the
// sensor position it was seen from, and the moments of its points, from
// which merged walls are refitted.
struct WallPiece {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  Eigen::Vector2d viewpoint = Eigen::Vector2d::Zero();
  int sweep = -1;
  internal::LineMoments moments;

  double Length() const { return (b - a).norm(); }
};

// The pieces of 'scan' (beams within options.max_range_m, in beam order),
// moved into the world by 'T_world_laser', tagged with 'sweep'. CHECKs
// 'options'.
std::vector<WallPiece> ExtractWallPieces(const Scan& scan,
                                         const Pose2& T_world_laser, int sweep,
                                         const FieldMapOptions& options);

struct FieldMapStats {
  int pieces = 0;          // in
  int merged_walls = 0;    // after merging
  int dropped_walls = 0;   // seen by too few sweeps or too short
  int joined_corners = 0;  // wall ends moved to a corner
};

// The walls that 'pieces' make (see the file comment), in a deterministic
// order (by length, longest first, before corner joining). CHECKs 'options'.
Map MergeWallPieces(const std::vector<WallPiece>& pieces,
                    const FieldMapOptions& options,
                    FieldMapStats* stats = nullptr);

// The map of the sweeps 'scans[i]' with 'use[i]' (all when 'use' is empty),
// each at its pose 'T_world_laser[i]'.
Map MakeFieldMap(const Scans& scans, const std::vector<Pose2>& T_world_laser,
                 const std::vector<bool>& use, const FieldMapOptions& options,
                 FieldMapStats* stats = nullptr);

// Which sweeps count as revisits of sweep 'test', so that its map holds
// none of the sweeps the reference pose of 'test' was made consistent with
// (the SLAM that corrected the log aligned each sweep with its neighbours):
// a sweep is left out when it was recorded within 'min_separation_s' of
// 'test', or during the same visit, the run of sweeps around 'test' over
// which the laser stayed within 'visit_radius_m' of where 'test' was taken.
struct RevisitOptions {
  double min_separation_s = 60.0;
  double visit_radius_m = 10.0;
};
std::vector<bool> RevisitSweeps(const std::vector<double>& timestamps_s,
                                const std::vector<Pose2>& poses, int test,
                                const RevisitOptions& options);

// The raw odometry of a corrected CARMEN log as a guess of each sweep's
// pose: the last ODOM line before the sweep's line (after the previous
// sweep), or none. In the classic corrected logs the ODOM lines after a
// sweep start at its corrected pose and add the robot's odometry, so this
// is the previous sweep's reference pose moved by odometry. 'log' is what
// LoadCarmenLog read from 'path'. Throws InputError naming the file and the
// line of an ODOM line it cannot read.
std::vector<std::optional<Pose2>> OdometryBeforeSweeps(const std::string& path,
                                                       const CarmenLog& log);

// How the field studies judge a pose against a sweep's recorded (SLAM)
// pose, good to a few centimetres (experiments/data/README.md): right
// within these; a beam explained by the map when it ends within
// kExplainedM of a wall at the recorded pose (the reference is no better);
// a sweep well mapped when its map explains kWellMapped of its beams.
constexpr double kRightPositionM = 0.10;
constexpr double kRightHeadingDeg = 2.0;
constexpr double kExplainedM = 0.10;
constexpr double kWellMapped = 0.8;

// The fraction of the valid beams of 'scan' that end within 'within_m' of
// a wall of 'index' from 'pose' (how well a map explains a sweep).
double ExplainedFraction(const Scan& scan, const Pose2& pose,
                         const MapIndex& index, double within_m);

// A CSV cell: 'v' times 'scale', or empty when there is no value.
std::string Optional(const std::optional<double>& v, double scale);

// 'map' in the CSV that LoadMap reads ("x1,y1,x2,y2", millimetres), after
// the lines of 'comment' as '#' lines.
std::string MapCsv(const Map& map, const std::string& comment);

}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_FIELD_MAP_H_
