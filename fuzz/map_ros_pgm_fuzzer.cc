// Fuzzes the ROS map image reader and WallsFromGrid (core/map_ros.h): the
// bytes are the image (PGM or PNG, told by its first bytes) of a fixed
// map_server YAML. The reader has no
// parse-from-memory entry point for the image, so the bytes go through a
// scratch file.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/map_ros.h"
#include "fuzz/fuzz_checks.h"

namespace {

constexpr char kYaml[] =
    "image: fuzz.pgm\n"
    "resolution: 0.25\n"
    "origin: [-0.125, -0.125, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string image = lrfcal::fuzz::WriteScratchFile(
      "fuzz.pgm", std::string(reinterpret_cast<const char*>(data), size));
  const std::string yaml_path = image.substr(0, image.rfind('/')) + "/map.yaml";
  return lrfcal::fuzz::RunReader([&] {
    std::istringstream in(kYaml);
    std::vector<std::string> warnings;
    lrfcal::fuzz::ExpectValidMap(lrfcal::ParseRosMap(in, yaml_path, &warnings));
  });
}
