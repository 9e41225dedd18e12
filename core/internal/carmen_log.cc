#include "core/internal/carmen_log.h"

#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/limits.h"
#include "core/internal/text_fields.h"
#include "core/internal/wall_builder.h"

namespace lrfcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxReadings = internal::kMaxBeamsPerSweep;

// A whole number in [min, max] in field 'i'.
int Count(const internal::FieldReader& reader, size_t i,
          const std::string& what, int min, int max) {
  const double v = reader.Finite(i, what);
  if (v != std::floor(v)) {
    reader.Fail(what + " '" + reader.fields()[i] + "' is not a whole number");
  }
  if (v < min || v > max) {
    reader.Fail(what + " " + reader.fields()[i] + " is outside [" +
                std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<int>(v);
}

// A range reading in metres: finite, not negative.
double Range(const internal::FieldReader& reader, size_t i, int beam) {
  const double r = reader.Finite(i, "range " + std::to_string(beam));
  if (r < 0.0) {
    reader.Fail("range " + std::to_string(beam) + " " + reader.fields()[i] +
                " is negative");
  }
  if (r > 1e5) {
    reader.Fail("range " + std::to_string(beam) + " " + reader.fields()[i] +
                " is beyond 100 km");
  }
  return r;
}

Pose2 LaserPose(const internal::FieldReader& reader, size_t i) {
  const double x = reader.Finite(i, "laser x");
  const double y = reader.Finite(i + 1, "laser y");
  const double theta = reader.Finite(i + 2, "laser theta");
  if (std::abs(x) > internal::kMaxCoordinateM ||
      std::abs(y) > internal::kMaxCoordinateM) {
    reader.Fail("laser pose beyond 1e8 m");
  }
  if (std::abs(theta) > 1e3) reader.Fail("laser theta beyond 1000 rad");
  return Pose2(x, y, theta);  // Pose2 normalises theta
}

bool IsMessageName(const std::string& name) {
  return !name.empty() && std::isupper(static_cast<unsigned char>(name[0])) &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return std::isupper(static_cast<unsigned char>(c)) ||
                  std::isdigit(static_cast<unsigned char>(c)) || c == '_';
         });
}

// NaN for no return: 0 (what loggers write for a dropped reading) or at or
// beyond 'max_range_m'.
double Reading(double r, double max_range_m) {
  return r == 0.0 || r >= max_range_m ? NAN : r;
}

// A FLASER line: its beams' angles over the field of view into 'scan', its
// laser pose and timestamp into 'log', and its raw ranges into
// 'flaser_ranges', kept until the no-return threshold is known.
void ReadFlaser(const internal::FieldReader& reader,
                const CarmenOptions& options, int first_line, CarmenLog* log,
                Scan* scan, std::vector<std::vector<double>>* flaser_ranges) {
  const std::vector<std::string>& fields = reader.fields();
  const bool first = log->scans.empty();
  const int n = Count(reader, 1, "num_readings", 1, kMaxReadings);
  const size_t want = static_cast<size_t>(n) + 11;
  if (fields.size() != want) {
    reader.Fail("FLASER with " + std::to_string(n) + " readings needs " +
                std::to_string(want) + " fields, has " +
                std::to_string(fields.size()));
  }
  if (!first && static_cast<size_t>(n) != log->scans[0].size()) {
    reader.Fail("FLASER has " + std::to_string(n) +
                " readings, the first (line " + std::to_string(first_line) +
                ") had " + std::to_string(log->scans[0].size()) +
                ": every sweep must have the same beams");
  }
  std::vector<double> ranges;
  const double fov = DegToRad(options.flaser_fov_deg);
  for (int i = 0; i < n; ++i) {
    ranges.push_back(Range(reader, 2 + i, i));
    scan->angles_rad.push_back(-0.5 * fov + i * fov / n);
  }
  log->laser_poses.push_back(LaserPose(reader, 2 + n));
  log->timestamps_s.push_back(reader.Finite(8 + n, "ipc_timestamp"));
  flaser_ranges->push_back(ranges);
}

// What a ROBOTLASER1 line says of its beams.
struct RobotLaserBeams {
  int n = 0;  // readings
  int m = 0;  // remissions
  double start = 0.0;
  double step = 0.0;
  double max_range = 0.0;
};

// A ROBOTLASER1 line's beams, checked, and the same as the first line's
// ('robot_start' and 'robot_step', set by the first).
RobotLaserBeams ReadRobotLaserBeams(const internal::FieldReader& reader,
                                    const CarmenLog& log, int first_line,
                                    double* robot_start, double* robot_step) {
  const std::vector<std::string>& fields = reader.fields();
  const bool first = log.scans.empty();
  RobotLaserBeams beams;
  const int n = Count(reader, 8, "num_readings", 1, kMaxReadings);
  const int m = fields.size() > 9u + n
                    ? Count(reader, 9 + n, "num_remissions", 0, kMaxReadings)
                    : 0;
  const size_t want = static_cast<size_t>(n) + m + 24;
  if (fields.size() != want) {
    reader.Fail("ROBOTLASER1 with " + std::to_string(n) + " readings and " +
                std::to_string(m) + " remissions needs " +
                std::to_string(want) + " fields, has " +
                std::to_string(fields.size()));
  }
  const double start = reader.Finite(2, "start_angle");
  const double step = reader.Finite(4, "angular_resolution");
  const double max_range = reader.Finite(5, "maximum_range");
  if (std::abs(start) > 2.0 * M_PI + 1e-6) {
    reader.Fail("start_angle " + fields[2] + " rad is beyond +-2 pi");
  }
  if (step == 0.0 || std::abs(step) * (n - 1) > 2.0 * M_PI + 1e-6) {
    reader.Fail("angular_resolution " + fields[4] +
                " rad is zero or spreads the beams beyond a full turn");
  }
  if (!(max_range > 0.0 && max_range <= 1e5)) {
    reader.Fail("maximum_range " + fields[5] + " is not in (0, 1e5] m");
  }
  if (first) {
    *robot_start = start;
    *robot_step = step;
  } else if (static_cast<size_t>(n) != log.scans[0].size() ||
             start != *robot_start || step != *robot_step) {
    reader.Fail(
        "ROBOTLASER1 beams (" + std::to_string(n) + " from " + fields[2] +
        " by " + fields[4] + " rad) differ from the first's (line " +
        std::to_string(first_line) + "): every sweep must have the same beams");
  }
  beams.n = n;
  beams.m = m;
  beams.start = start;
  beams.step = step;
  beams.max_range = max_range;
  return beams;
}

// A ROBOTLASER1 line: its beams (in increasing angle, no return as NaN)
// into 'scan', its laser pose, timestamp and no-return threshold into
// 'log'.
void ReadRobotLaser(const internal::FieldReader& reader,
                    const CarmenOptions& options, int first_line,
                    double* robot_start, double* robot_step, CarmenLog* log,
                    Scan* scan) {
  const std::vector<std::string>& fields = reader.fields();
  const RobotLaserBeams beams =
      ReadRobotLaserBeams(reader, *log, first_line, robot_start, robot_step);
  const int n = beams.n, m = beams.m;
  const double start = beams.start, step = beams.step;
  const double threshold =
      options.max_range_m > 0.0 ? options.max_range_m : beams.max_range;
  for (int i = 0; i < n; ++i) {
    scan->angles_rad.push_back(start + i * step);
    // A step below the angles' precision (1e-300 from 1.5) gives beams
    // of one angle, which Scan's strictly increasing angles exclude.
    if (i > 0 &&
        !(step > 0.0 ? scan->angles_rad[i] > scan->angles_rad[i - 1]
                     : scan->angles_rad[i] < scan->angles_rad[i - 1])) {
      reader.Fail("angular_resolution " + fields[4] +
                  " rad is too small to tell beams " + std::to_string(i - 1) +
                  " and " + std::to_string(i) + " apart from start_angle " +
                  fields[2]);
    }
    scan->ranges_m.push_back(Reading(Range(reader, 9 + i, i), threshold));
  }
  if (step < 0.0) {
    // Clockwise scanners: beams in increasing angle, as Scan wants.
    std::reverse(scan->angles_rad.begin(), scan->angles_rad.end());
    std::reverse(scan->ranges_m.begin(), scan->ranges_m.end());
  }
  log->laser_poses.push_back(LaserPose(reader, 10 + n + m));
  log->timestamps_s.push_back(reader.Finite(21 + n + m, "ipc_timestamp"));
  log->max_range_m = threshold;
}

// A FLASER log's no-return threshold (the caller's, or the one the ranges
// show) and its sweeps' ranges, no return as NaN.
void SetFlaserRanges(const CarmenOptions& options,
                     const std::vector<std::vector<double>>& flaser_ranges,
                     CarmenLog* log) {
  log->max_range_m = options.max_range_m > 0.0 ? options.max_range_m : kInf;
  if (options.max_range_m == 0.0) {
    // The no-echo value a logger writes stands out as the most common
    // maximum: real ranges to walls are spread over many values.
    double largest = 0.0;
    size_t total = 0, at_largest = 0;
    for (const std::vector<double>& ranges : flaser_ranges) {
      for (double r : ranges) {
        ++total;
        if (r > largest) {
          largest = r;
          at_largest = 0;
        }
        if (r == largest) ++at_largest;
      }
    }
    if (largest > 0.0 && at_largest >= 2 && at_largest >= 0.005 * total) {
      log->max_range_m = largest;
    }
  }
  for (size_t k = 0; k < log->scans.size(); ++k) {
    for (double r : flaser_ranges[k]) {
      log->scans[k].ranges_m.push_back(Reading(r, log->max_range_m));
    }
  }
}

}  // namespace

bool CarmenOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(flaser_fov_deg > 0.0 && flaser_fov_deg <= 360.0)) {
    return fail("flaser_fov_deg must be in (0, 360]");
  }
  if (!(max_range_m >= 0.0 && std::isfinite(max_range_m))) {
    return fail("max_range_m must be >= 0 (0: from the log)");
  }
  if (!message.empty() && message != "FLASER" && message != "ROBOTLASER1") {
    return fail("message must be FLASER, ROBOTLASER1 or empty");
  }
  return true;
}

CarmenLog ParseCarmenLog(std::istream& in, const std::string& file_name,
                         const CarmenOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  internal::FieldReader reader(&in, file_name);
  CarmenLog log;
  log.message = options.message;
  // The raw FLASER ranges, sweep by sweep, until the threshold is known.
  std::vector<std::vector<double>> flaser_ranges;
  double robot_start = 0.0, robot_step = 0.0;
  int first_line = 0;
  while (reader.Next()) {
    const std::string& name = reader.fields()[0];
    if (!IsMessageName(name)) {
      reader.Fail("'" + name.substr(0, 40) +
                  "' is not a CARMEN message name: not a CARMEN log?");
    }
    if (name != "FLASER" && name != "ROBOTLASER1") continue;
    if (log.message.empty()) log.message = name;
    if (name != log.message) {
      if (!options.message.empty()) continue;
      reader.Fail("the log has " + log.message + " (line " +
                  std::to_string(first_line) + ") and " + name +
                  " lines, maybe of two lasers: choose one with "
                  "CarmenOptions::message");
    }
    const bool first = log.scans.empty();
    if (first) first_line = reader.line_number();
    if (!first &&
        (log.scans.size() + 1) * log.scans[0].size() > internal::kMaxBeams) {
      reader.Fail("more than " + std::to_string(internal::kMaxBeams) +
                  " beams in all: more sweeps than a calibration can use "
                  "(keep fewer)");
    }
    Scan scan;
    if (name == "FLASER") {
      ReadFlaser(reader, options, first_line, &log, &scan, &flaser_ranges);
    } else {
      ReadRobotLaser(reader, options, first_line, &robot_start, &robot_step,
                     &log, &scan);
    }
    log.scans.push_back(scan);
    log.lines.push_back(reader.line_number());
  }
  if (log.scans.empty()) {
    throw InputError(file_name, 0,
                     options.message.empty()
                         ? std::string("no FLASER or ROBOTLASER1 lines")
                         : "no " + options.message + " lines");
  }
  if (log.message == "FLASER") SetFlaserRanges(options, flaser_ranges, &log);
  return log;
}

CarmenLog LoadCarmenLog(const std::string& path, const CarmenOptions& options) {
  std::ifstream in;
  OpenForReading(path, "CARMEN log", &in);
  return ParseCarmenLog(in, path, options);
}

}  // namespace lrfcal
