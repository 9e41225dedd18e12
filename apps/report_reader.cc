#include "apps/report_reader.h"

#include <cmath>
#include <limits>

#include "core/internal/wall_builder.h"

namespace lrfcal {
namespace report {

// 'object[key]', null when absent (const json's operator[] would be
// undefined behaviour); throws DamagedEntry unless 'object' is an object.
const nlohmann::json& Field(const nlohmann::json& object, const char* key) {
  static const nlohmann::json kNull;
  if (!object.is_object()) {
    throw DamagedEntry(std::string("not an object where '") + key +
                       "' should be");
  }
  const auto it = object.find(key);
  return it == object.end() ? kNull : *it;
}

// A list, empty when absent or null.
const nlohmann::json& List(const nlohmann::json& object, const char* key) {
  static const nlohmann::json kEmpty = nlohmann::json::array();
  const nlohmann::json& value = Field(object, key);
  if (value.is_null()) return kEmpty;
  if (!value.is_array()) {
    throw DamagedEntry(std::string("'") + key + "' is not a list");
  }
  return value;
}

// The element 'i' of a list, which must have it.
const nlohmann::json& Element(const nlohmann::json& list, size_t i) {
  if (!list.is_array() || i >= list.size()) {
    throw DamagedEntry("a list too short, or not a list");
  }
  return list[i];
}

double Number(const nlohmann::json& value) {
  // The report writes an infinite or unknown value as null.
  if (value.is_null()) return std::numeric_limits<double>::infinity();
  if (!value.is_number()) throw DamagedEntry("a number that is not one");
  return value.get<double>();
}

std::string Text(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (!value.is_string()) throw DamagedEntry("a text that is not one");
  return value.get<std::string>();
}

bool Flag(const nlohmann::json& value) {
  if (value.is_null()) return false;
  if (!value.is_boolean()) throw DamagedEntry("a flag that is not one");
  return value.get<bool>();
}

int Count(const nlohmann::json& value) {
  if (value.is_null()) return 0;
  // A double outside int's range would be undefined behaviour to convert.
  if (!value.is_number() ||
      !(value.get<double>() >= 0.0 && value.get<double>() <= 2147483647.0)) {
    throw DamagedEntry("a count that is not one");
  }
  return static_cast<int>(value.get<double>());
}

// A pose as the report writes it, within the coordinates of any map
// (internal::kMaxCoordinateM), as the plots and the bound need.
Pose2 PoseOf(const nlohmann::json& pose) {
  const double x = Number(Field(pose, "x")), y = Number(Field(pose, "y")),
               theta_deg = Number(Field(pose, "theta_deg"));
  if (!(std::abs(x) <= internal::kMaxCoordinateM &&
        std::abs(y) <= internal::kMaxCoordinateM && std::isfinite(theta_deg))) {
    throw DamagedEntry("a pose that is not one");
  }
  return Pose2(x, y, DegToRad(theta_deg));
}

PoseStd StdOf(const nlohmann::json& std) {
  if (std.is_null()) return PoseStd();
  return {Number(Field(std, "x_mm")) * 1e-3, Number(Field(std, "y_mm")) * 1e-3,
          DegToRad(Number(Field(std, "theta_deg")))};
}

}  // namespace report

namespace {

using report::Count;
using report::Element;
using report::Field;
using report::Flag;
using report::List;
using report::Number;
using report::PoseOf;
using report::StdOf;
using report::Text;

Scenario ScenarioNamed(const std::string& name) {
  for (Scenario s : {Scenario::kA, Scenario::kB, Scenario::kC, Scenario::kD}) {
    if (name == ScenarioName(s)) return s;
  }
  return Scenario::kD;
}

// The covariance, its stds, the bound and a degenerate pose's unknown
// direction, as CalibrationReport wrote them.
void ReadUncertainty(const nlohmann::json& entry, CalibrationResult* r) {
  const nlohmann::json& covariance = Field(entry, "covariance");
  r->covariance_valid = covariance.is_object();
  if (r->covariance_valid) {
    const nlohmann::json& rows = Field(covariance, "matrix");
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        r->covariance(i, j) = Number(Element(Element(rows, i), j));
      }
    }
    r->std = StdOf(Field(entry, "std"));
  }
  r->observability.bound_std = StdOf(Field(entry, "crlb"));
  const nlohmann::json& unobservable = Field(entry, "unobservable");
  if (!unobservable.is_null()) {
    for (int i = 0; i < 3; ++i) {
      r->observability.weakest(i) = Number(Element(unobservable, i));
    }
    r->observability.length_m =
        Number(Field(entry, "unobservable_theta_scale_m"));
  }
}

// The fit of an entry that has one (its "candidates").
}  // namespace

CalibrationResult ReadCalibration(const nlohmann::json& entry) {
  CalibrationResult r;
  r.scenario = ScenarioNamed(Text(Field(entry, "scenario")));
  if (Field(entry, "method").is_string()) {
    r.method = Text(Field(entry, "method"));
    r.pose = PoseOf(Field(entry, "pose"));
  }
  r.rms_error_m = Number(Field(entry, "e_pp_mm")) * 1e-3;
  r.converged = Flag(Field(entry, "converged"));
  r.reason = Text(Field(entry, "reason"));
  r.bad_fit = Flag(Field(entry, "bad_fit"));
  r.ambiguous = Flag(Field(entry, "ambiguous"));
  r.degenerate = Flag(Field(entry, "degenerate"));
  const std::string status = Text(Field(entry, "calibration_status"));
  for (CalibrationStatus c :
       {CalibrationStatus::kOk, CalibrationStatus::kAmbiguous,
        CalibrationStatus::kDegenerate, CalibrationStatus::kBadFit,
        CalibrationStatus::kNotConverged, CalibrationStatus::kNoWallsInView}) {
    if (status == StatusName(c)) r.status = c;
  }
  const nlohmann::json& noise = Field(entry, "noise");
  if (!noise.is_null()) {
    r.noise.model_m = Number(Field(noise, "model_m"));
    r.noise.map_m = Number(Field(noise, "map_m"));
    r.noise.estimated_m = Number(Field(noise, "estimated_m"));
  }
  ReadUncertainty(entry, &r);
  const nlohmann::json& beams = Field(entry, "beams");
  if (!beams.is_null()) {
    r.beams_used = Count(Field(beams, "used"));
    r.inliers = Count(Field(beams, "inliers"));
  }
  for (const nlohmann::json& c : List(entry, "candidates")) {
    RefinedCandidate candidate;
    candidate.pose = PoseOf(Field(c, "pose"));
    candidate.rms_error_m = Number(Field(c, "e_pp_mm")) * 1e-3;
    candidate.method = Text(Field(c, "method"));
    r.candidates.push_back(candidate);
  }
  for (const nlohmann::json& p : List(entry, "icp_path")) {
    r.icp_path.push_back(PoseOf(p));
  }
  for (const nlohmann::json& note : List(entry, "notes")) {
    if (note.is_string()) r.notes.push_back(note);
  }
  return r;
}

}  // namespace lrfcal
