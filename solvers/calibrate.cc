#include "solvers/calibrate.h"

#include <glog/logging.h>

#include <chrono>
#include <cmath>

#include "core/error.h"

namespace lrfcal {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The fewest beams that can fix three pose parameters.
constexpr int kMinBeams = 3;

}  // namespace

Scenario ScenarioOf(const InitialGuess& guess) {
  const bool position = guess.x.has_value() && guess.y.has_value();
  const bool heading = guess.theta_rad.has_value();
  if (position && heading) return Scenario::kA;
  if (position) return Scenario::kB;
  if (heading) return Scenario::kC;
  return Scenario::kD;
}

const char* ScenarioName(Scenario scenario) {
  switch (scenario) {
    case Scenario::kA:
      return "A";
    case Scenario::kB:
      return "B";
    case Scenario::kC:
      return "C";
    case Scenario::kD:
      return "D";
  }
  return "?";
}

bool CalibrationOptions::IsValid(std::string* error) const {
  if (!preprocess.IsValid(error) || !map_index.IsValid(error) ||
      !icp.IsValid(error) || !refiner.IsValid(error)) {
    return false;
  }
  if (!(bad_fit_factor > 0.0)) {
    if (error != nullptr) *error = "bad_fit_factor must be positive";
    return false;
  }
  return true;
}

CalibrationResult Calibrate(const MapIndex& index, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(model.IsValid(&error)) << error;
  const Clock::time_point start = Clock::now();
  CalibrationResult result;
  result.scenario = ScenarioOf(guess);
  if (result.scenario != Scenario::kA) {
    throw InputError("initial guess", 0,
                     std::string("scenario ") + ScenarioName(result.scenario) +
                         " (x, y and theta not all given) is not supported "
                         "yet: this version needs the full guess (scenario A)");
  }

  Clock::time_point stage = Clock::now();
  result.preprocessed = Preprocess(scans, model, options.preprocess);
  result.timings.push_back({"preprocess", SecondsSince(stage)});
  result.beams_used = static_cast<int>(result.preprocessed.size());
  result.pose = Pose2(*guess.x, *guess.y, *guess.theta_rad);
  if (result.beams_used < kMinBeams) {
    result.reason = "only " + std::to_string(result.beams_used) +
                    " usable beams after preprocessing; a pose needs " +
                    std::to_string(kMinBeams);
    result.runtime_s = SecondsSince(start);
    return result;
  }
  const std::vector<Eigen::Vector2d> points = result.preprocessed.Points();

  stage = Clock::now();
  const IcpResult icp = AlignIcp(points, index, result.pose, options.icp);
  result.timings.push_back({"icp", SecondsSince(stage)});
  result.icp_iterations = icp.iterations;
  result.icp_path = icp.path;

  stage = Clock::now();
  const RefinerResult refined = Refine(points, result.preprocessed.range_std_m,
                                       index, icp.pose, options.refiner);
  result.timings.push_back({"refine", SecondsSince(stage)});

  result.method = "icp+ceres";
  result.pose = refined.pose;
  result.converged = refined.converged;
  result.reason = refined.reason;
  result.refiner_rounds = refined.rounds;
  result.solver_iterations = refined.solver_iterations;
  result.inliers = refined.inliers;
  result.rms_error_m = std::sqrt(refined.mean_squared_error);
  result.bad_fit = result.rms_error_m > options.bad_fit_factor * model.std_m;
  if (refined.inliers < kMinBeams) {
    result.converged = false;
    result.reason = "fewer than " + std::to_string(kMinBeams) +
                    " beams end near a wall: are the walls in view mapped?";
  }
  result.runtime_s = SecondsSince(start);
  return result;
}

}  // namespace lrfcal
