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

#include "core/internal/map_ros.h"
#include "core/map.h"
#include "fuzz/fuzz_checks.h"

namespace {

constexpr char kYaml[] =
    "image: fuzz.pgm\n"
    "resolution: 0.25\n"
    "origin: [-0.125, -0.125, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

// The most cells a PNG under test may claim: 2^20. A 4 kB input's deflate
// stream can unpack to 30 million cells (a valid map of 10,000 x 3,000),
// which the reader and WallsFromGrid handle in time and memory linear in the
// cells (2-6 s, 390 MB in Release; the bounds tests measure those), but
// which under ASan passes the runner's 10 s and 2 GB per input. Such inputs
// are big work, not bugs: skipped, so that the time goes to small inputs.
constexpr uint64_t kMaxFuzzedPngCells = uint64_t{1} << 20;

// The width times height a PNG's IHDR (bytes 16 to 23, big-endian) claims,
// or 0 when the bytes are too few to be a PNG.
uint64_t PngCells(const uint8_t* data, size_t size) {
  if (size < 24 || data[0] != 0x89 || data[1] != 'P') return 0;
  auto word = [&](size_t at) {
    return (uint64_t{data[at]} << 24) | (uint64_t{data[at + 1]} << 16) |
           (uint64_t{data[at + 2]} << 8) | data[at + 3];
  };
  return word(16) * word(20);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (PngCells(data, size) > kMaxFuzzedPngCells) return 0;
  const std::string image = lrfcal::fuzz::WriteScratchFile(
      "fuzz.pgm", std::string(reinterpret_cast<const char*>(data), size));
  const std::string yaml_path = image.substr(0, image.rfind('/')) + "/map.yaml";
  return lrfcal::fuzz::RunReader([&] {
    std::istringstream in(kYaml);
    std::vector<std::string> warnings;
    lrfcal::fuzz::ExpectValidMap(lrfcal::ParseRosMap(in, yaml_path, &warnings));
  });
}
