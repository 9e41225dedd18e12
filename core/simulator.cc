#include "core/simulator.h"

#include <glog/logging.h>

#include <cmath>
#include <limits>
#include <random>

namespace lrfcal {

bool SimulatorOptions::IsValid(std::string* error) const {
  if (num_scans < 1) {
    if (error != nullptr) *error = "num_scans must be >= 1";
    return false;
  }
  if (!(wall_reflectivity >= 0.0 && wall_reflectivity <= 1.0)) {
    if (error != nullptr) *error = "wall_reflectivity must be in [0, 1]";
    return false;
  }
  if (!(std::isfinite(range_bias_m) && range_scale > 0.0 &&
        std::isfinite(range_scale))) {
    if (error != nullptr)
      *error = "range_bias_m must be finite and range_scale positive";
    return false;
  }
  return true;
}

RayHit CastRay(const Map& world, const Eigen::Vector2d& origin,
               const Eigen::Vector2d& direction) {
  RayHit hit{std::numeric_limits<double>::infinity(), -1};
  const auto& segments = world.segments();
  for (size_t i = 0; i < segments.size(); ++i) {
    const double r = RayRangeToSegment(segments[i], origin, direction);
    if (r < hit.range_m) {
      hit.range_m = r;
      hit.segment = static_cast<int>(i);
    }
  }
  return hit;
}

Scans Simulate(const Map& world, const Pose2& T_map_sensor,
               const SensorModel& model, const SimulatorOptions& options) {
  std::string error;
  CHECK(model.IsValid(&error)) << error;
  CHECK(options.IsValid(&error)) << error;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  const int n = model.NumBeams();
  Scans scans(options.num_scans);
  for (Scan& scan : scans) {
    scan.angles_rad.resize(n);
    scan.ranges_m.resize(n);
    for (int i = 0; i < n; ++i) {
      const double nominal = model.BeamAngle(i);
      scan.angles_rad[i] = nominal;
      // Eq. 4: the angular deviation first, then the range deviation along
      // the deviated ray (the two do not commute on a non-flat map).
      double angle = nominal;
      double range_noise = 0.0;
      if (options.add_noise) {
        angle += model.angular_std_rad * standard_normal(rng);
        range_noise = model.std_m * standard_normal(rng);
      }
      const double world_angle = T_map_sensor.theta() + angle;
      const Eigen::Vector2d direction(std::cos(world_angle),
                                      std::sin(world_angle));
      const RayHit hit = CastRay(world, T_map_sensor.translation(), direction);
      double range = std::numeric_limits<double>::quiet_NaN();
      if (hit.segment >= 0 && hit.range_m <= model.max_range_m) {
        const Segment& wall = world.segments()[hit.segment];
        const Eigen::Vector2d along = (wall.b - wall.a).normalized();
        const double cos_incidence =
            std::sqrt(std::max(0.0, 1.0 - std::pow(direction.dot(along), 2)));
        const bool detected = Detected(model, hit.range_m, cos_incidence,
                                       options.wall_reflectivity);
        // With the defaults (1, 0) exactly the true range plus the noise.
        double measured = options.range_scale * hit.range_m +
                          options.range_bias_m + range_noise;
        if (model.linear_resolution_m > 0.0) {
          measured = std::round(measured / model.linear_resolution_m) *
                     model.linear_resolution_m;
        }
        if (detected && measured >= model.min_range_m &&
            measured <= model.max_range_m) {
          range = measured;
        }
      }
      scan.ranges_m[i] = range;
    }
  }
  return scans;
}

bool Detected(const SensorModel& model, double range_m, double cos_incidence,
              double wall_reflectivity) {
  return wall_reflectivity * cos_incidence >= model.MinReflectivity(range_m);
}

}  // namespace lrfcal
