#ifndef LRFCAL_SOLVERS_CALIBRATE_H_
#define LRFCAL_SOLVERS_CALIBRATE_H_

#include <optional>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/map_index.h"
#include "core/pose2.h"
#include "core/preprocess.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "solvers/icp.h"
#include "solvers/refiner.h"

namespace lrfcal {

// What is known of the sensor's pose before calibration; a missing part is
// unknown. Which parts are given picks the scenario (paper §3).
struct InitialGuess {
  std::optional<double> x;  // metres, map frame
  std::optional<double> y;
  std::optional<double> theta_rad;
};

enum class Scenario { kA, kB, kC, kD };
// A: x, y, theta; B: x and y; C: theta; D: nothing (a lone x or y counts as
// unknown position).
Scenario ScenarioOf(const InitialGuess& guess);
const char* ScenarioName(Scenario scenario);

struct CalibrationOptions {
  PreprocessOptions preprocess;
  MapIndexOptions map_index;
  IcpOptions icp;
  RefinerOptions refiner;
  // The paper's sign of a bad guess (§3.2): the fit's RMS error ends this
  // many times above the sensor's one-sweep std.
  double bad_fit_factor = 10.0;

  bool IsValid(std::string* error) const;
};

struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

struct CalibrationResult {
  Pose2 pose;  // T_map_sensor
  Scenario scenario = Scenario::kA;
  std::string method;  // initialiser + refiner, e.g. "icp+ceres"
  bool converged = false;
  std::string reason;  // why it did or did not converge

  // Root of Eq. 1's mean squared error at 'pose', metres.
  double rms_error_m = 0.0;
  // rms_error_m > bad_fit_factor * model std: the guess was bad.
  bool bad_fit = false;
  int icp_iterations = 0;
  int refiner_rounds = 0;
  int solver_iterations = 0;
  int beams_used = 0;
  int inliers = 0;

  PreprocessedScan preprocessed;  // counts of the beams kept and dropped
  std::vector<Pose2> icp_path;
  std::vector<StageTime> timings;  // preprocess, icp, refine
  double runtime_s = 0.0;
};

// Finds the sensor's pose T_map_sensor from its sweeps 'scans' and the map in
// 'index' (paper §3): preprocessing (§3.1), an initialiser picked by the
// scenario, then the Ceres refinement. Throws InputError for a scenario this
// version cannot run. A fit that fails is data, not an error: see
// 'converged' and 'reason'.
CalibrationResult Calibrate(const MapIndex& index, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_CALIBRATE_H_
