#ifndef LRFCAL_SOLVERS_MONITOR_H_
#define LRFCAL_SOLVERS_MONITOR_H_

// After a calibration: has the sensor moved since (CheckPose)? Which walls
// of the map disagree with what the sensors see (AuditMap)? Each answer is
// a statistical test at a false-alarm rate the caller states, not a
// threshold tuned to a map (docs/ARCHITECTURE.md, "Living with a network").

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/observability.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "solvers/calibrate.h"

namespace lrfcal {

// A sensor's pose as an earlier calibration found it, and how sure it was.
struct EarlierCalibration {
  Pose2 pose;  // T_map_sensor
  // Its covariance of (x, y, theta), metres and radians
  // (CalibrationResult::covariance). Unset when that pose was degenerate (a
  // corridor): the check then takes the earlier fit to be as sure, along the
  // directions the walls fix, as the fresh fit's Cramer-Rao bound scaled by
  // the sweeps, since the same sensor sees the same walls from the same pose.
  std::optional<Eigen::Matrix3d> covariance;
  int num_sweeps = 1;  // the sweeps it was fitted on
};

struct CheckOptions {
  // The test's false-alarm rate: the chance that an unmoved sensor is
  // reported moved, when the noise model holds.
  double level = 0.01;
  // How far the sensor may have moved and still be found, one std: the
  // fresh fit's guess around the earlier pose (a bumped bracket moves
  // centimetres to decimetres; the defaults reach metres).
  double position_std_m = InitialGuess().position_std_m;
  double heading_std_rad = InitialGuess().heading_std_rad;
  // False, with the reason, when 'level' is not in (0, 1) or a std is not
  // positive and finite.
  bool IsValid(std::string* error) const;
};

enum class Moved { kNo, kYes, kCannotTell };
// "no", "yes", "cannot_tell".
const char* MovedName(Moved moved);

struct CheckResult {
  Moved moved = Moved::kCannotTell;
  std::string reason;  // why, in words, with the test's figures
  // The chance of a displacement at least this large, in the units of its
  // own covariance, from an unmoved sensor: 'moved' is kYes when it is below
  // the level. NaN when no test could be made (no fresh pose).
  double p_value = 0.0;
  double statistic = 0.0;  // the displacement's squared Mahalanobis length
  int dof = 0;             // the directions tested (3, fewer in a corridor)
  // The fresh pose minus the earlier one: x, y in metres (map frame) and
  // theta in radians; and its std under both fits' covariances (infinite
  // along a direction the walls do not fix).
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  PoseStd shift_std;
  // The fresh beams the map does not explain at the fresh pose (farther
  // than 3 expected stds from every wall): people, new objects, furniture
  // the map lacks. A moved sensor's beams are explained at its new pose; a
  // changed scene's are not, at either pose.
  double changed_fraction = 0.0;
  // The same beams against the earlier pose: high, with 'changed_fraction'
  // low, is a sensor that moved.
  double unexplained_at_earlier_fraction = 0.0;
  CalibrationResult fresh;  // the fresh scans' fit around the earlier pose
};

// Whether the sensor of 'earlier' has moved, from its fresh sweeps 'scans':
// fits them around the earlier pose with 'calibrator' (robustly: beams on
// new objects are left out), then tests the displacement against both fits'
// covariances, a chi-square test of 3 degrees of freedom at
// options.level. A degenerate pose (a corridor with no end in view) is
// tested along the directions its walls fix; a displacement there is a
// move, no displacement there is 'cannot_tell' (a shift along the corridor
// would not show). A fresh fit that fails, or that fits as well elsewhere,
// is 'cannot_tell' with its reason. CHECKs options.IsValid().
CheckResult CheckPose(const Calibrator& calibrator, const Scans& scans,
                      const SensorModel& model,
                      const EarlierCalibration& earlier,
                      const CheckOptions& options = CheckOptions());

// A calibrated sensor whose beams an audit compares with the map.
struct AuditedSensor {
  std::string name;
  Scans scans;
  SensorModel model;
  Pose2 pose;             // its calibrated T_map_sensor
  bool mirrored = false;  // as CalibrationOptions::mirrored
};

struct AuditOptions {
  // The chance that a map whose walls all lie where drawn (within the map's
  // std) shows any suspect or phantom wall: the run's false-alarm rate,
  // shared equally among the tests made (Bonferroni).
  double level = 0.01;
  // As CalibrationOptions::through_wall_rate: how often a beam may pass
  // through a wall that is there (glass, a door left open); a phantom wall
  // lets through significantly more.
  double through_wall_rate = 0.05;
  // A wall is tested (and a missing wall is found) with at least this many
  // beams on it: PointMapOptions::min_points, the one rule for "a wall" in
  // lrfcal.
  int min_beams = 5;
  // The largest error of a drawn wall the audit calls that wall misdrawn:
  // beams farther than this (and 3 of their stds) from their nearest wall
  // are returns the map does not explain, lined up as missing walls, not
  // the wall's beams seen shifted or turned. The map's worst error as its
  // user knows it (a survey's tolerance); the default holds a wall drawn a
  // hand's width off, and keeps a wall missing from the map (whose beams
  // end nearest to some other wall, metres away) from passing as that wall
  // turned by tens of degrees.
  double max_offset_m = 0.25;
  // Refit the sensors with beams on a suspect or phantom wall without it.
  bool refit = true;
  bool IsValid(std::string* error) const;
};

// One wall as the beams see it.
struct WallAudit {
  int wall = -1;  // into Map::segments()
  WallSource source;
  Segment segment;  // map coordinates
  int beams = 0;    // beams on it (all sensors)
  int sensors = 0;
  // The wall seen moved by offset_m along its normal (the left of a -> b)
  // at 'centre' (the beams' centroid on it) and turned by rotation_rad
  // about it, relative to as drawn; their stds hold the beams' noise and
  // the sensors' poses, fitted with the wall's offset free.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double offset_m = 0.0;
  double offset_std_m = std::numeric_limits<double>::infinity();
  double rotation_rad = 0.0;
  double rotation_std_rad = std::numeric_limits<double>::infinity();
  // The chi-square test of (offset, rotation) against the map's own std:
  // dof 0 when the wall was not tested (under min_beams beams, or its
  // offset cannot be told from the poses of the sensors that see it).
  double statistic = 0.0;
  int dof = 0;
  double p_value = std::numeric_limits<double>::quiet_NaN();
  bool suspect = false;  // p_value below the per-test level
  // A suspect's walls whose offsets can no longer be told once its own is
  // free: they alone fix some direction of the poses with it, so the beams
  // cannot tell which of them is off (two parallel walls, one sensor
  // between them). Any of them may be the wrong one.
  std::vector<int> confounded_with;
  std::string reason;  // why untested, or the test's figures
};

// A mapped wall that beams pass through (glass, a wall not built).
struct PhantomWall {
  int wall = -1;
  WallSource source;
  Segment segment;
  int beams = 0;         // beams whose ray meets it first
  int through = 0;       // of those, ending well beyond it
  double p_value = 0.0;  // of so many through under through_wall_rate
};

// Returns where the map has no wall: a wall missing from the map, or a
// large object. Map coordinates.
struct MissingWall {
  Segment segment;
  int beams = 0;
  int sensors = 0;
};

// A sensor with beams on a suspect or phantom wall, calibrated again
// without those walls, from its audited pose.
struct AuditRefit {
  std::string name;
  std::vector<int> walls;  // the walls left out that it saw
  Pose2 before;
  CalibrationResult fit;
  // Why there is no fit, when the calibration refused its input (its
  // audited pose is no guess on the map without those walls).
  std::string error;
  // fit.pose minus before: x, y in metres (map frame), theta in radians.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
};

struct AuditResult {
  std::vector<WallAudit> walls;  // every wall with a beam on it, map order
  std::vector<PhantomWall> phantom_walls;
  std::vector<MissingWall> missing_walls;
  std::vector<AuditRefit> refits;
  int tests = 0;            // walls and phantom tests made
  double test_level = 0.0;  // each test's level: options.level / tests
  double map_std_m = 0.0;   // the walls' own std the tests allow
  // What the walls show of it: the spread of the offsets of the tested
  // walls that are not suspect beyond their own stds (a method-of-moments
  // estimate; 0 when the noise explains it all), from 'estimated_from'
  // walls. Well
  // over map_std_m, the map is worse than it was said to be, and the tests
  // call correct walls wrong; give it as the map's std (--map_std_m).
  double map_std_estimate_m = 0.0;
  int estimated_from = 0;
};

// Which walls of the calibrator's map disagree with the beams of the
// 'sensors' at their calibrated poses (docs/ARCHITECTURE.md, "Auditing a
// map"): each beam is matched to its nearest wall, each wall's beams are
// fitted with a line robustly (beams on objects in front left out), and
// each wall's offset and rotation are estimated with the sensors' poses
// free and tested against the map's std; the most significant wall is
// freed and the rest tested again until none is significant (Baarda's
// data snooping). Walls that rays cross with the beam ending beyond them
// are tested as phantoms, and returns no wall explains are fitted with
// lines as missing walls. CHECKs options.IsValid().
AuditResult AuditMap(const Calibrator& calibrator,
                     const std::vector<AuditedSensor>& sensors,
                     const AuditOptions& options = AuditOptions());

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_MONITOR_H_
