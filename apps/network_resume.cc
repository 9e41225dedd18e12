#include "apps/network_resume.h"

#include <glog/logging.h>
#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "apps/report_reader.h"
#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/preprocess.h"
#include "core/observability.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "solvers/internal/calibration_settings.h"

#ifndef LRFCAL_VERSION
#define LRFCAL_VERSION "unknown"
#endif

namespace lrfcal {
namespace {

using report::Field;
using report::Number;
using report::Text;

constexpr const char* kProgressKey = "lrfcal_network_progress";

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

// What ResultFromEntry makes of 'entry' but for the model and the plots'
// beams; throws DamagedEntry (or a json exception) for an entry that is not
// as NetworkSensorReport writes it, or not of 'sensor'.
NetworkSensorResult ReadEntry(const nlohmann::json& entry,
                              const NetworkSensor& sensor) {
  if (Text(Field(entry, "name")) != sensor.name) {
    throw DamagedEntry("the entry is of another sensor, '" +
                       Text(Field(entry, "name")) + "'");
  }
  NetworkSensorResult out;
  out.name = sensor.name;
  out.scans_path = sensor.scans_path;
  out.guess = sensor.guess;
  out.status = StatusNamed(Text(Field(entry, "status")));
  if (out.status == SensorStatus::kFailed) {
    out.reason = Text(Field(entry, "reason"));
  }
  out.runtime_s = Number(Field(entry, "runtime_s"));
  if (!std::isfinite(out.runtime_s)) out.runtime_s = 0.0;
  if (!entry.contains("candidates")) return out;  // no fit ran
  out.calibration = ReadCalibration(entry);
  out.calibration->runtime_s = out.runtime_s;
  return out;
}

// By name: the earlier entry, or null when the one found was damaged.
using EntriesByName = std::map<std::string, nlohmann::json>;
// By name: why the sensor's progress line is not to be trusted.
using DamagedByName = std::map<std::string, std::string>;

// The sensors' entries in an earlier report, into 'earlier'; throws
// unless the report is of 'config'.
void ReadReportEntries(std::istream& report, const NetworkConfig& config,
                       const std::string& report_path, EntriesByName* earlier) {
  const nlohmann::json parsed = nlohmann::json::parse(report, nullptr, false);
  CheckSameNetwork(parsed, config, report_path);
  if (parsed.contains("sensors") && parsed["sensors"].is_array()) {
    for (const nlohmann::json& entry : parsed["sensors"]) {
      if (entry.is_object() && entry.contains("name") &&
          entry["name"].is_string()) {
        (*earlier)[entry["name"].get<std::string>()] = entry;
      }
    }
  }
}

// The entries of a progress file's lines after its header, into 'earlier'
// over the report's, and the sensors whose line is damaged; false when the
// file has no header line. Throws unless the header is of 'config'.
bool ReadProgressLines(std::istream& progress, const NetworkConfig& config,
                       const std::string& progress_path, EntriesByName* earlier,
                       DamagedByName* damaged) {
  std::string line;
  if (!std::getline(progress, line)) return false;
  const nlohmann::json header = nlohmann::json::parse(line, nullptr, false);
  if (!header.is_object() || !header.contains(kProgressKey)) {
    throw InputError(progress_path, 1, "is not a network progress file");
  }
  CheckSameNetwork(header, config, progress_path);
  // A run killed outright may have left its last line half written, and
  // any line may have been damaged since: each line is read on its own,
  // so that one bad line loses none after it.
  while (std::getline(progress, line)) {
    const nlohmann::json row = nlohmann::json::parse(line, nullptr, false);
    if (!row.is_object() || !row.contains("name") || !row["name"].is_string()) {
      continue;  // whose it was is unknown: nothing to rerun for it
    }
    const std::string name = row["name"];
    const nlohmann::json* entry =
        row.contains("entry") ? &row["entry"] : nullptr;
    // The line's name is whose entry it is: an entry naming another
    // sensor would stand for that one twice.
    if (entry == nullptr || !entry->is_object() || !entry->contains("name") ||
        (*entry)["name"] != name) {
      (*damaged)[name] = "its progress line is damaged";
      continue;
    }
    damaged->erase(name);
    (*earlier)[name] = *entry;
  }
  return true;
}

// Why 'sensor' is to be rerun ('entry': its earlier entry, null if none;
// 'fingerprint': its inputs now); empty when its earlier entry stands.
std::string WhyRerun(const NetworkSensor& sensor, const nlohmann::json* entry,
                     const nlohmann::json& fingerprint,
                     const DamagedByName& damaged) {
  std::string why;
  if (damaged.count(sensor.name)) {
    why = damaged.at(sensor.name);
  } else if (entry == nullptr) {
    why = "not in the earlier run";
  } else if (!IsFinal(*entry)) {
    why = "did not finish";
  } else if (entry->value("fingerprint", nlohmann::json()).is_null()) {
    why = "its files could not be read, or changed while it ran";
  } else if ((*entry)["fingerprint"] != fingerprint) {
    why = "its inputs changed";
  } else {
    try {
      ReadEntry(*entry, sensor);
    } catch (const std::exception& e) {
      // DamagedEntry, or a json exception the checks above let through.
      why = std::string("its entry is damaged (") + e.what() + ")";
    }
  }
  return why;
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
  // A read error midway: the bytes hashed are not the file's.
  if (in.bad()) return "unreadable";
  char text[80];
  std::snprintf(text, sizeof(text), "size %" PRIu64 " fnv1a64 %016" PRIx64,
                size, hash);
  return text;
}

nlohmann::json ModelFingerprint(const NetworkSensor& sensor) {
  // A model file by its bytes; a built-in by its name (and the version).
  std::error_code error;
  const std::string digest =
      std::filesystem::is_regular_file(sensor.model_name, error)
          ? FileDigest(sensor.model_name)
          : "built-in";
  return {{"name", sensor.model_name}, {"digest", digest}};
}

nlohmann::json SensorFingerprint(const NetworkConfig& config, int index,
                                 const std::string& map_digest) {
  const NetworkSensor& sensor = config.sensors.at(index);
  const InitialGuess& g = sensor.guess;
  auto value = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json fingerprint = {{"scans", FileDigest(sensor.scans_path)},
                                {"model", ModelFingerprint(sensor)},
                                {"map", map_digest},
                                {"guess",
                                 {{"x", value(g.x)},
                                  {"y", value(g.y)},
                                  {"theta_rad", value(g.theta_rad)}}},
                                {"loss", LossName(config.options.loss)},
                                {"method", MethodName(config.options.method)},
                                {"version", LRFCAL_VERSION}};
  // Only when set: the fingerprints of the reports written before the key
  // existed stay those of their sensors.
  if (sensor.mirrored) fingerprint["mirrored"] = true;
  return fingerprint;
}

std::string DumpJson(const nlohmann::json& json, int indent) {
  return json.dump(indent, ' ', false,
                   nlohmann::json::error_handler_t::replace);
}

std::string ProgressPath(const std::string& out) { return out + ".partial"; }

ResumeState LoadResume(const NetworkConfig& config,
                       const std::vector<nlohmann::json>& fingerprints,
                       const std::string& out) {
  std::error_code error;
  const bool has_report = std::filesystem::exists(out, error);
  std::ifstream report, progress;
  if (has_report) report.open(out);
  const std::string progress_path = ProgressPath(out);
  progress.open(progress_path);
  return ReadResume(config, fingerprints, has_report ? &report : nullptr, out,
                    progress ? &progress : nullptr, progress_path);
}

ResumeState ReadResume(const NetworkConfig& config,
                       const std::vector<nlohmann::json>& fingerprints,
                       std::istream* report, const std::string& report_path,
                       std::istream* progress,
                       const std::string& progress_path) {
  CHECK_EQ(fingerprints.size(), config.sensors.size());
  ResumeState state;
  EntriesByName earlier;
  DamagedByName damaged;
  if (report != nullptr) {
    ReadReportEntries(*report, config, report_path, &earlier);
    state.found = true;
  }
  if (progress != nullptr &&
      ReadProgressLines(*progress, config, progress_path, &earlier, &damaged)) {
    state.found = true;
  }
  for (size_t i = 0; i < config.sensors.size(); ++i) {
    const NetworkSensor& sensor = config.sensors[i];
    const auto it = earlier.find(sensor.name);
    const std::string why =
        WhyRerun(sensor, it == earlier.end() ? nullptr : &it->second,
                 fingerprints[i], damaged);
    state.kept.push_back(why.empty() ? it->second : nlohmann::json(nullptr));
    state.why_rerun.push_back(why);
  }
  return state;
}

nlohmann::json FingerprintAsRead(const NetworkConfig& config, int index,
                                 const std::string& map_digest,
                                 const nlohmann::json& before,
                                 const NetworkSensorResult& result) {
  if (result.unreadable) return nullptr;
  const nlohmann::json after = SensorFingerprint(config, index, map_digest);
  return after == before ? before : nlohmann::json(nullptr);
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
  NetworkSensorResult out = ReadEntry(entry, sensor);
  try {
    out.model =
        sensor.model ? *sensor.model : LoadSensorModel(sensor.model_name);
  } catch (const InputError&) {
    // As in the run that made the entry: the model could not be read.
  }
  if (for_plot && out.model && out.calibration) {
    // The beams and the bound the plots draw, as the fit had them.
    CalibrationResult& r = *out.calibration;
    try {
      const Scans scans =
          sensor.scans ? *sensor.scans : LoadScans(sensor.scans_path);
      r.preprocessed =
          Preprocess(scans, *out.model, ResolveSettings(options).preprocess);
      r.observability = ObservabilityOfBeams(map, r.pose, *out.model,
                                             r.preprocessed.angles_rad,
                                             r.preprocessed.num_returns);
    } catch (const InputError&) {
      // Unchanged since the fit, by its fingerprint; plotted without beams.
    }
  }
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
  const std::string line = DumpJson(row, -1) + "\n";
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

namespace lrfcal {
namespace {

// --resume's state, with its notes told: what it keeps, and why the rest
// rerun. Nothing kept without --resume.
ResumeState ResumeFor(const NetworkConfig& config,
                      const std::vector<nlohmann::json>& fingerprints,
                      const NetworkJobOptions& options) {
  const int n = static_cast<int>(config.sensors.size());
  ResumeState resume;
  resume.kept.assign(n, nullptr);
  if (!options.resume) return resume;
  resume = LoadResume(config, fingerprints, options.out_path);
  if (!options.note) return resume;
  if (!resume.found) {
    options.note("--resume: no " + options.out_path + " yet, running all");
    return resume;
  }
  int kept = 0;
  for (int i = 0; i < n; ++i) kept += !resume.kept[i].is_null();
  std::string text = "--resume: " + std::to_string(kept) + " of " +
                     std::to_string(n) + " sensors kept";
  for (int i = 0; i < n; ++i) {
    if (resume.kept[i].is_null()) {
      text += "; " + config.sensors[i].name + " rerun (" + resume.why_rerun[i] +
              ")";
    }
  }
  options.note(text);
  return resume;
}

}  // namespace

NetworkResult RunNetworkJob(const NetworkConfig& config, const Map& map,
                            const std::string& map_digest,
                            const NetworkJobOptions& options) {
  CHECK(!options.resume || !options.out_path.empty());
  const int n = static_cast<int>(config.sensors.size());
  const bool report = !options.out_path.empty();
  // What each sensor's result depends on, kept in the report for --resume.
  // Taken before any sensor reads its files; 'recorded' is what the report
  // says of each, FingerprintAsRead once it ran.
  std::vector<nlohmann::json> fingerprints;
  if (report) {
    for (int i = 0; i < n; ++i) {
      fingerprints.push_back(SensorFingerprint(config, i, map_digest));
    }
  }
  std::vector<nlohmann::json> recorded = fingerprints;
  const ResumeState resume = ResumeFor(config, fingerprints, options);

  NetworkOptions network;
  network.calibration = config.options;
  network.calibration.map_name = config.map_path;
  network.num_threads = options.num_threads;
  network.progress = options.progress;
  network.cancelled = options.cancelled;
  if (options.resume) {
    network.skip.resize(n);
    for (int i = 0; i < n; ++i) network.skip[i] = !resume.kept[i].is_null();
  }
  // Each finished sensor's entry as it finishes: a run killed outright
  // (kill -9, power) still leaves them for --resume.
  std::unique_ptr<ProgressFile> progress;
  const int threads_per_sensor = ThreadsPerSensor(options.num_threads, n);
  if (report) {
    progress = std::make_unique<ProgressFile>(options.out_path, config);
    for (int i = 0; i < n; ++i) {
      if (!resume.kept[i].is_null()) {
        progress->Append(
            {{"name", config.sensors[i].name}, {"entry", resume.kept[i]}});
      }
    }
    network.finished = [&](int i, const NetworkSensorResult& s) {
      recorded[i] =
          FingerprintAsRead(config, i, map_digest, fingerprints[i], s);
      nlohmann::json entry =
          NetworkSensorReport(config, i, s, threads_per_sensor);
      entry["fingerprint"] = recorded[i];
      progress->Append({{"name", s.name}, {"entry", entry}});
    };
  }
  NetworkResult result = CalibrateNetwork(map, config.sensors, network);
  for (int i = 0; i < n; ++i) {
    if (!resume.kept[i].is_null()) {
      result.sensors[i] =
          ResultFromEntry(resume.kept[i], config.sensors[i], map,
                          config.options, options.for_plots);
    }
  }
  if (report) {
    // Kept entries as they were: the report an uninterrupted run writes.
    WriteFileAtomically(
        options.out_path,
        DumpJson(ResumedNetworkReport(config, result, resume, recorded), 2) +
            "\n");
    progress->Remove();  // the report holds all it held
  }
  return result;
}

}  // namespace lrfcal
