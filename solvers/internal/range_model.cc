#include "solvers/internal/range_model.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "core/internal/statistics.h"
#include "core/observability.h"
#include "solvers/internal/refiner.h"

namespace lrfcal {
namespace {

// The parameters: (x, y, theta, bias[, scale]).
struct Parameters {
  Eigen::VectorXd v;
  Pose2 pose() const { return Pose2(v(0), v(1), v(2)); }
  double bias() const { return v(3); }
  double scale() const { return v.size() > 4 ? v(4) : 1.0; }
};

// A beam's corrected end point (range (r - bias) / scale) against the line
// of its nearest wall at the parameters: residual e = n . (q - target), its
// weight (1 / its std), whitened size z and derivatives. 'matched' is false
// past a wall's end (no line to fit; z infinite).
struct BeamRow {
  bool matched = false;
  double e = 0.0, w = 0.0;
  double z = std::numeric_limits<double>::infinity();
  Eigen::VectorXd j;
};

std::vector<BeamRow> MatchBeams(const std::vector<double>& angles_rad,
                                const std::vector<double>& ranges_m,
                                const std::vector<double>& sigmas_m,
                                const MapIndex& index, const Parameters& p,
                                const RangeModelOptions& options) {
  const int k = static_cast<int>(p.v.size());
  std::vector<BeamRow> rows(angles_rad.size());
  const Pose2 pose = p.pose();
  const Eigen::Matrix2d rotation = pose.rotation();
  const double s = p.scale(), b = p.bias();
  for (size_t i = 0; i < angles_rad.size(); ++i) {
    const Eigen::Vector2d u_world =
        rotation *
        Eigen::Vector2d(std::cos(angles_rad[i]), std::sin(angles_rad[i]));
    const double corrected = (ranges_m[i] - b) / s;
    const Eigen::Vector2d rp = corrected * u_world;
    const Eigen::Vector2d q = rp + pose.translation();
    const ClosestPoint closest = index.NearestOnSegments(q);
    if (!closest.interior) continue;  // past a wall's end: no line to fit
    const Segment& wall = index.map().segments()[closest.segment];
    const Eigen::Vector2d along = (wall.b - wall.a).normalized();
    const Eigen::Vector2d n(-along.y(), along.x());
    BeamRow& row = rows[i];
    row.matched = true;
    row.e = n.dot(q - closest.point);
    // The range's std, as the corrected range's along the normal, and the
    // angular jitter's across it (the refiner's weights, the Cramer-Rao
    // bound's model), floored for a near-grazing beam
    // (RefinerOptions::min_incidence_factor).
    const double own = ResidualStdAcrossWall(
        corrected, sigmas_m[i] / s, u_world, n, options.angular_std_rad,
        options.min_incidence_factor);
    row.w = 1.0 / std::hypot(own, options.map_std_m);
    row.z = std::abs(row.e) * row.w;
    row.j.resize(k);
    row.j(0) = n.x();
    row.j(1) = n.y();
    row.j(2) = n.dot(Eigen::Vector2d(-rp.y(), rp.x()));
    row.j(3) = -n.dot(u_world) / s;
    if (k > 4) row.j(4) = -n.dot(u_world) * (ranges_m[i] - b) / (s * s);
  }
  return rows;
}

// One round's normal equations over the beams kept.
struct Normal {
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  int fitted = 0;
  double sum_e2 = 0.0;  // of the fitted beams, m^2
  int explained = 0;    // beams within 3 stds of their wall's line
};

// The normal equations of the matched beams with z within 'cut', weighted
// by Cauchy's rho'(z^2) = 1 / (1 + z^2 / c^2) when 'cauchy_c' > 0
// (iteratively reweighted: its stationary points are the Cauchy loss's).
Normal Accumulate(const std::vector<BeamRow>& rows, int k, double cut,
                  double cauchy_c = 0.0) {
  Normal out{Eigen::MatrixXd::Zero(k, k), Eigen::VectorXd::Zero(k)};
  for (const BeamRow& row : rows) {
    if (!row.matched) continue;
    out.explained += row.z <= 3.0;
    if (row.z > cut) continue;
    out.sum_e2 += row.e * row.e;
    const double rho = cauchy_c > 0.0
                           ? 1.0 / (1.0 + row.z * row.z / (cauchy_c * cauchy_c))
                           : 1.0;
    out.h.noalias() += rho * row.w * row.w * row.j * row.j.transpose();
    out.g += rho * row.w * row.w * row.e * row.j;
    ++out.fitted;
  }
  return out;
}

// The robust scale of the whitened residuals (1.4826 x their median, the
// MAD of a zero-mean normal), never under 1: the cut follows a start that
// the bias leaves off by several stds down to the noise model's.
double RobustCut(const std::vector<BeamRow>& rows, double trim_sigmas) {
  std::vector<double> finite;
  for (const BeamRow& row : rows) {
    if (row.matched) finite.push_back(row.z);
  }
  if (finite.empty()) return 0.0;
  return trim_sigmas * std::max(1.0, internal::kMadToStd *
                                         internal::UpperMedianInPlace(&finite));
}

// (x, y, L theta, bias[, L scale]): the units in which no direction of the
// information is small for its units alone (L: the median range).
Eigen::VectorXd UnitScale(int k, double length_m) {
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(k);
  scale(2) = length_m;
  if (k > 4) scale(4) = length_m;
  return scale;
}

// Cauchy's scale, in stds: 95% of least squares' efficiency on normal
// residuals (RefinerOptions::LossScale's).
constexpr double kCauchyScale = 2.385;

// One Gauss-Newton step of 'normal' on 'p'; false, with 'fit' told why,
// when the rounds end: settled (converged), too few beams, or degenerate.
bool Step(const Normal& normal, const Eigen::VectorXd& unit, Parameters* p,
          RangeModelFit* fit) {
  const int k = static_cast<int>(p->v.size());
  if (normal.fitted < k) return false;
  const Eigen::MatrixXd scaled = unit.cwiseInverse().asDiagonal() * normal.h *
                                 unit.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  const Eigen::VectorXd values = eigen.eigenvalues();
  fit->degenerate = !(values(k - 1) > 0.0) ||
                    values(0) < kRelativeInformationFloor * values(k - 1);
  if (fit->degenerate) return false;
  const Eigen::VectorXd step = -normal.h.ldlt().solve(normal.g);
  if (!step.allFinite()) return false;
  p->v += step;
  p->v(2) = NormalizeAngle(p->v(2));
  // Below a micrometre and a microradian (in the units above): the
  // parameters are settled far below their stds.
  if (step.cwiseProduct(unit).norm() < 1e-6) {
    fit->converged = true;
    return false;
  }
  return true;
}

}  // namespace

RangeModelFit FitRangeModel(const std::vector<double>& angles_rad,
                            const std::vector<double>& ranges_m,
                            const std::vector<double>& sigmas_m,
                            const MapIndex& index, const Pose2& start,
                            const RangeModelOptions& options) {
  CHECK_EQ(angles_rad.size(), ranges_m.size());
  CHECK_EQ(angles_rad.size(), sigmas_m.size());
  const int k = options.scale ? 5 : 4;
  Parameters p{Eigen::VectorXd::Zero(k)};
  p.v.head<3>() << start.x(), start.y(), start.theta();
  if (options.scale) p.v(4) = 1.0;
  std::vector<double> ranges = ranges_m;
  const double length_m = std::max(internal::UpperMedianInPlace(&ranges), 1e-3);
  const Eigen::VectorXd unit = UnitScale(k, length_m);
  RangeModelFit fit;
  fit.with_scale = options.scale;
  double cut = std::numeric_limits<double>::infinity();
  Normal normal;
  Eigen::VectorXd last_step = Eigen::VectorXd::Zero(k);
  bool capped = false;  // the trimmed phase ended at its round cap
  // Two phases, as the refiner's trim_from_cauchy: a Cauchy loss over every
  // beam matched to a wall's line first, so that the beams a biased start
  // misfits still pull (a hard cut there keeps the subset that agrees with
  // the start: a bias of 4 standard errors halved, on the basement map), then
  // the hard cut at the robust scale, which no clutter pulls.
  for (const bool soft : {true, false}) {
    for (int round = 0; round < options.max_rounds; ++round) {
      const std::vector<BeamRow> rows =
          MatchBeams(angles_rad, ranges_m, sigmas_m, index, p, options);
      if (soft) {
        normal = Accumulate(rows, k, std::numeric_limits<double>::infinity(),
                            kCauchyScale);
      } else {
        // The cut from this pose's residuals, then the equations with it.
        cut = RobustCut(rows, options.trim_sigmas);
        normal = Accumulate(rows, k, cut);
      }
      ++fit.rounds;
      fit.converged = false;
      const Eigen::VectorXd before = p.v;
      const bool more = Step(normal, unit, &p, &fit);
      last_step = p.v - before;
      last_step(2) = NormalizeAngle(last_step(2));
      capped = !soft && more && round + 1 == options.max_rounds;
      if (!more) break;
    }
    if (fit.degenerate || normal.fitted < k) break;
  }
  fit.pose = p.pose();
  fit.bias_m = p.bias();
  fit.scale = p.scale();
  if (!fit.degenerate && normal.fitted >= k) {
    // At the solution, with its matches.
    normal = Accumulate(
        MatchBeams(angles_rad, ranges_m, sigmas_m, index, p, options), k, cut);
    fit.covariance = normal.h.ldlt().solve(Eigen::MatrixXd::Identity(k, k));
    fit.covariance_valid = fit.covariance.allFinite();
    // As the refiner's AcceptSettledAtRoundCap: the trimmed set can
    // alternate a beam or two between rounds, and the parameters with it,
    // so the round cap ends a fit whose every parameter moves less than a
    // tenth of its own std from round to round.
    if (!fit.converged && fit.covariance_valid && capped) {
      bool settled = true;
      for (int i = 0; i < k; ++i) {
        settled &= std::abs(last_step(i)) <=
                   0.1 * std::sqrt(std::max(0.0, fit.covariance(i, i)));
      }
      fit.converged = settled;
    }
  }
  fit.fitted = normal.fitted;
  if (normal.fitted > 0) {
    fit.inlier_rms_m = std::sqrt(normal.sum_e2 / normal.fitted);
  }
  if (!angles_rad.empty()) {
    fit.explained_fraction =
        static_cast<double>(normal.explained) / angles_rad.size();
  }
  return fit;
}

}  // namespace lrfcal
