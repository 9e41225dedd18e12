#include "core/sensor_model.h"

#include <glog/logging.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/yaml_reader.h"
#include "core/pose2.h"

namespace lrfcal {
namespace {

// A diffuse target must return a fraction of the light that grows with range
// (paper §4.1). Manuals give such a curve per device; this generic one
// detects a 10% target at full range and almost anything up close, so only
// near-grazing beams on far walls drop out.
std::vector<std::pair<double, double>> GenericReflectivityCurve(
    double max_range_m) {
  return {{0.0, 0.02}, {max_range_m, 0.10}};
}

}  // namespace

SensorModel SensorModel::Sim180() {
  SensorModel m;
  m.name = "sim180";
  m.fov_rad = DegToRad(180.0);
  m.std_m = 0.05;
  m.max_range_m = 100.0;
  m.min_range_m = 0.02;
  m.linear_resolution_m = 0.001;
  m.angular_resolution_rad = DegToRad(0.5);
  m.angular_std_rad = DegToRad(0.01);
  m.reflectivity_curve = GenericReflectivityCurve(m.max_range_m);
  return m;
}

SensorModel SensorModel::Urg04lx() {
  SensorModel m;
  m.name = "urg04lx";
  m.fov_rad = DegToRad(240.0);
  m.std_m = 0.05;
  m.max_range_m = 4.0;
  m.min_range_m = 0.02;  // the URG-04LX-UG01 manual: 20 mm
  m.linear_resolution_m = 0.001;
  m.angular_resolution_rad = DegToRad(0.36);
  m.angular_std_rad = DegToRad(0.01);
  m.reflectivity_curve = GenericReflectivityCurve(m.max_range_m);
  return m;
}

int SensorModel::NumBeams() const {
  CHECK_GT(angular_resolution_rad, 0.0);
  // The small slack keeps 180/0.5 from becoming 359.9999 -> 360 beams.
  return static_cast<int>(std::floor(fov_rad / angular_resolution_rad + 1e-9)) +
         1;
}

double SensorModel::BeamAngle(int i) const {
  const int n = NumBeams();
  DCHECK(i >= 0 && i < n);
  return (i - 0.5 * (n - 1)) * angular_resolution_rad;
}

double SensorModel::MinReflectivity(double range_m) const {
  if (reflectivity_curve.empty()) return 0.0;
  if (range_m <= reflectivity_curve.front().first) {
    return reflectivity_curve.front().second;
  }
  for (size_t i = 1; i < reflectivity_curve.size(); ++i) {
    const auto& [r1, q1] = reflectivity_curve[i];
    if (range_m <= r1) {
      const auto& [r0, q0] = reflectivity_curve[i - 1];
      return q0 + (q1 - q0) * (range_m - r0) / (r1 - r0);
    }
  }
  return reflectivity_curve.back().second;
}

bool SensorModel::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(fov_rad > 0.0 && fov_rad <= 2.0 * M_PI)) {
    return fail("fov must be in (0, 360] degrees");
  }
  if (!(std_m > 0.0)) return fail("std_m must be positive");
  if (!(min_range_m >= 0.0 && max_range_m > min_range_m)) {
    return fail("need 0 <= min_range_m < max_range_m");
  }
  if (!(linear_resolution_m >= 0.0)) {
    return fail("linear_resolution_m must be >= 0");
  }
  if (!(angular_resolution_rad > 0.0 && angular_resolution_rad <= fov_rad)) {
    return fail("angular resolution must be in (0, fov]");
  }
  if (!(angular_std_rad >= 0.0)) return fail("angular std must be >= 0");
  for (size_t i = 1; i < reflectivity_curve.size(); ++i) {
    if (!(reflectivity_curve[i].first > reflectivity_curve[i - 1].first)) {
      return fail("reflectivity curve ranges must increase");
    }
  }
  return true;
}

SensorModel SensorModelByName(const std::string& name) {
  if (name == "sim180") return SensorModel::Sim180();
  if (name == "urg04lx") return SensorModel::Urg04lx();
  throw InputError(name, 0,
                   "unknown sensor model (built-ins: sim180, urg04lx)");
}

namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "dir/urg04lx.yaml" -> "urg04lx".
std::string Stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

}  // namespace

SensorModel ParseSensorModel(std::istream& in, const std::string& file_name) {
  const internal::YamlMap yaml(in, file_name);
  yaml.CheckKeys({"name", "fov_deg", "std_m", "max_range_m", "min_range_m",
                  "linear_resolution_m", "angular_resolution_deg",
                  "angular_std_deg", "reflectivity"});
  // Each value within bounds that keep the simulator and the solvers sane:
  // a 1e-9 degree resolution would ask for billions of beams.
  auto number = [&yaml](const char* key, double min, bool min_open,
                        double max) {
    const double v = yaml.Number(key);
    if (v < min || (min_open && v == min) || v > max) {
      char range[96];
      std::snprintf(range, sizeof(range), "%s%g, %g]", min_open ? "(" : "[",
                    min, max);
      yaml.Fail(key,
                "must be in " + std::string(range) + ", is " + yaml.Text(key));
    }
    return v;
  };
  SensorModel m;
  m.name = yaml.Has("name") ? yaml.Text("name") : Stem(file_name);
  if (m.name.empty()) yaml.Fail("name", "is empty");
  // The field of view holds at least one step of the finest resolution
  // read below (0.001 deg), or that resolution's range would be empty.
  constexpr double kFinestResolutionDeg = 0.001;
  const double fov_deg = number("fov_deg", kFinestResolutionDeg, false, 360.0);
  m.fov_rad = DegToRad(fov_deg);
  m.std_m = number("std_m", 0.0, true, 10.0);
  m.max_range_m = number("max_range_m", 0.0, true, 1e5);
  m.min_range_m = number("min_range_m", 0.0, false, 1e5);
  if (!(m.min_range_m < m.max_range_m)) {
    yaml.Fail("min_range_m", "must be below max_range_m");
  }
  m.linear_resolution_m = number("linear_resolution_m", 0.0, false, 1.0);
  m.angular_resolution_rad = DegToRad(
      number("angular_resolution_deg", kFinestResolutionDeg, false, fov_deg));
  if (yaml.Has("angular_std_deg")) {
    m.angular_std_rad = DegToRad(number("angular_std_deg", 0.0, false, 10.0));
  }
  if (yaml.Has("reflectivity")) {
    m.reflectivity_curve = yaml.Pairs("reflectivity");
    for (size_t i = 0; i < m.reflectivity_curve.size(); ++i) {
      const auto& [range_m, reflectivity] = m.reflectivity_curve[i];
      const std::string entry = "entry " + std::to_string(i) + " ";
      if (range_m < 0.0) yaml.Fail("reflectivity", entry + "has range < 0");
      if (reflectivity < 0.0 || reflectivity > 1.0) {
        yaml.Fail("reflectivity", entry + "has reflectivity outside [0, 1]");
      }
      if (i > 0 && !(range_m > m.reflectivity_curve[i - 1].first)) {
        yaml.Fail("reflectivity", entry + "does not increase in range");
      }
    }
  }
  std::string error;
  // The bounds above imply a valid model; a failure here is a bug in them.
  CHECK(m.IsValid(&error)) << file_name << ": " << error;
  return m;
}

SensorModel LoadSensorModel(const std::string& name_or_path) {
  if (!EndsWith(name_or_path, ".yaml") && !EndsWith(name_or_path, ".yml")) {
    if (name_or_path == "sim180" || name_or_path == "urg04lx") {
      return SensorModelByName(name_or_path);
    }
    throw InputError(name_or_path, 0,
                     "unknown sensor model (built-ins: sim180, urg04lx; or "
                     "a .yaml sensor model file)");
  }
  std::ifstream in;
  OpenForReading(name_or_path, "sensor model file", &in);
  return ParseSensorModel(in, name_or_path);
}

}  // namespace lrfcal
