#include "apps/network_report.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apps/report.h"
#include "core/pose2.h"

namespace lrfcal {
namespace {

template <typename... Args>
std::string Format(const char* format, Args... args) {
  char text[512];
  std::snprintf(text, sizeof(text), format, args...);
  return text;
}

// A fit ran and proposed a pose (even one that failed).
bool HasEstimate(const NetworkSensorResult& s) {
  return s.calibration && !s.calibration->method.empty();
}

nlohmann::json GuessJson(const InitialGuess& guess) {
  auto value = [](const std::optional<double>& v, double scale) {
    return v ? nlohmann::json(*v * scale) : nlohmann::json(nullptr);
  };
  return {{"x", value(guess.x, 1.0)},
          {"y", value(guess.y, 1.0)},
          {"theta_deg", value(guess.theta_rad, 180.0 / M_PI)}};
}

nlohmann::json SensorEntry(const NetworkConfig& config,
                           const NetworkSensor& sensor,
                           const NetworkSensorResult& s,
                           const CalibrationOptions& options) {
  nlohmann::json entry;
  if (s.calibration) {
    ReportContext context;
    context.map_path = config.map_path;
    context.scans_path = sensor.scans_path;
    context.sensor = sensor.model_name;
    context.guess = sensor.guess;
    context.options = options;
    context.options.mirrored = sensor.mirrored;
    entry = CalibrationReport(*s.calibration, context);
    if (!HasEstimate(s)) {
      // Too few beams to propose any pose: the guess it holds is no result.
      entry["pose"] = nullptr;
      entry["method"] = nullptr;
      entry["e_pp_mm"] = nullptr;
    }
  } else {
    // The same keys, empty, so that a reader need not look at 'status' to
    // find them.
    entry["pose"] = nullptr;
    entry["std"] = nullptr;
    entry["e_pp_mm"] = nullptr;
    entry["method"] = nullptr;
    entry["scenario"] = ScenarioName(ScenarioOf(sensor.guess));
    entry["converged"] = false;
    entry["guess"] = GuessJson(sensor.guess);
    entry["inputs"] = {{"map", config.map_path},
                       {"scans", sensor.scans_path},
                       {"sensor", sensor.model_name}};
  }
  entry["name"] = s.name;
  // The calibration's own verdict, beside the sensor's (which adds failed
  // and not_run).
  if (entry.contains("status")) entry["calibration_status"] = entry["status"];
  entry["status"] = SensorStatusName(s.status);
  // A failed sensor's reason says why it failed; any other keeps the fit's
  // (why it converged), as calibrate's report has it.
  if (s.status == SensorStatus::kFailed || s.status == SensorStatus::kNotRun) {
    entry["reason"] = s.reason;
  }
  // Reading the files and the fit, for this sensor.
  entry["runtime_s"] = s.runtime_s;
  return entry;
}

// A std in 'scale' units, "-" when there is none, "unobs." when infinite.
std::string StdCell(const CalibrationResult& r, double value, double scale,
                    int decimals) {
  if (!r.covariance_valid) return "-";
  if (!std::isfinite(value)) return "unobs.";
  return Format("%.*f", decimals, value * scale);
}

}  // namespace

nlohmann::json NetworkSensorReport(const NetworkConfig& config, int index,
                                   const NetworkSensorResult& result,
                                   int threads_per_sensor) {
  CalibrationOptions options = config.options;
  options.num_threads = threads_per_sensor;
  return SensorEntry(config, config.sensors.at(index), result, options);
}

nlohmann::json NetworkReport(const NetworkConfig& config,
                             const NetworkResult& result) {
  CHECK_EQ(config.sensors.size(), result.sensors.size());
  CalibrationOptions options = config.options;
  options.num_threads = result.threads_per_sensor;
  nlohmann::json sensors = nlohmann::json::array();
  for (size_t i = 0; i < result.sensors.size(); ++i) {
    sensors.push_back(
        SensorEntry(config, config.sensors[i], result.sensors[i], options));
  }
  nlohmann::json report;
  report["config"] = config.path;
  report["map"] = config.map_path;
  report["settings"] = {{"loss", LossName(config.options.loss)},
                        {"method", MethodName(config.options.method)},
                        {"threads", result.num_threads},
                        {"threads_per_sensor", result.threads_per_sensor}};
  report["summary"] = {{"sensors", result.sensors.size()},
                       {"ok", result.Count(SensorStatus::kOk)},
                       {"ambiguous", result.Count(SensorStatus::kAmbiguous)},
                       {"degenerate", result.Count(SensorStatus::kDegenerate)},
                       {"failed", result.Count(SensorStatus::kFailed)},
                       {"not_run", result.Count(SensorStatus::kNotRun)}};
  report["interrupted"] = result.interrupted;
  report["runtime_s"] = result.runtime_s;
  report["sensors"] = sensors;
  return report;
}

std::string NetworkSummaryTable(const NetworkResult& result) {
  int name_width = 4;
  for (const NetworkSensorResult& s : result.sensors) {
    name_width = std::max(name_width, static_cast<int>(s.name.size()));
  }
  std::string text = Format(
      "%-*s  %-10s  %-8s  %-6s  %10s  %10s  %11s  %10s  %10s  %12s  "
      "%9s\n",
      name_width, "name", "status", "scenario", "method", "x (m)", "y (m)",
      "theta (deg)", "std x (mm)", "std y (mm)", "std th (deg)", "e_pp (mm)");
  for (const NetworkSensorResult& s : result.sensors) {
    const std::string scenario = ScenarioName(ScenarioOf(s.guess));
    if (!HasEstimate(s)) {
      text += Format(
          "%-*s  %-10s  %-8s  %-6s  %10s  %10s  %11s  %10s  %10s  %12s  %9s\n",
          name_width, s.name.c_str(), SensorStatusName(s.status),
          scenario.c_str(), "-", "-", "-", "-", "-", "-", "-", "-");
      continue;
    }
    const CalibrationResult& r = *s.calibration;
    text += Format(
        "%-*s  %-10s  %-8s  %-6s  %10.3f  %10.3f  %11.3f  %10s  %10s  %12s  "
        "%9.1f\n",
        name_width, s.name.c_str(), SensorStatusName(s.status),
        ScenarioName(r.scenario), r.method.c_str(), r.pose.x(), r.pose.y(),
        RadToDeg(r.pose.theta()), StdCell(r, r.std.x_m, 1e3, 1).c_str(),
        StdCell(r, r.std.y_m, 1e3, 1).c_str(),
        StdCell(r, r.std.theta_rad, 180.0 / M_PI, 4).c_str(),
        r.rms_error_m * 1e3);
  }
  for (const NetworkSensorResult& s : result.sensors) {
    if (s.status == SensorStatus::kFailed) {
      text += "  " + s.name + " failed: " + s.reason + "\n";
    } else if (s.status == SensorStatus::kNotRun) {
      text += "  " + s.name + " not run: " + s.reason + "\n";
    } else if (s.status == SensorStatus::kAmbiguous) {
      text += "  " + s.name +
              " is ambiguous: another pose fits as well (see its "
              "candidates in the report)\n";
    } else if (s.status == SensorStatus::kDegenerate) {
      const Eigen::Vector3d& w = s.calibration->observability.weakest;
      text += Format(
          "  %s is degenerate: its pose cannot be known along (%.2f, %.2f, "
          "%.2f) [x, y, theta x %.1f m]\n",
          s.name.c_str(), w(0), w(1), w(2),
          s.calibration->observability.length_m);
    }
  }
  return text;
}

}  // namespace lrfcal
