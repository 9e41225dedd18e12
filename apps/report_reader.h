#ifndef LRFCAL_APPS_REPORT_READER_H_
#define LRFCAL_APPS_REPORT_READER_H_

// Reading back what CalibrationReport (apps/report.h) and the network report
// wrote: a resumed network's finished sensors (apps/network_resume.h) and a
// check's earlier calibration (lrfcal check). Every reader throws
// DamagedEntry for a value that is not as lrfcal writes it, never crashes.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/observability.h"
#include "core/pose2.h"
#include "solvers/calibrate.h"

namespace lrfcal {

// An entry the report or the progress file holds is not as lrfcal wrote it
// (edited, or cut): its sensor is rerun, never a crash.
class DamagedEntry : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace report {

// 'object[key]', null when absent; throws unless 'object' is an object.
const nlohmann::json& Field(const nlohmann::json& object, const char* key);
// A list, empty when absent or null.
const nlohmann::json& List(const nlohmann::json& object, const char* key);
// The element 'i' of a list, which must have it.
const nlohmann::json& Element(const nlohmann::json& list, size_t i);
// A number; null (the report's infinite or unknown) is infinity.
double Number(const nlohmann::json& value);
std::string Text(const nlohmann::json& value);  // null: ""
bool Flag(const nlohmann::json& value);         // null: false
int Count(const nlohmann::json& value);         // null: 0
// A pose {x, y, theta_deg}, within the coordinates of any map.
Pose2 PoseOf(const nlohmann::json& pose);
// A std {x_mm, y_mm, theta_deg}; null: zeros.
PoseStd StdOf(const nlohmann::json& std);

}  // namespace report

// The fit a report (or a network report's sensor entry) holds: its pose,
// verdict, noise, covariance, bound and candidates, as CalibrationReport
// wrote them.
CalibrationResult ReadCalibration(const nlohmann::json& entry);

}  // namespace lrfcal

#endif  // LRFCAL_APPS_REPORT_READER_H_
