// Calibrates one sensor with lrfcal as a library: loads a map and the
// sensor's scans, calibrates from a partial guess (the position, heading
// unknown: the paper's scenario B; none at all: scenario D) and prints the
// pose, its std and whether another pose fits as well.
//
//   calibrate_one MAP.csv SCANS.csv [X Y [SENSOR]]
//
// SENSOR is a built-in model ("sim180", the default, or "urg04lx"). Exit
// codes: 0 a pose, 1 the fit failed, 2 bad input (one line on stderr).

#include <lrfcal/lrfcal.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

// 'text' as a number, or InputError naming the argument.
double ParseNumber(const std::string& name, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') {
    throw lrfcal::InputError(name, 0, "'" + text + "' is not a number");
  }
  return value;
}

int Run(int argc, char** argv) {
  if (argc != 3 && argc != 5 && argc != 6) {
    std::fprintf(stderr,
                 "usage: calibrate_one MAP.csv SCANS.csv [X Y [SENSOR]]\n");
    return 2;
  }
  const std::string map_path = argv[1], scans_path = argv[2];
  lrfcal::InitialGuess guess;
  if (argc >= 5) {
    guess.x = ParseNumber("X", argv[3]);
    guess.y = ParseNumber("Y", argv[4]);
  }
  const lrfcal::SensorModel model =
      lrfcal::SensorModelByName(argc == 6 ? argv[5] : "sim180");

  std::vector<std::string> warnings;  // walls skipped (zero-length, twice)
  const lrfcal::Map map = lrfcal::LoadMap(map_path, &warnings);
  for (const std::string& warning : warnings) {
    std::fprintf(stderr, "calibrate_one: warning: %s\n", warning.c_str());
  }
  const lrfcal::Scans scans = lrfcal::LoadScans(scans_path);
  lrfcal::CheckScansAgainstModel(scans, model, scans_path);
  // Builds what depends on the map alone, once: keep it to calibrate more
  // sensors on this map.
  const lrfcal::Calibrator calibrator(map, lrfcal::CalibrationOptions());
  const lrfcal::CalibrationResult result =
      calibrator.Calibrate(scans, model, guess);

  std::printf("scenario  %s, method %s, e_pp %.1f mm\n",
              lrfcal::ScenarioName(result.scenario), result.method.c_str(),
              1e3 * result.rms_error_m);
  std::printf("pose      x %.4f m, y %.4f m, theta %.3f deg\n", result.pose.x(),
              result.pose.y(), lrfcal::RadToDeg(result.pose.theta()));
  if (result.covariance_valid) {
    std::printf("std       x %.1f mm, y %.1f mm, theta %.3f deg\n",
                1e3 * result.std.x_m, 1e3 * result.std.y_m,
                lrfcal::RadToDeg(result.std.theta_rad));
  } else {
    std::printf("std       unknown (the problem is not of full rank)\n");
  }
  std::printf("status    %s\n", lrfcal::StatusName(result.status));
  if (result.status == lrfcal::CalibrationStatus::kAmbiguous) {
    for (const lrfcal::RefinedCandidate& candidate : result.candidates) {
      std::printf("  candidate %s (e_pp %.1f mm)\n",
                  candidate.pose.ToString().c_str(),
                  1e3 * candidate.rms_error_m);
    }
  }
  if (!result.IsUsable()) {
    std::fprintf(stderr, "calibrate_one: do not use this pose: %s\n",
                 result.reason.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const lrfcal::InputError& e) {
    std::fprintf(stderr, "calibrate_one: %s\n", e.what());
    return 2;
  }
}
