#ifndef LRFCAL_CORE_INTERNAL_LASER_SCAN_CSV_H_
#define LRFCAL_CORE_INTERNAL_LASER_SCAN_CSV_H_

#include <istream>
#include <string>
#include <vector>

#include "core/scan.h"

namespace lrfcal {

// Reads ROS sensor_msgs/LaserScan messages exported as CSV, one message a
// row, the columns named by a header line. Names may carry rostopic's
// "field." prefix and a leading '%'. Needed: angle_min, angle_increment
// (radians), range_min, range_max (metres), and the ranges, either as
// columns ranges0, ranges1, ... (what `rostopic echo -p` writes) or as one
// last column "ranges" that the rest of each row fills:
//   angle_min,angle_increment,range_min,range_max,ranges
//   -1.5708,0.0174533,0.02,30,2.51,2.50,nan,...
// Other columns (time, header.*, angle_max, scan_time, intensities*) are
// ignored, but a column named twice, or a gap in ranges0..N (or
// intensities0..N), is an error. A range that is not finite, empty, or outside
// [range_min, range_max] is NaN, as ROS defines. Every row must have the same
// beams; a negative increment is read as beams in reverse order. Throws
// InputError naming the file, the line and the problem.
Scans ParseLaserScanCsv(std::istream& in, const std::string& file_name);

// True when a first line's 'fields' are a LaserScan CSV header (they name
// angle_min and angle_increment).
bool IsLaserScanCsvHeader(const std::vector<std::string>& fields);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_LASER_SCAN_CSV_H_
