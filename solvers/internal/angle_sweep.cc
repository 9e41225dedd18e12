#include "solvers/internal/angle_sweep.h"

#include <glog/logging.h>

#include <cmath>

namespace lrfcal {

bool AngleSweepOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (num_headings < 1) return fail("num_headings must be >= 1");
  if (max_candidates < 1) return fail("max_candidates must be >= 1");
  if (num_threads < 0) return fail("num_threads must be >= 0");
  if (!(truncation_m > 0.0)) return fail("truncation_m must be positive");
  return icp.IsValid(error);
}

std::vector<Candidate> SweepHeadings(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const Eigen::Vector2d& position, const AngleSweepOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  std::vector<Pose2> starts;
  for (int k = 0; k < options.num_headings; ++k) {
    starts.emplace_back(position, 2.0 * M_PI * k / options.num_headings);
  }
  return SelectDistinct(
      AlignIcpFromEach(points_sensor, index, starts, options.icp,
                       options.icp_points, options.truncation_m,
                       options.num_threads, "sweep"),
      options.max_candidates, Separation());
}

}  // namespace lrfcal
