// lrfcal crlb: the Cramer-Rao bound of a sensor placement, before it is
// installed (Censi 2007; apps/commands.h).

#include <cmath>
#include <cstdio>
#include <string>

#include "apps/cli_args.h"
#include "apps/commands.h"
#include "core/error.h"
#include "core/observability.h"

namespace lrfcal {

CrlbArgs CrlbArgsFromFlags() {
  CrlbArgs args;
  args.map_path = RequiredFlag("map", FLAGS_map);
  args.map_options = MapOptionsFromFlags(args.map_path);
  args.pose = cli::ParsePose("pose", RequiredFlag("pose", FLAGS_pose));
  args.sensor = FLAGS_sensor;
  args.sweeps = SweepsFromFlags("crlb");
  return args;
}

int RunCrlb(const CrlbArgs& args) {
  const Map map = LoadMapWarning(args.map_path, args.map_options);
  const Pose2& pose = args.pose;
  const SensorModel model = LoadSensorModel(args.sensor);
  const int sweeps = args.sweeps;
  const Observability o = ObservabilityAt(map, pose, model, sweeps);
  if (o.beams_on_walls == 0) {
    throw InputError(args.map_path, 0,
                     "no wall in view of the sensor at " + pose.ToString());
  }
  auto show = [](double v, double scale, const char* unit, int digits = 2) {
    char text[64];
    if (std::isfinite(v)) {
      std::snprintf(text, sizeof(text), "%.*f %s", digits, v * scale, unit);
    } else {
      std::snprintf(text, sizeof(text), "unobservable");
    }
    return std::string(text);
  };
  std::printf(
      "crlb at %s, %s, %d sweeps, %d of %d beams on walls: x %s, y %s, theta "
      "%s\n",
      pose.ToString().c_str(), model.name.c_str(), sweeps, o.beams_on_walls,
      model.NumBeams(), show(o.bound_std.x_m, 1e3, "mm").c_str(),
      show(o.bound_std.y_m, 1e3, "mm").c_str(),
      show(o.bound_std.theta_rad, 180.0 / M_PI, "deg", 4).c_str());
  if (o.degenerate) {
    std::printf(
        "  DEGENERATE: the pose cannot be known along (%.2f, %.2f, %.2f) "
        "[x, y, theta x %.1f m]\n",
        o.weakest(0), o.weakest(1), o.weakest(2), o.length_m);
  }
  return kExitOk;
}

}  // namespace lrfcal
