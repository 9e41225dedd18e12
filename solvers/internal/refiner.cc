#include "solvers/internal/refiner.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/internal/statistics.h"

namespace lrfcal {
namespace {

// The radius of a two-dimensional standard normal that holds as much as
// [-k, k] of a one-dimensional one: sqrt of chi-square(2)'s quantile.
double EqualCoverageRadius2d(double k) {
  return std::sqrt(-2.0 * std::log(std::erfc(k / std::sqrt(2.0))));
}

// RefinerOptions::trim_sigmas' rule: marks 'active' the beams whose
// whitened residual 'z' is within the cut, with the scale '*s' updated from
// the last round's inliers (those 'active' on entry). 'two_d' tells which
// residuals are two-dimensional. Returns the number of inliers.
int TrimBeams(const std::vector<double>& z, const std::vector<char>& two_d,
              double trim_sigmas, double* s, std::vector<char>* active) {
  std::vector<double> previous;
  for (size_t i = 0; i < z.size(); ++i) {
    if ((*active)[i] && !two_d[i]) previous.push_back(z[i]);
  }
  if (!previous.empty()) {
    *s = std::min(*s,
                  std::max(1.0, internal::kMadToStd *
                                    internal::UpperMedianInPlace(&previous)));
  }
  const double cut = trim_sigmas * *s;
  const double cut_2d = EqualCoverageRadius2d(trim_sigmas) * *s;
  int count = 0;
  for (size_t i = 0; i < z.size(); ++i) {
    (*active)[i] = z[i] <= (two_d[i] ? cut_2d : cut);
    count += (*active)[i];
  }
  // Never fewer than the best-fitting half, as trimmed ICP: below that the
  // median is no inlier scale.
  return internal::KeepAtLeastHalf(z, count, active);
}

// The one-sided 1% point of the standard normal: a measured noise counts as
// over the expected one when its excess is this many of its own standard
// errors.
constexpr double kExcessZ = 2.326;

// Whether consecutive beam end points 'a' and 'b' (sensor frame) lie on one
// surface: no farther apart than 5 beam spacings at their range (the
// spacing is the range times the angle between them, so any gap in the
// angles also breaks a surface only where the points are far apart).
bool SameSurface(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double step = std::abs(
      NormalizeAngle(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x())));
  const double spacing = std::max(a.norm(), b.norm()) * step;
  return (a - b).norm() <= 5.0 * spacing;
}

// What PoseCovariance reads off the beams it counts: the information of
// their whitened Jacobian rows (one for a point-to-line match, two for a
// point match), the part of it from each beam's own noise, per surface the
// sum of J / std (what a shared wall offset moves), and the residuals' sums.
struct InformationSums {
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d own = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Vector3d> shared;  // per surface: sum of J / std
  double sum_d2 = 0.0, sum_z2 = 0.0, sum_std2 = 0.0;
  int count = 0;
};

InformationSums SumInformation(
    const std::vector<Eigen::Vector2d>& points_sensor,
    const std::vector<PoseResidual>& residuals,
    const std::vector<double>& beam_std, const std::vector<char>& active,
    const Pose2& pose) {
  InformationSums sums;
  const Eigen::Matrix2d rotation = pose.rotation();
  int last = -1;  // the last beam put on a surface
  for (size_t i = 0; i < points_sensor.size(); ++i) {
    const PoseResidual& m = residuals[i];
    if (!active.empty() && !active[i]) continue;
    if (m.weight == 0.0) continue;
    const Eigen::Vector2d rp = rotation * points_sensor[i];
    const Eigen::Vector2d q = rp + pose.translation();
    const Eigen::Vector2d d_theta(-rp.y(), rp.x());
    const double std = 1.0 / m.weight;
    // The share of the beam's variance that is its own.
    const double own_share = beam_std[i] * beam_std[i] / (std * std);
    if (m.point_to_line) {
      const Eigen::Vector3d j(m.normal.x(), m.normal.y(),
                              m.normal.dot(d_theta));
      const Eigen::Vector3d jw = j * m.weight;
      sums.information += jw * jw.transpose();
      sums.own += own_share * jw * jw.transpose();
      const double r = m.normal.dot(q - m.target);
      sums.sum_d2 += r * r;
      sums.sum_z2 += r * r * m.weight * m.weight;
      // A wall offset moves every residual of its surface alike.
      if (last < 0 || !SameSurface(points_sensor[last], points_sensor[i])) {
        sums.shared.push_back(Eigen::Vector3d::Zero());
      }
      sums.shared.back() += jw * m.weight;
      last = static_cast<int>(i);
    } else {
      Eigen::Matrix<double, 2, 3> j;
      j << 1.0, 0.0, d_theta.x(), 0.0, 1.0, d_theta.y();
      const Eigen::Matrix<double, 2, 3> jw = j * m.weight;
      sums.information += jw.transpose() * jw;
      // A match at a wall's end: the map's part counted as its own.
      sums.own += jw.transpose() * jw;
      const double r2 = (q - m.target).squaredNorm();
      sums.sum_d2 += r2 / 2.0;
      sums.sum_z2 += r2 * m.weight * m.weight / 2.0;
    }
    sums.sum_std2 += std * std;
    ++sums.count;
  }
  return sums;
}

// The measured noise of the beams 'active' (all when empty) at 'result'->
// pose under the last round's 'residuals', whose beams' own stds are
// 'beam_std' (RefinerResult's inlier_rms_m,
// inlier_mean_z2, fitted and noise_excess), and the pose's covariance from
// them (covariance, covariance_valid: false when the information is rank
// deficient).
void PoseCovariance(const std::vector<Eigen::Vector2d>& points_sensor,
                    const std::vector<PoseResidual>& residuals,
                    const std::vector<double>& beam_std,
                    const std::vector<char>& active, double map_std_m,
                    RefinerResult* result) {
  result->covariance_valid = false;
  const InformationSums sums =
      SumInformation(points_sensor, residuals, beam_std, active, result->pose);
  const int count = sums.count;
  result->fitted = count;
  if (count == 0) return;
  result->inlier_rms_m = std::sqrt(sums.sum_d2 / count);
  result->inlier_mean_z2 = sums.sum_z2 / count;
  // The measured noise over the expected: its mean square has a standard
  // error of sqrt(2 / count) (chi-square) when the model holds.
  result->noise_excess =
      result->inlier_mean_z2 > 1.0 + kExcessZ * std::sqrt(2.0 / count);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(sums.information);
  const Eigen::Vector3d values = eigen.eigenvalues();
  if (!(values(0) > 1e-12 * values(2))) return;
  const Eigen::Matrix3d inverse = eigen.eigenvectors() *
                                  values.cwiseInverse().asDiagonal() *
                                  eigen.eigenvectors().transpose();
  // A significant excess is noise the model lacks: counted as shared by
  // each surface's beams, the cautious choice (it does not average away).
  double shared_var = map_std_m * map_std_m;
  if (result->noise_excess) {
    shared_var += (result->inlier_mean_z2 - 1.0) * sums.sum_std2 / count;
  }
  Eigen::Matrix3d surfaces = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& u : sums.shared) surfaces += u * u.transpose();
  result->covariance = inverse * (sums.own + shared_var * surfaces) * inverse;
  result->covariance_valid = result->covariance.allFinite();
}

// One round's matches at 'pose': each beam's residual (to its wall's line,
// so the point may slide along the wall, or to the wall's end or a sampled
// point), the beam's own part of its std ('beam_std'; the weight is 1 / the
// whole std, the beam's and the map's), whether the residual is
// two-dimensional, and its whitened size 'z'.
void MatchBeams(const std::vector<Eigen::Vector2d>& points_sensor,
                const std::vector<double>& sigmas_m, const MapIndex& index,
                const Pose2& pose, const RefinerOptions& options,
                std::vector<PoseResidual>* residuals,
                std::vector<double>* beam_std, std::vector<char>* two_d,
                std::vector<double>* z) {
  const Eigen::Matrix2d rotation = pose.rotation();
  for (size_t i = 0; i < points_sensor.size(); ++i) {
    const Eigen::Vector2d q = rotation * points_sensor[i] + pose.translation();
    PoseResidual& r = (*residuals)[i];
    double& own_std = (*beam_std)[i];
    own_std = sigmas_m[i];
    if (options.residual == Correspondence::kSegment) {
      r = ResidualToWall(index.map(), points_sensor[i],
                         index.NearestOnSegments(q));
      if (r.point_to_line) {
        // The distance to the wall's line errs by the range error times
        // cos(incidence) plus the beam's angular jitter times range times
        // sin(incidence): weighting by that std makes the fit the maximum
        // likelihood one (the Cramer-Rao bound's model). The floor keeps
        // near-grazing beams, whose match is the least sure, from ruling.
        const double range = points_sensor[i].norm();
        own_std = ResidualStdAcrossWall(
            range, sigmas_m[i], rotation * points_sensor[i] / range, r.normal,
            options.angular_std_rad, options.min_incidence_factor);
      }
    } else {
      r.point_sensor = points_sensor[i];
      r.target = index.Match(q, Correspondence::kSampledPoint);
      r.point_to_line = false;
    }
    r.weight = 1.0 / std::hypot(own_std, options.map_std_m);
    (*two_d)[i] = !r.point_to_line;
    (*z)[i] = r.weight * (r.point_to_line ? std::abs(r.normal.dot(q - r.target))
                                          : (q - r.target).norm());
  }
}

// RefinerResult's mean_squared_error and inliers at result->pose, against
// the residual's own metric (the beam's distance to its match, unweighted).
void FinalStatistics(const std::vector<Eigen::Vector2d>& points_sensor,
                     const std::vector<double>& sigmas_m, const MapIndex& index,
                     const RefinerOptions& options, RefinerResult* result) {
  const Eigen::Matrix2d rotation = result->pose.rotation();
  double sum = 0.0;
  for (size_t i = 0; i < points_sensor.size(); ++i) {
    const Eigen::Vector2d q =
        rotation * points_sensor[i] + result->pose.translation();
    const double d2 = (index.Match(q, options.residual) - q).squaredNorm();
    sum += d2;
    const double expected2 =
        sigmas_m[i] * sigmas_m[i] + options.map_std_m * options.map_std_m;
    if (d2 <= 9.0 * expected2) ++result->inliers;
  }
  result->mean_squared_error = sum / points_sensor.size();
}

// RefinerOptions::trim_from_cauchy: 'result' starts where a Cauchy fit from
// it ends, with that fit's rounds and iterations counted.
void WarmStartFromCauchy(const std::vector<Eigen::Vector2d>& points_sensor,
                         const std::vector<double>& sigmas_m,
                         const MapIndex& index, const RefinerOptions& options,
                         RefinerResult* result) {
  RefinerOptions soft = options;
  soft.loss = LossType::kCauchy;
  soft.loss_scale_sigmas = 0.0;
  const RefinerResult warm =
      Refine(points_sensor, sigmas_m, index, result->pose, soft);
  result->pose = warm.pose;
  result->rounds = warm.rounds;
  result->solver_iterations = warm.solver_iterations;
}

// What the rounds leave for the covariance: the last round's matches
// (MatchBeams') and kTrimmed's inliers ('active', all beams otherwise).
struct RoundState {
  explicit RoundState(size_t n)
      : residuals(n), beam_std(n), active(n, 1), two_d(n, 0), z(n, 0.0) {}
  std::vector<PoseResidual> residuals;
  std::vector<double> beam_std;
  std::vector<char> active, two_d;
  std::vector<double> z;
};

// The last round's step of the pose.
struct Steps {
  double m = std::numeric_limits<double>::infinity();
  double rad = std::numeric_limits<double>::infinity();
};

// The rounds: match every beam at the pose, trim (kTrimmed), solve with the
// matches held, until the pose (and the inlier set) stops changing, the
// solve fails or options.max_rounds. Fills 'result''s pose, converged,
// reason, rounds, solver_iterations, last_solve and trimmed.
Steps RunRounds(const std::vector<Eigen::Vector2d>& points_sensor,
                const std::vector<double>& sigmas_m, const MapIndex& index,
                const RefinerOptions& options, RoundState* state,
                RefinerResult* result) {
  PoseFitOptions fit_options;
  fit_options.loss = options.loss;
  fit_options.loss_scale = options.LossScale();
  fit_options.max_iterations = options.max_solver_iterations;
  const size_t n = points_sensor.size();
  const bool trimmed = options.loss == LossType::kTrimmed;
  // kTrimmed's state: which beams the last round fitted, and its scale.
  std::vector<char> previous_active;
  double trim_scale = std::numeric_limits<double>::infinity();
  int num_active = static_cast<int>(n);
  const int warm_rounds = result->rounds;
  Steps last;
  for (int round = 0; round < options.max_rounds; ++round) {
    MatchBeams(points_sensor, sigmas_m, index, result->pose, options,
               &state->residuals, &state->beam_std, &state->two_d, &state->z);
    if (trimmed) {
      previous_active = state->active;
      num_active = TrimBeams(state->z, state->two_d, options.trim_sigmas,
                             &trim_scale, &state->active);
      for (size_t i = 0; i < n; ++i) {
        if (!state->active[i]) state->residuals[i].weight = 0.0;
      }
    }
    const PoseFitResult fit =
        FitPose(state->residuals, result->pose, fit_options);
    result->solver_iterations += fit.iterations;
    result->last_solve =
        SolveSummary{fit.initial_cost, fit.cost, fit.iterations,
                     fit.termination, fit.usable};
    result->rounds = warm_rounds + round + 1;
    if (!fit.usable) {
      // The last usable pose stands: never a NaN one.
      result->reason = "the pose fit failed: " + fit.message;
      break;
    }
    const Pose2& updated = fit.pose;
    last.m = (updated.translation() - result->pose.translation()).norm();
    last.rad = std::abs(NormalizeAngle(updated.theta() - result->pose.theta()));
    result->pose = updated;
    if (last.m < options.min_step_m && last.rad < options.min_step_rad &&
        (!trimmed || state->active == previous_active)) {
      result->converged = true;
      result->reason = trimmed ? "pose and inlier set stopped changing"
                               : "pose stopped moving";
      break;
    }
  }
  result->trimmed = static_cast<int>(n) - num_active;
  return last;
}

// On a staircase of grid cells a beam's nearest wall can alternate
// between two steps from round to round, and the pose with it, so the
// round cap ends a fit that has settled for every purpose: a pose that
// moves less than a tenth of its own std (1% of its variance) is found.
void AcceptSettledAtRoundCap(const Steps& last, RefinerResult* result) {
  if (!result->converged && result->reason == "round cap reached" &&
      result->covariance_valid &&
      last.m <= 0.1 * std::sqrt(result->covariance(0, 0) +
                                result->covariance(1, 1)) &&
      last.rad <= 0.1 * std::sqrt(result->covariance(2, 2))) {
    result->converged = true;
    result->reason =
        "the pose moves less than a tenth of its std from round to round "
        "(matches alternate between walls)";
  }
}

}  // namespace

double AveragedAngularStd(const SensorModel& model, int num_sweeps) {
  return model.angular_std_rad / std::sqrt(std::max(1, num_sweeps));
}

double ResidualStdAcrossWall(double range_m, double range_std_m,
                             const Eigen::Vector2d& direction,
                             const Eigen::Vector2d& normal,
                             double angular_std_rad,
                             double min_incidence_factor) {
  const double along_range = range_std_m * normal.dot(direction);
  const double across =
      range_m * angular_std_rad *
      normal.dot(Eigen::Vector2d(-direction.y(), direction.x()));
  return std::max(std::hypot(along_range, across),
                  min_incidence_factor * range_std_m);
}

bool RefinerOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(loss_scale_sigmas >= 0.0)) return fail("loss scale must be >= 0");
  if (!(trim_sigmas > 0.0)) return fail("trim_sigmas must be positive");
  if (max_rounds < 1) return fail("max_rounds must be >= 1");
  if (max_solver_iterations < 1)
    return fail("max_solver_iterations must be >= 1");
  if (!(min_step_m >= 0.0 && min_step_rad >= 0.0)) {
    return fail("minimum steps must be >= 0");
  }
  return true;
}

double RefinerOptions::LossScale() const {
  if (loss == LossType::kTrimmed) return trim_sigmas;
  if (loss_scale_sigmas > 0.0) return loss_scale_sigmas;
  return loss == LossType::kCauchy ? 2.385 : 1.345;
}

RefinerResult Refine(const std::vector<Eigen::Vector2d>& points_sensor,
                     const std::vector<double>& sigmas_m, const MapIndex& index,
                     const Pose2& initial, const RefinerOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK_EQ(points_sensor.size(), sigmas_m.size());
  CHECK(!points_sensor.empty());

  RefinerResult result;
  result.pose = initial;
  result.reason = "round cap reached";
  if (options.loss == LossType::kTrimmed && options.trim_from_cauchy) {
    WarmStartFromCauchy(points_sensor, sigmas_m, index, options, &result);
  }
  const size_t n = points_sensor.size();
  RoundState state(n);
  const Steps last =
      RunRounds(points_sensor, sigmas_m, index, options, &state, &result);

  // Covariance at the solution, with the last round's matches.
  // The beams it was fitted on: kTrimmed's last inliers; a soft loss's
  // within 3 stds of their match (the rest it fitted with little weight).
  std::vector<char> fit_set = state.active;
  if (options.loss != LossType::kTrimmed) {
    for (size_t i = 0; i < n; ++i) fit_set[i] = state.z[i] <= 3.0;
  }
  PoseCovariance(points_sensor, state.residuals, state.beam_std, fit_set,
                 options.map_std_m, &result);
  AcceptSettledAtRoundCap(last, &result);
  FinalStatistics(points_sensor, sigmas_m, index, options, &result);
  return result;
}

}  // namespace lrfcal
