#ifndef LRFCAL_CORE_SENSOR_MODEL_H_
#define LRFCAL_CORE_SENSOR_MODEL_H_

#include <istream>
#include <string>
#include <utility>
#include <vector>

namespace lrfcal {

// What a 2D LRF measures and how well (paper §4.1 and §5.1). Angles in
// radians. Beams are evenly spaced by 'angular_resolution_rad', symmetric
// about the sensor's x axis, covering 'fov_rad'.
// The diffuse reflectivity lrfcal takes a wall to have where it must assume
// one: the simulator's walls, the Cramer-Rao bound of a planned placement,
// and which silent beams an audit counts as through a wall.
constexpr double kWallReflectivity = 0.8;

struct SensorModel {
  std::string name;
  double fov_rad = 0.0;
  double std_m = 0.0;  // range noise, one sweep (the paper's STD)
  double max_range_m = 0.0;
  double min_range_m = 0.0;
  double linear_resolution_m = 0.0;  // ranges are rounded to this
  double angular_resolution_rad = 0.0;
  // Jitter of the beam direction (Eq. 4's angular deviation). Manuals do not
  // state it; the paper calls it "almost insignificant".
  double angular_std_rad = 0.0;
  // (range_m, minimum reflectivity detected at that range), ascending in
  // range, interpolated linearly; empty means every return is detected.
  std::vector<std::pair<double, double>> reflectivity_curve;

  // The paper's simulated LRF: 180 deg, sigma 50 mm, 100 m, 1 mm, 0.5 deg.
  static SensorModel Sim180();
  // Hokuyo URG-04LX-UG01 as the paper states it: 240 deg, 50 mm, 4 m, 1 mm,
  // 0.36 deg.
  static SensorModel Urg04lx();

  int NumBeams() const;
  // Angle of beam 'i' in [0, NumBeams()), sensor frame.
  double BeamAngle(int i) const;
  // The reflectivity a target at 'range_m' needs to be detected.
  double MinReflectivity(double range_m) const;

  bool IsValid(std::string* error) const;
};

// A built-in model by name ("sim180", "urg04lx"); throws InputError for an
// unknown name, listing the known ones.
SensorModel SensorModelByName(const std::string& name);

// Reads a sensor model file (YAML, one "key: value" a line):
//   name: urg04lx                 # optional; default: the file name's stem
//   fov_deg: 240                  # [0.001, 360]
//   std_m: 0.05                   # range noise, (0, 10]
//   max_range_m: 4                # (min_range_m, 1e5]
//   min_range_m: 0.02             # [0, max_range_m)
//   linear_resolution_m: 0.001    # [0, 1]
//   angular_resolution_deg: 0.36  # [0.001, fov_deg]
//   angular_std_deg: 0.01         # optional, [0, 10]; default 0
//   reflectivity:                 # optional: [range_m, min_reflectivity]
//     - [0, 0.02]                 #   ranges ascending, reflectivity in [0, 1];
//     - [4, 0.10]                 #   default: every return detected
// A missing or unknown key, a value that is not a finite number or out of
// its range throws InputError naming 'file_name' and the line.
SensorModel ParseSensorModel(std::istream& in, const std::string& file_name);

// 'name_or_path' ending in .yaml or .yml is read as a sensor model file;
// anything else must be a built-in name (SensorModelByName).
SensorModel LoadSensorModel(const std::string& name_or_path);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_SENSOR_MODEL_H_
