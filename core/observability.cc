#include "core/observability.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/internal/statistics.h"
#include "core/simulator.h"

namespace lrfcal {

namespace {

// One beam's range derivative about the pose, 'g' (d range / d (x, y,
// theta)), and its variance, from the range to the wall it hits along world
// direction 'u', averaged over 'returns' returns; false when it hits no
// wall in range, grazes it, or (when 'wall_reflectivity' is positive) would
// not be detected.
bool BeamGradient(const Map& map, const Pose2& T_map_sensor,
                  const SensorModel& model, double beam_angle, int returns,
                  double wall_reflectivity, Eigen::Vector3d* g,
                  double* variance, double* range) {
  const double phi = T_map_sensor.theta() + beam_angle;
  const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
  const RayHit hit = CastRay(map, T_map_sensor.translation(), u);
  if (hit.segment < 0 || hit.range_m < model.min_range_m ||
      hit.range_m > model.max_range_m) {
    return false;
  }
  // The drawn wall's normal where the beam ends (a curve's, not its
  // chord's: Map::NormalAt), at the hit's parameter along the segment.
  const Eigen::Vector2d end = T_map_sensor.translation() + hit.range_m * u;
  const Eigen::Vector2d n = map.NormalAt(
      hit.segment, ClosestPointOnSegment(map.segments()[hit.segment], end).t);
  const double nu = n.dot(u);
  if (std::abs(nu) < 1e-9) return false;  // grazing: no range to speak of
  if (wall_reflectivity > 0.0 &&
      !Detected(model, hit.range_m, std::abs(nu), wall_reflectivity)) {
    return false;
  }
  const Eigen::Vector2d u_turned(-u.y(), u.x());
  g->head<2>() = -n / nu;
  (*g)(2) = -hit.range_m * n.dot(u_turned) / nu;
  // The beam's angular jitter moves its range by dr/dphi = g(2) times the
  // jitter: the range's variance is the sum, averaged over the returns.
  *variance = (model.std_m * model.std_m +
               std::pow((*g)(2) * model.angular_std_rad, 2)) /
              returns;
  *range = hit.range_m;
  return true;
}

// BeamGradient's information, g g^T / variance.
bool BeamInformation(const Map& map, const Pose2& T_map_sensor,
                     const SensorModel& model, double beam_angle, int returns,
                     double wall_reflectivity, Eigen::Matrix3d* information,
                     double* range) {
  Eigen::Vector3d g;
  double variance;
  if (!BeamGradient(map, T_map_sensor, model, beam_angle, returns,
                    wall_reflectivity, &g, &variance, range)) {
    return false;
  }
  *information = g * g.transpose() / variance;
  return true;
}

// The summed information of the beams, and their ranges.
Eigen::Matrix3d Information(const Map& map, const Pose2& T_map_sensor,
                            const SensorModel& model,
                            const std::vector<double>& angles_rad,
                            const std::vector<int>& returns,
                            double wall_reflectivity,
                            std::vector<double>* ranges) {
  CHECK_EQ(angles_rad.size(), returns.size());
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < angles_rad.size(); ++i) {
    CHECK_GE(returns[i], 1);
    Eigen::Matrix3d beam;
    double range;
    if (BeamInformation(map, T_map_sensor, model, angles_rad[i], returns[i],
                        wall_reflectivity, &beam, &range)) {
      information += beam;
      if (ranges != nullptr) ranges->push_back(range);
    }
  }
  return information;
}

// Every beam of the model, each averaged over 'num_sweeps'.
void ModelBeams(const SensorModel& model, int num_sweeps,
                std::vector<double>* angles, std::vector<int>* returns) {
  CHECK_GE(num_sweeps, 1);
  for (int i = 0; i < model.NumBeams(); ++i) {
    angles->push_back(model.BeamAngle(i));
    returns->push_back(num_sweeps);
  }
}

Observability Analyse(const Eigen::Matrix3d& information,
                      std::vector<double> ranges) {
  double median = 1.0;  // no beam on a wall: any length, nothing to scale
  if (!ranges.empty()) {
    median = std::max(internal::UpperMedianInPlace(&ranges), 1e-3);
  }
  Observability result = AnalyseInformation(information, median);
  result.beams_on_walls = static_cast<int>(ranges.size());
  return result;
}

}  // namespace

Eigen::Matrix3d RangeFisherInformation(const Map& map,
                                       const Pose2& T_map_sensor,
                                       const SensorModel& model,
                                       int num_sweeps) {
  std::vector<double> angles;
  std::vector<int> returns;
  ModelBeams(model, num_sweeps, &angles, &returns);
  return Information(map, T_map_sensor, model, angles, returns,
                     /*wall_reflectivity=*/0.0, nullptr);
}

Observability ObservabilityAt(const Map& map, const Pose2& T_map_sensor,
                              const SensorModel& model, int num_sweeps,
                              double wall_reflectivity) {
  CHECK_GT(wall_reflectivity, 0.0);
  std::vector<double> angles, ranges;
  std::vector<int> returns;
  ModelBeams(model, num_sweeps, &angles, &returns);
  const Eigen::Matrix3d information = Information(
      map, T_map_sensor, model, angles, returns, wall_reflectivity, &ranges);
  return Analyse(information, std::move(ranges));
}

Observability ObservabilityOfBeams(const Map& map, const Pose2& T_map_sensor,
                                   const SensorModel& model,
                                   const std::vector<double>& angles_rad,
                                   const std::vector<int>& returns) {
  std::vector<double> ranges;
  const Eigen::Matrix3d information =
      Information(map, T_map_sensor, model, angles_rad, returns,
                  /*wall_reflectivity=*/0.0, &ranges);
  return Analyse(information, std::move(ranges));
}

Eigen::MatrixXd RangeModelInformation(const Map& map, const Pose2& T_map_sensor,
                                      const SensorModel& model,
                                      const std::vector<double>& angles_rad,
                                      const std::vector<int>& returns,
                                      bool with_scale) {
  CHECK_EQ(angles_rad.size(), returns.size());
  const int n = with_scale ? 5 : 4;
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n, n);
  for (size_t i = 0; i < angles_rad.size(); ++i) {
    CHECK_GE(returns[i], 1);
    Eigen::Vector3d g;
    double variance, range;
    if (!BeamGradient(map, T_map_sensor, model, angles_rad[i], returns[i],
                      /*wall_reflectivity=*/0.0, &g, &variance, &range)) {
      continue;
    }
    // The range read is scale x the true range + bias.
    Eigen::VectorXd full(n);
    full.head<3>() = g;
    full(3) = 1.0;
    if (with_scale) full(4) = range;
    information += full * full.transpose() / variance;
  }
  return information;
}

Observability AnalyseInformation(const Eigen::Matrix3d& information,
                                 double length_m) {
  CHECK_GT(length_m, 0.0);
  Observability result;
  result.information = information;
  result.length_m = length_m;
  // In (x, y, L theta): the information about L theta is I_theta / L^2.
  Eigen::Matrix3d scale = Eigen::Matrix3d::Identity();
  scale(2, 2) = 1.0 / length_m;
  const Eigen::Matrix3d scaled = scale * information * scale;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scaled);
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  result.weakest = eigen.eigenvectors().col(0);
  // A sign that does not flip between runs: largest component positive.
  int largest = 0;
  result.weakest.cwiseAbs().maxCoeff(&largest);
  if (result.weakest(largest) < 0.0) result.weakest = -result.weakest;
  result.degenerate =
      !(values(2) > 0.0) || values(0) < kRelativeInformationFloor * values(2);
  const double inf = std::numeric_limits<double>::infinity();
  if (!(values(2) > 0.0)) {
    result.bound = Eigen::Matrix3d::Constant(inf);
    result.bound_std = {inf, inf, inf};
    return result;
  }
  // Invert on the observable subspace; unobservable directions get an
  // infinite std rather than a number made of round-off.
  Eigen::Matrix3d inverse_scaled = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (values(k) >= kRelativeInformationFloor * values(2)) {
      inverse_scaled += eigen.eigenvectors().col(k) *
                        eigen.eigenvectors().col(k).transpose() / values(k);
    }
  }
  result.bound = scale * inverse_scaled * scale;
  result.bound_std = {std::sqrt(result.bound(0, 0)),
                      std::sqrt(result.bound(1, 1)),
                      std::sqrt(result.bound(2, 2))};
  if (result.degenerate) {
    // Infinite along the unobservable direction: every component it has.
    const Eigen::Vector3d w = result.weakest;
    if (std::abs(w(0)) > 1e-6) result.bound_std.x_m = inf;
    if (std::abs(w(1)) > 1e-6) result.bound_std.y_m = inf;
    if (std::abs(w(2)) > 1e-6) result.bound_std.theta_rad = inf;
  }
  return result;
}

std::vector<std::string> UnknownComponents(const Observability& o) {
  std::vector<std::string> unknown;
  if (!std::isfinite(o.bound_std.x_m)) unknown.push_back("x");
  if (!std::isfinite(o.bound_std.y_m)) unknown.push_back("y");
  if (!std::isfinite(o.bound_std.theta_rad)) unknown.push_back("theta_deg");
  return unknown;
}

}  // namespace lrfcal
