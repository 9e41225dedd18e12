// Fuzzes `lrfcal network`'s inputs but the files its config names: the
// config YAML (apps/network_config.h), and the report and progress file
// --resume reads back (apps/network_resume.h). The bytes are the config,
// then optionally a line "%%report" and the report, then optionally a line
// "%%progress" and the progress file ('%' opens no line of a config: YAML
// takes it for a directive). Sensor i's fingerprint is the number i, so
// that an entry can match it, and its model the built-in sim180, so that
// no file of the machine is read. Contract: ParseNetworkConfig and
// ReadResume return or throw InputError; every entry they keep reads back
// (ResultFromEntry) with a final status, and the report written of them
// dumps.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/network_config.h"
#include "apps/network_report.h"
#include "apps/network_resume.h"
#include "core/map.h"
#include "core/pose2.h"
#include "core/sensor_model.h"
#include "fuzz/fuzz_checks.h"

namespace {

// The text of 'input' after the line 'marker' up to the next marker line
// (or the end); nullopt without it. 'input' keeps what comes before.
std::optional<std::string> CutSection(std::string* input,
                                      const std::string& marker) {
  const std::string line = "\n" + marker + "\n";
  const size_t at = input->find(line);
  if (at == std::string::npos) return std::nullopt;
  std::string section = input->substr(at + line.size());
  input->resize(at + 1);
  const size_t next = section.find("\n%%");
  if (next != std::string::npos) section.resize(next + 1);
  return section;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string config_text(reinterpret_cast<const char*>(data), size);
  const std::optional<std::string> progress_text =
      CutSection(&config_text, "%%progress");
  const std::optional<std::string> report_text =
      CutSection(&config_text, "%%report");
  return lrfcal::fuzz::RunReader([&] {
    std::istringstream in(config_text);
    lrfcal::NetworkConfig config = lrfcal::ParseNetworkConfig(in, "net.yaml");
    const size_t n = config.sensors.size();
    LRFCAL_FUZZ_EXPECT(n > 0 && config.sensor_lines.size() == n,
                       "a config of no sensor, or lines not one a sensor");
    std::vector<nlohmann::json> fingerprints;
    for (size_t i = 0; i < n; ++i) {
      fingerprints.push_back(static_cast<int>(i));
      config.sensors[i].model = lrfcal::SensorModel::Sim180();
      const lrfcal::InitialGuess& g = config.sensors[i].guess;
      // The reader bounds, not wraps, a heading (as --theta_deg): 540
      // degrees is kept as 3 pi.
      LRFCAL_FUZZ_EXPECT(
          (!g.x || std::abs(*g.x) <= lrfcal::internal::kMaxCoordinateM) &&
              (!g.y || std::abs(*g.y) <= lrfcal::internal::kMaxCoordinateM) &&
              (!g.theta_rad || std::abs(lrfcal::RadToDeg(*g.theta_rad)) <=
                                   lrfcal::kMaxHeadingDeg),
          "a guess not finite or beyond the maps' coordinates, or a heading "
          "beyond kMaxHeadingDeg");
    }
    std::istringstream report(report_text.value_or(""));
    std::istringstream progress(progress_text.value_or(""));
    const lrfcal::ResumeState state = lrfcal::ReadResume(
        config, fingerprints, report_text ? &report : nullptr, "report.json",
        progress_text ? &progress : nullptr, "report.json.partial");
    LRFCAL_FUZZ_EXPECT(state.kept.size() == n && state.why_rerun.size() == n,
                       "not one verdict a sensor");
    if (std::getenv("LRFCAL_FUZZ_VERBOSE") != nullptr) {
      for (size_t i = 0; i < n; ++i) {
        std::fprintf(
            stderr, "  %s: %s\n", config.sensors[i].name.c_str(),
            state.kept[i].is_null() ? state.why_rerun[i].c_str() : "kept");
      }
    }
    const lrfcal::Map map;  // unused without the plots
    lrfcal::NetworkResult result;
    result.sensors.resize(n);
    for (size_t i = 0; i < n; ++i) {
      result.sensors[i].name = config.sensors[i].name;
      if (state.kept[i].is_null()) {
        LRFCAL_FUZZ_EXPECT(!state.why_rerun[i].empty(), "a rerun without why");
        continue;
      }
      result.sensors[i] = lrfcal::ResultFromEntry(
          state.kept[i], config.sensors[i], map, config.options, false);
      LRFCAL_FUZZ_EXPECT(
          result.sensors[i].status != lrfcal::SensorStatus::kNotRun &&
              result.sensors[i].name == config.sensors[i].name,
          "a kept entry not final, or of another sensor");
    }
    const std::string written = lrfcal::DumpJson(
        lrfcal::ResumedNetworkReport(config, result, state, fingerprints), 2);
    LRFCAL_FUZZ_EXPECT(!written.empty(), "an empty report");
    LRFCAL_FUZZ_EXPECT(!lrfcal::NetworkSummaryTable(result).empty(),
                       "an empty table");
  });
}
