// lrfcal: the command line. Subcommand first, gflags after:
//   lrfcal <command> --flag=value ...
// main parses and validates flags, then calls the library with plain values.
// A user's bad input ends with one stderr line and exit code 2.

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "apps/network_config.h"
#include "apps/network_report.h"
#include "apps/network_resume.h"
#include "apps/report.h"
#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/map_index.h"
#include "core/internal/preprocess.h"
#include "core/map.h"
#include "core/observability.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "features/internal/features.h"
#include "plot/calibration_plot.h"
#include "plot/network_plot.h"
#include "plot/plot.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/network.h"

DEFINE_string(map, "",
              "Map file: .csv/.txt (x1,y1,x2,y2 in metres a line), .dxf (CAD) "
              "or .yaml (ROS map_server).");
DEFINE_string(map_units, "",
              "DXF map: its units, m, mm, cm, in or ft, over the drawing's "
              "$INSUNITS. Default: $INSUNITS, metres without it.");
DEFINE_string(dxf_layers, "",
              "DXF map: the layers whose entities are walls, A,B,... (case "
              "ignored). Default: every layer.");
DEFINE_string(scans, "",
              "calibrate, features: scans CSV (scan,angle_deg,range_m), "
              "CARMEN .log or ROS LaserScan CSV. simulate, crlb: the number "
              "of sweeps.");
DEFINE_string(sensor, "sim180",
              "Sensor model: sim180, urg04lx or a .yaml sensor model file.");
DEFINE_string(
    out, "",
    "calibrate: JSON report to write. simulate: scans CSV to write. "
    "features: JSON of the segments and vertices. network: JSON report "
    "of every sensor.");
DEFINE_string(pose, "",
              "simulate: true pose X,Y,THETA_DEG (m, m, degrees). crlb: the "
              "sensor's planned pose.");
DEFINE_uint64(seed, 1, "simulate: random seed; same seed, same scans.");
DEFINE_double(wall_reflectivity, 0.8,
              "simulate: diffuse reflectivity of the walls, 0..1.");
DEFINE_double(x, 0.0, "calibrate: guessed x (m); leave out if unknown.");
DEFINE_double(y, 0.0, "calibrate: guessed y (m); leave out if unknown.");
DEFINE_double(theta_deg, 0.0,
              "calibrate: guessed heading (deg); leave out if unknown.");
DEFINE_string(guess_std, "2,10",
              "calibrate: how far off the guess may be, one std: POS_M,"
              "THETA_DEG. A pose outside the guess's 99% region wins only on "
              "a decisive fit, and is then flagged ambiguous.");
DEFINE_double(map_std_m, 0.0,
              "calibrate: how far the map's walls may lie from the real ones "
              "(m, one std). Default: a grid map's from its cell size, a map "
              "of points' from their scatter, a drawing (CSV, DXF) 0, taken "
              "as built.");
DEFINE_bool(mirrored, false,
            "calibrate: the sensor is mounted upside down (its beam angles "
            "run clockwise in the map). A pose that fails gets a note when "
            "the mirrored beams fit decisively better.");
DEFINE_string(loss, "trimmed",
              "calibrate: robust loss: trimmed, huber, cauchy, or none (the "
              "paper's method end to end: plain ICP, plain least squares; "
              "the robust ones also trim ICP).");
DEFINE_string(correspondence, "segment",
              "calibrate: match beams to the exact wall ('segment') or to the "
              "nearest sampled map point ('sampled_point', the paper).");
DEFINE_string(icp, "point_to_point",
              "calibrate: how ICP solves each iteration: 'point_to_point' (the "
              "paper's closed form by SVD; alias 'svd') or 'point_to_line' "
              "(to the matched wall, a fifth of the iterations; segment "
              "correspondence only).");
DEFINE_double(points_per_metre, 50.0,
              "calibrate: density of the sampled map points (the paper: 50; "
              "at most 1000). Left at its default, over 100 km of walls are "
              "sampled as densely as the 5 million points the index holds "
              "allow (exact for --correspondence=segment).");
DEFINE_string(
    method, "auto",
    "calibrate: initialiser: auto (by the guess: icp, sweep, voting or "
    "vertex, with fallbacks), or one forced alone: icp, sweep, voting, "
    "vertex, grid, bnb.");
DEFINE_int32(threads, 0,
             "calibrate: threads for the searches (0: every core). "
             "network: threads in all, shared by the sensors.");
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
DEFINE_string(config, "",
              "network: the network's YAML file: the map, and each sensor's "
              "name, scans, model and optional guess (README).");
DEFINE_string(plot_dir, "",
              "network: folder (created if missing) for a plot per sensor, "
              "<name>.png, and the overview of them all, network.png.");
DEFINE_bool(resume, false,
            "network: keep the sensors that --out (and its progress file "
            "<out>.partial) already has, finished and with unchanged "
            "inputs, and run the rest.");
DEFINE_string(truth, "",
              "calibrate: true pose X,Y,THETA_DEG when known (simulated "
              "scans): the errors are printed and reported.");

namespace lrfcal {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitUntrusted = 1;  // ran, but the pose is not to be trusted
constexpr int kExitBadInput = 2;
// network: SIGINT or SIGTERM stopped it; the report holds what finished
// (128 + SIGINT, as a shell reports a command that Ctrl-C ended).
constexpr int kExitInterrupted = 130;

// Set by the first SIGINT or SIGTERM of a network run. Lock-free, so a
// signal handler may store to it.
std::atomic<bool> interrupt_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void RequestInterrupt(int) {
  // Only this: async-signal-safe. SA_RESETHAND restored the default, so a
  // second Ctrl-C ends the run at once.
  interrupt_requested.store(true);
}

// Until destroyed, SIGINT and SIGTERM ask a network run to stop.
class InterruptHandler {
 public:
  InterruptHandler() {
    struct sigaction action = {};
    action.sa_handler = RequestInterrupt;
    action.sa_flags = SA_RESETHAND;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~InterruptHandler() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction old_int_ = {};
  struct sigaction old_term_ = {};
};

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

// A file a command reads, named as its error message names it.
struct InputFile {
  std::string what;  // "map file", "scans file of sensor 'a'"
  std::string path;  // empty: none
};

// --sensor as an input: a model file, told from a built-in name as
// LoadSensorModel tells it (by its extension); none for a built-in.
InputFile SensorInput(const std::string& sensor) {
  auto ends_with = [&sensor](const std::string& end) {
    return sensor.size() >= end.size() &&
           sensor.compare(sensor.size() - end.size(), end.size(), end) == 0;
  };
  const bool file = ends_with(".yaml") || ends_with(".yml");
  return {"sensor model file", file ? sensor : std::string()};
}

// Refuses --'flag''s output 'path' (or, when 'what' is not empty, the
// output 'what' that the flag makes) when it is one of 'inputs', by
// identity: a hard link, a symlink or "./x" is the file 'x' too. Writing it
// would destroy what the run reads, and what a rerun would need. Checked
// before the run, not after minutes of it.
void CheckOutput(const std::string& flag, const std::string& path,
                 const std::vector<InputFile>& inputs,
                 const std::string& what = "") {
  if (path.empty()) return;
  for (const InputFile& input : inputs) {
    if (input.path.empty() || !SameFile(path, input.path)) continue;
    FlagError(flag, (what.empty() ? "" : what + " ") + "'" + path +
                        "' is the " + input.what +
                        (path == input.path ? "" : " '" + input.path + "'") +
                        ": writing it would destroy an input; give another "
                        "name");
  }
}

// How --map_units and --dxf_layers read the map at 'path'; they apply to a
// DXF drawing only, and given for another map are a mistake worth saying.
MapLoadOptions MapOptionsFromFlags(const std::string& path) {
  MapLoadOptions options;
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  for (char& c : ext) c = static_cast<char>(std::tolower(c));
  for (const char* flag : {"map_units", "dxf_layers"}) {
    if (FlagGiven(flag) && ext != ".dxf") {
      FlagError(flag, "applies to a .dxf map only, not '" + path + "'");
    }
  }
  if (!FLAGS_map_units.empty() &&
      !ParseUnitName(FLAGS_map_units, &options.dxf.unit_m)) {
    FlagError("map_units",
              "'" + FLAGS_map_units + "' is not m, mm, cm, in or ft");
  }
  if (FlagGiven("dxf_layers") &&
      !ParseLayerNames(FLAGS_dxf_layers, &options.dxf.layers)) {
    FlagError("dxf_layers", "'" + FLAGS_dxf_layers +
                                "' has an empty layer name (want A,B,...)");
  }
  return options;
}

// LoadMap, with its warnings (walls skipped: zero length, duplicates) told
// on stderr: a map that lost walls should not look whole.
Map LoadMapWarning(const std::string& path, const MapLoadOptions& options) {
  std::vector<std::string> warnings;
  Map map = LoadMap(path, options, &warnings);
  for (const std::string& w : warnings) {
    std::fprintf(stderr, "lrfcal: warning: %s\n", w.c_str());
  }
  return map;
}

// The map of the command line's --map, with its --map_units and
// --dxf_layers.
Map LoadMapWarning(const std::string& path) {
  return LoadMapWarning(path, MapOptionsFromFlags(path));
}

// CheckScansAgainstModel, and ScanModelWarnings on stderr: where either
// suspects the sensor model ("another sensor model?"), the line names the
// flag that chose it.
void CheckScansWithModel(const Scans& scans, const SensorModel& model,
                         const std::string& path) {
  const std::string suspect = "another sensor model?";
  const std::string flag = " (--sensor=" + FLAGS_sensor + ")";
  auto ends_suspecting = [&suspect](const std::string& text) {
    return text.size() >= suspect.size() &&
           text.compare(text.size() - suspect.size(), suspect.size(),
                        suspect) == 0;
  };
  try {
    CheckScansAgainstModel(scans, model, path);
  } catch (const InputError& e) {
    if (!ends_suspecting(e.problem())) throw;
    throw InputError(e.file(), e.line(), e.problem() + flag);
  }
  for (const std::string& w : ScanModelWarnings(scans, model)) {
    std::fprintf(stderr, "lrfcal: warning: %s: %s%s\n", path.c_str(), w.c_str(),
                 ends_suspecting(w) ? flag.c_str() : "");
  }
}

int RunSimulate() {
  const std::string map_path = RequiredFlag("map", FLAGS_map);
  const std::string out_path = RequiredFlag("out", FLAGS_out);
  const Pose2 pose = cli::ParsePose("pose", RequiredFlag("pose", FLAGS_pose));
  SimulatorOptions options;
  options.num_scans =
      FLAGS_scans.empty()
          ? 1
          : cli::ParseSweepCount("scans", FLAGS_scans, "simulate");
  options.seed = FLAGS_seed;
  options.wall_reflectivity = FLAGS_wall_reflectivity;
  std::string error;
  if (!options.IsValid(&error)) FlagError("wall_reflectivity", error);
  CheckOutput("out", out_path,
              {{"map file", map_path}, SensorInput(FLAGS_sensor)});

  const Map map = LoadMapWarning(map_path);
  const SensorModel model = LoadSensorModel(FLAGS_sensor);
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
    context.guess.theta_rad = cli::HeadingRad("theta_deg", FLAGS_theta_deg);
  const cli::GuessStd guess_std = cli::ParseGuessStd(FLAGS_guess_std);
  context.guess.position_std_m = guess_std.position_m;
  context.guess.heading_std_rad = guess_std.heading_rad;
  if (FLAGS_truth.size()) context.truth = cli::ParsePose("truth", FLAGS_truth);
  // A plot format is checked before the calibration runs, not after.
  if (!FLAGS_plot.empty()) PlotFormatOf(FLAGS_plot);

  CalibrationOptions& options = context.options;
  if (!ParseLoss(FLAGS_loss, &options.loss)) {
    FlagError("loss", "'" + FLAGS_loss + "' is not one of " + LossNames());
  }
  if (!ParseCorrespondence(FLAGS_correspondence, &options.correspondence)) {
    FlagError("correspondence", "'" + FLAGS_correspondence +
                                    "' is not one of " + CorrespondenceNames());
  }
  if (!ParseIcpMetric(FLAGS_icp, &options.icp_metric)) {
    FlagError("icp", "'" + FLAGS_icp + "' is not one of " + IcpMetricNames());
  }
  if (options.icp_metric == IcpMetric::kPointToLine &&
      options.correspondence != Correspondence::kSegment) {
    FlagError("icp", "point_to_line needs the walls: --correspondence=segment");
  }
  if (!ParseMethod(FLAGS_method, &options.method)) {
    FlagError("method",
              "'" + FLAGS_method + "' is not one of " + MethodNames());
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
  if (FlagGiven("map_std_m")) {
    if (!(FLAGS_map_std_m >= 0.0 && FLAGS_map_std_m < 1e3)) {
      FlagError("map_std_m", "must be a number of metres >= 0");
    }
    options.map_std_m = FLAGS_map_std_m;
  }
  options.mirrored = FLAGS_mirrored;
  if (FlagGiven("points_per_metre")) {
    options.points_per_metre = FLAGS_points_per_metre;
  }
  options.map_name = context.map_path;
  std::string error;
  if (!options.IsValid(&error)) FlagError("points_per_metre", error);
  std::vector<InputFile> inputs = {{"map file", context.map_path},
                                   {"scans file", context.scans_path},
                                   SensorInput(FLAGS_sensor)};
  CheckOutput("out", FLAGS_out, inputs);
  inputs.push_back({"report (--out)", FLAGS_out});
  CheckOutput("plot", FLAGS_plot, inputs);

  const Map map = LoadMapWarning(context.map_path);
  const SensorModel model = LoadSensorModel(FLAGS_sensor);
  std::vector<std::string> scan_warnings;
  const Scans scans = LoadScans(context.scans_path, &scan_warnings);
  for (const std::string& w : scan_warnings) {
    std::fprintf(stderr, "lrfcal: warning: %s: %s\n",
                 context.scans_path.c_str(), w.c_str());
  }
  CheckScansWithModel(scans, model, context.scans_path);
  // Before Calibrate, whose global search over a map in the wrong units
  // may stop at its raster cap.
  for (const std::string& w : MapScaleWarnings(scans, map.bounds())) {
    std::fprintf(stderr, "lrfcal: warning: %s: %s\n", context.map_path.c_str(),
                 w.c_str());
  }
  const Calibrator calibrator(map, options);
  const MapIndex& index = calibrator.index();
  const double asked_per_metre =
      calibrator.settings().map_index.points_per_metre;
  if (index.points_per_metre() < asked_per_metre) {
    std::fprintf(stderr,
                 "lrfcal: warning: %s: %.0f km of walls sampled at %.3g points "
                 "per metre, not %g: the most the map index holds "
                 "(exact for the segment correspondence)\n",
                 context.map_path.c_str(), map.TotalLength() / 1e3,
                 index.points_per_metre(), asked_per_metre);
    context.points_per_metre_used = index.points_per_metre();
  }
  const CalibrationResult result =
      calibrator.Calibrate(scans, model, context.guess);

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
    PlotCalibration(map, result, plot_context, PlotOptions()).Write(FLAGS_plot);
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
  switch (result.status) {
    case CalibrationStatus::kOk:
      return kExitOk;
    case CalibrationStatus::kNoWallsInView:
      // No walls in view is unusable input, not a pose: the scans' when
      // they hold too few beams, else the map's (no wall near the guess).
      throw InputError(
          result.beams_used < kMinBeams ? context.scans_path : context.map_path,
          0, result.reason);
    default:
      // A pose, but not one to use as it stands: the summary line and the
      // report say why (ambiguous, degenerate, bad fit, not converged).
      std::fprintf(stderr,
                   "lrfcal: warning: do not use this pose as it is: %s\n",
                   result.reason.c_str());
      return kExitUntrusted;
  }
}

// Every sensor of a network, several at once. A sensor that fails is a
// row of the report and the table; only a config or a map that cannot be
// used is bad input.
int RunNetwork() {
  const std::string config_path = RequiredFlag("config", FLAGS_config);
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  const NetworkConfig config = LoadNetworkConfig(config_path);
  // The plots' folder, before minutes of calibrations rather than after.
  const std::filesystem::path plot_dir(FLAGS_plot_dir);
  constexpr const char* kOverview = "network";
  if (!FLAGS_plot_dir.empty()) {
    for (size_t i = 0; i < config.sensors.size(); ++i) {
      if (config.sensors[i].name == kOverview) {
        throw InputError(config.path, config.sensor_lines[i],
                         "a sensor named 'network' would overwrite "
                         "--plot_dir's overview network.png: rename it");
      }
    }
    std::error_code error;
    std::filesystem::create_directories(plot_dir, error);
    if (!std::filesystem::is_directory(plot_dir)) {
      FlagError("plot_dir", "cannot create the folder '" + FLAGS_plot_dir +
                                "'" + (error ? ": " + error.message() : ""));
    }
  }
  if (FLAGS_resume && FLAGS_out.empty()) {
    FlagError("resume", "needs --out, the report to resume");
  }
  {
    std::vector<InputFile> inputs = {{"network config", config.path},
                                     {"map file", config.map_path}};
    for (const NetworkSensor& sensor : config.sensors) {
      inputs.push_back(
          {"scans file of sensor '" + sensor.name + "'", sensor.scans_path});
      InputFile model = SensorInput(sensor.model_name);
      model.what += " of sensor '" + sensor.name + "'";
      inputs.push_back(model);
    }
    CheckOutput("out", FLAGS_out, inputs);
    if (!FLAGS_out.empty()) {
      CheckOutput("out", ProgressPath(FLAGS_out), inputs, "its progress file");
      inputs.push_back({"report (--out)", FLAGS_out});
      inputs.push_back({"progress file", ProgressPath(FLAGS_out)});
    }
    if (!FLAGS_plot_dir.empty()) {
      for (const NetworkSensor& sensor : config.sensors) {
        CheckOutput("plot_dir", (plot_dir / (sensor.name + ".png")).string(),
                    inputs, "the plot");
      }
      CheckOutput("plot_dir",
                  (plot_dir / (std::string(kOverview) + ".png")).string(),
                  inputs, "the overview");
    }
  }
  // The map's digest both sides of its read: every fingerprint holds it, so
  // it must be of the bytes read.
  const std::string map_digest = FileDigest(config.map_path);
  // The reader's warnings (units, layers, skipped entities) as calibrate
  // prints them.
  const Map map = LoadMapWarning(config.map_path, config.map_options);
  if (FileDigest(config.map_path) != map_digest) {
    throw InputError(config.map_path, 0,
                     "the map changed while it was read: run again");
  }
  // A guess in another frame or unit is the config's mistake, found before
  // any sensor runs.
  for (size_t i = 0; i < config.sensors.size(); ++i) {
    const std::string outside = GuessOutsideMap(map, config.sensors[i].guess);
    if (!outside.empty()) {
      throw InputError(
          config.path, config.sensor_lines[i],
          "sensor '" + config.sensors[i].name + "': guess " + outside);
    }
  }
  NetworkOptions options;
  options.calibration = config.options;
  options.num_threads = FLAGS_threads;
  const int n = static_cast<int>(config.sensors.size());
  // What each sensor's result depends on, kept in the report for --resume.
  // Taken before any sensor reads its files; 'recorded' is what the report
  // says of each, FingerprintAsRead once it ran.
  std::vector<nlohmann::json> fingerprints;
  if (!FLAGS_out.empty()) {
    for (int i = 0; i < n; ++i) {
      fingerprints.push_back(SensorFingerprint(config, i, map_digest));
    }
  }
  std::vector<nlohmann::json> recorded = fingerprints;
  ResumeState resume;
  resume.kept.assign(n, nullptr);
  if (FLAGS_resume) {
    resume = LoadResume(config, fingerprints, FLAGS_out);
    int kept = 0;
    for (int i = 0; i < n; ++i) kept += !resume.kept[i].is_null();
    if (!resume.found) {
      std::fprintf(stderr, "lrfcal: note: --resume: no %s yet, running all\n",
                   FLAGS_out.c_str());
    } else {
      std::fprintf(stderr, "lrfcal: note: --resume: %d of %d sensors kept",
                   kept, n);
      for (int i = 0; i < n; ++i) {
        if (resume.kept[i].is_null()) {
          std::fprintf(stderr, "; %s rerun (%s)",
                       config.sensors[i].name.c_str(),
                       resume.why_rerun[i].c_str());
        }
      }
      std::fprintf(stderr, "\n");
    }
    options.skip.resize(n);
    for (int i = 0; i < n; ++i) options.skip[i] = !resume.kept[i].is_null();
  }
  // Each finished sensor's entry as it finishes: a run killed outright
  // (kill -9, power) still leaves them for --resume.
  std::unique_ptr<ProgressFile> progress;
  const int threads_per_sensor = ThreadsPerSensor(FLAGS_threads, n);
  if (!FLAGS_out.empty()) {
    progress = std::make_unique<ProgressFile>(FLAGS_out, config);
    for (int i = 0; i < n; ++i) {
      if (!resume.kept[i].is_null()) {
        progress->Append(
            {{"name", config.sensors[i].name}, {"entry", resume.kept[i]}});
      }
    }
    options.finished = [&](int i, const NetworkSensorResult& s) {
      recorded[i] =
          FingerprintAsRead(config, i, map_digest, fingerprints[i], s);
      nlohmann::json entry =
          NetworkSensorReport(config, i, s, threads_per_sensor);
      entry["fingerprint"] = recorded[i];
      progress->Append({{"name", s.name}, {"entry", entry}});
    };
  }
  if (isatty(fileno(stderr))) {
    options.progress = [](int done, int total) {
      std::fprintf(stderr, "\rsensors %d/%d%s", done, total,
                   done == total ? "\n" : "");
    };
  }
  interrupt_requested = false;
  options.cancelled = [] { return interrupt_requested.load(); };
  options.calibration.map_name = config.map_path;
  const MapIndex index(map, ResolveSettings(options.calibration).map_index);
  NetworkResult result;
  {
    const InterruptHandler handler;
    result = CalibrateNetwork(index, config.sensors, options);
  }
  for (int i = 0; i < n; ++i) {
    if (!resume.kept[i].is_null()) {
      result.sensors[i] =
          ResultFromEntry(resume.kept[i], config.sensors[i], map,
                          config.options, !FLAGS_plot_dir.empty());
    }
  }

  if (!FLAGS_out.empty()) {
    // Kept entries as they were: the report an uninterrupted run writes.
    WriteFileAtomically(
        FLAGS_out,
        DumpJson(ResumedNetworkReport(config, result, resume, recorded), 2) +
            "\n");
    progress->Remove();  // the report holds all it held
  }
  if (!FLAGS_plot_dir.empty()) {
    for (size_t i = 0; i < result.sensors.size(); ++i) {
      const NetworkSensor& sensor = config.sensors[i];
      const NetworkSensorResult& s = result.sensors[i];
      // A sensor that failed before its fit gets a plot too: the map, its
      // guess and why.
      CalibrationResult failed;
      if (!s.calibration) {
        failed.scenario = ScenarioOf(sensor.guess);
        failed.reason = s.reason;
      }
      CalibrationPlotContext plot_context;
      plot_context.guess = sensor.guess;
      plot_context.title = "lrfcal network: " + s.name + " (" +
                           SensorStatusName(s.status) +
                           "): " + sensor.scans_path + " (" +
                           (s.model ? s.model->name : sensor.model_name) +
                           ") on " + config.map_path;
      PlotCalibration(map, s.calibration ? *s.calibration : failed,
                      plot_context, PlotOptions())
          .Write((plot_dir / (s.name + ".png")).string());
    }
    NetworkPlotContext overview;
    overview.title =
        "lrfcal network: " + config.path + " on " + config.map_path;
    PlotNetwork(map, result, overview, PlotOptions())
        .Write((plot_dir / (std::string(kOverview) + ".png")).string());
  }
  std::printf(
      "lrfcal network: %zu sensors on %s: %d ok, %d ambiguous, %d "
      "degenerate, %d failed%s; %.2f s on %d thread%s\n",
      result.sensors.size(), config.map_path.c_str(),
      result.Count(SensorStatus::kOk), result.Count(SensorStatus::kAmbiguous),
      result.Count(SensorStatus::kDegenerate),
      result.Count(SensorStatus::kFailed),
      result.Count(SensorStatus::kNotRun) == 0
          ? ""
          : (", " + std::to_string(result.Count(SensorStatus::kNotRun)) +
             " not run")
                .c_str(),
      result.runtime_s, result.num_threads, result.num_threads == 1 ? "" : "s");
  std::printf("%s", NetworkSummaryTable(result).c_str());
  if (!FLAGS_out.empty()) std::printf("  report    %s\n", FLAGS_out.c_str());
  if (!FLAGS_plot_dir.empty()) {
    std::printf("  plots     %s/<name>.png, overview %s\n",
                FLAGS_plot_dir.c_str(),
                (plot_dir / (std::string(kOverview) + ".png")).c_str());
  }
  if (result.interrupted) {
    std::fprintf(stderr, "\nlrfcal: interrupted: %d of %d sensors not run%s\n",
                 result.Count(SensorStatus::kNotRun), n,
                 FLAGS_out.empty()
                     ? ""
                     : ("; the report has the rest: rerun with --resume to "
                        "finish " +
                        FLAGS_out)
                           .c_str());
    return kExitInterrupted;
  }
  return kExitOk;
}

// The Cramer-Rao bound for a sensor placement, before installing it.
int RunCrlb() {
  const Map map = LoadMapWarning(RequiredFlag("map", FLAGS_map));
  const Pose2 pose = cli::ParsePose("pose", RequiredFlag("pose", FLAGS_pose));
  const SensorModel model = LoadSensorModel(FLAGS_sensor);
  const int sweeps = FLAGS_scans.empty()
                         ? 1
                         : cli::ParseSweepCount("scans", FLAGS_scans, "crlb");
  const Observability o = ObservabilityAt(map, pose, model, sweeps);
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

int RunFeatures() {
  const std::string scans_path = RequiredFlag("scans", FLAGS_scans);
  const SensorModel model = LoadSensorModel(FLAGS_sensor);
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
  // Each override checked as it is set, so that an error names the flag
  // given; the presets' own thresholds are valid.
  const struct {
    const char* flag;
    double value;
    double max;  // the merge slope: at most a right angle
    double* field;
    double scale;
  } overrides[] = {
      {"cluster_m", FLAGS_cluster_m, HUGE_VAL, &options.cluster_threshold_m, 1},
      {"split_m", FLAGS_split_m, HUGE_VAL, &options.split_threshold_m, 1},
      {"slope_deg", FLAGS_slope_deg, 90, &options.merge_slope_rad, M_PI / 180},
      {"proximity_m", FLAGS_proximity_m, HUGE_VAL, &options.merge_proximity_m,
       1},
  };
  std::string error;
  for (const auto& o : overrides) {
    if (o.value == 0.0) continue;  // the preset's
    if (!(o.value > 0.0 && o.value <= o.max)) {
      FlagError(o.flag, o.max == HUGE_VAL
                            ? "must be > 0 (0 keeps the preset's)"
                            : "must be in (0, 90] (0 keeps the preset's)");
    }
    *o.field = o.value * o.scale;
    if (!options.IsValid(&error)) FlagError(o.flag, error);
  }
  CheckOutput("out", FLAGS_out,
              {{"scans file", scans_path}, SensorInput(FLAGS_sensor)});

  const Scans scans = LoadScans(scans_path);
  CheckScansWithModel(scans, model, scans_path);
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
       {"map",
        "map_units",
        "dxf_layers",
        "scans",
        "sensor",
        "x",
        "y",
        "theta_deg",
        "guess_std",
        "map_std_m",
        "mirrored",
        "loss",
        "correspondence",
        "icp",
        "points_per_metre",
        "method",
        "threads",
        "truth",
        "out",
        "plot"},
       RunCalibrate},
      {"crlb",
       "the Cramer-Rao bound of a sensor placement (Censi 2007)",
       {"map", "map_units", "dxf_layers", "pose", "sensor", "scans"},
       RunCrlb},
      {"features",
       "extract the line segments and corners of a scan (paper section 3.5.1)",
       {"scans", "sensor", "preset", "cluster_m", "split_m", "slope_deg",
        "proximity_m", "out"},
       RunFeatures},
      {"network",
       "calibrate every sensor of a network (a YAML config), in parallel",
       {"config", "out", "plot_dir", "threads", "resume"},
       RunNetwork},
      {"simulate",
       "simulate sweeps of a sensor at a pose (paper section 4.1)",
       {"map", "map_units", "dxf_layers", "pose", "sensor", "scans", "seed",
        "wall_reflectivity", "out"},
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
      "exit codes: 0 a pose to use (status ok); 1 ran, but the pose is not "
      "to be used as it is (status ambiguous, degenerate, bad_fit or "
      "not_converged, said on stderr); 2 bad input (no walls in view too). "
      "network: 0 once every sensor ran (each "
      "has its status), 2 when its config or map is unusable (or --resume "
      "meets another network's report), 130 when SIGINT or SIGTERM stopped "
      "it (the report has what finished).\n");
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
  const cli::ParsedFlags parsed = cli::ParseFlagArgs(
      std::vector<std::string>(argv + 2, argv + argc),
      [](const std::string& flag) {
        gflags::CommandLineFlagInfo info;
        return gflags::GetCommandLineFlagInfo(flag.c_str(), &info) &&
               info.type == "bool";
      });
  if (!parsed.error.empty()) {
    std::fprintf(stderr, "lrfcal: error: %s\n", parsed.error.c_str());
    return kExitBadInput;
  }
  for (const cli::FlagArg& f : parsed.flags) {
    const char* flag = f.name.c_str();
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(flag, &info)) {
      std::fprintf(stderr,
                   "lrfcal: error: unknown flag --%s (try lrfcal %s --help)\n",
                   flag, command->name);
      return kExitBadInput;
    }
    const std::string problem = cli::FlagValueProblem(info.type, f.value);
    if (!problem.empty()) {
      std::fprintf(stderr, "lrfcal: error: --%s: %s\n", flag, problem.c_str());
      return kExitBadInput;
    }
    if (gflags::SetCommandLineOption(flag, f.value.c_str()).empty()) {
      std::fprintf(stderr, "lrfcal: error: --%s: '%s' is not a valid %s\n",
                   flag, f.value.c_str(), info.type.c_str());
      return kExitBadInput;
    }
  }
  for (const std::string& w : parsed.warnings) {
    std::fprintf(stderr, "lrfcal: warning: %s\n", w.c_str());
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
