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
  const int angle_min_col = Column(names, "angle_min");
  const int increment_col = Column(names, "angle_increment");
  const int range_min_col = Column(names, "range_min");
  const int range_max_col = Column(names, "range_max");
  if (angle_min_col < 0 || increment_col < 0 || range_min_col < 0 ||
      range_max_col < 0) {
    reader.Fail(
        "a LaserScan CSV header must name angle_min, angle_increment, "
        "range_min, range_max and the ranges");
  }
  // The ranges: one "ranges" column that the rest of each row fills, or
  // rostopic's ranges0, ranges1, ... in order.
  const int ranges_col = Column(names, "ranges");
  std::vector<int> range_cols = NumberedColumns(columns, "ranges", reader);
  // Not read, but a gap in them is a header damaged as the ranges' would be.
  NumberedColumns(columns, "intensities", reader);
  if (ranges_col >= 0) {
    if (!range_cols.empty()) {
      reader.Fail("both a column 'ranges' and ranges0, ...: name one");
    }
    if (ranges_col != static_cast<int>(names.size()) - 1) {
      reader.Fail("column 'ranges' must be the last: the rest of each row");
    }
  } else if (range_cols.empty()) {
    reader.Fail("no ranges: name a last column 'ranges', or ranges0, ...");
  }
  const std::string header_line = std::to_string(reader.line_number());

  Scans scans;
  double first_min = 0.0, first_increment = 0.0;
  while (reader.Next()) {
    const std::vector<std::string>& fields = reader.fields();
    if (ranges_col < 0 && fields.size() != names.size()) {
      reader.Fail("expected " + std::to_string(names.size()) +
                  " fields as in the header, found " +
                  std::to_string(fields.size()));
    }
    if (ranges_col >= 0 && fields.size() <= static_cast<size_t>(ranges_col)) {
      reader.Fail("expected at least " + std::to_string(ranges_col + 1) +
                  " fields, found " + std::to_string(fields.size()));
    }
    const double angle_min = reader.Finite(angle_min_col, "angle_min");
    const double increment = reader.Finite(increment_col, "angle_increment");
    const double range_min = reader.Finite(range_min_col, "range_min");
    const double range_max = reader.Finite(range_max_col, "range_max");
    const size_t n =
        ranges_col >= 0 ? fields.size() - ranges_col : range_cols.size();
    if (n > static_cast<size_t>(internal::kMaxBeamsPerSweep)) {
      reader.Fail(std::to_string(n) + " ranges: more than " +
                  std::to_string(internal::kMaxBeamsPerSweep) +
                  " beams a sweep");
    }
    if ((scans.size() + 1) * n > internal::kMaxBeams) {
      reader.Fail("more than " + std::to_string(internal::kMaxBeams) +
                  " beams in all: more sweeps than a calibration can use "
                  "(keep fewer)");
    }
    if (std::abs(angle_min) > 2.0 * M_PI + 1e-6) {
      reader.Fail("angle_min " + fields[angle_min_col] +
                  " rad is beyond +-2 pi: degrees?");
    }
    if (increment == 0.0 || std::abs(increment) * (n - 1) > 2.0 * M_PI + 1e-6) {
      reader.Fail("angle_increment " + fields[increment_col] +
                  " rad is zero or spreads the " + std::to_string(n) +
                  " beams beyond a full turn");
    }
    if (!(range_min >= 0.0 && range_max > range_min && range_max <= 1e5)) {
      reader.Fail("need 0 <= range_min < range_max <= 1e5 m, have " +
                  fields[range_min_col] + " and " + fields[range_max_col]);
    }
    if (scans.empty()) {
      first_min = angle_min;
      first_increment = increment;
    } else if (angle_min != first_min || increment != first_increment ||
               n != scans[0].size()) {
      reader.Fail(std::to_string(n) + " beams from angle_min " +
                  fields[angle_min_col] + " by " + fields[increment_col] +
                  " differ from the first row's: every sweep must have the "
                  "same beams");
    }
    Scan scan;
    for (size_t i = 0; i < n; ++i) {
      const size_t col = ranges_col >= 0 ? ranges_col + i : range_cols[i];
      const std::string& text = fields[col];
      double r = NAN;
      if (!text.empty() && !internal::ParseDouble(text, &r)) {
        reader.Fail("range " + std::to_string(i) + " '" + text.substr(0, 40) +
                    "' is not a number");
      }
      // ROS: values outside [range_min, range_max] are to be discarded.
      if (!(r >= range_min && r <= range_max && r > 0.0)) r = NAN;
      scan.angles_rad.push_back(angle_min + i * increment);
      // An increment below the angles' precision (1e-300 from 1) gives
      // beams of one angle, which Scan's strictly increasing angles exclude.
      if (i > 0 &&
          !(increment > 0.0 ? scan.angles_rad[i] > scan.angles_rad[i - 1]
                            : scan.angles_rad[i] < scan.angles_rad[i - 1])) {
        reader.Fail("angle_increment " + fields[increment_col] +
                    " rad is too small to tell beams " + std::to_string(i - 1) +
                    " and " + std::to_string(i) + " apart from angle_min " +
                    fields[angle_min_col]);
      }
      scan.ranges_m.push_back(r);
    }
    if (increment < 0.0) {
      std::reverse(scan.angles_rad.begin(), scan.angles_rad.end());
      std::reverse(scan.ranges_m.begin(), scan.ranges_m.end());
    }
    scans.push_back(scan);
  }
  if (scans.empty()) {
    throw InputError(file_name, 0,
                     "no messages after the header (line " + header_line + ")");
  }
  return scans;
}

}  // namespace lrfcal
