#include "solvers/internal/pose_fit.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "core/internal/enum_names.h"

namespace lrfcal {
namespace {

// rho(s) of Ceres's HuberLoss and CauchyLoss (s the squared whitened
// residual, 'a2' the squared scale) and rho'(s), the reweighting.
double Rho(LossType loss, double a2, double s, double* derivative) {
  switch (loss) {
    case LossType::kHuber:
      if (s <= a2) break;
      *derivative = std::sqrt(a2 / s);
      return 2.0 * std::sqrt(a2 * s) - a2;
    case LossType::kCauchy:
      *derivative = 1.0 / (1.0 + s / a2);
      return a2 * std::log1p(s / a2);
    case LossType::kNone:
    case LossType::kTrimmed:
      break;
  }
  *derivative = 1.0;
  return s;
}

// The cost 1/2 sum rho at (x, y, theta) and the reweighted normal
// equations there: h = sum rho' J^T J, g = sum rho' J^T r.
double Evaluate(const std::vector<PoseResidual>& residuals,
                const PoseFitOptions& options, const Eigen::Vector3d& x,
                Eigen::Matrix3d* h, Eigen::Vector3d* g) {
  const double c = std::cos(x.z()), s = std::sin(x.z());
  const double a2 = options.loss_scale * options.loss_scale;
  double cost = 0.0;
  h->setZero();
  g->setZero();
  for (const PoseResidual& r : residuals) {
    if (r.weight == 0.0) continue;
    const Eigen::Vector2d rp(c * r.point_sensor.x() - s * r.point_sensor.y(),
                             s * r.point_sensor.x() + c * r.point_sensor.y());
    const Eigen::Vector2d d = rp + x.head<2>() - r.target;
    const Eigen::Vector2d d_theta(-rp.y(), rp.x());  // d(R p) / d theta
    double rho_prime = 1.0;
    if (r.point_to_line) {
      const double e = r.weight * r.normal.dot(d);
      cost += 0.5 * Rho(options.loss, a2, e * e, &rho_prime);
      const Eigen::Vector3d j =
          r.weight *
          Eigen::Vector3d(r.normal.x(), r.normal.y(), r.normal.dot(d_theta));
      h->noalias() += rho_prime * j * j.transpose();
      *g += rho_prime * e * j;
    } else {
      const Eigen::Vector2d e = r.weight * d;
      cost += 0.5 * Rho(options.loss, a2, e.squaredNorm(), &rho_prime);
      const double w2 = rho_prime * r.weight * r.weight;
      // J = weight [I | d_theta].
      (*h)(0, 0) += w2;
      (*h)(1, 1) += w2;
      (*h)(0, 2) += w2 * d_theta.x();
      (*h)(1, 2) += w2 * d_theta.y();
      (*h)(2, 2) += w2 * d_theta.squaredNorm();
      (*g) +=
          rho_prime * r.weight * Eigen::Vector3d(e.x(), e.y(), d_theta.dot(e));
    }
  }
  (*h)(2, 0) = (*h)(0, 2);
  (*h)(2, 1) = (*h)(1, 2);
  return cost;
}

// Ceres's defaults where they decide the answer: the first damping is the
// inverse of its initial trust region radius (1e4), and the damping scales
// a diagonal clamped below at min_lm_diagonal. The solve stops when a step
// is below 1e-10 of the parameters (Ceres's parameter_tolerance is 1e-8,
// with a function_tolerance of 1e-6 that stops it earlier still): a step
// costs one pass over the beams, not a solve, and Gauss-Newton converges
// quadratically near a point-to-line fit, so the last step's 1e-10 leaves
// an error far below it (at 16 km from the origin, 1.6 um).
constexpr double kInitialDamping = 1e-4;
constexpr double kMinDiagonal = 1e-6;
constexpr double kParameterTolerance = 1e-10;
// A sum of a few thousand squares is exact to about 1e-13 of itself.
constexpr double kRoundingFloor = 1e-12;

}  // namespace

// In the order messages list them: the default first.
constexpr internal::NamedValue<LossType> kLossNames[] = {
    {LossType::kTrimmed, "trimmed"},
    {LossType::kHuber, "huber"},
    {LossType::kCauchy, "cauchy"},
    {LossType::kNone, "none"}};

const char* LossName(LossType loss) {
  return internal::NameIn(kLossNames, loss);
}

bool ParseLoss(const std::string& text, LossType* loss) {
  return internal::ValueIn(kLossNames, text, loss);
}

std::string LossNames() { return internal::NamesIn(kLossNames); }

PoseResidual ResidualToWall(const Map& map, const Eigen::Vector2d& point_sensor,
                            const ClosestPoint& closest) {
  PoseResidual r;
  r.point_sensor = point_sensor;
  r.target = closest.point;
  r.point_to_line = closest.interior;
  if (closest.interior) {
    const Segment& wall = map.segments()[closest.segment];
    const Eigen::Vector2d along = (wall.b - wall.a).normalized();
    r.normal = Eigen::Vector2d(-along.y(), along.x());
  }
  return r;
}

PoseFitResult FitPose(const std::vector<PoseResidual>& residuals,
                      const Pose2& initial, const PoseFitOptions& options) {
  PoseFitResult result;
  Eigen::Vector3d x(initial.x(), initial.y(), initial.theta());
  Eigen::Matrix3d h;
  Eigen::Vector3d g;
  double cost = Evaluate(residuals, options, x, &h, &g);
  result.initial_cost = cost;
  double damping = kInitialDamping;
  double growth = 2.0;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (!std::isfinite(cost) || !h.allFinite() || !g.allFinite()) {
      result.usable = false;
      result.message = "the cost is not a finite number";
      result.termination = result.message;
      break;
    }
    const Eigen::Vector3d diagonal = h.diagonal().cwiseMax(kMinDiagonal);
    Eigen::Matrix3d a = h;
    a.diagonal() += damping * diagonal;
    const Eigen::Vector3d step = a.ldlt().solve(-g);
    ++result.iterations;
    if (!step.allFinite()) {
      result.usable = false;
      result.message = "a step that is not a finite number";
      result.termination = result.message;
      break;
    }
    if (step.norm() <= kParameterTolerance * (x.norm() + kParameterTolerance)) {
      result.termination = "the step is below the parameter tolerance";
      break;
    }
    // The trial point's normal equations with its cost, in the same pass:
    // most steps are taken, and they are then the next step's.
    const Eigen::Vector3d next = x + step;
    Eigen::Matrix3d next_h;
    Eigen::Vector3d next_g;
    const double next_cost =
        Evaluate(residuals, options, next, &next_h, &next_g);
    // A change of the cost within rounding of it ends the solve: the
    // minimum is found to the precision the cost can tell (steps then go
    // back and forth by its rounding).
    const bool at_floor =
        std::abs(next_cost - cost) <= kRoundingFloor * std::abs(cost);
    if (std::isfinite(next_cost) && next_cost < cost) {
      x = next;
      cost = next_cost;
      h = next_h;
      g = next_g;
      damping = std::max(damping / 3.0, 1e-16);
      growth = 2.0;
    } else {
      damping *= growth;
      growth *= 2.0;
    }
    if (at_floor) {
      result.termination = "the cost changes within its rounding";
      break;
    }
  }
  result.pose = Pose2(x.x(), x.y(), x.z());
  result.cost = cost;
  return result;
}

}  // namespace lrfcal
