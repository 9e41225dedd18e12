#include "core/scan.h"

#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/internal/carmen_log.h"
#include "core/internal/file_io.h"
#include "core/internal/laser_scan_csv.h"
#include "core/internal/limits.h"
#include "core/internal/statistics.h"
#include "core/internal/text_fields.h"
#include "core/pose2.h"

namespace lrfcal {

int Scan::NumValid() const {
  int n = 0;
  for (double r : ranges_m) n += IsValidRange(r) ? 1 : 0;
  return n;
}

namespace {

// Whether the reader's line, the first, is the header (its first field no
// number); fails unless its columns are the ones read. 'columns': the
// header's count.
bool ReadScansHeader(const internal::FieldReader& reader, size_t* columns) {
  const std::vector<std::string>& fields = reader.fields();
  double unused;
  if (internal::ParseDouble(fields[0], &unused)) return false;
  // Header: check that the columns are the ones we read.
  if (fields.size() < 3 || fields[0] != "scan" || fields[1] != "angle_deg" ||
      fields[2] != "range_m") {
    reader.Fail("header must be scan,angle_deg,range_m[,intensity]");
  }
  *columns = fields.size();
  if (*columns > 4) reader.Fail("header has more than 4 columns");
  return true;
}

// The sweep the reader's line is a beam of: the last one, or a new one
// after it (added to 'scans').
size_t ReadSweepNumber(const internal::FieldReader& reader, Scans* scans) {
  const std::vector<std::string>& fields = reader.fields();
  const double scan_value = reader.Finite(0, "scan");
  if (scan_value != std::floor(scan_value) || scan_value < 0) {
    reader.Fail("scan '" + fields[0] + "' is not a sweep number 0, 1, ...");
  }
  // Compared as doubles: a huge sweep number does not fit a size_t.
  if (scan_value == static_cast<double>(scans->size())) {
    scans->emplace_back();
  } else if (scan_value + 1.0 != static_cast<double>(scans->size())) {
    reader.Fail("scan " + fields[0] + " out of order: expected " +
                (scans->empty() ? std::string("0")
                                : std::to_string(scans->size() - 1) + " or " +
                                      std::to_string(scans->size())));
  }
  return static_cast<size_t>(scan_value);
}

// The range of the reader's line in metres: NaN for no return (empty,
// infinite or 0).
double ReadRange(const internal::FieldReader& reader) {
  double range = 0.0;
  const std::string& range_text = reader.fields()[2];
  if (range_text.empty()) {
    range = NAN;
  } else if (!internal::ParseDouble(range_text, &range)) {
    reader.Fail("range_m '" + range_text + "' is not a number");
  }
  if (std::isinf(range) || range == 0.0) range = NAN;  // no return
  if (range < 0.0) reader.Fail("range_m " + range_text + " is negative");
  if (range > 1e5) reader.Fail("range_m " + range_text + " is beyond 100 km");
  return range;
}

// Fails unless the beam at 'angle' comes after the sweep's others and is
// one of sweep 0's, in the same place.
void CheckBeamAngle(const internal::FieldReader& reader, const Scans& scans,
                    size_t scan_index, double angle) {
  const Scan& scan = scans.back();
  if (!scan.angles_rad.empty() && !(angle > scan.angles_rad.back())) {
    reader.Fail("angle_deg " + reader.fields()[1] +
                " does not increase within the sweep (repeated or unsorted)");
  }
  if (scans.size() > 1) {
    const Scan& reference = scans.front();
    const size_t i = scan.angles_rad.size();
    if (i >= reference.size() ||
        std::abs(reference.angles_rad[i] - angle) > 1e-9) {
      reader.Fail("sweep " + std::to_string(scan_index) + " beam " +
                  std::to_string(i) +
                  " has an angle sweep 0 does not have: every sweep must "
                  "have the same beams");
    }
  }
}

}  // namespace

Scans ParseScans(std::istream& in, const std::string& file_name) {
  internal::FieldReader reader(&in, file_name);
  Scans scans;
  bool first = true;
  size_t columns = 0;
  size_t beams = 0;
  while (reader.Next()) {
    const std::vector<std::string>& fields = reader.fields();
    if (first) {
      first = false;
      if (ReadScansHeader(reader, &columns)) continue;
    }
    if (fields.size() < 3 || fields.size() > 4 ||
        (columns != 0 && fields.size() != columns)) {
      reader.Fail("expected " +
                  std::string(columns == 4
                                  ? "4 fields scan,angle_deg,range_m,intensity"
                                  : "3 fields scan,angle_deg,range_m") +
                  ", found " + std::to_string(fields.size()));
    }
    const size_t scan_index = ReadSweepNumber(reader, &scans);
    const double angle_deg = reader.Finite(1, "angle_deg");
    if (std::abs(angle_deg) > 360.0) {
      reader.Fail("angle_deg " + fields[1] + " is beyond +-360");
    }
    const double range = ReadRange(reader);
    const double angle = DegToRad(angle_deg);
    CheckBeamAngle(reader, scans, scan_index, angle);
    if (++beams > internal::kMaxBeams) {
      reader.Fail("more than " + std::to_string(internal::kMaxBeams) +
                  " beams in all: more sweeps than a calibration can use "
                  "(keep fewer)");
    }
    Scan& scan = scans.back();
    scan.angles_rad.push_back(angle);
    scan.ranges_m.push_back(range);
  }
  if (scans.empty()) throw InputError(file_name, 0, "no beams in scans file");
  for (size_t k = 1; k < scans.size(); ++k) {
    if (scans[k].size() != scans[0].size()) {
      throw InputError(file_name, 0,
                       "sweep " + std::to_string(k) + " has " +
                           std::to_string(scans[k].size()) +
                           " beams, sweep 0 has " +
                           std::to_string(scans[0].size()));
    }
  }
  return scans;
}

namespace {

// What a CARMEN log's laser poses say against one fixed sensor: a pose that
// moves by more than a millimetre, or turns by more than 1e-4 rad (a
// millimetre at 10 m), moves the beams by more than any LRF's range noise
// (a millimetre at best) between the sweeps that calibrate averages.
void CarmenPoseWarnings(const CarmenLog& log,
                        std::vector<std::string>* warnings) {
  if (log.laser_poses.size() < 2) return;
  double moved = 0.0, turned = 0.0;
  for (const Pose2& p : log.laser_poses) {
    const PoseError e = ComparePoses(log.laser_poses.front(), p);
    moved = std::max(moved, e.position_m);
    turned = std::max(turned, e.heading_rad);
  }
  if (moved <= 1e-3 && turned <= 1e-4) return;
  char text[400];
  std::snprintf(text, sizeof(text),
                "the log's laser pose moves by up to %.3g m and %.3g deg over "
                "its %zu sweeps: a moving robot's sweeps, which calibrate "
                "averages as one fixed sensor's; give it the sweeps of one "
                "stop, or one sweep",
                moved, RadToDeg(turned), log.laser_poses.size());
  warnings->push_back(text);
}

}  // namespace

Scans LoadScans(const std::string& path) {
  std::vector<std::string> warnings;
  return LoadScans(path, &warnings);
}

Scans LoadScans(const std::string& path, std::vector<std::string>* warnings) {
  CHECK(warnings != nullptr);
  auto carmen = [&](std::istream& in) {
    CarmenLog log = ParseCarmenLog(in, path);
    CarmenPoseWarnings(log, warnings);
    return std::move(log.scans);
  };
  std::ifstream in;
  OpenForReading(path, "scans file", &in);
  std::string ext;
  const size_t dot = path.find_last_of('.');
  if (dot != std::string::npos && path.find('/', dot) == std::string::npos) {
    ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(c));
  }
  if (ext == "log") return carmen(in);
  // Otherwise the first line tells: a CARMEN message, a LaserScan header, or
  // the scans CSV (with or without its header).
  std::vector<std::string> first;
  {
    internal::FieldReader peek(&in, path);
    if (peek.Next()) first = peek.fields();
  }
  in.clear();
  if (!in.seekg(0)) {
    throw InputError(path, 0,
                     "cannot read the scans twice (a pipe?): give a file");
  }
  if (!first.empty() && (first[0] == "FLASER" || first[0] == "ROBOTLASER1" ||
                         first[0] == "ODOM" || first[0] == "PARAM")) {
    return carmen(in);
  }
  if (IsLaserScanCsvHeader(first)) return ParseLaserScanCsv(in, path);
  return ParseScans(in, path);
}

void WriteScans(const Scans& scans, std::ostream& out) {
  out << "scan,angle_deg,range_m\n";
  char line[96];
  for (size_t k = 0; k < scans.size(); ++k) {
    const Scan& scan = scans[k];
    for (size_t i = 0; i < scan.size(); ++i) {
      const double r = scan.ranges_m[i];
      if (Scan::IsValidRange(r)) {
        std::snprintf(line, sizeof(line), "%zu,%.6f,%.4f\n", k,
                      RadToDeg(scan.angles_rad[i]), r);
      } else {
        std::snprintf(line, sizeof(line), "%zu,%.6f,nan\n", k,
                      RadToDeg(scan.angles_rad[i]));
      }
      out << line;
    }
  }
}

void CheckScansAgainstModel(const Scans& scans, const SensorModel& model,
                            const std::string& file_name) {
  if (scans.empty()) throw InputError(file_name, 0, "no sweeps");
  // Half a beam of slack: files round angles.
  const double half_fov =
      0.5 * model.fov_rad + 0.5 * model.angular_resolution_rad;
  for (double a : scans.front().angles_rad) {
    if (std::abs(a) > half_fov) {
      throw InputError(file_name, 0,
                       "beam angle " + std::to_string(RadToDeg(a)) +
                           " deg is outside the field of view of sensor '" +
                           model.name + "' (+-" +
                           std::to_string(RadToDeg(0.5 * model.fov_rad)) +
                           " deg): the scans of another sensor model?");
    }
  }
  int valid = 0;
  for (const Scan& s : scans) valid += s.NumValid();
  if (valid == 0)
    throw InputError(file_name, 0, "no valid returns in any sweep");
}

namespace {

// The share of returns a sensor gives beyond its max range: spurious far
// echoes (multipath off a shiny surface, a reflector's flare) that a
// driver passes on. 1%, generous: a real sensor clips at its max range and
// gives almost none, so many more are the scans of a longer-ranged sensor.
constexpr double kSpuriousFarReturnRate = 0.01;

}  // namespace

std::vector<std::string> ScanModelWarnings(const Scans& scans,
                                           const SensorModel& model) {
  int valid = 0, below = 0, beyond = 0;
  for (const Scan& s : scans) {
    for (double r : s.ranges_m) {
      if (!Scan::IsValidRange(r)) continue;
      ++valid;
      below += r < model.min_range_m;
      // One linear resolution of slack: a reading at max range rounded up.
      beyond += r > model.max_range_m + model.linear_resolution_m;
    }
  }
  std::vector<std::string> warnings;
  char text[400];
  if (below > 0) {
    std::snprintf(text, sizeof(text),
                  "%d of %d returns lie below the min range %g m of sensor "
                  "model '%s': taken as no return",
                  below, valid, model.min_range_m, model.name.c_str());
    warnings.push_back(text);
  }
  if (beyond > internal::BinomialQuantile99(valid, kSpuriousFarReturnRate)) {
    std::snprintf(text, sizeof(text),
                  "%d of %d returns (%.1f%%) lie beyond the max range %g m of "
                  "sensor model '%s', more than the %g%% of spurious far "
                  "returns such a sensor gives: the scans of another sensor "
                  "model?",
                  beyond, valid, 100.0 * beyond / valid, model.max_range_m,
                  model.name.c_str(), 100.0 * kSpuriousFarReturnRate);
    warnings.push_back(text);
  }
  return warnings;
}

std::vector<std::string> MapScaleWarnings(const Scans& scans,
                                          const Bounds& map_bounds) {
  // See the header: a thousand times (the mm-for-m factor) too wide, or a
  // tenth too narrow.
  constexpr double kTooWide = 1000.0, kTooNarrow = 0.1;
  std::vector<double> ranges;
  for (const Scan& s : scans) {
    for (double r : s.ranges_m) {
      if (Scan::IsValidRange(r)) ranges.push_back(r);
    }
  }
  if (ranges.empty()) return {};
  const double median = internal::Median(std::move(ranges));
  const double span = (map_bounds.max - map_bounds.min).maxCoeff();
  if (span <= kTooWide * median && span >= kTooNarrow * median) return {};
  char text[400];
  std::snprintf(text, sizeof(text),
                "the map spans %.3g m, %.3g times the scans' median return "
                "of %.3g m: wrong map units? (a DXF: set them with "
                "--map_units=m|mm|cm|in|ft; a CSV is read in metres; a ROS "
                "map: its resolution)",
                span, span / median, median);
  return {text};
}

}  // namespace lrfcal
