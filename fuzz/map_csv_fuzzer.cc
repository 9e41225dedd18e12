// Fuzzes ParseMap, the CSV map reader (core/map.h): the bytes are the file.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/map.h"
#include "fuzz/fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lrfcal::fuzz::RunReader([&] {
    std::istringstream in(
        std::string(reinterpret_cast<const char*>(data), size));
    std::vector<std::string> warnings;
    lrfcal::fuzz::ExpectValidMap(lrfcal::ParseMap(in, "fuzz.csv", &warnings));
  });
}
