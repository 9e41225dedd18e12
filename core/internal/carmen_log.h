#ifndef LRFCAL_CORE_INTERNAL_CARMEN_LOG_H_
#define LRFCAL_CORE_INTERNAL_CARMEN_LOG_H_

#include <istream>
#include <string>
#include <vector>

#include "core/pose2.h"
#include "core/scan.h"

namespace lrfcal {

struct CarmenOptions {
  // FLASER lines carry no beam angles: beam i of n is taken at
  // -fov/2 + i * fov / n (the classic SICK LMS logs: 180 degrees, beams at
  // -90, -89, ..., +89 for 180 readings).
  double flaser_fov_deg = 180.0;
  // Ranges at or beyond this are no return (NaN). 0: for ROBOTLASER1 the
  // line's own maximum_range; for FLASER the log's largest range when at
  // least 0.5% of the beams have exactly it (the value the logger wrote for
  // no echo: 81.83 m in the Intel log, 50 m in ACES), else none.
  double max_range_m = 0.0;
  // The message to read: "FLASER", "ROBOTLASER1", or "" for whichever the
  // log has (a log with both is an error: they may be two lasers).
  std::string message;

  bool IsValid(std::string* error) const;
};

// The sweeps of one laser in a CARMEN log, with what the log says of each.
struct CarmenLog {
  Scans scans;
  // The laser's pose in the world frame as logged, per sweep (in the
  // classic corrected logs a SLAM estimate, good to a few centimetres).
  std::vector<Pose2> laser_poses;
  std::vector<double> timestamps_s;  // the ipc timestamp, per sweep
  std::vector<int> lines;            // the log line of each sweep
  std::string message;               // "FLASER" or "ROBOTLASER1"
  // The no-return threshold applied to FLASER sweeps (infinity: none); for
  // ROBOTLASER1 that of the last line.
  double max_range_m = 0.0;
};

// Reads FLASER lines
//   FLASER n r_0 ... r_{n-1} x y theta odom_x odom_y odom_theta
//          ipc_timestamp host logger_timestamp
// or ROBOTLASER1 lines
//   ROBOTLASER1 laser_type start_angle fov angular_resolution max_range
//          accuracy remission_mode n r_0 ... r_{n-1} m rem_0 ... rem_{m-1}
//          laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv
//          forward_safety_dist side_safety_dist turn_axis ipc_timestamp
//          host logger_timestamp
// (metres, radians), one sweep each; beam angles from 'options' for FLASER,
// start_angle + i * angular_resolution for ROBOTLASER1. Other messages
// (ODOM, PARAM, NEFF, RAWLASER1, ...) and '#' comments are skipped. Every
// sweep must have the same beams. A range of 0 or at/beyond the no-return
// threshold is NaN. Throws InputError naming the file, the line and the
// problem; CHECKs that 'options' are valid.
CarmenLog ParseCarmenLog(std::istream& in, const std::string& file_name,
                         const CarmenOptions& options = CarmenOptions());
CarmenLog LoadCarmenLog(const std::string& path,
                        const CarmenOptions& options = CarmenOptions());

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_CARMEN_LOG_H_
