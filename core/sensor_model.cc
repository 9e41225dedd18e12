#include "core/sensor_model.h"

#include <glog/logging.h>

#include <cmath>

#include "core/error.h"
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

}  // namespace lrfcal
