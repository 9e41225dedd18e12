// lrfcal network: every sensor of a network (a YAML config), several at
// once (apps/commands.h). A sensor that fails is a row of the report and
// the table; only a config or a map that cannot be used is bad input.

#include <gflags/gflags.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/network_config.h"
#include "apps/network_report.h"
#include "apps/network_resume.h"
#include "core/error.h"
#include "plot/calibration_plot.h"
#include "plot/network_plot.h"
#include "plot/plot.h"
#include "solvers/network.h"

DEFINE_string(config, "",
              "network: the network's YAML file: the map, and each sensor's "
              "name, scans, model and optional guess (README).");
DEFINE_string(plot_dir, "",
              "network: folder (created if missing) for a plot per sensor, "
              "<name>.png, and the overview of them all, network.png.");
DEFINE_string(check, "",
              "network: check every sensor's fresh scans (the config's) "
              "against this earlier network report instead of calibrating: "
              "has it moved (as lrfcal check)?");
DEFINE_bool(resume, false,
            "network: keep the sensors that --out (and its progress file "
            "<out>.partial) already has, finished and with unchanged "
            "inputs, and run the rest.");

namespace lrfcal {
namespace {

// The overview's name in --plot_dir: network.png.
constexpr const char* kOverview = "network";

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

// The plots' folder (created) and every output, checked before minutes of
// calibrations rather than after.
void CheckNetworkOutputs(const NetworkConfig& config, const NetworkArgs& args) {
  const std::filesystem::path plot_dir(args.plot_dir);
  if (!args.plot_dir.empty()) {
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
      FlagError("plot_dir", "cannot create the folder '" + args.plot_dir + "'" +
                                (error ? ": " + error.message() : ""));
    }
  }
  std::vector<InputFile> inputs = {{"network config", config.path},
                                   {"map file", config.map_path}};
  for (const NetworkSensor& sensor : config.sensors) {
    inputs.push_back(
        {"scans file of sensor '" + sensor.name + "'", sensor.scans_path});
    InputFile model = SensorInput(sensor.model_name);
    model.what += " of sensor '" + sensor.name + "'";
    inputs.push_back(model);
  }
  if (!args.check_path.empty()) {
    inputs.push_back({"earlier report (--check)", args.check_path});
  }
  CheckOutput("out", args.out_path, inputs);
  if (!args.out_path.empty()) {
    CheckOutput("out", ProgressPath(args.out_path), inputs,
                "its progress file");
    inputs.push_back({"report (--out)", args.out_path});
    inputs.push_back({"progress file", ProgressPath(args.out_path)});
  }
  if (!args.plot_dir.empty()) {
    for (const NetworkSensor& sensor : config.sensors) {
      CheckOutput("plot_dir", (plot_dir / (sensor.name + ".png")).string(),
                  inputs, "the plot");
    }
    CheckOutput("plot_dir",
                (plot_dir / (std::string(kOverview) + ".png")).string(), inputs,
                "the overview");
  }
}

// The map, with its digest both sides of the read (every fingerprint holds
// it, so it must be of the bytes read), and every sensor's guess checked
// against it before any sensor runs.
Map LoadNetworkMap(const NetworkConfig& config, std::string* map_digest) {
  *map_digest = FileDigest(config.map_path);
  // The reader's warnings (units, layers, skipped entities) as calibrate
  // prints them.
  const Map map = LoadMapWarning(config.map_path, config.map_options);
  if (FileDigest(config.map_path) != *map_digest) {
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
  return map;
}

// A plot per sensor, <name>.png, and the overview, network.png.
void PlotNetworkRun(const NetworkConfig& config, const Map& map,
                    const NetworkResult& result, const NetworkArgs& args) {
  const std::filesystem::path plot_dir(args.plot_dir);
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
    PlotCalibration(map, s.calibration ? *s.calibration : failed, plot_context,
                    PlotOptions())
        .Write((plot_dir / (s.name + ".png")).string());
  }
  NetworkPlotContext overview;
  overview.title = "lrfcal network: " + config.path + " on " + config.map_path;
  PlotNetwork(map, result, overview, PlotOptions())
      .Write((plot_dir / (std::string(kOverview) + ".png")).string());
}

// The summary line and table, where the report and plots went, and the
// exit code (interrupted: 130).
int PrintNetworkRun(const NetworkConfig& config, const NetworkResult& result,
                    const NetworkArgs& args) {
  const std::filesystem::path plot_dir(args.plot_dir);
  const int n = static_cast<int>(result.sensors.size());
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
  if (!args.out_path.empty())
    std::printf("  report    %s\n", args.out_path.c_str());
  if (!args.plot_dir.empty()) {
    std::printf("  plots     %s/<name>.png, overview %s\n",
                args.plot_dir.c_str(),
                (plot_dir / (std::string(kOverview) + ".png")).c_str());
  }
  if (result.interrupted) {
    std::fprintf(stderr, "\nlrfcal: interrupted: %d of %d sensors not run%s\n",
                 result.Count(SensorStatus::kNotRun), n,
                 args.out_path.empty()
                     ? ""
                     : ("; the report has the rest: rerun with --resume to "
                        "finish " +
                        args.out_path)
                           .c_str());
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

NetworkArgs NetworkArgsFromFlags() {
  NetworkArgs args;
  args.config_path = RequiredFlag("config", FLAGS_config);
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  args.num_threads = FLAGS_threads;
  args.out_path = FLAGS_out;
  args.plot_dir = FLAGS_plot_dir;
  args.resume = FLAGS_resume;
  if (args.resume && args.out_path.empty()) {
    FlagError("resume", "needs --out, the report to resume");
  }
  args.check_path = FLAGS_check;
  if (!args.check_path.empty() && (args.resume || !args.plot_dir.empty())) {
    FlagError("check",
              "checks against an earlier report: it resumes nothing "
              "and plots nothing (drop --resume and --plot_dir)");
  }
  args.level = LevelFromFlags();
  return args;
}

int RunNetwork(const NetworkArgs& args) {
  const NetworkConfig config = LoadNetworkConfig(args.config_path);
  CheckNetworkOutputs(config, args);
  std::string map_digest;
  const Map map = LoadNetworkMap(config, &map_digest);
  if (!args.check_path.empty()) {
    return RunNetworkCheck(config, map, map_digest, args);
  }
  NetworkJobOptions job;
  job.out_path = args.out_path;
  job.resume = args.resume;
  job.for_plots = !args.plot_dir.empty();
  job.num_threads = args.num_threads;
  if (isatty(fileno(stderr))) {
    job.progress = [](int done, int total) {
      std::fprintf(stderr, "\rsensors %d/%d%s", done, total,
                   done == total ? "\n" : "");
    };
  }
  job.note = [](const std::string& text) {
    std::fprintf(stderr, "lrfcal: note: %s\n", text.c_str());
  };
  interrupt_requested = false;
  job.cancelled = [] { return interrupt_requested.load(); };
  NetworkResult result;
  {
    const InterruptHandler handler;
    result = RunNetworkJob(config, map, map_digest, job);
  }
  if (!args.plot_dir.empty()) PlotNetworkRun(config, map, result, args);
  return PrintNetworkRun(config, result, args);
}

}  // namespace lrfcal
