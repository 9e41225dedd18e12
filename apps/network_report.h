#ifndef LRFCAL_APPS_NETWORK_REPORT_H_
#define LRFCAL_APPS_NETWORK_REPORT_H_

#include <nlohmann/json.hpp>
#include <string>

#include "apps/network_config.h"
#include "solvers/network.h"

namespace lrfcal {

// The JSON report of `lrfcal network --out`: config, map, settings,
// summary (counts by status), interrupted, runtime_s, and 'sensors', one
// entry per sensor in the config's order: calibrate's report
// (CalibrationReport) when the fit ran, plus name, status and, for a failed
// or not run sensor, the reason; a sensor that failed before its fit, or
// did not run, has pose, std, e_pp_mm and method null.
nlohmann::json NetworkReport(const NetworkConfig& config,
                             const NetworkResult& result);

// The entry of 'sensors' that NetworkReport writes for 'result', sensor
// 'index' of 'config', its settings.threads 'threads_per_sensor'.
nlohmann::json NetworkSensorReport(const NetworkConfig& config, int index,
                                   const NetworkSensorResult& result,
                                   int threads_per_sensor);

// The table printed on stdout: a row per sensor (name, status, scenario,
// method, x, y, theta, std, e_pp), then the failed sensors' reasons.
std::string NetworkSummaryTable(const NetworkResult& result);

}  // namespace lrfcal

#endif  // LRFCAL_APPS_NETWORK_REPORT_H_
