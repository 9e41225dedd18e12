#include "solvers/internal/candidates.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/simulator.h"

namespace lrfcal {

std::vector<Candidate> SelectDistinct(std::vector<Candidate> candidates,
                                      int max_count,
                                      const Separation& separation) {
  CHECK_GE(max_count, 0);
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) {
              return std::make_tuple(a.score, a.pose.x(), a.pose.y(),
                                     a.pose.theta()) <
                     std::make_tuple(b.score, b.pose.x(), b.pose.y(),
                                     b.pose.theta());
            });
  std::vector<Candidate> kept;
  for (const Candidate& c : candidates) {
    if (static_cast<int>(kept.size()) >= max_count) break;
    const bool duplicate =
        std::any_of(kept.begin(), kept.end(), [&](const Candidate& k) {
          const PoseError e = ComparePoses(k.pose, c.pose);
          return e.position_m < separation.position_m &&
                 e.heading_rad < separation.heading_rad;
        });
    if (!duplicate) kept.push_back(c);
  }
  return kept;
}

std::vector<Eigen::Vector2d> Subsample(
    const std::vector<Eigen::Vector2d>& points, int max_count) {
  if (max_count <= 0 || static_cast<int>(points.size()) <= max_count)
    return points;
  // Evenly spaced fractional positions, so that exactly 'max_count' remain.
  std::vector<Eigen::Vector2d> kept(max_count);
  for (int k = 0; k < max_count; ++k) {
    kept[k] = points[static_cast<size_t>(k) * points.size() / max_count];
  }
  return kept;
}

TruncatedError TruncatedErrorStats(
    const std::vector<Eigen::Vector2d>& points_sensor,
    const Pose2& T_map_sensor, const MapIndex& index, double truncation_m,
    bool free_space, const std::vector<double>* explained_radius_m) {
  CHECK_GT(truncation_m, 0.0);
  CHECK(explained_radius_m == nullptr ||
        explained_radius_m->size() == points_sensor.size());
  TruncatedError result;
  const size_t n = points_sensor.size();
  if (n == 0) return result;
  const Eigen::Matrix2d rotation = T_map_sensor.rotation();
  const double cap = truncation_m * truncation_m;
  double sum = 0.0, sum_squares = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = points_sensor[i];
    const Eigen::Vector2d q = rotation * p + T_map_sensor.translation();
    const double distance = index.NearestOnSegments(q).distance;
    double e = std::min(cap, distance * distance);
    bool through = false;
    if (free_space) {
      const double range = p.norm();
      const RayHit hit =
          index.CastRay(T_map_sensor.translation(), (rotation * p) / range,
                        range - truncation_m);
      if (hit.segment >= 0 && hit.range_m < range - truncation_m) {
        e = cap;
        ++result.through_walls;
        through = true;
      }
    }
    if (explained_radius_m != nullptr && !through &&
        distance <= (*explained_radius_m)[i]) {
      ++result.explained;
    }
    sum += e;
    sum_squares += e * e;
  }
  result.mean = sum / n;
  if (n > 1) {
    const double variance =
        std::max(0.0, (sum_squares - sum * result.mean) / (n - 1));
    result.standard_error = std::sqrt(variance / n);
  }
  return result;
}

double TruncatedMeanSquaredError(
    const std::vector<Eigen::Vector2d>& points_sensor,
    const Pose2& T_map_sensor, const MapIndex& index, double truncation_m) {
  return TruncatedErrorStats(points_sensor, T_map_sensor, index, truncation_m)
      .mean;
}

}  // namespace lrfcal
