// Fuzzes ParseRosMap's YAML (core/map_ros.h): the bytes are the map_server
// YAML file, read from a scratch folder that holds a small valid image as
// plan.pgm (the name tests/data/plan.yaml, a seed, gives). The image format
// itself is map_ros_pgm_fuzzer's.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/internal/map_ros.h"
#include "core/map.h"
#include "fuzz/fuzz_checks.h"

namespace {

// A 4 x 3 text PGM: an L of black (occupied) cells.
constexpr char kImage[] =
    "P2\n4 3\n255\n"
    "0 255 255 255\n"
    "0 255 255 255\n"
    "0 0 0 0\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The image path is the YAML's: with a '/' (or a '\' escape making one) it
  // could name any file of the machine, /dev/urandom included, which would
  // be reading the machine rather than fuzzing the reader.
  if (text.find_first_of("/\\") != std::string::npos) return 0;
  static const std::string image =
      lrfcal::fuzz::WriteScratchFile("plan.pgm", kImage);
  const std::string yaml_path = image.substr(0, image.rfind('/')) + "/map.yaml";
  return lrfcal::fuzz::RunReader([&] {
    std::istringstream in(text);
    std::vector<std::string> warnings;
    lrfcal::fuzz::ExpectValidMap(lrfcal::ParseRosMap(in, yaml_path, &warnings));
  });
}
