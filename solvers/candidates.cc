#include "solvers/candidates.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <tuple>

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

double TruncatedMeanSquaredError(
    const std::vector<Eigen::Vector2d>& points_sensor,
    const Pose2& T_map_sensor, const MapIndex& index, double truncation_m) {
  CHECK_GT(truncation_m, 0.0);
  if (points_sensor.empty()) return 0.0;
  const Eigen::Matrix2d rotation = T_map_sensor.rotation();
  const double cap = truncation_m * truncation_m;
  double sum = 0.0;
  for (const Eigen::Vector2d& p : points_sensor) {
    const Eigen::Vector2d q = rotation * p + T_map_sensor.translation();
    sum += std::min(cap, std::pow(index.NearestOnSegments(q).distance, 2));
  }
  return sum / points_sensor.size();
}

}  // namespace lrfcal
