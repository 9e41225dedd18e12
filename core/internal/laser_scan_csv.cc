#include "core/internal/laser_scan_csv.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/internal/limits.h"
#include "core/internal/text_fields.h"

namespace lrfcal {
namespace {

// "%field.angle_min" -> "angle_min".
std::string ColumnName(std::string name) {
  if (!name.empty() && name[0] == '%') name.erase(0, 1);
  if (name.rfind("field.", 0) == 0) name.erase(0, 6);
  return name;
}

// The index of column 'name' in 'names', or -1.
int Column(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// The columns 'prefix'0, 'prefix'1, ... (rostopic's ranges0, ...) of the
// header with 'columns' (name -> index, each name once), in index order;
// empty when there are none. Fails unless they are side by side with every
// index from 0 to the highest: a column left out would make every later
// beam another's.
std::vector<int> NumberedColumns(const std::map<std::string, int>& columns,
                                 const std::string& prefix,
                                 const internal::FieldReader& reader) {
  std::map<int, int> by_index;  // index -> column
  for (const auto& [name, col] : columns) {
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix))
      continue;
    const std::string index = name.substr(prefix.size());
    if (index.find_first_not_of("0123456789") != std::string::npos) continue;
    if (index.size() > 9 || (index.size() > 1 && index[0] == '0')) {
      reader.Fail("column '" + name + "' is not one of " + prefix + "0, " +
                  prefix + "1, ...");
    }
    by_index[std::stoi(index)] = col;
  }
  std::vector<int> cols;
  for (const auto& [index, col] : by_index) {
    const int expected = static_cast<int>(cols.size());
    if (index != expected) {
      reader.Fail("column '" + prefix + std::to_string(expected) +
                  "' is missing: " + prefix + "0 to " + prefix +
                  std::to_string(by_index.rbegin()->first) +
                  " must all be there");
    }
    if (!cols.empty() && col != cols.back() + 1) {
      reader.Fail("columns " + prefix + "0, " + prefix +
                  "1, ... must be side by side");
    }
    cols.push_back(col);
  }
  return cols;
}

// The columns a LaserScan CSV's header names.
struct LaserScanColumns {
  size_t count = 0;  // the header's fields
  int angle_min = -1;
  int increment = -1;
  int range_min = -1;
  int range_max = -1;
  // The ranges: one "ranges" column that the rest of each row fills
  // (ranges, its index), or rostopic's ranges0, ranges1, ... in order
  // (numbered_ranges).
  int ranges = -1;
  std::vector<int> numbered_ranges;
};

// The columns of the header, the reader's line: each named once, the
// ranges' either way, the last or side by side.
LaserScanColumns ReadLaserScanHeader(const internal::FieldReader& reader) {
  std::vector<std::string> names;
  for (const std::string& f : reader.fields()) names.push_back(ColumnName(f));
  // A column twice would leave which one is meant to a guess.
  std::map<std::string, int> columns;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto [it, added] = columns.emplace(names[i], static_cast<int>(i));
    if (!added) {
      reader.Fail("column '" + names[i] + "' appears twice (columns " +
                  std::to_string(it->second + 1) + " and " +
                  std::to_string(i + 1) + ")");
    }
  }
  LaserScanColumns cols;
  cols.count = names.size();
  cols.angle_min = Column(names, "angle_min");
  cols.increment = Column(names, "angle_increment");
  cols.range_min = Column(names, "range_min");
  cols.range_max = Column(names, "range_max");
  if (cols.angle_min < 0 || cols.increment < 0 || cols.range_min < 0 ||
      cols.range_max < 0) {
    reader.Fail(
        "a LaserScan CSV header must name angle_min, angle_increment, "
        "range_min, range_max and the ranges");
  }
  cols.ranges = Column(names, "ranges");
  cols.numbered_ranges = NumberedColumns(columns, "ranges", reader);
  // Not read, but a gap in them is a header damaged as the ranges' would be.
  NumberedColumns(columns, "intensities", reader);
  if (cols.ranges >= 0) {
    if (!cols.numbered_ranges.empty()) {
      reader.Fail("both a column 'ranges' and ranges0, ...: name one");
    }
    if (cols.ranges != static_cast<int>(names.size()) - 1) {
      reader.Fail("column 'ranges' must be the last: the rest of each row");
    }
  } else if (cols.numbered_ranges.empty()) {
    reader.Fail("no ranges: name a last column 'ranges', or ranges0, ...");
  }
  return cols;
}

// What a message row says of its beams.
struct LaserScanBeams {
  size_t n = 0;  // beams
  double angle_min = 0.0;
  double increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
};

// The beams of the reader's row, checked, and the same as the first row's
// ('scans'[0], 'first_min' and 'first_increment', set by the first).
LaserScanBeams ReadLaserScanBeams(const internal::FieldReader& reader,
                                  const LaserScanColumns& cols,
                                  const Scans& scans, double* first_min,
                                  double* first_increment) {
  const std::vector<std::string>& fields = reader.fields();
  if (cols.ranges < 0 && fields.size() != cols.count) {
    reader.Fail("expected " + std::to_string(cols.count) +
                " fields as in the header, found " +
                std::to_string(fields.size()));
  }
  if (cols.ranges >= 0 && fields.size() <= static_cast<size_t>(cols.ranges)) {
    reader.Fail("expected at least " + std::to_string(cols.ranges + 1) +
                " fields, found " + std::to_string(fields.size()));
  }
  LaserScanBeams b;
  b.angle_min = reader.Finite(cols.angle_min, "angle_min");
  b.increment = reader.Finite(cols.increment, "angle_increment");
  b.range_min = reader.Finite(cols.range_min, "range_min");
  b.range_max = reader.Finite(cols.range_max, "range_max");
  b.n = cols.ranges >= 0 ? fields.size() - cols.ranges
                         : cols.numbered_ranges.size();
  const size_t n = b.n;
  if (n > static_cast<size_t>(internal::kMaxBeamsPerSweep)) {
    reader.Fail(std::to_string(n) + " ranges: more than " +
                std::to_string(internal::kMaxBeamsPerSweep) + " beams a sweep");
  }
  if ((scans.size() + 1) * n > internal::kMaxBeams) {
    reader.Fail("more than " + std::to_string(internal::kMaxBeams) +
                " beams in all: more sweeps than a calibration can use "
                "(keep fewer)");
  }
  if (std::abs(b.angle_min) > 2.0 * M_PI + 1e-6) {
    reader.Fail("angle_min " + fields[cols.angle_min] +
                " rad is beyond +-2 pi: degrees?");
  }
  if (b.increment == 0.0 ||
      std::abs(b.increment) * (n - 1) > 2.0 * M_PI + 1e-6) {
    reader.Fail("angle_increment " + fields[cols.increment] +
                " rad is zero or spreads the " + std::to_string(n) +
                " beams beyond a full turn");
  }
  if (!(b.range_min >= 0.0 && b.range_max > b.range_min &&
        b.range_max <= 1e5)) {
    reader.Fail("need 0 <= range_min < range_max <= 1e5 m, have " +
                fields[cols.range_min] + " and " + fields[cols.range_max]);
  }
  if (scans.empty()) {
    *first_min = b.angle_min;
    *first_increment = b.increment;
  } else if (b.angle_min != *first_min || b.increment != *first_increment ||
             n != scans[0].size()) {
    reader.Fail(std::to_string(n) + " beams from angle_min " +
                fields[cols.angle_min] + " by " + fields[cols.increment] +
                " differ from the first row's: every sweep must have the "
                "same beams");
  }
  return b;
}

// The sweep of the reader's row: its beams in increasing angle, a range
// outside [range_min, range_max] (or none) as NaN.
Scan ReadLaserScanRow(const internal::FieldReader& reader,
                      const LaserScanColumns& cols, const LaserScanBeams& b) {
  const std::vector<std::string>& fields = reader.fields();
  const double angle_min = b.angle_min, increment = b.increment;
  Scan scan;
  for (size_t i = 0; i < b.n; ++i) {
    const size_t col =
        cols.ranges >= 0 ? cols.ranges + i : cols.numbered_ranges[i];
    const std::string& text = fields[col];
    double r = NAN;
    if (!text.empty() && !internal::ParseDouble(text, &r)) {
      reader.Fail("range " + std::to_string(i) + " '" + text.substr(0, 40) +
                  "' is not a number");
    }
    // ROS: values outside [range_min, range_max] are to be discarded.
    if (!(r >= b.range_min && r <= b.range_max && r > 0.0)) r = NAN;
    scan.angles_rad.push_back(angle_min + i * increment);
    // An increment below the angles' precision (1e-300 from 1) gives
    // beams of one angle, which Scan's strictly increasing angles exclude.
    if (i > 0 &&
        !(increment > 0.0 ? scan.angles_rad[i] > scan.angles_rad[i - 1]
                          : scan.angles_rad[i] < scan.angles_rad[i - 1])) {
      reader.Fail("angle_increment " + fields[cols.increment] +
                  " rad is too small to tell beams " + std::to_string(i - 1) +
                  " and " + std::to_string(i) + " apart from angle_min " +
                  fields[cols.angle_min]);
    }
    scan.ranges_m.push_back(r);
  }
  if (increment < 0.0) {
    std::reverse(scan.angles_rad.begin(), scan.angles_rad.end());
    std::reverse(scan.ranges_m.begin(), scan.ranges_m.end());
  }
  return scan;
}

}  // namespace

bool IsLaserScanCsvHeader(const std::vector<std::string>& fields) {
  std::vector<std::string> names;
  for (const std::string& f : fields) names.push_back(ColumnName(f));
  return Column(names, "angle_min") >= 0 &&
         Column(names, "angle_increment") >= 0;
}

Scans ParseLaserScanCsv(std::istream& in, const std::string& file_name) {
  internal::FieldReader reader(&in, file_name);
  if (!reader.Next()) throw InputError(file_name, 0, "empty LaserScan CSV");
  const LaserScanColumns cols = ReadLaserScanHeader(reader);
  const std::string header_line = std::to_string(reader.line_number());
  Scans scans;
  double first_min = 0.0, first_increment = 0.0;
  while (reader.Next()) {
    const LaserScanBeams beams =
        ReadLaserScanBeams(reader, cols, scans, &first_min, &first_increment);
    scans.push_back(ReadLaserScanRow(reader, cols, beams));
  }
  if (scans.empty()) {
    throw InputError(file_name, 0,
                     "no messages after the header (line " + header_line + ")");
  }
  return scans;
}

}  // namespace lrfcal
