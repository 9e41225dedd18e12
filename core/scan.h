#ifndef LRFCAL_CORE_SCAN_H_
#define LRFCAL_CORE_SCAN_H_

#include <Eigen/Core>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/sensor_model.h"

namespace lrfcal {

// One sweep of a 2D LRF: beam angles (sensor frame, x forward,
// counter-clockwise, radians, strictly increasing) and ranges in metres. An
// invalid return (no echo, out of range) is kept, as NaN, so every sweep of a
// sensor has the same beams.
struct Scan {
  std::vector<double> angles_rad;
  std::vector<double> ranges_m;

  size_t size() const { return angles_rad.size(); }
  static bool IsValidRange(double range_m) { return range_m > 0.0; }
  int NumValid() const;
};

// Many sweeps of one fixed sensor, all with the same beam angles.
using Scans = std::vector<Scan>;

// Reads the scans of one sensor, choosing the reader by the file:
//   *.log, or a first line that is a CARMEN message: a CARMEN log
//     (core/carmen_log.h, default options: FLASER beams over 180 degrees);
//   a header naming angle_min and angle_increment: ROS LaserScan messages
//     as CSV (core/laser_scan_csv.h);
//   anything else: the scans CSV below (ParseScans).
// Throws InputError naming the file, the line and the problem.
Scans LoadScans(const std::string& path);
// The same, adding to 'warnings' what the file says about its sweeps that
// calibrating them as one fixed sensor's would get wrong: a CARMEN log
// whose logged laser pose moves (a robot's log, whose sweeps are averaged).
Scans LoadScans(const std::string& path, std::vector<std::string>* warnings);

// Reads the scans CSV of README.md ("File formats"): header
// "scan,angle_deg,range_m" with an optional 4th column "intensity"; one row a
// beam; sweeps numbered 0..K-1 in order; an invalid return is "nan", empty,
// "inf" or 0.
Scans ParseScans(std::istream& in, const std::string& file_name);

// Writes 'scans' in the format LoadScans reads; invalid returns as "nan".
void WriteScans(const Scans& scans, std::ostream& out);

// Throws InputError (naming 'file_name') when a beam angle lies outside the
// model's field of view or no sweep has a valid return.
void CheckScansAgainstModel(const Scans& scans, const SensorModel& model,
                            const std::string& file_name);

// What in 'scans' 'model' does not describe, one line each for the user
// (none when all is well): returns below the model's min range (which
// Preprocess takes as no return), and more returns beyond its max range than
// the 99% point of Binomial(returns, 1%), 1% a generous rate of spurious far
// returns: a sign of the wrong model (sim180's 100 m scans read as an
// urg04lx's 4 m ones lose their far beams' information and look
// degenerate). Calibrate adds them to its notes.
std::vector<std::string> ScanModelWarnings(const Scans& scans,
                                           const SensorModel& model);

// Whether the map's size agrees with the distances 'scans' measure, one
// line for the user when it does not by orders of magnitude (none when it
// does): a map in the wrong units (a drawing in millimetres read as metres,
// a ROS map with a wrong resolution). The median return r of the scans is a
// typical distance from the sensor to what it sees, and a sensor in the map
// sees its walls:
// - the map is wider than 1000 r: the factor of the mm-for-m mistake (a
//   5 m room in millimetres read as metres spans 5 km; a site that big
//   seen by a sensor whose returns are metres long is a map to crop);
// - the map is narrower than r / 10: the sensor's typical return reaches
//   ten times past the whole map (metres read as centimetres or smaller).
// The line names --map_units (a DXF), the CSV's metres and the ROS
// resolution. Calibrate adds it to its notes.
std::vector<std::string> MapScaleWarnings(const Scans& scans,
                                          const Bounds& map_bounds);

// One averaged sweep: the beams that survived the preprocessing (paper
// §3.1, core/internal/preprocess.h), each with its range and that range's
// standard deviation. A calibration reports it (CalibrationResult).
struct PreprocessedScan {
  std::vector<double> angles_rad;
  std::vector<double> ranges_m;
  std::vector<double> range_std_m;
  std::vector<int> num_returns;  // valid returns averaged per beam

  int num_sweeps = 0;
  int beams_total = 0;
  int beams_dropped_few_returns = 0;
  int beams_dropped_non_normal = 0;
  int returns_dropped_stray = 0;  // over all beams
  // Returns below the model's min_range_m, taken as no return (over all
  // beams; ScanModelWarnings tells the user).
  int returns_below_min_range = 0;
  // Pooled sample standard deviation of one return, from beams with enough
  // returns (0 when there were none): to compare with the model's std_m.
  double sigma_one_return_m = 0.0;
  static constexpr const char* kNormalityTest = "Anderson-Darling";

  size_t size() const { return ranges_m.size(); }
  // Beam end points in the sensor frame.
  std::vector<Eigen::Vector2d> Points() const;
};

}  // namespace lrfcal

#endif  // LRFCAL_CORE_SCAN_H_
