#ifndef LRFCAL_APPS_REPORT_H_
#define LRFCAL_APPS_REPORT_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "solvers/calibrate.h"

namespace lrfcal {

// What the report says about how the calibration was asked for.
struct ReportContext {
  std::string map_path;
  std::string scans_path;
  std::string sensor;
  // The map file's and the sensor model file's digests (FileDigest), so that
  // a later check knows the map and the model it was made with; empty: not
  // written (a built-in model has none).
  std::string map_digest;
  std::string sensor_digest;
  InitialGuess guess;
  std::optional<Pose2> truth;  // simulated data: the pose the scans came from
  CalibrationOptions options;
  // The map index's samples per metre of wall, when it sampled fewer than
  // the options asked for (a large map, thinned to fit); 0: as asked.
  double points_per_metre_used = 0.0;
};

// The JSON report (README.md, "File formats"): pose{x, y, theta_deg}, scenario,
// method, e_pp_mm, converged, runtime_s, iterations, plus beams, timings and
// the ICP path. Keys are stable once released.
nlohmann::json CalibrationReport(const CalibrationResult& result,
                                 const ReportContext& context);

// A pose as the reports write it: {x, y, theta_deg}.
nlohmann::json PoseJson(const Pose2& pose);
// A pose's std as the reports write it: {x_mm, y_mm, theta_deg}, each
// null when it is infinite (unobservable) or unknown.
nlohmann::json PoseStdJson(const PoseStd& std);
// A std (or a probability) times 'scale', in the report's units: null when
// it is infinite (unobservable) or unknown (NaN, negative).
nlohmann::json StdJson(double value, double scale);

// One line for humans: scenario, method, pose, fit and time.
std::string SummaryLine(const CalibrationResult& result);

}  // namespace lrfcal

#endif  // LRFCAL_APPS_REPORT_H_
