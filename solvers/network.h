#ifndef LRFCAL_SOLVERS_NETWORK_H_
#define LRFCAL_SOLVERS_NETWORK_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/map_index.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "solvers/calibrate.h"

namespace lrfcal {

// One sensor of a network of fixed LRFs on one map.
struct NetworkSensor {
  std::string name;  // unique within the network
  // Its sweeps: 'scans' when set, else read from 'scans_path' (LoadScans).
  // 'scans_path' also names the sweeps in messages and reports.
  std::string scans_path;
  std::optional<Scans> scans;
  // Its model: 'model' when set, else LoadSensorModel('model_name'): a
  // built-in name or a sensor model YAML file.
  std::string model_name;
  std::optional<SensorModel> model;
  InitialGuess guess;  // any parts; they pick the sensor's scenario
};

struct NetworkOptions {
  // Every sensor's calibration. Its 'num_threads' and 'progress' are
  // ignored: 'num_threads' below is shared out, and 'progress' reports
  // sensors.
  CalibrationOptions calibration;
  // Threads in all (0: every core): min(threads, sensors) sensors run at
  // once, each calibration's searches get an equal share of the rest.
  // Results do not depend on it.
  int num_threads = 0;
  // Told (sensors done, sensors in all) as each sensor ends, one call at a
  // time, from any thread; may be empty.
  std::function<void(int, int)> progress;

  bool IsValid(std::string* error) const;
};

// What became of one sensor.
enum class SensorStatus {
  kOk,          // a pose to use
  kAmbiguous,   // a pose, but another distinct one fits as well
  kDegenerate,  // a pose, but a direction of it cannot be known
  kFailed,      // no pose: unreadable input, no walls in view, a failed fit
};
// "ok", "ambiguous", "degenerate", "failed".
const char* SensorStatusName(SensorStatus status);

struct NetworkSensorResult {
  std::string name;
  SensorStatus status = SensorStatus::kFailed;
  // kFailed: why, in one line (an InputError's "file:line: problem", or
  // what the fit says). Empty otherwise.
  std::string reason;
  std::string scans_path;  // as given
  InitialGuess guess;      // as given
  // The model used, when it could be read.
  std::optional<SensorModel> model;
  // The calibration, when it ran (a failed fit has one too, to show why);
  // absent when the sensor failed before it (its scans or model unusable).
  std::optional<CalibrationResult> calibration;
  double runtime_s = 0.0;  // reading and calibrating this sensor
};

struct NetworkResult {
  // One per sensor, in the order they were given.
  std::vector<NetworkSensorResult> sensors;
  int num_threads = 0;         // threads used in all
  int threads_per_sensor = 0;  // each calibration's num_threads
  double runtime_s = 0.0;
  int Count(SensorStatus status) const;
};

// The status of a finished calibration: kFailed when it has no usable pose
// (fewer than 3 beams, or near walls; not converged; a bad fit), with
// 'reason' set; else kDegenerate, kAmbiguous or kOk, in that order.
SensorStatus StatusOf(const CalibrationResult& result, std::string* reason);

// Calibrates every sensor of 'sensors' on the map of 'index' (shared by
// all), several at once. Each sensor's scans and model are read (when not
// given) and checked (CheckScansAgainstModel) in its own task; one
// sensor's failure, an unreadable or malformed file or a fit that fails, is
// its status and reason, and never stops the others. CHECKs that 'options'
// are valid and the names unique.
NetworkResult CalibrateNetwork(const MapIndex& index,
                               const std::vector<NetworkSensor>& sensors,
                               const NetworkOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_NETWORK_H_
