#include "solvers/internal/icp.h"

#include <glog/logging.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/internal/enum_names.h"
#include "core/internal/statistics.h"
#include "solvers/internal/parallel.h"
#include "solvers/internal/pose_fit.h"

namespace lrfcal {
namespace {

// Which of 'distances' an iteration of trimmed ICP keeps (see
// IcpOptions::trim_sigmas), the scale from those 'kept' so far, which is
// updated, and sets '*cut_out' to the cut. Returns the number kept.
// 'scratch' is the caller's, so that an iteration allocates nothing.
int TrimPairs(const std::vector<double>& distances, const IcpOptions& options,
              std::vector<char>* kept, std::vector<double>* scratch,
              double* cut_out) {
  std::vector<double>& previous = *scratch;
  previous.clear();
  for (size_t i = 0; i < distances.size(); ++i) {
    if ((*kept)[i]) previous.push_back(distances[i]);
  }
  if (previous.empty()) previous = distances;
  const double scale =
      std::max(options.sigma_m,
               internal::kMadToStd * internal::UpperMedianInPlace(&previous));
  const double cut = options.trim_sigmas * scale;
  *cut_out = cut;
  int count = 0;
  for (size_t i = 0; i < distances.size(); ++i) {
    (*kept)[i] = distances[i] <= cut;
    count += (*kept)[i];
  }
  return internal::KeepAtLeastHalf(distances, count, kept);
}

// One iteration's pairs, and the buffers ICP keeps across iterations so
// that an iteration allocates nothing.
struct IcpPairs {
  IcpPairs(size_t n, bool point_to_line)
      : moved(n),
        matched(n),
        distances(n),
        kept(n, 1),
        associations(n, -1),
        residuals(point_to_line ? n : 0) {
    scratch.reserve(n);
  }
  std::vector<Eigen::Vector2d> moved, matched;  // the end points, matches
  std::vector<Eigen::Vector2d> moved_kept, matched_kept;
  std::vector<double> distances, scratch;
  std::vector<char> kept;
  // Which map point (sampled) or wall (point to line) each pair has.
  std::vector<int> associations, previous_associations;
  std::vector<PoseResidual> residuals;  // point to line
};

// Moves every end point by 'pose' and pairs it with its match: the nearest
// sampled map point, or the closest point on a wall (with its residual to
// the wall, point to line).
void MatchPairs(const std::vector<Eigen::Vector2d>& points_sensor,
                const MapIndex& index, const Pose2& pose,
                const IcpOptions& options, bool point_to_line,
                IcpPairs* pairs) {
  const Eigen::Matrix2d rotation = pose.rotation();
  for (size_t i = 0; i < points_sensor.size(); ++i) {
    Eigen::Vector2d& moved = pairs->moved[i];
    Eigen::Vector2d& matched = pairs->matched[i];
    moved = rotation * points_sensor[i] + pose.translation();
    if (options.correspondence == Correspondence::kSampledPoint) {
      double squared_distance;
      CHECK(index.NearestNeighbor(moved, &pairs->associations[i],
                                  &squared_distance));
      matched = index.sampled().points[pairs->associations[i]];
    } else {
      const ClosestPoint closest = index.NearestOnSegments(moved);
      matched = closest.point;
      if (point_to_line) {
        pairs->residuals[i] =
            ResidualToWall(index.map(), points_sensor[i], closest);
        // The wall, and whether at its end, tell the pairs apart.
        pairs->associations[i] =
            2 * closest.segment + (closest.interior ? 1 : 0);
      }
    }
    pairs->distances[i] = (moved - matched).norm();
  }
}

// Point to line: the kept pairs' own least-squares pose (FitPose, a few
// Gauss-Newton steps with the pairs fixed). Its step is the sensor's own
// move, not a transform about the map's origin (whose translation grows
// with the distance from it). False when ICP stops.
bool PointToLineStep(const IcpOptions& options, int iteration, IcpPairs* pairs,
                     IcpResult* result) {
  for (size_t i = 0; i < pairs->residuals.size(); ++i) {
    pairs->residuals[i].weight = pairs->kept[i] ? 1.0 : 0.0;
  }
  const PoseFitResult fit =
      FitPose(pairs->residuals, result->pose, PoseFitOptions());
  if (!fit.usable) {
    result->stop_reason = "the pose fit failed: " + fit.message;
    return false;
  }
  const double step_m =
      (fit.pose.translation() - result->pose.translation()).norm();
  const double step_rad =
      std::abs(NormalizeAngle(fit.pose.theta() - result->pose.theta()));
  result->pose = fit.pose;
  result->path.push_back(result->pose);
  result->iterations = iteration + 1;
  if (step_m < options.min_step_m && step_rad < options.min_step_rad) {
    result->converged = true;
    result->stop_reason = "step below tolerance";
    return false;
  }
  return true;
}

// Point to point (the paper's Eq. 3): the rigid transform of the kept
// end points onto their matches, applied to the pose. False when ICP stops.
bool PointToPointStep(const IcpOptions& options, int iteration, IcpPairs* pairs,
                      IcpResult* result) {
  Pose2 step;
  if (result->inliers == static_cast<int>(pairs->moved.size())) {
    step = SolveRigidTransform(pairs->moved, pairs->matched);
  } else {
    pairs->moved_kept.clear();
    pairs->matched_kept.clear();
    for (size_t i = 0; i < pairs->moved.size(); ++i) {
      if (!pairs->kept[i]) continue;
      pairs->moved_kept.push_back(pairs->moved[i]);
      pairs->matched_kept.push_back(pairs->matched[i]);
    }
    step = SolveRigidTransform(pairs->moved_kept, pairs->matched_kept);
  }
  result->pose = step * result->pose;
  result->path.push_back(result->pose);
  result->iterations = iteration + 1;
  if (step.translation().norm() < options.min_step_m &&
      std::abs(step.theta()) < options.min_step_rad) {
    result->converged = true;
    result->stop_reason = "step below tolerance";
    return false;
  }
  return true;
}

}  // namespace

bool IcpOptions::IsValid(std::string* error) const {
  if (max_iterations < 1) {
    if (error != nullptr) *error = "max_iterations must be >= 1";
    return false;
  }
  if (!(min_step_m >= 0.0 && min_step_rad >= 0.0)) {
    if (error != nullptr) *error = "minimum steps must be >= 0";
    return false;
  }
  if (!(trim_sigmas >= 0.0 && sigma_m >= 0.0)) {
    if (error != nullptr) *error = "trim_sigmas and sigma_m must be >= 0";
    return false;
  }
  return true;
}

// "svd" is point to point's other name (the paper solves it by SVD); a
// value's name is its first.
constexpr internal::NamedValue<IcpMetric> kIcpMetricNames[] = {
    {IcpMetric::kPointToPoint, "point_to_point"},
    {IcpMetric::kPointToPoint, "svd"},
    {IcpMetric::kPointToLine, "point_to_line"}};

const char* IcpMetricName(IcpMetric metric) {
  return internal::NameIn(kIcpMetricNames, metric);
}

bool ParseIcpMetric(const std::string& text, IcpMetric* metric) {
  return internal::ValueIn(kIcpMetricNames, text, metric);
}

std::string IcpMetricNames() { return internal::NamesIn(kIcpMetricNames); }

IcpOptions SearchIcpOptions() {
  IcpOptions options;
  options.max_iterations = 50;
  options.trim_sigmas = 0.0;
  return options;
}

Pose2 SolveRigidTransform(const std::vector<Eigen::Vector2d>& source,
                          const std::vector<Eigen::Vector2d>& target) {
  CHECK_EQ(source.size(), target.size());
  CHECK(!source.empty());
  const double n = static_cast<double>(source.size());
  Eigen::Vector2d source_mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d target_mean = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    source_mean += source[i];
    target_mean += target[i];
  }
  source_mean /= n;
  target_mean /= n;
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    h += (source[i] - source_mean) * (target[i] - target_mean).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(
      h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d v = svd.matrixV();
  // Arun's correction: a reflection (det = -1) is not a rotation.
  if ((v * svd.matrixU().transpose()).determinant() < 0.0) v.col(1) *= -1.0;
  const Eigen::Matrix2d r = v * svd.matrixU().transpose();
  const double theta = std::atan2(r(1, 0), r(0, 0));
  return Pose2(target_mean - r * source_mean, theta);
}

IcpResult AlignIcp(const std::vector<Eigen::Vector2d>& points_sensor,
                   const MapIndex& index, const Pose2& initial,
                   const IcpOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(!points_sensor.empty());
  IcpResult result;
  result.pose = initial;
  const size_t n = points_sensor.size();
  const bool trimmed = options.trim_sigmas > 0.0;
  const bool point_to_line = options.metric == IcpMetric::kPointToLine &&
                             options.correspondence == Correspondence::kSegment;
  IcpPairs pairs(n, point_to_line);
  result.stop_reason = "iteration cap";
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    MatchPairs(points_sensor, index, result.pose, options, point_to_line,
               &pairs);
    double cut = std::numeric_limits<double>::infinity();
    result.inliers = trimmed ? TrimPairs(pairs.distances, options, &pairs.kept,
                                         &pairs.scratch, &cut)
                             : static_cast<int>(n);
    if (result.inliers == 0) {
      // Every distance was dropped (not a number: a pose or points off every
      // scale); there is no transform to solve for.
      result.stop_reason = "no pairs kept";
      break;
    }
    // A dropped pair is told apart from a kept one with the same map point.
    for (size_t i = 0; i < n; ++i) {
      if (!pairs.kept[i]) pairs.associations[i] = -2 - pairs.associations[i];
    }
    // The paper's criterion: the same associations as the last iteration
    // give the same transform again (point to line: the same walls, and the
    // same ones at their ends).
    if ((options.correspondence == Correspondence::kSampledPoint ||
         point_to_line) &&
        pairs.associations == pairs.previous_associations) {
      result.converged = true;
      result.stop_reason = "associations repeat";
      break;
    }
    pairs.previous_associations = pairs.associations;
    const bool go_on =
        point_to_line ? PointToLineStep(options, iteration, &pairs, &result)
                      : PointToPointStep(options, iteration, &pairs, &result);
    if (!go_on) break;
  }
  result.mean_squared_error = MeanSquaredError(points_sensor, result.pose,
                                               index, options.correspondence);
  return result;
}

std::vector<Candidate> AlignIcpFromEach(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const std::vector<Pose2>& starts, const IcpOptions& options,
    int max_icp_points, double truncation_m, int num_threads,
    const std::string& method) {
  const std::vector<Eigen::Vector2d> icp_points =
      Subsample(points_sensor, max_icp_points);
  std::vector<Candidate> candidates(starts.size());
  ParallelFor(static_cast<int>(starts.size()), num_threads, [&](int i) {
    const IcpResult icp = AlignIcp(icp_points, index, starts[i], options);
    candidates[i].pose = icp.pose;
    candidates[i].score = TruncatedErrorStats(points_sensor, icp.pose, index,
                                              truncation_m, /*free_space=*/true)
                              .mean;
    candidates[i].method = method;
  });
  return candidates;
}

}  // namespace lrfcal
