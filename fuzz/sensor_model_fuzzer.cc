// Fuzzes ParseSensorModel, the sensor model YAML reader
// (core/sensor_model.h): the bytes are the file. A model read must be
// within the bounds the header lists, and usable: its beams and
// reflectivity curve evaluate to finite values.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/pose2.h"
#include "core/sensor_model.h"
#include "fuzz/fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lrfcal::fuzz::RunReader([&] {
    std::istringstream in(
        std::string(reinterpret_cast<const char*>(data), size));
    const lrfcal::SensorModel m = lrfcal::ParseSensorModel(in, "fuzz.yaml");
    std::string error;
    LRFCAL_FUZZ_EXPECT(m.IsValid(&error), "an invalid model was returned");
    LRFCAL_FUZZ_EXPECT(!m.name.empty(), "empty name");
    LRFCAL_FUZZ_EXPECT(m.fov_rad > 0.0 && m.fov_rad <= 2.0 * M_PI + 1e-12,
                       "fov outside (0, 360] degrees");
    LRFCAL_FUZZ_EXPECT(m.std_m > 0.0 && m.std_m <= 10.0,
                       "std_m outside (0, 10]");
    LRFCAL_FUZZ_EXPECT(m.max_range_m <= 1e5, "max_range_m beyond 1e5");
    LRFCAL_FUZZ_EXPECT(
        m.linear_resolution_m >= 0.0 && m.linear_resolution_m <= 1.0,
        "linear_resolution_m outside [0, 1]");
    LRFCAL_FUZZ_EXPECT(
        m.angular_std_rad >= 0.0 && m.angular_std_rad <= lrfcal::DegToRad(10.0),
        "angular_std_deg outside [0, 10]");
    // 360 degrees at 0.001 degrees: 360001 beams at most.
    const int beams = m.NumBeams();
    LRFCAL_FUZZ_EXPECT(beams >= 1 && beams <= 360001, "beam count");
    LRFCAL_FUZZ_EXPECT(
        std::isfinite(m.BeamAngle(0)) && std::isfinite(m.BeamAngle(beams - 1)),
        "non-finite beam angle");
    LRFCAL_FUZZ_EXPECT(std::abs(m.BeamAngle(0)) <= 0.5 * m.fov_rad + 1e-9,
                       "first beam outside the field of view");
    for (const auto& [range_m, reflectivity] : m.reflectivity_curve) {
      LRFCAL_FUZZ_EXPECT(std::isfinite(range_m) && range_m >= 0.0 &&
                             reflectivity >= 0.0 && reflectivity <= 1.0,
                         "reflectivity curve entry out of bounds");
    }
    for (double range_m : {0.0, 0.5 * m.max_range_m, m.max_range_m, 1e6}) {
      const double q = m.MinReflectivity(range_m);
      LRFCAL_FUZZ_EXPECT(q >= 0.0 && q <= 1.0,
                         "minimum reflectivity outside [0, 1]");
    }
  });
}
