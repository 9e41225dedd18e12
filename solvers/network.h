#ifndef LRFCAL_SOLVERS_NETWORK_H_
#define LRFCAL_SOLVERS_NETWORK_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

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
  // Mounted upside down (CalibrationOptions::mirrored, for this sensor: a
  // network config's 'mirrored: true').
  bool mirrored = false;
};

struct NetworkSensorResult;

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
  // Asked before each sensor starts, from any thread; once it answers true
  // no further sensor starts (those running finish), and each left out is
  // kNotRun, reason "interrupted". May be empty. A signal handler's flag
  // belongs here: the check must be cheap and thread-safe.
  std::function<bool()> cancelled;
  // Empty, or one per sensor: a sensor marked true is not run (kNotRun,
  // reason "skipped"), e.g. one a resumed run already has. The threads are
  // shared out over all sensors, skipped or not, so that each calibration
  // gets the same 'threads_per_sensor' as in a run of them all.
  std::vector<bool> skip;
  // Told (index, result) as each sensor that ran ends, one call at a time
  // (with 'progress'), from any thread; may be empty.
  std::function<void(int, const NetworkSensorResult&)> finished;

  bool IsValid(std::string* error) const;
};

// What became of one sensor.
enum class SensorStatus {
  kOk,          // a pose to use
  kAmbiguous,   // a pose, but another distinct one fits as well
  kDegenerate,  // a pose, but a direction of it cannot be known
  kFailed,      // no pose: unreadable input, no walls in view, a failed fit
  kNotRun,      // not calibrated: interrupted before it started, or skipped
};
// "ok", "ambiguous", "degenerate", "failed", "not_run".
const char* SensorStatusName(SensorStatus status);

struct NetworkSensorResult {
  std::string name;
  SensorStatus status = SensorStatus::kFailed;
  // kFailed: why, in one line (an InputError's "file:line: problem", or
  // what the fit says); kNotRun: "interrupted" or "skipped". Empty
  // otherwise.
  std::string reason;
  std::string scans_path;  // as given
  InitialGuess guess;      // as given
  // The model used, when it could be read.
  std::optional<SensorModel> model;
  // The calibration, when it ran (a failed fit has one too, to show why);
  // absent when the sensor failed before it (its scans or model unusable).
  std::optional<CalibrationResult> calibration;
  double runtime_s = 0.0;  // reading and calibrating this sensor
  // kFailed because its scans or model file could not be opened
  // (CannotOpenError): maybe for a moment, so not a verdict to keep.
  bool unreadable = false;
};

struct NetworkResult {
  // One per sensor, in the order they were given.
  std::vector<NetworkSensorResult> sensors;
  int num_threads = 0;         // threads used in all
  int threads_per_sensor = 0;  // each calibration's num_threads
  double runtime_s = 0.0;
  // 'cancelled' answered true: some sensors may be kNotRun.
  bool interrupted = false;
  int Count(SensorStatus status) const;
};

// Each calibration's num_threads when CalibrateNetwork shares 'num_threads'
// (0: every core) out over 'num_sensors' sensors.
int ThreadsPerSensor(int num_threads, int num_sensors);

// The status of a finished calibration, a view of CalibrationResult::status:
// kFailed when it has no pose (no walls in view, not converged, a bad fit),
// with 'reason' set; else kDegenerate, kAmbiguous or kOk as it says.
SensorStatus StatusOf(const CalibrationResult& result, std::string* reason);

// Calibrates every sensor of 'sensors' on the map of 'index' (shared by
// all), several at once. Each sensor's scans and model are read (when not
// given) and checked (CheckScansAgainstModel) in its own task; one
// sensor's failure, an unreadable or malformed file, a fit that fails or
// any exception its calibration throws (std::bad_alloc too), is its status
// and reason, and never stops the others. Sensors start in the
// order given; once 'options.cancelled' says so, the rest are kNotRun.
// CHECKs that 'options' are valid, 'skip' sized, and the names unique.
NetworkResult CalibrateNetwork(const MapIndex& index,
                               const std::vector<NetworkSensor>& sensors,
                               const NetworkOptions& options);
// The same, building the map's index first (options.calibration's
// sampling); throws InputError as Calibrator's constructor does.
NetworkResult CalibrateNetwork(const Map& map,
                               const std::vector<NetworkSensor>& sensors,
                               const NetworkOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_NETWORK_H_
