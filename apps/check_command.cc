// lrfcal check: has a calibrated sensor moved since its calibration
// (apps/commands.h; solvers/monitor.h, CheckPose)?

#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "apps/commands.h"
#include "apps/network_config.h"
#include "apps/network_resume.h"
#include "apps/report.h"
#include "apps/report_reader.h"
#include "core/error.h"
#include "core/internal/file_io.h"
#include "solvers/internal/parallel.h"
#include "solvers/monitor.h"

namespace lrfcal {
namespace {

// The earlier pose and its covariance from 'report': a report without a
// covariance (a failed fit) cannot be checked against, unless its pose was
// degenerate (CheckPose tests the directions its walls fix).
EarlierCalibration EarlierFrom(const nlohmann::json& report,
                               const std::string& path,
                               CalibrationResult* fit) {
  EarlierCalibration earlier;
  try {
    *fit = ReadCalibration(report);
    // Read whatever the method says: a pose that is not one is no pose to
    // check against.
    fit->pose = report::PoseOf(report::Field(report, "pose"));
    const nlohmann::json& preprocessing =
        report::Field(report, "preprocessing");
    earlier.num_sweeps =
        preprocessing.is_null()
            ? 1
            : std::max(1,
                       report::Count(report::Field(preprocessing, "sweeps")));
  } catch (const std::exception& e) {
    throw InputError(
        path, 0,
        std::string("is damaged, not as lrfcal wrote it: ") + e.what());
  }
  earlier.pose = fit->pose;
  if (fit->covariance_valid) {
    earlier.covariance = fit->covariance;
  } else if (!fit->degenerate) {
    throw InputError(path, 0,
                     "has no covariance (status '" + TextAt(report, "status") +
                         "'): the check needs the earlier fit's uncertainty; "
                         "recalibrate first");
  }
  return earlier;
}

nlohmann::json ShiftJson(const Eigen::Vector3d& shift) {
  return {{"x_mm", shift(0) * 1e3},
          {"y_mm", shift(1) * 1e3},
          {"theta_deg", RadToDeg(shift(2))}};
}

// The check's answer in the report's words (README, "lrfcal check"):
// moved, reason, p_value, shift {x_mm, y_mm, theta_deg, std}, the beams'
// fractions and the earlier pose.
nlohmann::json CheckJson(const CheckResult& r, double level,
                         const EarlierCalibration& earlier) {
  nlohmann::json report;
  report["moved"] = MovedName(r.moved);
  report["reason"] = r.reason;
  report["p_value"] =
      std::isfinite(r.p_value) ? nlohmann::json(r.p_value) : nullptr;
  report["level"] = level;
  report["statistic"] = r.statistic;
  report["dof"] = r.dof;
  report["shift"] = ShiftJson(r.shift);
  // Null along a direction the walls do not fix (an infinite std).
  report["shift"]["std"] = PoseStdJson(r.shift_std);
  report["changed_fraction"] = r.changed_fraction;
  report["unexplained_at_earlier_fraction"] = r.unexplained_at_earlier_fraction;
  report["earlier"] = {{"pose", PoseJson(earlier.pose)},
                       {"sweeps", earlier.num_sweeps}};
  return report;
}

CheckOptions CheckOptionsOf(double level, const InitialGuess& reach) {
  CheckOptions check;
  check.level = level;
  check.position_std_m = reach.position_std_m;
  check.heading_std_rad = reach.heading_std_rad;
  return check;
}

// How the fresh sweeps are fitted and reported: the noise judged as the
// earlier fit judged it (its loss and its map std), the guess the earlier
// pose with the check's reach.
ReportContext FreshContext(const CheckArgs& args,
                           const nlohmann::json& earlier_report,
                           const CalibrationResult& earlier_fit,
                           const EarlierCalibration& earlier,
                           const CheckOptions& check) {
  ReportContext context;
  context.map_path = args.map_path;
  context.scans_path = args.scans_path;
  context.sensor = args.sensor;
  CalibrationOptions& options = context.options;
  UseReportsNoise(earlier_report, earlier_fit, args.calibration_path, &options);
  options.num_threads = args.num_threads;
  options.map_name = args.map_path;
  context.guess.x = earlier.pose.x();
  context.guess.y = earlier.pose.y();
  context.guess.theta_rad = earlier.pose.theta();
  context.guess.position_std_m = check.position_std_m;
  context.guess.heading_std_rad = check.heading_std_rad;
  return context;
}

void PrintCheck(const CheckResult& result, const EarlierCalibration& earlier,
                const std::string& out_path) {
  std::printf("lrfcal: moved: %s: %s\n", MovedName(result.moved),
              result.reason.c_str());
  std::printf("  earlier   %s\n", earlier.pose.ToString().c_str());
  std::printf("  fresh     %s\n", SummaryLine(result.fresh).c_str());
  std::printf(
      "  beams     %.1f%% on things the map lacks; %.1f%% unexplained "
      "at the earlier pose\n",
      100.0 * result.changed_fraction,
      100.0 * result.unexplained_at_earlier_fraction);
  if (!out_path.empty()) std::printf("  report    %s\n", out_path.c_str());
}

// One sensor of a network checked against its entry of the earlier network
// report ('earlier', null when it has none): its own problems (no entry, no
// covariance, scans that cannot be read) are its row's 'cannot_tell', never
// the run's.
nlohmann::json CheckNetworkSensor(const NetworkConfig& config, int i,
                                  const nlohmann::json& earlier,
                                  const Calibrator& calibrator, double level) {
  const NetworkSensor& sensor = config.sensors[i];
  nlohmann::json row = {{"name", sensor.name}};
  auto cannot_tell = [&row](const std::string& why) {
    row["moved"] = MovedName(Moved::kCannotTell);
    row["reason"] = why;
    row["p_value"] = nullptr;
    return row;
  };
  if (earlier.is_null()) {
    return cannot_tell("the earlier report has no sensor of this name");
  }
  try {
    CalibrationResult fit;
    const EarlierCalibration before =
        EarlierFrom(earlier, "its earlier entry", &fit);
    const SensorModel model = LoadSensorModel(sensor.model_name);
    const Scans scans = LoadScans(sensor.scans_path);
    CheckScansAgainstModel(scans, model, sensor.scans_path);
    const CheckResult r = CheckPose(calibrator, scans, model, before,
                                    CheckOptionsOf(level, sensor.guess));
    row.update(CheckJson(r, level, before));
    row["fresh_status"] = StatusName(r.fresh.status);
  } catch (const std::exception& e) {
    // InputError, or a json type error of an entry not as lrfcal wrote it.
    return cannot_tell(e.what());
  }
  return row;
}

// The earlier network report's entries by sensor, after checking that it is
// a network report of this map (by the digest its fingerprints hold) and
// that each sensor's model is the one it was calibrated with.
std::vector<nlohmann::json> EarlierEntries(const NetworkConfig& config,
                                           const std::string& map_digest,
                                           const std::string& path) {
  const nlohmann::json report = ReadNetworkReport(path);
  std::vector<nlohmann::json> entries(config.sensors.size());
  for (size_t i = 0; i < config.sensors.size(); ++i) {
    for (const nlohmann::json& entry : report["sensors"]) {
      if (TextAt(entry, "name") != config.sensors[i].name) continue;
      // Its scans are the fresh ones, by design not those it was fitted on.
      CheckEntryMadeWith(entry, path, map_digest, config.map_path,
                         config.sensors[i]);
      entries[i] = entry;
    }
  }
  return entries;
}

}  // namespace

int RunNetworkCheck(const NetworkConfig& config, const Map& map,
                    const std::string& map_digest, const NetworkArgs& args) {
  const std::vector<nlohmann::json> earlier =
      EarlierEntries(config, map_digest, args.check_path);
  CalibrationOptions options = config.options;
  options.num_threads = 1;  // the sensors run in parallel
  const Calibrator calibrator(map, options);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<nlohmann::json> checked(config.sensors.size());
  ParallelFor(
      static_cast<int>(config.sensors.size()), args.num_threads, [&](int i) {
        checked[i] =
            CheckNetworkSensor(config, i, earlier[i], calibrator, args.level);
      });
  int yes = 0, no = 0, cannot = 0;
  std::printf("lrfcal network --check: %zu sensors on %s against %s\n",
              config.sensors.size(), config.map_path.c_str(),
              args.check_path.c_str());
  for (const nlohmann::json& row : checked) {
    const std::string moved = row["moved"];
    yes += moved == "yes";
    no += moved == "no";
    cannot += moved == "cannot_tell";
    std::printf("  %-16s moved: %-11s %s\n",
                row["name"].get<std::string>().c_str(), moved.c_str(),
                row["reason"].get<std::string>().c_str());
    rows.push_back(row);
  }
  std::printf("  %d moved, %d not moved, %d cannot tell\n", yes, no, cannot);
  if (!args.out_path.empty()) {
    const nlohmann::json report = {{"config", config.path},
                                   {"map", config.map_path},
                                   {"check_of", args.check_path},
                                   {"level", args.level},
                                   {"sensors", rows}};
    WriteFileAtomically(args.out_path, report.dump(2) + "\n");
    std::printf("  report    %s\n", args.out_path.c_str());
  }
  return kExitOk;
}

CheckArgs CheckArgsFromFlags() {
  CheckArgs args;
  args.map_path = RequiredFlag("map", FLAGS_map);
  args.scans_path = RequiredFlag("scans", FLAGS_scans);
  args.calibration_path = RequiredFlag("calibration", FLAGS_calibration);
  args.sensor = FLAGS_sensor;
  args.sensor_given = FlagGiven("sensor");
  args.out_path = FLAGS_out;
  args.level = LevelFromFlags();
  const cli::GuessStd guess_std = cli::ParseGuessStd(FLAGS_guess_std);
  args.position_std_m = guess_std.position_m;
  args.heading_std_rad = guess_std.heading_rad;
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  args.num_threads = FLAGS_threads;
  args.map_options = MapOptionsFromFlags(args.map_path);
  return args;
}

int RunCheck(const CheckArgs& given) {
  CheckArgs args = given;
  CheckOutput("out", args.out_path,
              {{"map file", args.map_path},
               {"scans file", args.scans_path},
               {"calibration report", args.calibration_path},
               SensorInput(args.sensor)});
  const nlohmann::json earlier_report =
      ReadCalibrationReport(args.calibration_path);
  // The model defaults to the earlier calibration's.
  if (!args.sensor_given) {
    const std::string theirs = ReportInput(earlier_report, "sensor");
    if (!theirs.empty()) args.sensor = theirs;
  }
  CalibrationResult earlier_fit;
  const EarlierCalibration earlier =
      EarlierFrom(earlier_report, args.calibration_path, &earlier_fit);
  // A pose not to be used as it was is still the pose the sensor was left
  // with; the check compares against it, and says so.
  WarnOfUntrustedStatus(args.calibration_path, TextAt(earlier_report, "status"),
                        "checking against it");
  const Map map = LoadMapWarning(args.map_path, args.map_options);
  CheckCalibratedWith(earlier_report, args.calibration_path, args.map_path,
                      args.sensor);
  const SensorModel model = LoadSensorModel(args.sensor);
  std::vector<std::string> warnings;
  const Scans scans = LoadScans(args.scans_path, &warnings);
  for (const std::string& w : warnings) {
    std::fprintf(stderr, "lrfcal: warning: %s: %s\n", args.scans_path.c_str(),
                 w.c_str());
  }
  CheckScansWithModel(scans, model, args.scans_path, args.sensor);

  InitialGuess reach;
  reach.position_std_m = args.position_std_m;
  reach.heading_std_rad = args.heading_std_rad;
  const CheckOptions check = CheckOptionsOf(args.level, reach);
  const ReportContext context =
      FreshContext(args, earlier_report, earlier_fit, earlier, check);
  const Calibrator calibrator(map, context.options);
  const CheckResult result =
      CheckPose(calibrator, scans, model, earlier, check);
  if (!args.out_path.empty()) {
    nlohmann::json report = CheckJson(result, args.level, earlier);
    report["earlier"]["report"] = args.calibration_path;
    report["fresh"] = CalibrationReport(result.fresh, context);
    WriteFileAtomically(args.out_path, report.dump(2) + "\n");
  }
  PrintCheck(result, earlier, args.out_path);
  // Whatever the answer, the check ran: 0.
  return kExitOk;
}

}  // namespace lrfcal
