#include "solvers/network.h"

#include <glog/logging.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <set>

#include "core/error.h"
#include "core/internal/enum_names.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/internal/parallel.h"

namespace lrfcal {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Reads what 'sensor' lacks and calibrates it; every failure is data.
NetworkSensorResult CalibrateOne(const MapIndex& index,
                                 const NetworkSensor& sensor,
                                 const CalibrationSettings& options) {
  const Clock::time_point start = Clock::now();
  NetworkSensorResult out;
  out.name = sensor.name;
  out.scans_path = sensor.scans_path;
  out.guess = sensor.guess;
  try {
    out.model =
        sensor.model ? *sensor.model : LoadSensorModel(sensor.model_name);
    const Scans scans =
        sensor.scans ? *sensor.scans : LoadScans(sensor.scans_path);
    CheckScansAgainstModel(scans, *out.model, sensor.scans_path);
    if (sensor.mirrored != options.mirrored) {
      CalibrationSettings own = options;
      own.mirrored = sensor.mirrored;
      out.calibration = Calibrate(index, scans, *out.model, sensor.guess, own);
    } else {
      out.calibration =
          Calibrate(index, scans, *out.model, sensor.guess, options);
    }
    out.status = StatusOf(*out.calibration, &out.reason);
  } catch (const CannotOpenError& e) {
    out.status = SensorStatus::kFailed;
    out.reason = e.what();
    out.unreadable = true;
  } catch (const InputError& e) {
    out.status = SensorStatus::kFailed;
    out.reason = e.what();
  } catch (const std::exception& e) {
    // Out of memory on a huge file, say: still this sensor's alone.
    out.status = SensorStatus::kFailed;
    out.reason = std::string("error: ") + e.what();
  } catch (...) {
    out.status = SensorStatus::kFailed;
    out.reason = "error: an exception that is no std::exception";
  }
  out.runtime_s = SecondsSince(start);
  return out;
}

}  // namespace

constexpr internal::NamedValue<SensorStatus> kSensorStatusNames[] = {
    {SensorStatus::kOk, "ok"},
    {SensorStatus::kAmbiguous, "ambiguous"},
    {SensorStatus::kDegenerate, "degenerate"},
    {SensorStatus::kFailed, "failed"},
    {SensorStatus::kNotRun, "not_run"}};

const char* SensorStatusName(SensorStatus status) {
  return internal::NameIn(kSensorStatusNames, status);
}

bool NetworkOptions::IsValid(std::string* error) const {
  if (num_threads < 0) {
    if (error != nullptr) *error = "num_threads must be >= 0";
    return false;
  }
  return calibration.IsValid(error);
}

int NetworkResult::Count(SensorStatus status) const {
  return static_cast<int>(std::count_if(
      sensors.begin(), sensors.end(),
      [status](const NetworkSensorResult& s) { return s.status == status; }));
}

int ThreadsPerSensor(int num_threads, int num_sensors) {
  const int threads = ResolveThreads(num_threads);
  return std::max(1, threads / std::max(1, std::min(threads, num_sensors)));
}

SensorStatus StatusOf(const CalibrationResult& result, std::string* reason) {
  CHECK(reason != nullptr);
  reason->clear();
  switch (result.status) {
    case CalibrationStatus::kOk:
      return SensorStatus::kOk;
    case CalibrationStatus::kAmbiguous:
      return SensorStatus::kAmbiguous;
    case CalibrationStatus::kDegenerate:
      return SensorStatus::kDegenerate;
    case CalibrationStatus::kNoWallsInView:
      *reason = "no walls in view: " + result.reason;
      return SensorStatus::kFailed;
    case CalibrationStatus::kBadFit:
    case CalibrationStatus::kNotConverged:
      *reason = result.reason;
      return SensorStatus::kFailed;
  }
  return SensorStatus::kFailed;
}

NetworkResult CalibrateNetwork(const MapIndex& index,
                               const std::vector<NetworkSensor>& sensors,
                               const NetworkOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(options.skip.empty() || options.skip.size() == sensors.size())
      << "'skip' has " << options.skip.size() << " entries for "
      << sensors.size() << " sensors";
  std::set<std::string> names;
  for (const NetworkSensor& s : sensors) {
    CHECK(names.insert(s.name).second)
        << "sensor name '" << s.name << "' given twice";
  }
  const Clock::time_point start = Clock::now();
  const int n = static_cast<int>(sensors.size());
  const int threads = ResolveThreads(options.num_threads);
  // Sensors first (they are independent, and scale best); each gets an
  // equal share of the threads left over for its searches.
  const int outer = std::max(1, std::min(threads, n));
  CalibrationSettings calibration = ResolveSettings(options.calibration);
  calibration.num_threads = ThreadsPerSensor(options.num_threads, n);
  calibration.progress = nullptr;

  NetworkResult result;
  result.sensors.resize(sensors.size());
  result.num_threads = threads;
  result.threads_per_sensor = calibration.num_threads;
  std::mutex progress_mutex;
  int done = 0;
  std::atomic<bool> interrupted{false};
  ParallelFor(n, outer, [&](int i) {
    NetworkSensorResult& out = result.sensors[i];
    const bool skipped = !options.skip.empty() && options.skip[i];
    // Asked once per sensor, in the order they start: a sensor that found
    // the flag unset runs to its end.
    if (skipped || interrupted || (options.cancelled && options.cancelled())) {
      if (!skipped) interrupted = true;
      out.name = sensors[i].name;
      out.scans_path = sensors[i].scans_path;
      out.guess = sensors[i].guess;
      out.status = SensorStatus::kNotRun;
      out.reason = skipped ? "skipped" : "interrupted";
      if (skipped && options.progress) {
        // Done already: the count still reaches the total.
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, n);
      }
      return;
    }
    out = CalibrateOne(index, sensors[i], calibration);
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (options.finished) options.finished(i, out);
    if (options.progress) options.progress(done, n);
  });
  result.interrupted = interrupted;
  result.runtime_s = SecondsSince(start);
  return result;
}

NetworkResult CalibrateNetwork(const Map& map,
                               const std::vector<NetworkSensor>& sensors,
                               const NetworkOptions& options) {
  const MapIndex index(map, ResolveSettings(options.calibration).map_index);
  return CalibrateNetwork(index, sensors, options);
}

}  // namespace lrfcal
