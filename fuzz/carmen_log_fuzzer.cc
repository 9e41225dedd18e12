// Fuzzes ParseCarmenLog (core/carmen_log.h): the bytes are the log, read with
// the default options and with each message chosen (which skips the other
// kind) and a no-return threshold or field of view of the caller's.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/internal/carmen_log.h"
#include "core/scan.h"
#include "fuzz/fuzz_checks.h"

namespace {

void ExpectValidLog(const lrfcal::CarmenLog& log,
                    const lrfcal::CarmenOptions& options) {
  lrfcal::fuzz::ExpectValidScans(log.scans);
  const size_t n = log.scans.size();
  LRFCAL_FUZZ_EXPECT(log.laser_poses.size() == n &&
                         log.timestamps_s.size() == n && log.lines.size() == n,
                     "per-sweep lists of different lengths");
  for (size_t k = 0; k < n; ++k) {
    const lrfcal::Pose2& pose = log.laser_poses[k];
    LRFCAL_FUZZ_EXPECT(std::isfinite(pose.x()) && std::isfinite(pose.y()) &&
                           std::isfinite(pose.theta()),
                       "non-finite laser pose");
    LRFCAL_FUZZ_EXPECT(std::isfinite(log.timestamps_s[k]),
                       "non-finite timestamp");
    LRFCAL_FUZZ_EXPECT(k == 0 || log.lines[k] > log.lines[k - 1],
                       "sweep lines not increasing");
  }
  LRFCAL_FUZZ_EXPECT(log.message == "FLASER" || log.message == "ROBOTLASER1",
                     "unknown message");
  LRFCAL_FUZZ_EXPECT(options.message.empty() || log.message == options.message,
                     "a message other than the one chosen");
  LRFCAL_FUZZ_EXPECT(log.max_range_m > 0.0, "no-return threshold not positive");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  lrfcal::CarmenOptions defaults;
  lrfcal::CarmenOptions flaser;
  flaser.message = "FLASER";
  flaser.flaser_fov_deg = 360.0;
  lrfcal::CarmenOptions robot_laser;
  robot_laser.message = "ROBOTLASER1";
  robot_laser.max_range_m = 10.0;
  for (const lrfcal::CarmenOptions* options :
       {&defaults, &flaser, &robot_laser}) {
    lrfcal::fuzz::RunReader([&] {
      std::istringstream in(text);
      ExpectValidLog(lrfcal::ParseCarmenLog(in, "fuzz.log", *options),
                     *options);
    });
  }
  return 0;
}
