// What lrfcal's commands share: the flags several read, and the checks of
// flags, inputs and outputs (apps/commands.h).

#include <gflags/gflags.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "apps/commands.h"
#include "apps/network_config.h"
#include "apps/network_resume.h"
#include "core/error.h"
#include "core/internal/file_io.h"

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
              "CARMEN .log or ROS LaserScan CSV.");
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
DEFINE_int32(threads, 0,
             "calibrate: threads for the searches (0: every core). "
             "network: threads in all, shared by the sensors.");
DEFINE_string(guess_std, "2,10",
              "calibrate, check: how far off the guess may be, one std: "
              "POS_M,THETA_DEG. calibrate: a pose outside the guess's 99% "
              "region wins only on a decisive fit, and is then flagged "
              "ambiguous. check: how far the sensor may have moved and still "
              "be found.");
DEFINE_double(level, 0.01,
              "check, network --check: the test's false-alarm rate: the "
              "chance that an unmoved sensor is reported moved. audit: the "
              "run's: the chance that a correct map shows any suspect or "
              "phantom wall (shared among its tests).");
DEFINE_string(calibration, "",
              "check, audit: the earlier calibration's report (lrfcal "
              "calibrate --out): check tests the fresh scans against its pose "
              "and covariance; audit compares the map with the beams at its "
              "pose.");
DEFINE_string(plot, "",
              "calibrate: plot to write, .png, .svg or .pdf: the map, the "
              "guess, the estimate with its uncertainty, the beams, the "
              "candidates and the ICP path. audit: the map with each suspect "
              "wall coloured by its offset, phantom and missing walls.");
DEFINE_string(sweeps, "",
              "simulate: the number of sweeps to write. crlb: the number of "
              "sweeps averaged (default 1).");

namespace lrfcal {

void FlagError(const std::string& flag, const std::string& problem) {
  throw InputError("--" + flag, 0, problem);
}

bool FlagGiven(const char* name) {
  return !gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

std::string RequiredFlag(const std::string& name, const std::string& value) {
  if (value.empty()) FlagError(name, "is required");
  return value;
}

InputFile SensorInput(const std::string& sensor) {
  auto ends_with = [&sensor](const std::string& end) {
    return sensor.size() >= end.size() &&
           sensor.compare(sensor.size() - end.size(), end.size(), end) == 0;
  };
  const bool file = ends_with(".yaml") || ends_with(".yml");
  return {"sensor model file", file ? sensor : std::string()};
}

void CheckOutput(const std::string& flag, const std::string& path,
                 const std::vector<InputFile>& inputs,
                 const std::string& what) {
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

Map LoadMapWarning(const std::string& path, const MapLoadOptions& options) {
  std::vector<std::string> warnings;
  Map map = LoadMap(path, options, &warnings);
  for (const std::string& w : warnings) {
    std::fprintf(stderr, "lrfcal: warning: %s\n", w.c_str());
  }
  return map;
}

void CheckScansWithModel(const Scans& scans, const SensorModel& model,
                         const std::string& path, const std::string& sensor) {
  const std::string suspect = "another sensor model?";
  const std::string flag = " (--sensor=" + sensor + ")";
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

double LevelFromFlags() {
  if (!(FLAGS_level > 0.0 && FLAGS_level < 1.0)) {
    FlagError("level", "must be a probability in (0, 1), e.g. 0.01");
  }
  return FLAGS_level;
}

int SweepsFromFlags(const char* command) {
  return FLAGS_sweeps.empty()
             ? 1
             : cli::ParseSweepCount("sweeps", FLAGS_sweeps, command);
}

// The earlier report, parsed, with the path its errors name.
nlohmann::json ReadCalibrationReport(const std::string& path) {
  std::ifstream in;
  OpenForReading(path, "calibration report", &in);
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  if (report.is_discarded()) {
    throw InputError(path, 0, "is not JSON: not a calibration report");
  }
  if (!report.is_object()) {
    throw InputError(path, 0,
                     "is not a calibration report (not a JSON object)");
  }
  if (!report.contains("pose") || !report.contains("inputs")) {
    throw InputError(path, 0,
                     "is not a calibration report of lrfcal calibrate (no "
                     "'pose' or 'inputs')");
  }
  return report;
}

// 'object[key]' as text; empty when either is not there or not of its
// kind (a damaged report is then refused by what it lacks, never a crash).
std::string TextAt(const nlohmann::json& object, const char* key) {
  if (!object.is_object()) return "";
  const auto value = object.find(key);
  return value != object.end() && value->is_string() ? value->get<std::string>()
                                                     : "";
}

const nlohmann::json& At(const nlohmann::json& object, const char* key) {
  static const nlohmann::json kNull;
  if (!object.is_object()) return kNull;
  const auto value = object.find(key);
  return value != object.end() ? *value : kNull;
}

// The report's "inputs" 'key' as text, empty when absent.
std::string ReportInput(const nlohmann::json& report, const char* key) {
  return TextAt(At(report, "inputs"), key);
}

// The map and the model given are those the earlier calibration was made
// with, by their digests: another map's or model's pose and covariance
// would be compared with this one's as if they were.
void CheckCalibratedWith(const nlohmann::json& report,
                         const std::string& calibration_path,
                         const std::string& map_path,
                         const std::string& sensor) {
  const std::string their_map = ReportInput(report, "map");
  const std::string map_digest = ReportInput(report, "map_digest");
  if (map_digest.empty()) {
    std::fprintf(stderr,
                 "lrfcal: warning: %s: no map digest (a report of an older "
                 "lrfcal): cannot tell whether it was made on %s\n",
                 calibration_path.c_str(), map_path.c_str());
  } else if (map_digest != FileDigest(map_path)) {
    throw InputError(calibration_path, 0,
                     "was calibrated on map '" + their_map +
                         "', whose bytes differ from --map '" + map_path +
                         "': give the map it was calibrated on");
  }
  const std::string their_sensor = ReportInput(report, "sensor");
  const std::string sensor_digest = ReportInput(report, "sensor_digest");
  const std::string model_file = SensorInput(sensor).path;
  const bool same =
      model_file.empty()
          ? sensor_digest.empty() && their_sensor == sensor
          : !sensor_digest.empty() && sensor_digest == FileDigest(model_file);
  if (!same) {
    throw InputError(calibration_path, 0,
                     "was calibrated with sensor model '" + their_sensor +
                         "', not --sensor '" + sensor +
                         "': give the model it was calibrated with");
  }
}

nlohmann::json ReadNetworkReport(const std::string& path) {
  std::ifstream in;
  OpenForReading(path, "network report", &in);
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  if (report.is_discarded() || !report.is_object() ||
      !At(report, "sensors").is_array()) {
    throw InputError(path, 0, "is not a network report of lrfcal network");
  }
  return report;
}

void CheckEntryMadeWith(const nlohmann::json& entry, const std::string& path,
                        const std::string& map_digest,
                        const std::string& map_path,
                        const NetworkSensor& sensor) {
  const std::string name = TextAt(entry, "name");
  const nlohmann::json& then = At(entry, "fingerprint");
  if (TextAt(then, "map") != map_digest) {
    throw InputError(path, 0,
                     "sensor '" + name +
                         "' was calibrated on another map than '" + map_path +
                         "' (its digest differs)");
  }
  if (At(then, "model") != ModelFingerprint(sensor)) {
    throw InputError(path, 0,
                     "sensor '" + name +
                         "' was calibrated with another sensor model than '" +
                         sensor.model_name + "'");
  }
}

void UseReportsNoise(const nlohmann::json& report, const CalibrationResult& fit,
                     const std::string& path, CalibrationOptions* options) {
  const std::string loss = TextAt(At(report, "settings"), "loss");
  if (!loss.empty() && !ParseLoss(loss, &options->loss)) {
    throw InputError(path, 0,
                     "has loss '" + loss + "', not one of " + LossNames());
  }
  options->map_std_m = fit.noise.map_m;
}

void WarnOfUntrustedStatus(const std::string& whose, const std::string& status,
                           const std::string& doing) {
  if (status == "ok" || status == "degenerate") return;
  std::fprintf(stderr,
               "lrfcal: warning: %s: its calibration's status is '%s': its "
               "pose was not to be used as it was; %s anyway\n",
               whose.c_str(), status.c_str(), doing.c_str());
}

}  // namespace lrfcal
