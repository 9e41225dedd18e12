#ifndef LRFCAL_TESTS_SOLVER_TEST_HELPERS_H_
#define LRFCAL_TESTS_SOLVER_TEST_HELPERS_H_

// Tolerances for the solver tests, derived from the sensor model and the
// map rather than picked by hand.

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"

namespace lrfcal {
namespace test {

// Standard deviations of a least-squares point-to-line pose fit of one
// sweep of 'model' at 'truth' on 'world', to first order: each beam i ends
// on a wall with normal n_i, its residual n_i . (R p_i + t - m_i) moves by
// (n_i . u_i) for a range error along its ray u_i, so with equal weights the
// covariance is the sandwich (A^T A)^-1 A^T diag(sigma^2 (n_i . u_i)^2) A
// (A^T A)^-1, A's rows d r_i / d(x, y, theta). Divide by sqrt(K) for K
// averaged sweeps.
struct PredictedStd {
  double position_m = 0.0;  // sqrt(var x + var y)
  double heading_rad = 0.0;
};

inline PredictedStd PredictPoseStd(const Map& world, const Pose2& truth,
                                   const SensorModel& model) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d meat = Eigen::Matrix3d::Zero();
  for (int i = 0; i < model.NumBeams(); ++i) {
    const double angle = truth.theta() + model.BeamAngle(i);
    const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
    const RayHit hit = CastRay(world, truth.translation(), u);
    if (hit.segment < 0 || hit.range_m > model.max_range_m) continue;
    const Segment& wall = world.segments()[hit.segment];
    const Eigen::Vector2d along = (wall.b - wall.a).normalized();
    const Eigen::Vector2d n(-along.y(), along.x());
    const Eigen::Vector2d lever = hit.range_m * u;  // q - t
    const Eigen::Vector3d a(n.x(), n.y(),
                            n.dot(Eigen::Vector2d(-lever.y(), lever.x())));
    ata += a * a.transpose();
    const double projected = model.std_m * n.dot(u);
    meat += projected * projected * a * a.transpose();
  }
  const Eigen::Matrix3d inverse = ata.inverse();
  const Eigen::Matrix3d covariance = inverse * meat * inverse;
  return {std::sqrt(covariance(0, 0) + covariance(1, 1)),
          std::sqrt(covariance(2, 2))};
}

// Scenario A's guess exactly at 'pose'.
inline InitialGuess GuessAt(const Pose2& pose) {
  InitialGuess guess;
  guess.x = pose.x();
  guess.y = pose.y();
  guess.theta_rad = pose.theta();
  return guess;
}

// 'map' with the four walls of an axis-aligned box of half sides 'half'
// around 'center' appended: a world with an object its map lacks.
inline Map WithBox(const Map& map, const Eigen::Vector2d& center,
                   const Eigen::Vector2d& half) {
  std::vector<Segment> walls = map.segments();
  const Eigen::Vector2d corners[] = {
      center + Eigen::Vector2d(-1, -1).cwiseProduct(half),
      center + Eigen::Vector2d(1, -1).cwiseProduct(half),
      center + Eigen::Vector2d(1, 1).cwiseProduct(half),
      center + Eigen::Vector2d(-1, 1).cwiseProduct(half)};
  for (int k = 0; k < 4; ++k)
    walls.push_back({corners[k], corners[(k + 1) % 4]});
  return Map(walls);
}

// The fraction of the beams of 'model' from 'pose' in 'world' that end on
// its walls from 'first_segment' on (of those that hit anything).
inline double FractionOfBeamsOn(const Map& world, int first_segment,
                                const Pose2& pose, const SensorModel& model) {
  int hits = 0, on = 0;
  for (int i = 0; i < model.NumBeams(); ++i) {
    const double angle = pose.theta() + model.BeamAngle(i);
    const RayHit hit =
        CastRay(world, pose.translation(),
                Eigen::Vector2d(std::cos(angle), std::sin(angle)));
    if (hit.segment < 0 || hit.range_m > model.max_range_m) continue;
    ++hits;
    on += hit.segment >= first_segment;
  }
  return hits > 0 ? static_cast<double>(on) / hits : 0.0;
}

}  // namespace test
}  // namespace lrfcal

#endif  // LRFCAL_TESTS_SOLVER_TEST_HELPERS_H_
