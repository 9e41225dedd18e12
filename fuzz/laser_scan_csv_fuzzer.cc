// Fuzzes ParseLaserScanCsv, the ROS LaserScan CSV reader
// (core/laser_scan_csv.h): the bytes are the file.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/internal/laser_scan_csv.h"
#include "core/scan.h"
#include "fuzz/fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lrfcal::fuzz::RunReader([&] {
    std::istringstream in(
        std::string(reinterpret_cast<const char*>(data), size));
    lrfcal::fuzz::ExpectValidScans(lrfcal::ParseLaserScanCsv(in, "fuzz.csv"));
  });
}
