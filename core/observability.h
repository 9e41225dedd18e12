#ifndef LRFCAL_CORE_OBSERVABILITY_H_
#define LRFCAL_CORE_OBSERVABILITY_H_

// How well a pose can be known from range scans of a map: the Fisher
// information of the ranges, its Cramer-Rao bound, and the directions it
// leaves unobservable (Censi 2007, "On achievable accuracy for range-finder
// localization").

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"
#include "core/sensor_model.h"

namespace lrfcal {

// The Fisher information about (x, y, theta) of the ranges 'model' measures
// at 'T_map_sensor' on 'map', with 'num_sweeps' sweeps averaged. Each beam
// that hits a wall at range r, along u, on a wall of normal n, gives the
// range derivatives dr/dt = -n / (n . u) and dr/dtheta = -r (n . u') /
// (n . u) (u' = u turned by +90 degrees), weighted by 1 / sigma^2 with
// sigma^2 = (std_m^2 + (dr/dtheta * angular_std_rad)^2) / num_sweeps: the
// range noise and the range error the beam's angular jitter causes. Beams
// with no return (out of range, parallel to the wall) carry none; all
// others count, whatever their reflectivity (see ObservabilityAt). Units:
// 1/m^2, 1/(m rad), 1/rad^2.
Eigen::Matrix3d RangeFisherInformation(const Map& map,
                                       const Pose2& T_map_sensor,
                                       const SensorModel& model,
                                       int num_sweeps);

// Standard deviations of (x, y, theta): metres, metres, radians.
struct PoseStd {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

// What the information matrix says of the pose.
struct Observability {
  // The Fisher information it is made of (RangeFisherInformation's units).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  // The Cramer-Rao bound, inverse of the information (infinite stds along
  // an unobservable direction).
  Eigen::Matrix3d bound = Eigen::Matrix3d::Zero();
  PoseStd bound_std;
  // The weakest direction (unit vector in (x, y, theta * length_m) space,
  // map frame) and whether it is unobservable: its information, against the
  // strongest, below 'kRelativeInformationFloor'.
  Eigen::Vector3d weakest = Eigen::Vector3d::Zero();
  bool degenerate = false;
  // The length that makes an angle comparable with a position (the median
  // beam range): theta's row and column are scaled by it before the
  // eigen-analysis, so that the weakest direction does not depend on units.
  double length_m = 1.0;
  // Beams that hit a wall in range (ObservabilityAt only).
  int beams_on_walls = 0;
};

// A direction whose information is below this fraction of the strongest
// one carries none that noise will not swamp: 1e-6 is a std a thousand
// times the best-known direction's.
constexpr double kRelativeInformationFloor = 1e-6;

// The Fisher information about (x, y, theta, range bias[, range scale]) of
// the ranges of the beams 'angles_rad' (sensor frame, each the mean of
// 'returns' returns) at 'T_map_sensor': a sensor that reads scale x the
// true range + bias, so d range / d bias = 1 and d range / d scale = the
// true range, beside RangeFisherInformation's pose rows. 4 x 4, or 5 x 5
// 'with_scale'. Units: metres and radians, the scale unitless.
Eigen::MatrixXd RangeModelInformation(const Map& map, const Pose2& T_map_sensor,
                                      const SensorModel& model,
                                      const std::vector<double>& angles_rad,
                                      const std::vector<int>& returns,
                                      bool with_scale);

// The pose components with an infinite bound ("x", "y", "theta_deg", as
// the report names them): empty unless 'o.degenerate'.
std::vector<std::string> UnknownComponents(const Observability& o);

// Eigen-analysis of 'information' (as RangeFisherInformation gives it)
// with 'length_m' scaling theta (see Observability::length_m).
Observability AnalyseInformation(const Eigen::Matrix3d& information,
                                 double length_m);

// RangeFisherInformation then AnalyseInformation at 'T_map_sensor', with
// the median range of the beams that hit a wall as 'length_m': what a
// planned placement allows. Beams the model would not detect (a near-grazing
// hit on a far wall of 'wall_reflectivity', as the simulator decides) carry
// no information: they return nothing.
Observability ObservabilityAt(const Map& map, const Pose2& T_map_sensor,
                              const SensorModel& model, int num_sweeps,
                              double wall_reflectivity = kWallReflectivity);

// The same for the beams actually measured: 'angles_rad' (sensor frame),
// each the mean of 'returns' valid returns. The bound of the data in hand:
// a beam the sensor dropped, or preprocessing rejected, does not count.
Observability ObservabilityOfBeams(const Map& map, const Pose2& T_map_sensor,
                                   const SensorModel& model,
                                   const std::vector<double>& angles_rad,
                                   const std::vector<int>& returns);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_OBSERVABILITY_H_
