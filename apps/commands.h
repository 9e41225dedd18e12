#ifndef LRFCAL_APPS_COMMANDS_H_
#define LRFCAL_APPS_COMMANDS_H_

// The lrfcal command's commands, one file each (apps/<name>_command.cc): an
// <Name>Args struct of plain values, <Name>ArgsFromFlags() that reads and
// checks the command's flags (InputError naming the flag), and
// Run<Name>(const <Name>Args&) that runs it and returns the exit code.
// lrfcal_main.cc dispatches; the flags several commands read are defined
// once, in command_common.cc.

#include <gflags/gflags.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/report.h"
#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "solvers/calibrate.h"
#include "solvers/monitor.h"

DECLARE_string(map);
DECLARE_string(map_units);
DECLARE_string(dxf_layers);
DECLARE_string(scans);
DECLARE_string(sweeps);
DECLARE_string(sensor);
DECLARE_string(out);
DECLARE_string(pose);
DECLARE_string(guess_std);
DECLARE_double(level);
DECLARE_string(calibration);
DECLARE_string(plot);
DECLARE_int32(threads);

namespace lrfcal {

constexpr int kExitOk = 0;
constexpr int kExitUntrusted = 1;  // ran, but the pose is not to be trusted
constexpr int kExitBadInput = 2;
// network: SIGINT or SIGTERM stopped it; the report holds what finished
// (128 + SIGINT, as a shell reports a command that Ctrl-C ended).
constexpr int kExitInterrupted = 130;

// A bad flag value: reported like a bad file line.
[[noreturn]] void FlagError(const std::string& flag,
                            const std::string& problem);
bool FlagGiven(const char* name);
std::string RequiredFlag(const std::string& name, const std::string& value);

// A file a command reads, named as its error message names it.
struct InputFile {
  std::string what;  // "map file", "scans file of sensor 'a'"
  std::string path;  // empty: none
};
// --sensor as an input: a model file, told from a built-in name as
// LoadSensorModel tells it (by its extension); none for a built-in.
InputFile SensorInput(const std::string& sensor);
// Refuses --'flag''s output 'path' (or, when 'what' is not empty, the
// output 'what' that the flag makes) when it is one of 'inputs', by
// identity: a hard link, a symlink or "./x" is the file 'x' too. Writing it
// would destroy what the run reads, and what a rerun would need. Checked
// before the run, not after minutes of it.
void CheckOutput(const std::string& flag, const std::string& path,
                 const std::vector<InputFile>& inputs,
                 const std::string& what = "");

// How --map_units and --dxf_layers read the map at 'path'; they apply to a
// DXF drawing only, and given for another map are a mistake worth saying.
MapLoadOptions MapOptionsFromFlags(const std::string& path);
// LoadMap, with its warnings (walls skipped: zero length, duplicates) told
// on stderr: a map that lost walls should not look whole.
Map LoadMapWarning(const std::string& path, const MapLoadOptions& options);
// CheckScansAgainstModel, and ScanModelWarnings on stderr: where either
// suspects the sensor model ("another sensor model?"), the line names the
// flag that chose it, --sensor='sensor'.
void CheckScansWithModel(const Scans& scans, const SensorModel& model,
                         const std::string& path, const std::string& sensor);
// --sweeps: how many sweeps (1 when not given).
int SweepsFromFlags(const char* command);
// --level (check, network --check, audit): a probability in (0, 1).
double LevelFromFlags();

// An earlier calibration's report (lrfcal calibrate --out), parsed: check
// and audit read it. InputError naming 'path' when it is not JSON, or not
// a calibration report.
nlohmann::json ReadCalibrationReport(const std::string& path);
// 'object[key]' as text (or the node, null): empty when either is not
// there or not of its kind, so that a damaged report is refused by what it
// lacks, never a crash.
std::string TextAt(const nlohmann::json& object, const char* key);
const nlohmann::json& At(const nlohmann::json& object, const char* key);
// The report's "inputs" 'key' as text, empty when absent.
std::string ReportInput(const nlohmann::json& report, const char* key);
// Throws InputError naming 'calibration_path' unless 'report' was made on
// the map at 'map_path' and with the sensor model 'sensor', by their
// digests: another map's or model's pose would be used as if it were.
void CheckCalibratedWith(const nlohmann::json& report,
                         const std::string& calibration_path,
                         const std::string& map_path,
                         const std::string& sensor);

// A network report (lrfcal network --out), parsed: InputError naming
// 'path' when it is not JSON, or not a network report (no 'sensors' list).
nlohmann::json ReadNetworkReport(const std::string& path);
struct NetworkSensor;  // apps/network_config.h
// Throws InputError naming 'path' unless the network report's sensor entry
// 'entry' was calibrated on the map of digest 'map_digest' (at 'map_path')
// and with the model of 'sensor', by the map and model parts of its
// fingerprint (SensorFingerprint; its scans are not compared).
void CheckEntryMadeWith(const nlohmann::json& entry, const std::string& path,
                        const std::string& map_digest,
                        const std::string& map_path,
                        const NetworkSensor& sensor);
// The options of a fit that judges the sensor's beams as the report's fit
// did ('fit', read from 'report'): its loss and its map std. InputError
// naming 'path' for a loss lrfcal does not know.
void UseReportsNoise(const nlohmann::json& report, const CalibrationResult& fit,
                     const std::string& path, CalibrationOptions* options);
// Says on stderr that the calibration of 'whose' ("a.json", "sensor 'a'")
// has status 'status', unless it is ok or degenerate: its pose was not to be
// used as it was, and the command goes on 'doing' ("checking against it").
void WarnOfUntrustedStatus(const std::string& whose, const std::string& status,
                           const std::string& doing);

// lrfcal calibrate.
struct CalibrateArgs {
  ReportContext context;  // map, scans, sensor, guess, truth and options
  MapLoadOptions map_options;
  std::string out_path;   // the JSON report; empty: none
  std::string plot_path;  // empty: none
};
CalibrateArgs CalibrateArgsFromFlags();
int RunCalibrate(const CalibrateArgs& args);

// lrfcal network.
struct NetworkArgs {
  std::string config_path;
  std::string out_path;  // the JSON report; empty: none
  std::string plot_dir;  // empty: no plots
  int num_threads = 0;
  bool resume = false;
  // --check: the earlier network report each sensor's fresh scans are
  // checked against (lrfcal check for every sensor); empty: calibrate.
  std::string check_path;
  double level = 0.01;  // --level, for --check
};
NetworkArgs NetworkArgsFromFlags();
int RunNetwork(const NetworkArgs& args);

struct NetworkConfig;
// network --check: every sensor of 'config' on 'map' (whose file had
// 'map_digest') checked against its entry of args.check_path (a network
// report of the same map and models, else InputError); a sensor without an
// entry, a covariance or readable scans is 'cannot_tell'. Prints a row a
// sensor, writes args.out_path, returns 0.
int RunNetworkCheck(const NetworkConfig& config, const Map& map,
                    const std::string& map_digest, const NetworkArgs& args);

// lrfcal simulate.
struct SimulateArgs {
  std::string map_path;
  MapLoadOptions map_options;
  std::string sensor;
  std::string out_path;
  Pose2 pose;
  int sweeps = 1;
  uint64_t seed = 1;
  double wall_reflectivity = 0.8;
};
SimulateArgs SimulateArgsFromFlags();
int RunSimulate(const SimulateArgs& args);

// lrfcal crlb.
struct CrlbArgs {
  std::string map_path;
  MapLoadOptions map_options;
  std::string sensor;
  Pose2 pose;
  int sweeps = 1;
};
CrlbArgs CrlbArgsFromFlags();
int RunCrlb(const CrlbArgs& args);

// lrfcal check.
struct CheckArgs {
  std::string map_path;
  MapLoadOptions map_options;
  std::string scans_path;        // the fresh sweeps
  std::string calibration_path;  // the earlier calibration's report
  std::string sensor;            // the model; the report's when not given
  bool sensor_given = false;
  std::string out_path;  // the JSON report; empty: none
  double level = 0.01;
  double position_std_m = 2.0;
  double heading_std_rad = 0.0;
  int num_threads = 0;
};
CheckArgs CheckArgsFromFlags();
int RunCheck(const CheckArgs& args);

// lrfcal audit.
struct AuditArgs {
  std::string map_path;  // with --network: the report's when not given
  MapLoadOptions map_options;
  // One sensor: its scans and its calibration's report.
  std::string scans_path;
  std::string calibration_path;
  std::string sensor;  // the model; the report's when not given
  bool sensor_given = false;
  // Or a network's report: every sensor it calibrated.
  std::string network_path;
  std::string out_path;   // the JSON report; empty: none
  std::string plot_path;  // empty: none
  double level = 0.01;    // the run's false-alarm rate
  double max_offset_m = AuditOptions().max_offset_m;
  int num_threads = 0;
};
AuditArgs AuditArgsFromFlags();
int RunAudit(const AuditArgs& args);

// lrfcal features.
struct FeaturesArgs {
  std::string scans_path;
  std::string sensor;
  std::string out_path;  // the JSON of segments and vertices; empty: none
  std::string preset = "sensor";
  // Overrides of the preset's thresholds; 0 keeps the preset's.
  double cluster_m = 0.0;
  double split_m = 0.0;
  double slope_deg = 0.0;
  double proximity_m = 0.0;
};
FeaturesArgs FeaturesArgsFromFlags();
int RunFeatures(const FeaturesArgs& args);

}  // namespace lrfcal

#endif  // LRFCAL_APPS_COMMANDS_H_
