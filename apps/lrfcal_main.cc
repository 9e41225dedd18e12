// lrfcal: the command line. Subcommand first, gflags after:
//   lrfcal <command> --flag=value ...
// main parses and validates flags, then calls the library with plain values.
// A user's bad input ends with one stderr line and exit code 2.

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/report.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/internal/text_fields.h"
#include "core/map.h"
#include "core/map_index.h"
#include "core/observability.h"
#include "core/preprocess.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "experiments/experiment.h"
#include "features/features.h"
#include "plot/calibration_plot.h"
#include "plot/plot.h"
#include "solvers/calibrate.h"

DEFINE_string(map, "", "Map file: one wall a line, x1,y1,x2,y2 in metres.");
DEFINE_string(scans, "",
              "calibrate, features: scans CSV (scan,angle_deg,range_m). "
              "simulate, crlb: the number of sweeps.");
DEFINE_string(sensor, "sim180", "Sensor model: sim180 or urg04lx.");
DEFINE_string(out, "",
              "calibrate: JSON report to write. simulate: scans CSV to write. "
              "features: JSON of the segments and vertices. experiment: "
              "folder for <name>.md, .csv and plots.");
DEFINE_string(pose, "",
              "simulate: true pose X,Y,THETA_DEG (m, m, degrees). crlb: the "
              "sensor's planned pose.");
DEFINE_uint64(seed, 1,
              "simulate, experiment: random seed; same seed, same results.");
DEFINE_double(wall_reflectivity, 0.8,
              "simulate: diffuse reflectivity of the walls, 0..1.");
DEFINE_double(x, 0.0, "calibrate: guessed x (m); leave out if unknown.");
DEFINE_double(y, 0.0, "calibrate: guessed y (m); leave out if unknown.");
DEFINE_double(theta_deg, 0.0,
              "calibrate: guessed heading (deg); leave out if unknown.");
DEFINE_string(loss, "trimmed",
              "calibrate: robust loss: trimmed, huber, cauchy, or none (the "
              "paper's method end to end: plain ICP, plain least squares; "
              "the robust ones also trim ICP).");
DEFINE_string(correspondence, "segment",
              "calibrate: match beams to the exact wall ('segment') or to the "
              "nearest sampled map point ('sampled_point', the paper).");
DEFINE_double(points_per_metre, 50.0,
              "calibrate: density of the sampled map points (the paper: 50).");
DEFINE_string(
    method, "auto",
    "calibrate: initialiser: auto (by the guess: icp, sweep, voting or "
    "vertex, with fallbacks), or one forced alone: icp, sweep, voting, "
    "vertex, grid, bnb.");
DEFINE_int32(threads, 0,
             "calibrate: threads for the searches (0: every core).");
DEFINE_string(preset, "sensor",
              "features: thresholds: 'sensor' (derived from --sensor), "
              "'simulation' or 'field' (the paper's presets).");
DEFINE_double(cluster_m, 0.0,
              "features: DCC cluster threshold (m); 0 keeps the preset's.");
DEFINE_double(split_m, 0.0,
              "features: split threshold (m); 0 keeps the preset's.");
DEFINE_double(slope_deg, 0.0,
              "features: merge slope threshold (deg); 0 keeps the preset's.");
DEFINE_double(proximity_m, 0.0,
              "features: merge proximity threshold (m); 0 keeps the preset's.");
DEFINE_string(plot, "",
              "calibrate: plot to write, .png, .svg or .pdf: the map, the "
              "guess, the estimate with its uncertainty, the beams, the "
              "candidates and the ICP path.");
DEFINE_string(name, "",
              "experiment: which one (table1, montecarlo, scaling; "
              "--name=list lists them).");
DEFINE_int32(trials, 0,
             "experiment: trials per case (0: the experiment's default).");
DEFINE_string(maps_dir, "",
              "experiment: folder of the shipped maps (default: "
              "experiments/maps of the source tree).");
DEFINE_string(truth, "",
              "calibrate: true pose X,Y,THETA_DEG when known (simulated "
              "scans): the errors are printed and reported.");

namespace lrfcal {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitUntrusted = 1;  // ran, but the pose is not to be trusted
constexpr int kExitBadInput = 2;

// A bad flag value: reported like a bad file line.
[[noreturn]] void FlagError(const std::string& flag,
                            const std::string& problem) {
  throw InputError("--" + flag, 0, problem);
}

bool FlagGiven(const char* name) {
  return !gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

std::string RequiredFlag(const std::string& name, const std::string& value) {
  if (value.empty()) FlagError(name, "is required");
  return value;
}

// "X,Y,THETA_DEG" -> Pose2.
Pose2 ParsePoseFlag(const std::string& name, const std::string& text) {
  std::stringstream in(text);
  std::vector<double> v;
  std::string part;
  while (std::getline(in, part, ',')) {
    double value;
    if (!internal::ParseDouble(part, &value) || !std::isfinite(value)) {
      FlagError(name,
                "'" + part + "' is not a finite number (want X,Y,THETA_DEG)");
    }
    v.push_back(value);
  }
  if (v.size() != 3) FlagError(name, "want X,Y,THETA_DEG, got '" + text + "'");
  return Pose2(v[0], v[1], DegToRad(v[2]));
}

int RunSimulate() {
  const std::string map_path = RequiredFlag("map", FLAGS_map);
  const std::string out_path = RequiredFlag("out", FLAGS_out);
  const Pose2 pose = ParsePoseFlag("pose", RequiredFlag("pose", FLAGS_pose));
  SimulatorOptions options;
  double num_scans = 1;
  if (!FLAGS_scans.empty() &&
      (!internal::ParseDouble(FLAGS_scans, &num_scans) || num_scans < 1 ||
       num_scans != std::floor(num_scans) || num_scans > 1e6)) {
    FlagError("scans", "simulate wants a number of sweeps >= 1, got '" +
                           FLAGS_scans + "'");
  }
  options.num_scans = static_cast<int>(num_scans);
  options.seed = FLAGS_seed;
  options.wall_reflectivity = FLAGS_wall_reflectivity;
  std::string error;
  if (!options.IsValid(&error)) FlagError("wall_reflectivity", error);

  const Map map = LoadMap(map_path);
  const SensorModel model = SensorModelByName(FLAGS_sensor);
  const Scans scans = Simulate(map, pose, model, options);
  std::ostringstream text;
  WriteScans(scans, text);
  WriteFileAtomically(out_path, text.str());
  int valid = 0;
  for (const Scan& s : scans) valid += s.NumValid();
  std::printf(
      "simulated %d sweeps x %d beams of %s at %s: %d valid returns -> %s\n",
      options.num_scans, model.NumBeams(), model.name.c_str(),
      pose.ToString().c_str(), valid, out_path.c_str());
  return kExitOk;
}

void PrintComparison(const char* label, const Pose2& pose, const Pose2& truth) {
  const PoseError e = ComparePoses(truth, pose);
  std::printf("  %-9s %-32s error %9.1f mm %8.3f deg\n", label,
              pose.ToString().c_str(), e.position_m * 1e3,
              RadToDeg(e.heading_rad));
}

int RunCalibrate() {
  ReportContext context;
  context.map_path = RequiredFlag("map", FLAGS_map);
  context.scans_path = RequiredFlag("scans", FLAGS_scans);
  context.sensor = FLAGS_sensor;
  if (FlagGiven("x")) context.guess.x = FLAGS_x;
  if (FlagGiven("y")) context.guess.y = FLAGS_y;
  if (FlagGiven("theta_deg"))
    context.guess.theta_rad = DegToRad(FLAGS_theta_deg);
  if (FLAGS_truth.size()) context.truth = ParsePoseFlag("truth", FLAGS_truth);
  // A plot format is checked before the calibration runs, not after.
  if (!FLAGS_plot.empty()) PlotFormatOf(FLAGS_plot);

  CalibrationOptions& options = context.options;
  LossType loss;
  if (!ParseLoss(FLAGS_loss, &loss)) {
    FlagError("loss", "'" + FLAGS_loss +
                          "' is not one of trimmed, huber, cauchy, none");
  }
  UseLoss(loss, &options);
  if (FLAGS_correspondence == "segment") {
    options.icp.correspondence = options.refiner.residual =
        Correspondence::kSegment;
  } else if (FLAGS_correspondence == "sampled_point") {
    options.icp.correspondence = options.refiner.residual =
        Correspondence::kSampledPoint;
  } else {
    FlagError("correspondence", "'" + FLAGS_correspondence +
                                    "' is not one of segment, sampled_point");
  }
  if (!ParseMethod(FLAGS_method, &options.method)) {
    FlagError(
        "method",
        "'" + FLAGS_method +
            "' is not one of auto, icp, sweep, voting, vertex, grid, bnb");
  }
  const std::string missing = MissingGuessFor(options.method, context.guess);
  if (!missing.empty()) {
    FlagError("method", "'" + FLAGS_method + "' needs " + missing +
                            " in the guess (--x, --y, --theta_deg)");
  }
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  options.num_threads = FLAGS_threads;
  if (isatty(fileno(stderr))) {
    // Long searches tell how far they are, on a terminal only.
    options.progress = [](const std::string& stage, double fraction) {
      std::fprintf(stderr, "\r%s %3.0f%%%s", stage.c_str(), 100.0 * fraction,
                   fraction >= 1.0 ? "\n" : "");
    };
  }
  options.map_index.points_per_metre = FLAGS_points_per_metre;
  std::string error;
  if (!options.IsValid(&error)) FlagError("points_per_metre", error);

  const Map map = LoadMap(context.map_path);
  const SensorModel model = SensorModelByName(FLAGS_sensor);
  const Scans scans = LoadScans(context.scans_path);
  CheckScansAgainstModel(scans, model, context.scans_path);
  const MapIndex index(map, options.map_index);
  const CalibrationResult result =
      Calibrate(index, scans, model, context.guess, options);

  if (!FLAGS_out.empty()) {
    WriteFileAtomically(FLAGS_out,
                        CalibrationReport(result, context).dump(2) + "\n");
  }
  if (!FLAGS_plot.empty()) {
    CalibrationPlotContext plot_context;
    plot_context.guess = context.guess;
    plot_context.truth = context.truth;
    plot_context.title = "lrfcal calibrate: " + context.scans_path + " (" +
                         model.name + ") on " + context.map_path;
    PlotCalibration(index.map(), result, plot_context, PlotOptions())
        .Write(FLAGS_plot);
  }
  std::printf("lrfcal: %s\n", SummaryLine(result).c_str());
  for (const std::string& note : result.notes) {
    std::printf("  note      %s\n", note.c_str());
  }
  if (context.truth) {
    if (ScenarioOf(context.guess) == Scenario::kA) {
      const Pose2 guess(*context.guess.x, *context.guess.y,
                        *context.guess.theta_rad);
      PrintComparison("guess", guess, *context.truth);
    }
    PrintComparison("estimate", result.pose, *context.truth);
    std::printf("  %-9s %s\n", "truth", context.truth->ToString().c_str());
  }
  if (!FLAGS_out.empty()) std::printf("  report    %s\n", FLAGS_out.c_str());
  if (!FLAGS_plot.empty()) std::printf("  plot      %s\n", FLAGS_plot.c_str());
  if (result.beams_used < 3 || result.inliers < 3) {
    // No walls in view is unusable input, not a pose.
    throw InputError(context.scans_path, 0, result.reason);
  }
  // Ambiguous and degenerate results are answers, said in the summary
  // line, and exit 0; a fit that failed is not.
  if (!result.converged || result.bad_fit) {
    std::string why;
    if (!result.converged) why += result.reason + "; ";
    if (result.bad_fit) {
      why +=
          "the fit's error is over 10x the sensor's std (a bad guess, or the "
          "map does not match); ";
    }
    why.resize(why.size() - 2);
    std::fprintf(stderr, "lrfcal: warning: do not trust this pose: %s\n",
                 why.c_str());
    return kExitUntrusted;
  }
  return kExitOk;
}

// The Cramer-Rao bound for a sensor placement, before installing it.
int RunCrlb() {
  const Map map = LoadMap(RequiredFlag("map", FLAGS_map));
  const Pose2 pose = ParsePoseFlag("pose", RequiredFlag("pose", FLAGS_pose));
  const SensorModel model = SensorModelByName(FLAGS_sensor);
  double sweeps = 1;
  if (!FLAGS_scans.empty() &&
      (!internal::ParseDouble(FLAGS_scans, &sweeps) || sweeps < 1 ||
       sweeps != std::floor(sweeps) || sweeps > 1e6)) {
    FlagError("scans",
              "crlb wants a number of sweeps >= 1, got '" + FLAGS_scans + "'");
  }
  const Observability o =
      ObservabilityAt(map, pose, model, static_cast<int>(sweeps));
  if (o.beams_on_walls == 0) {
    throw InputError(FLAGS_map, 0,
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
      pose.ToString().c_str(), model.name.c_str(), static_cast<int>(sweeps),
      o.beams_on_walls, model.NumBeams(),
      show(o.bound_std.x_m, 1e3, "mm").c_str(),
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

int RunFeatures() {
  const std::string scans_path = RequiredFlag("scans", FLAGS_scans);
  const SensorModel model = SensorModelByName(FLAGS_sensor);
  FeatureOptions options;
  if (FLAGS_preset == "sensor") {
    options = FeatureOptions::FromSensor(model);
  } else if (FLAGS_preset == "simulation") {
    options = FeatureOptions::Simulation();
  } else if (FLAGS_preset == "field") {
    options = FeatureOptions::Field();
  } else {
    FlagError("preset",
              "'" + FLAGS_preset + "' is not one of sensor, simulation, field");
  }
  if (FLAGS_cluster_m > 0.0) options.cluster_threshold_m = FLAGS_cluster_m;
  if (FLAGS_split_m > 0.0) options.split_threshold_m = FLAGS_split_m;
  if (FLAGS_slope_deg > 0.0)
    options.merge_slope_rad = DegToRad(FLAGS_slope_deg);
  if (FLAGS_proximity_m > 0.0) options.merge_proximity_m = FLAGS_proximity_m;
  std::string error;
  if (!options.IsValid(&error)) FlagError("preset", error);

  const Scans scans = LoadScans(scans_path);
  CheckScansAgainstModel(scans, model, scans_path);
  const PreprocessedScan scan = Preprocess(scans, model, PreprocessOptions());
  const ScanFeatures features = ExtractFeatures(scan.Points(), options);

  nlohmann::json j;
  j["scans"] = scans_path;
  j["thresholds"] = {{"cluster_m", options.cluster_threshold_m},
                     {"split_m", options.split_threshold_m},
                     {"slope_deg", RadToDeg(options.merge_slope_rad)},
                     {"proximity_m", options.merge_proximity_m}};
  j["clusters"] = features.cluster_starts.size();
  std::printf(
      "%zu beams, %zu clusters, %zu segments, %zu vertices (sensor frame, m)\n",
      scan.size(), features.cluster_starts.size(), features.segments.size(),
      features.vertices.size());
  nlohmann::json segments = nlohmann::json::array();
  for (const LineSegment& s : features.segments) {
    segments.push_back({{"a", {s.a.x(), s.a.y()}},
                        {"b", {s.b.x(), s.b.y()}},
                        {"points", s.last - s.first + 1},
                        {"rms_mm", s.rms_m * 1e3}});
    std::printf(
        "  segment (%8.3f, %8.3f) - (%8.3f, %8.3f)  %4d points, rms %.1f mm\n",
        s.a.x(), s.a.y(), s.b.x(), s.b.y(), s.last - s.first + 1,
        s.rms_m * 1e3);
  }
  j["segments"] = segments;
  nlohmann::json vertices = nlohmann::json::array();
  for (const Vertex& v : features.vertices) {
    const double angle = RadToDeg(
        std::acos(std::clamp(v.direction_a.dot(v.direction_b), -1.0, 1.0)));
    vertices.push_back({{"point", {v.point.x(), v.point.y()}},
                        {"direction_a", {v.direction_a.x(), v.direction_a.y()}},
                        {"direction_b", {v.direction_b.x(), v.direction_b.y()}},
                        {"angle_deg", angle}});
    std::printf("  vertex  (%8.3f, %8.3f)  angle %.1f deg\n", v.point.x(),
                v.point.y(), angle);
  }
  j["vertices"] = vertices;
  if (!FLAGS_out.empty()) {
    WriteFileAtomically(FLAGS_out, j.dump(2) + "\n");
    std::printf("  features  %s\n", FLAGS_out.c_str());
  }
  return kExitOk;
}

int RunExperimentCommand() {
  const std::string name = RequiredFlag("name", FLAGS_name);
  if (name == "list") {
    for (const Experiment& e : Experiments()) {
      std::printf("%-12s %s\n", e.name.c_str(), e.summary.c_str());
    }
    return kExitOk;
  }
  const Experiment* experiment = FindExperiment(name);
  if (experiment == nullptr) {
    std::string known;
    for (const Experiment& e : Experiments()) {
      known += (known.empty() ? "" : ", ") + e.name;
    }
    FlagError("name", "'" + name + "' is not an experiment (" + known + ")");
  }
  if (FLAGS_trials < 0) FlagError("trials", "must be >= 0");
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  ExperimentOptions options;
  options.seed = FLAGS_seed;
  options.trials = FLAGS_trials;
  options.num_threads = FLAGS_threads;
  options.out_dir = FLAGS_out;
  // Before minutes of trials, not after.
  if (!options.out_dir.empty() &&
      !std::filesystem::is_directory(options.out_dir)) {
    FlagError("out", "'" + options.out_dir + "' is not a folder");
  }
  if (!FLAGS_maps_dir.empty()) options.maps_dir = FLAGS_maps_dir;
  if (isatty(fileno(stderr))) {
    options.progress = [name](double fraction) {
      std::fprintf(stderr, "\r%s %3.0f%%%s", name.c_str(), 100.0 * fraction,
                   fraction >= 1.0 ? "\n" : "");
    };
  }
  const ExperimentReport report = RunExperiment(*experiment, options);
  std::printf("%s", report.markdown.c_str());
  for (const std::string& file : report.files) {
    std::printf("  wrote     %s\n", file.c_str());
  }
  return kExitOk;
}

struct Command {
  const char* name;
  const char* summary;
  std::vector<const char*> flags;
  std::function<int()> run;
};

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"calibrate",
       "find a sensor's pose from its scans and the map",
       {"map", "scans", "sensor", "x", "y", "theta_deg", "loss",
        "correspondence", "points_per_metre", "method", "threads", "truth",
        "out", "plot"},
       RunCalibrate},
      {"crlb",
       "the Cramer-Rao bound of a sensor placement (Censi 2007)",
       {"map", "pose", "sensor", "scans"},
       RunCrlb},
      {"experiment",
       "run a study of the paper's and ours (--name=list lists them)",
       {"name", "trials", "seed", "threads", "maps_dir", "out"},
       RunExperimentCommand},
      {"features",
       "extract the line segments and corners of a scan (paper section 3.5.1)",
       {"scans", "sensor", "preset", "cluster_m", "split_m", "slope_deg",
        "proximity_m", "out"},
       RunFeatures},
      {"simulate",
       "simulate sweeps of a sensor at a pose (paper section 4.1)",
       {"map", "pose", "sensor", "scans", "seed", "wall_reflectivity", "out"},
       RunSimulate},
  };
  return commands;
}

void PrintUsage() {
  std::printf(
      "lrfcal: calibrate fixed 2D laser range finders against a wall map.\n\n"
      "usage: lrfcal <command> [--flag=value ...]\n\ncommands:\n");
  for (const Command& c : Commands())
    std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf(
      "\n'lrfcal <command> --help' lists a command's flags.\n"
      "exit codes: 0 a pose (read its ambiguous/degenerate flags); 1 ran, but "
      "the fit failed; 2 bad input.\n");
}

void PrintCommandHelp(const Command& command) {
  std::printf("usage: lrfcal %s [flags]\n%s\n\nflags:\n", command.name,
              command.summary);
  for (const char* name : command.flags) {
    const gflags::CommandLineFlagInfo info =
        gflags::GetCommandLineFlagInfoOrDie(name);
    std::printf("  --%s (%s, default '%s')\n      %s\n", name,
                info.type.c_str(), info.default_value.c_str(),
                info.description.c_str());
  }
}

int Main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" ||
      std::string(argv[1]) == "-h" || std::string(argv[1]) == "help") {
    PrintUsage();
    return argc < 2 ? kExitBadInput : kExitOk;
  }
  const std::string name = argv[1];
  const Command* command = nullptr;
  for (const Command& c : Commands()) {
    if (name == c.name) command = &c;
  }
  if (command == nullptr) {
    std::fprintf(stderr,
                 "lrfcal: error: unknown command '%s' (try lrfcal --help)\n",
                 name.c_str());
    return kExitBadInput;
  }
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h" || arg == "-help") {
      PrintCommandHelp(*command);
      return kExitOk;
    }
  }
  // Flags are set one by one, rather than by gflags' parser, so that an
  // unknown flag or a bad value is bad input (exit 2) like any other.
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg.find('=') == std::string::npos) {
      std::fprintf(stderr,
                   "lrfcal: error: unexpected argument '%s' (flags are "
                   "--name=value)\n",
                   arg.c_str());
      return kExitBadInput;
    }
    const std::string flag = arg.substr(2, arg.find('=') - 2);
    const std::string value = arg.substr(arg.find('=') + 1);
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(flag.c_str(), &info)) {
      std::fprintf(stderr,
                   "lrfcal: error: unknown flag --%s (try lrfcal %s --help)\n",
                   flag.c_str(), command->name);
      return kExitBadInput;
    }
    if (gflags::SetCommandLineOption(flag.c_str(), value.c_str()).empty()) {
      std::fprintf(stderr, "lrfcal: error: --%s: '%s' is not a valid %s\n",
                   flag.c_str(), value.c_str(), info.type.c_str());
      return kExitBadInput;
    }
  }
  // A flag that another command owns is a mistake worth saying.
  for (const Command& other : Commands()) {
    for (const char* flag : other.flags) {
      bool known = false;
      for (const char* f : command->flags)
        known = known || std::string(f) == flag;
      if (!known && FlagGiven(flag)) {
        std::fprintf(stderr, "lrfcal: error: --%s is not a flag of '%s'\n",
                     flag, command->name);
        return kExitBadInput;
      }
    }
  }
  try {
    return command->run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "lrfcal: error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace
}  // namespace lrfcal

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  // Only failed CHECKs (bugs) print: Ceres logs an ERROR when a covariance
  // is rank deficient, which lrfcal reports itself as 'degenerate', and the
  // user's errors have their own one-line messages.
  FLAGS_minloglevel = google::GLOG_FATAL;
  return lrfcal::Main(argc, argv);
}
