#include "apps/network_resume.h"

#include <glog/logging.h>
#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "core/error.h"
#include "core/file_io.h"
#include "core/observability.h"
#include "core/preprocess.h"
#include "core/scan.h"
#include "core/sensor_model.h"

#ifndef LRFCAL_VERSION
#define LRFCAL_VERSION "unknown"
#endif

namespace lrfcal {
namespace {

constexpr const char* kProgressKey = "lrfcal_network_progress";

double Number(const nlohmann::json& value) {
  // The report writes an infinite or unknown value as null.
  return value.is_number() ? value.get<double>()
                           : std::numeric_limits<double>::infinity();
}

Pose2 PoseOf(const nlohmann::json& pose) {
  return Pose2(pose.at("x").get<double>(), pose.at("y").get<double>(),
               DegToRad(pose.at("theta_deg").get<double>()));
}

PoseStd StdOf(const nlohmann::json& std) {
  if (!std.is_object()) return PoseStd();
  return {Number(std.at("x_mm")) * 1e-3, Number(std.at("y_mm")) * 1e-3,
          DegToRad(Number(std.at("theta_deg")))};
}

// Throws unless 'header' (a report, or a progress file's first line) is of
// 'config' on its map.
void CheckSameNetwork(const nlohmann::json& header, const NetworkConfig& config,
                      const std::string& path) {
  if (!header.is_object() || !header.contains("config") ||
      !header.contains("map") || !header["config"].is_string() ||
      !header["map"].is_string()) {
    throw InputError(path, 0,
                     "is not a network report: cannot resume from it "
                     "(drop --resume, or give another --out)");
  }
  const std::string their_config = header["config"];
  const std::string their_map = header["map"];
  if (!SameFile(their_config, config.path) ||
      !SameFile(their_map, config.map_path)) {
    throw InputError(path, 0,
                     "is the report of config '" + their_config + "' on map '" +
                         their_map + "', not of '" + config.path + "' on '" +
                         config.map_path +
                         "': resume only with the config it came from, or "
                         "give another --out");
  }
}

bool IsFinal(const nlohmann::json& entry) {
  if (!entry.is_object() || !entry.contains("status")) return false;
  const nlohmann::json& status = entry["status"];
  return status == "ok" || status == "ambiguous" || status == "degenerate" ||
         status == "failed";
}

SensorStatus StatusNamed(const std::string& name) {
  for (SensorStatus s :
       {SensorStatus::kOk, SensorStatus::kAmbiguous, SensorStatus::kDegenerate,
        SensorStatus::kFailed, SensorStatus::kNotRun}) {
    if (name == SensorStatusName(s)) return s;
  }
  return SensorStatus::kNotRun;
}

Scenario ScenarioNamed(const std::string& name) {
  for (Scenario s : {Scenario::kA, Scenario::kB, Scenario::kC, Scenario::kD}) {
    if (name == ScenarioName(s)) return s;
  }
  return Scenario::kD;
}

}  // namespace

std::string FileDigest(const std::string& path) {
  std::ifstream in;
  try {
    // Not std::ifstream alone: a FIFO's open() waits for a writer.
    OpenForReading(path, "file", &in);
  } catch (const InputError&) {
    return "absent";
  }
  uint64_t hash = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  uint64_t size = 0;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof(buffer));
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      hash ^= static_cast<unsigned char>(buffer[i]);
      hash *= 1099511628211ULL;  // FNV prime
    }
    size += static_cast<uint64_t>(n);
  }
  char text[80];
  std::snprintf(text, sizeof(text), "size %" PRIu64 " fnv1a64 %016" PRIx64,
                size, hash);
  return text;
}

nlohmann::json SensorFingerprint(const NetworkConfig& config, int index,
                                 const std::string& map_digest) {
  const NetworkSensor& sensor = config.sensors.at(index);
  const InitialGuess& g = sensor.guess;
  auto value = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  // A model file by its bytes; a built-in by its name (and the version).
  const std::string model = std::filesystem::is_regular_file(sensor.model_name)
                                ? FileDigest(sensor.model_name)
                                : "built-in";
  return {{"scans", FileDigest(sensor.scans_path)},
          {"model", {{"name", sensor.model_name}, {"digest", model}}},
          {"map", map_digest},
          {"guess",
           {{"x", value(g.x)},
            {"y", value(g.y)},
            {"theta_rad", value(g.theta_rad)}}},
          {"loss", LossName(config.options.refiner.loss)},
          {"method", MethodName(config.options.method)},
          {"version", LRFCAL_VERSION}};
}

std::string ProgressPath(const std::string& out) { return out + ".partial"; }

ResumeState LoadResume(const NetworkConfig& config,
                       const std::vector<nlohmann::json>& fingerprints,
                       const std::string& out) {
  CHECK_EQ(fingerprints.size(), config.sensors.size());
  ResumeState state;
  std::map<std::string, nlohmann::json> earlier;
  if (std::filesystem::exists(out)) {
    std::ifstream in(out);
    const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
    CheckSameNetwork(report, config, out);
    if (report.contains("sensors") && report["sensors"].is_array()) {
      for (const nlohmann::json& entry : report["sensors"]) {
        if (entry.is_object() && entry.contains("name") &&
            entry["name"].is_string()) {
          earlier[entry["name"]] = entry;
        }
      }
    }
    state.found = true;
  }
  const std::string progress = ProgressPath(out);
  std::ifstream in(progress);
  std::string line;
  if (in && std::getline(in, line)) {
    const nlohmann::json header = nlohmann::json::parse(line, nullptr, false);
    if (!header.is_object() || !header.contains(kProgressKey)) {
      throw InputError(progress, 1, "is not a network progress file");
    }
    CheckSameNetwork(header, config, progress);
    state.found = true;
    // A run killed outright may have left its last line half written.
    while (std::getline(in, line)) {
      const nlohmann::json row = nlohmann::json::parse(line, nullptr, false);
      if (!row.is_object() || !row.contains("name") || !row.contains("entry") ||
          !row["name"].is_string()) {
        break;
      }
      earlier[row["name"]] = row["entry"];
    }
  }
  for (size_t i = 0; i < config.sensors.size(); ++i) {
    const auto it = earlier.find(config.sensors[i].name);
    std::string why;
    if (it == earlier.end()) {
      why = "not in the earlier run";
    } else if (!IsFinal(it->second)) {
      why = "did not finish";
    } else if (!it->second.contains("fingerprint") ||
               it->second["fingerprint"] != fingerprints[i]) {
      why = "its inputs changed";
    }
    state.kept.push_back(why.empty() ? it->second : nlohmann::json(nullptr));
    state.why_rerun.push_back(why);
  }
  return state;
}

nlohmann::json ResumedNetworkReport(
    const NetworkConfig& config, const NetworkResult& result,
    const ResumeState& resume,
    const std::vector<nlohmann::json>& fingerprints) {
  CHECK_EQ(fingerprints.size(), config.sensors.size());
  CHECK(resume.kept.empty() || resume.kept.size() == config.sensors.size());
  nlohmann::json report = NetworkReport(config, result);
  for (size_t i = 0; i < config.sensors.size(); ++i) {
    if (!resume.kept.empty() && !resume.kept[i].is_null()) {
      report["sensors"][i] = resume.kept[i];
    }
    report["sensors"][i]["fingerprint"] = fingerprints[i];
  }
  return report;
}

NetworkSensorResult ResultFromEntry(const nlohmann::json& entry,
                                    const NetworkSensor& sensor, const Map& map,
                                    const CalibrationOptions& options,
                                    bool for_plot) {
  NetworkSensorResult out;
  out.name = sensor.name;
  out.scans_path = sensor.scans_path;
  out.guess = sensor.guess;
  out.status = StatusNamed(entry.value("status", ""));
  if (out.status == SensorStatus::kFailed)
    out.reason = entry.value("reason", "");
  out.runtime_s = entry.value("runtime_s", 0.0);
  try {
    out.model =
        sensor.model ? *sensor.model : LoadSensorModel(sensor.model_name);
  } catch (const InputError&) {
    // As in the run that made the entry: the model could not be read.
  }
  if (!entry.contains("candidates")) return out;  // no fit ran
  CalibrationResult r;
  r.scenario = ScenarioNamed(entry.value("scenario", ""));
  if (entry["method"].is_string()) {
    r.method = entry["method"];
    r.pose = PoseOf(entry["pose"]);
  }
  r.rms_error_m = Number(entry["e_pp_mm"]) * 1e-3;
  r.converged = entry.value("converged", false);
  r.reason = entry["reason"].is_string() ? entry["reason"].get<std::string>()
                                         : std::string();
  r.bad_fit = entry.value("bad_fit", false);
  r.ambiguous = entry.value("ambiguous", false);
  r.degenerate = entry.value("degenerate", false);
  const std::string status = entry.value("calibration_status", "");
  for (CalibrationStatus c :
       {CalibrationStatus::kOk, CalibrationStatus::kAmbiguous,
        CalibrationStatus::kDegenerate, CalibrationStatus::kBadFit,
        CalibrationStatus::kNotConverged, CalibrationStatus::kNoWallsInView}) {
    if (status == StatusName(c)) r.status = c;
  }
  if (entry.contains("noise")) {
    r.noise.model_m = Number(entry["noise"]["model_m"]);
    r.noise.map_m = Number(entry["noise"]["map_m"]);
    r.noise.estimated_m = Number(entry["noise"]["estimated_m"]);
  }
  r.covariance_valid = entry["covariance"].is_object();
  if (r.covariance_valid) {
    const nlohmann::json& rows = entry["covariance"]["matrix"];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r.covariance(i, j) = Number(rows[i][j]);
    }
    r.std = StdOf(entry["std"]);
  }
  r.observability.bound_std = StdOf(entry["crlb"]);
  if (entry.contains("unobservable")) {
    for (int i = 0; i < 3; ++i) {
      r.observability.weakest(i) = Number(entry["unobservable"][i]);
    }
    r.observability.length_m = Number(entry["unobservable_theta_scale_m"]);
  }
  r.beams_used = entry["beams"].value("used", 0);
  r.inliers = entry["beams"].value("inliers", 0);
  for (const nlohmann::json& c : entry["candidates"]) {
    RefinedCandidate candidate;
    candidate.pose = PoseOf(c["pose"]);
    candidate.rms_error_m = Number(c["e_pp_mm"]) * 1e-3;
    candidate.method = c.value("method", "");
    r.candidates.push_back(candidate);
  }
  for (const nlohmann::json& p : entry["icp_path"]) {
    r.icp_path.push_back(PoseOf(p));
  }
  for (const nlohmann::json& note : entry["notes"]) {
    if (note.is_string()) r.notes.push_back(note);
  }
  r.runtime_s = out.runtime_s;
  if (for_plot && out.model) {
    // The beams and the bound the plots draw, as the fit had them.
    try {
      const Scans scans =
          sensor.scans ? *sensor.scans : LoadScans(sensor.scans_path);
      r.preprocessed = Preprocess(scans, *out.model, options.preprocess);
      r.observability = ObservabilityOfBeams(map, r.pose, *out.model,
                                             r.preprocessed.angles_rad,
                                             r.preprocessed.num_returns);
    } catch (const InputError&) {
      // Unchanged since the fit, by its fingerprint; plotted without beams.
    }
  }
  out.calibration = r;
  return out;
}

ProgressFile::ProgressFile(const std::string& out, const NetworkConfig& config)
    : path_(ProgressPath(out)) {
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) {
    throw InputError(path_, 0, "cannot write the progress file");
  }
  Append(
      {{kProgressKey, 1}, {"config", config.path}, {"map", config.map_path}});
}

ProgressFile::~ProgressFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void ProgressFile::Append(const nlohmann::json& row) {
  if (file_ == nullptr) return;
  const std::string line = row.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), file_);
  std::fflush(file_);
  // A sensor took seconds to compute; a sync is cheap next to it.
  fsync(fileno(file_));
}

void ProgressFile::Remove() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
  std::remove(path_.c_str());
}

}  // namespace lrfcal
