#ifndef LRFCAL_CORE_SIMULATOR_H_
#define LRFCAL_CORE_SIMULATOR_H_

#include <Eigen/Core>
#include <cstdint>

#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"

namespace lrfcal {

struct SimulatorOptions {
  int num_scans = 1;
  uint64_t seed = 1;
  // Diffuse reflectivity of every wall (0..1); the return is detected when
  // reflectivity * cos(incidence) reaches the model's curve (paper §4.1).
  double wall_reflectivity = kWallReflectivity;
  // false: exact ranges (still rounded to the linear resolution).
  bool add_noise = true;
  // A sensor that reads every range wrong alike: it reports range_scale x
  // the true range + range_bias_m (before the noise and the rounding). The
  // defaults are a true sensor.
  double range_bias_m = 0.0;
  double range_scale = 1.0;

  bool IsValid(std::string* error) const;
};

// Whether 'model' detects a wall of diffuse 'wall_reflectivity' at
// 'range_m', hit at an incidence of cosine 'cos_incidence' (paper §4.1).
bool Detected(const SensorModel& model, double range_m, double cos_incidence,
              double wall_reflectivity);

// The nearest wall of 'world' hit by the ray from 'origin' along unit
// 'direction' (RayHit, core/map.h), by testing every wall: the reference
// MapIndex::CastRay is tested against.
RayHit CastRay(const Map& world, const Eigen::Vector2d& origin,
               const Eigen::Vector2d& direction);

// The LRF simulator of paper §4.1: for every beam of 'model', Eq. 4's angular
// deviation of the ray, ray casting against every wall (nearest hit), a
// Gaussian range deviation along the deviated ray, rounding to the linear
// resolution, the min/max range and the reflectivity check. Reported angles
// are the nominal ones. Deterministic given 'options.seed'. 'T_map_sensor'
// is the true pose.
Scans Simulate(const Map& world, const Pose2& T_map_sensor,
               const SensorModel& model, const SimulatorOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_SIMULATOR_H_
