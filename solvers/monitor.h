#ifndef LRFCAL_SOLVERS_MONITOR_H_
#define LRFCAL_SOLVERS_MONITOR_H_

// After a calibration: has the sensor moved since (CheckPose)? Each answer
// is a statistical test at a false-alarm rate the caller states, not a
// threshold tuned to a map (docs/ARCHITECTURE.md, "Living with a network").

#include <Eigen/Core>
#include <optional>
#include <string>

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

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_MONITOR_H_
