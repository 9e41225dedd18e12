#ifndef LRFCAL_FUZZ_FUZZ_CHECKS_H_
#define LRFCAL_FUZZ_FUZZ_CHECKS_H_

// The contract every reader's fuzz target checks: a reader either returns
// what its header promises or throws lrfcal::InputError. Anything else (another
// exception, a CHECK, a sanitizer report, a NaN where a finite value is
// promised) is a bug, and aborts so that libFuzzer (or fuzz_replay_main.cc)
// reports it with the input.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <tuple>

#include "core/error.h"
#include "core/internal/wall_builder.h"
#include "core/map.h"
#include "core/scan.h"

namespace lrfcal {
namespace fuzz {

// Aborts with 'what' when 'condition' is false. Not glog's CHECK: it must hold
// in the fuzzers' release builds as well.
#define LRFCAL_FUZZ_EXPECT(condition, what)                            \
  do {                                                                 \
    if (!(condition)) {                                                \
      std::fprintf(stderr, "%s:%d: reader contract broken: %s (%s)\n", \
                   __FILE__, __LINE__, what, #condition);              \
      std::abort();                                                    \
    }                                                                  \
  } while (0)

// Runs 'read' on one input; an InputError is the expected rejection of a bad
// input (printed when LRFCAL_FUZZ_VERBOSE is set, to see what a seed
// reaches), every other exception aborts naming it.
template <typename Read>
int RunReader(Read&& read) {
  static const bool verbose = std::getenv("LRFCAL_FUZZ_VERBOSE") != nullptr;
  try {
    read();
    if (verbose) std::fprintf(stderr, "  read\n");
  } catch (const InputError& e) {
    if (verbose) std::fprintf(stderr, "  rejected: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reader threw a non-InputError exception: %s\n",
                 e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "reader threw a non-std::exception\n");
    std::abort();
  }
  return 0;
}

// What every map reader promises (core/map.h): walls with finite end points
// within internal::kMaxCoordinateM and spanning at most kMaxExtentM, of
// positive length, none twice (in either direction), and at least one.
inline void ExpectValidMap(const Map& map) {
  LRFCAL_FUZZ_EXPECT(!map.empty(), "a map with no walls was returned");
  std::set<std::tuple<double, double, double, double>> seen;
  for (const Segment& s : map.segments()) {
    LRFCAL_FUZZ_EXPECT(s.a.allFinite() && s.b.allFinite(), "non-finite wall");
    LRFCAL_FUZZ_EXPECT(
        s.a.cwiseAbs().maxCoeff() <= internal::kMaxCoordinateM &&
            s.b.cwiseAbs().maxCoeff() <= internal::kMaxCoordinateM,
        "wall beyond 1e8 m");
    LRFCAL_FUZZ_EXPECT(s.Length() > 0.0, "zero-length wall");
    LRFCAL_FUZZ_EXPECT(
        seen.insert({s.a.x(), s.a.y(), s.b.x(), s.b.y()}).second &&
            !seen.count({s.b.x(), s.b.y(), s.a.x(), s.a.y()}),
        "duplicate wall");
  }
  const Bounds bounds = map.bounds();
  LRFCAL_FUZZ_EXPECT(
      (bounds.max - bounds.min).maxCoeff() <= internal::kMaxExtentM,
      "walls spanning over 1e6 m");
  LRFCAL_FUZZ_EXPECT(bounds.min.allFinite() && bounds.max.allFinite(),
                     "non-finite bounds");
}

// What every scan reader promises (core/scan.h): at least one sweep, every
// sweep with the beams of sweep 0, finite angles strictly increasing within
// +-2 pi (+ slack), every range NaN (no return) or finite and positive (at
// most 100 km).
inline void ExpectValidScans(const Scans& scans) {
  LRFCAL_FUZZ_EXPECT(!scans.empty(), "no sweeps were returned");
  const Scan& first = scans.front();
  LRFCAL_FUZZ_EXPECT(first.size() > 0, "a sweep with no beams");
  for (const Scan& scan : scans) {
    LRFCAL_FUZZ_EXPECT(scan.angles_rad.size() == scan.ranges_m.size(),
                       "angles and ranges differ in number");
    LRFCAL_FUZZ_EXPECT(scan.size() == first.size(),
                       "sweeps with different beam counts");
    for (size_t i = 0; i < scan.size(); ++i) {
      const double angle = scan.angles_rad[i];
      LRFCAL_FUZZ_EXPECT(std::isfinite(angle), "non-finite beam angle");
      // A start within +-2 pi and a span within a full turn.
      LRFCAL_FUZZ_EXPECT(std::abs(angle) <= 4.0 * M_PI + 1e-5,
                         "beam angle beyond two turns");
      LRFCAL_FUZZ_EXPECT(i == 0 || angle > scan.angles_rad[i - 1],
                         "beam angles not strictly increasing");
      LRFCAL_FUZZ_EXPECT(std::abs(angle - first.angles_rad[i]) <= 1e-9,
                         "a sweep's beam angles differ from sweep 0's");
      const double range = scan.ranges_m[i];
      LRFCAL_FUZZ_EXPECT(std::isnan(range) || (std::isfinite(range) &&
                                               range > 0.0 && range <= 1e5),
                         "range neither NaN nor in (0, 1e5] m");
    }
  }
}

// Writes 'bytes' to the file 'name' in a folder of this process's own (made
// once, removed at exit) and returns its path. For the ROS map reader, whose
// YAML names an image file.
inline std::string WriteScratchFile(const std::string& name,
                                    const std::string& bytes) {
  namespace fs = std::filesystem;
  // Never freed: the exit handler needs it after static destructors ran.
  static const std::string* folder = nullptr;
  if (folder == nullptr) {
    // In memory when there is /dev/shm (and no TMPDIR): writing a file per
    // input to disk made map_ros_pgm_fuzzer 3 times slower.
    const fs::path base =
        std::getenv("TMPDIR") == nullptr && fs::is_directory("/dev/shm")
            ? fs::path("/dev/shm")
            : fs::temp_directory_path();
    std::string pattern = (base / "lrfcal_fuzz_XXXXXX").string();
    LRFCAL_FUZZ_EXPECT(mkdtemp(pattern.data()) != nullptr,
                       "cannot make a scratch folder");
    folder = new std::string(pattern);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(*folder, ignored);
    });
  }
  const fs::path path = fs::path(*folder) / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  LRFCAL_FUZZ_EXPECT(out.good(), "cannot write a scratch file");
  return path.string();
}

}  // namespace fuzz
}  // namespace lrfcal

#endif  // LRFCAL_FUZZ_FUZZ_CHECKS_H_
