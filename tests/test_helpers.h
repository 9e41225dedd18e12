#ifndef LRFCAL_TESTS_TEST_HELPERS_H_
#define LRFCAL_TESTS_TEST_HELPERS_H_

// Shared by the tests: a pose comparison, an InputError expectation and a
// small synthetic map.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/internal/preprocess.h"
#include "core/map.h"
#include "core/pose2.h"
#include "core/simulator.h"

namespace lrfcal {
namespace test {

// Success when 'actual' is within 'position_tolerance_m' and
// 'heading_tolerance_rad' (wrapped) of 'expected'. Use as
// EXPECT_TRUE(PosesNear(...)); the failure message prints both poses.
inline ::testing::AssertionResult PosesNear(const Pose2& expected,
                                            const Pose2& actual,
                                            double position_tolerance_m,
                                            double heading_tolerance_rad) {
  const PoseError error = ComparePoses(expected, actual);
  if (error.position_m <= position_tolerance_m &&
      error.heading_rad <= heading_tolerance_rad) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "expected " << expected.ToString() << ", got " << actual.ToString()
         << ": position error " << error.position_m << " m (tolerance "
         << position_tolerance_m << "), heading error " << error.heading_rad
         << " rad (tolerance " << heading_tolerance_rad << ")";
}

// Success when 'run' throws lrfcal::InputError whose what() contains every
// one of 'fragments'.
inline ::testing::AssertionResult ThrowsInputError(
    const std::function<void()>& run,
    std::initializer_list<std::string> fragments) {
  try {
    run();
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& fragment : fragments) {
      if (what.find(fragment) == std::string::npos) {
        return ::testing::AssertionFailure()
               << "InputError \"" << what << "\" does not contain \""
               << fragment << "\"";
      }
    }
    return ::testing::AssertionSuccess() << "threw \"" << what << "\"";
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "threw another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

// Success when 'actual' has the walls of 'expected', each within
// 'tolerance_m' at both ends, in any order and either direction.
inline ::testing::AssertionResult SameWalls(const Map& expected,
                                            const Map& actual,
                                            double tolerance_m) {
  const std::vector<Segment>& want = expected.segments();
  const std::vector<Segment>& got = actual.segments();
  if (want.size() != got.size()) {
    return ::testing::AssertionFailure()
           << "expected " << want.size() << " walls, got " << got.size();
  }
  std::vector<bool> used(got.size(), false);
  for (const Segment& w : want) {
    bool found = false;
    for (size_t i = 0; i < got.size() && !found; ++i) {
      const Segment& g = got[i];
      const bool same = (g.a - w.a).norm() <= tolerance_m &&
                        (g.b - w.b).norm() <= tolerance_m;
      const bool flipped = (g.a - w.b).norm() <= tolerance_m &&
                           (g.b - w.a).norm() <= tolerance_m;
      if (!used[i] && (same || flipped)) used[i] = found = true;
    }
    if (!found) {
      return ::testing::AssertionFailure()
             << "no wall (" << w.a.x() << ", " << w.a.y() << ") - (" << w.b.x()
             << ", " << w.b.y() << ") in the map read";
    }
  }
  return ::testing::AssertionSuccess();
}

// Range values compare equal, NaN (an invalid return) equal to NaN.
inline bool SameRange(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

// A closed 12 x 8 m room, corners (0, 0) and (12, 8), with a notch that
// breaks its symmetry: a 1 m deep recess in the top wall between x = 7 and
// x = 9, and a free-standing diagonal wall inside.
// The end points (sensor frame) of one simulated sim180 sweep of 'map' from
// 'truth', preprocessed as Calibrate does.
inline std::vector<Eigen::Vector2d> SweepPoints(const Map& map,
                                                const Pose2& truth,
                                                uint64_t seed) {
  SimulatorOptions sim;
  sim.seed = seed;
  const SensorModel model = SensorModel::Sim180();
  return Preprocess(Simulate(map, truth, model, sim), model,
                    PreprocessOptions())
      .Points();
}

inline Map RoomMap() {
  auto wall = [](double x1, double y1, double x2, double y2) {
    return Segment{Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)};
  };
  return Map({
      wall(0, 0, 12, 0),
      wall(12, 0, 12, 8),
      wall(12, 8, 9, 8),
      wall(9, 8, 9, 9),
      wall(9, 9, 7, 9),
      wall(7, 9, 7, 8),
      wall(7, 8, 0, 8),
      wall(0, 8, 0, 0),
      wall(2, 5, 4, 6.5),
  });
}

}  // namespace test
}  // namespace lrfcal

#endif  // LRFCAL_TESTS_TEST_HELPERS_H_
