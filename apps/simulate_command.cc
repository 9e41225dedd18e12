// lrfcal simulate: the sweeps a sensor would record at a pose (paper §4.1;
// apps/commands.h).

#include <gflags/gflags.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "apps/cli_args.h"
#include "apps/commands.h"
#include "core/internal/file_io.h"
#include "core/simulator.h"

DEFINE_uint64(seed, 1, "simulate: random seed; same seed, same scans.");
DEFINE_double(wall_reflectivity, 0.8,
              "simulate: diffuse reflectivity of the walls, 0..1.");

namespace lrfcal {

SimulateArgs SimulateArgsFromFlags() {
  SimulateArgs args;
  args.map_path = RequiredFlag("map", FLAGS_map);
  args.out_path = RequiredFlag("out", FLAGS_out);
  args.pose = cli::ParsePose("pose", RequiredFlag("pose", FLAGS_pose));
  args.sweeps = SweepsFromFlags("simulate");
  args.seed = FLAGS_seed;
  args.wall_reflectivity = FLAGS_wall_reflectivity;
  args.sensor = FLAGS_sensor;
  args.map_options = MapOptionsFromFlags(args.map_path);
  return args;
}

int RunSimulate(const SimulateArgs& args) {
  SimulatorOptions options;
  options.num_scans = args.sweeps;
  options.seed = args.seed;
  options.wall_reflectivity = args.wall_reflectivity;
  std::string error;
  if (!options.IsValid(&error)) FlagError("wall_reflectivity", error);
  CheckOutput("out", args.out_path,
              {{"map file", args.map_path}, SensorInput(args.sensor)});

  const Map map = LoadMapWarning(args.map_path, args.map_options);
  const SensorModel model = LoadSensorModel(args.sensor);
  const Scans scans = Simulate(map, args.pose, model, options);
  std::ostringstream text;
  WriteScans(scans, text);
  WriteFileAtomically(args.out_path, text.str());
  int valid = 0;
  for (const Scan& s : scans) valid += s.NumValid();
  std::printf(
      "simulated %d sweeps x %d beams of %s at %s: %d valid returns -> %s\n",
      options.num_scans, model.NumBeams(), model.name.c_str(),
      args.pose.ToString().c_str(), valid, args.out_path.c_str());
  return kExitOk;
}

}  // namespace lrfcal
