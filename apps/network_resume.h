#ifndef LRFCAL_APPS_NETWORK_RESUME_H_
#define LRFCAL_APPS_NETWORK_RESUME_H_

#include <cstdio>
#include <functional>
#include <istream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/network_config.h"
#include "apps/network_report.h"
#include "core/map.h"
#include "solvers/network.h"

namespace lrfcal {

// "size N fnv1a64 H" of the bytes of the file 'path' (FNV-1a, 64 bits: a
// change detector, not a secure hash), "absent" when it cannot be opened,
// or "unreadable" when a read fails midway.
std::string FileDigest(const std::string& path);

// The 'model' of SensorFingerprint: {name, digest}, the digest FileDigest
// of a model file or "built-in".
nlohmann::json ModelFingerprint(const NetworkSensor& sensor);

// What sensor 'index' of 'config' depends on, as the report stores it in
// its entry's 'fingerprint': the digests of its scans file, its model (a
// file's digest, or the built-in name) and the map, its guess, the
// config's loss and method, and lrfcal's version. 'map_digest' is
// FileDigest(config.map_path), computed once for all sensors.
nlohmann::json SensorFingerprint(const NetworkConfig& config, int index,
                                 const std::string& map_digest);

// What a resumed run keeps of an earlier one.
struct ResumeState {
  // One per sensor of the config: the earlier report's entry to keep as it
  // is, or null when the sensor is to run (none, not final, or changed).
  std::vector<nlohmann::json> kept;
  std::vector<std::string> why_rerun;  // per sensor, empty when kept
  bool found = false;                  // a report or progress file was read
};

// The progress file next to a network report 'out': "<out>.partial".
std::string ProgressPath(const std::string& out);

// Reads the report 'out' and its progress file (either may be missing;
// the progress file's entries are the newer) and keeps each sensor whose
// entry has a final status (ok, ambiguous, degenerate, failed), the
// fingerprint 'fingerprints[i]' (not null: see FingerprintAsRead) and reads
// back as ResultFromEntry reads it. An entry that does not (a value of the
// wrong type, a key missing, a progress line whose entry names another
// sensor) reruns its sensor; a progress line that is not JSON is skipped,
// and the lines after it are read. Throws InputError when either file is
// of another config or map, or is not a network report.
ResumeState LoadResume(const NetworkConfig& config,
                       const std::vector<nlohmann::json>& fingerprints,
                       const std::string& out);
// LoadResume of the report 'report' and the progress file 'progress'
// (either null when absent), named 'report_path' and 'progress_path'.
ResumeState ReadResume(const NetworkConfig& config,
                       const std::vector<nlohmann::json>& fingerprints,
                       std::istream* report, const std::string& report_path,
                       std::istream* progress,
                       const std::string& progress_path);

// The fingerprint to record for sensor 'index', which ran to 'result':
// 'before', taken before its files were read, when SensorFingerprint is the
// same after its run; null, which --resume never keeps, when a file changed
// meanwhile (what was read is unknown) or could not be opened
// (result.unreadable: maybe for a moment, never a final failure).
nlohmann::json FingerprintAsRead(const NetworkConfig& config, int index,
                                 const std::string& map_digest,
                                 const nlohmann::json& before,
                                 const NetworkSensorResult& result);

// 'json' as text (json.dump with 'indent'), any invalid UTF-8 in its texts
// (a path, or bytes of a file quoted in a reason) replaced by U+FFFD rather
// than thrown on.
std::string DumpJson(const nlohmann::json& json, int indent);

// NetworkReport of 'result', each entry with its 'fingerprints[i]', and
// each sensor 'resume' kept its entry as it was: the report a run of them
// all writes, but for timings (and 'interrupted'). 'resume.kept' may be
// empty: nothing kept.
nlohmann::json ResumedNetworkReport(
    const NetworkConfig& config, const NetworkResult& result,
    const ResumeState& resume, const std::vector<nlohmann::json>& fingerprints);

// A report entry back as a result, for the table, the counts and the
// plots: status, reason, model and what the report holds of the
// calibration. With 'for_plot', the scans are read and preprocessed again
// (cheap next to a fit) for the beams and the bound the plots draw.
NetworkSensorResult ResultFromEntry(const nlohmann::json& entry,
                                    const NetworkSensor& sensor, const Map& map,
                                    const CalibrationOptions& options,
                                    bool for_plot);

// "<out>.partial": a header line (config, map), then one JSON line per
// finished sensor ({"name", "entry"}), each appended, flushed and synced
// as it is written, so that a run killed outright loses at most the
// sensors in flight. Not thread-safe: callers serialise Append.
class ProgressFile {
 public:
  // Creates (truncates) the file; throws InputError when it cannot.
  ProgressFile(const std::string& out, const NetworkConfig& config);
  ~ProgressFile();
  ProgressFile(const ProgressFile&) = delete;
  ProgressFile& operator=(const ProgressFile&) = delete;

  void Append(const nlohmann::json& entry);
  // Closes and deletes it: the report now holds all it held.
  void Remove();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

// A network run as `lrfcal network` makes it, as a library call: the
// fingerprints of every sensor's inputs, --resume's kept sensors, the
// progress file that a run killed outright leaves for the next, the
// calibrations (CalibrateNetwork), and the report.
struct NetworkJobOptions {
  // The JSON report to write, with its progress file (ProgressPath) while
  // the run lasts; empty: neither.
  std::string out_path;
  // Keep the sensors that 'out_path' (or its progress file) already has,
  // finished and with unchanged inputs, and run the rest. Needs out_path.
  bool resume = false;
  // Kept sensors get back the beams and the bound that plots draw.
  bool for_plots = false;
  int num_threads = 0;  // in all (0: every core)
  // As NetworkOptions': sensors done, and whether to stop starting more.
  std::function<void(int, int)> progress;
  std::function<bool()> cancelled;
  // Told what --resume keeps and why the rest rerun, before any runs.
  std::function<void(const std::string&)> note;
};
// Runs 'config' on 'map', whose file had 'map_digest' (FileDigest) when it
// was read. Throws InputError as LoadResume does (a report of another
// network) and when a file cannot be written.
NetworkResult RunNetworkJob(const NetworkConfig& config, const Map& map,
                            const std::string& map_digest,
                            const NetworkJobOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_APPS_NETWORK_RESUME_H_
