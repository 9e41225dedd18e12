#include "solvers/monitor.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/internal/statistics.h"
#include "solvers/internal/candidates.h"

namespace lrfcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The displacement's covariance and the directions it is tested along.
struct Test {
  double statistic = 0.0;
  int dof = 0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // x, y, theta
};

// Both fits' covariances summed: they are independent fits of independent
// sweeps, so under "not moved" the displacement is N(0, C_earlier +
// C_fresh), and its squared Mahalanobis length is chi-square(3).
Test FullRankTest(const Eigen::Vector3d& shift, const Eigen::Matrix3d& earlier,
                  const Eigen::Matrix3d& fresh) {
  Test test;
  test.covariance = earlier + fresh;
  test.dof = 3;
  test.statistic = shift.dot(test.covariance.ldlt().solve(shift));
  return test;
}

// A degenerate pose: the test along the directions the fresh beams' Fisher
// information fixes (in (x, y, L theta), L the observability's length, as
// AnalyseInformation scales them), with the fresh fit as sure as its
// Cramer-Rao bound there and the earlier one as its own covariance says or,
// without one, as the same bound scaled by the sweeps (the same sensor sees
// the same walls from the same pose).
Test ObservableSubspaceTest(const Eigen::Vector3d& shift,
                            const CalibrationResult& fresh,
                            const EarlierCalibration& earlier) {
  Test test;
  const Observability& o = fresh.observability;
  const Eigen::DiagonalMatrix<double, 3> scale(1.0, 1.0, o.length_m);
  const Eigen::DiagonalMatrix<double, 3> unscale(1.0, 1.0, 1.0 / o.length_m);
  const Eigen::Matrix3d scaled = unscale * o.information * unscale;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scaled);
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  // AnalyseInformation's floor: below it a direction is unobservable.
  std::vector<int> kept;
  for (int k = 0; k < 3; ++k) {
    if (values(2) > 0.0 && values(k) >= kRelativeInformationFloor * values(2)) {
      kept.push_back(k);
    }
  }
  test.dof = static_cast<int>(kept.size());
  if (test.dof == 0) return test;
  Eigen::MatrixXd basis(3, test.dof);
  Eigen::VectorXd fresh_var(test.dof);
  for (int j = 0; j < test.dof; ++j) {
    basis.col(j) = eigen.eigenvectors().col(kept[j]);
    fresh_var(j) = 1.0 / values(kept[j]);
  }
  Eigen::MatrixXd covariance = fresh_var.asDiagonal();
  if (earlier.covariance) {
    covariance +=
        basis.transpose() * (scale * *earlier.covariance * scale) * basis;
  } else {
    const int sweeps = std::max(1, fresh.preprocessed.num_sweeps);
    covariance += covariance * (static_cast<double>(sweeps) /
                                std::max(1, earlier.num_sweeps));
  }
  const Eigen::VectorXd along = basis.transpose() * (scale * shift);
  test.statistic = along.dot(covariance.ldlt().solve(along));
  test.covariance =
      unscale * (basis * covariance * basis.transpose()) * unscale;
  return test;
}

// The share of 'points' (with their range stds 'sigmas') that end farther
// than 3 expected stds (the beam's and the map's 'map_std_m') from every
// wall of 'index' at 'pose', or whose ray crosses one: the refiner's and
// the calibration's test of an explained beam.
double UnexplainedFraction(const std::vector<Eigen::Vector2d>& points,
                           const std::vector<double>& sigmas, double map_std_m,
                           const Pose2& pose, const MapIndex& index) {
  if (points.empty()) return 0.0;
  std::vector<double> radii;
  radii.reserve(sigmas.size());
  for (double sigma : sigmas)
    radii.push_back(3.0 * std::hypot(sigma, map_std_m));
  // The truncation only caps the score, which is not read here.
  const TruncatedError stats = TruncatedErrorStats(
      points, pose, index, /*truncation_m=*/1.0, /*free_space=*/true, &radii);
  return 1.0 - static_cast<double>(stats.explained) / points.size();
}

std::string ShiftText(const Eigen::Vector3d& shift) {
  char text[128];
  std::snprintf(text, sizeof(text), "(%.1f mm, %.1f mm, %.3f deg)",
                shift(0) * 1e3, shift(1) * 1e3, RadToDeg(shift(2)));
  return text;
}

// 'result''s verdict and reason from its test, fresh fit and level.
void Decide(const Test& test, double level, CheckResult* result) {
  const CalibrationResult& fresh = result->fresh;
  char figures[160];
  std::snprintf(figures, sizeof(figures),
                "chi-square %.2f on %d degree%s of freedom, p = %.3g",
                test.statistic, test.dof, test.dof == 1 ? "" : "s",
                result->p_value);
  const std::string shift = ShiftText(result->shift);
  if (test.dof > 0 && result->p_value < level) {
    result->moved = Moved::kYes;
    result->reason = "moved by " + shift + ": " + figures + " < " +
                     std::to_string(level).substr(0, 6) +
                     " (both fits' covariances)";
    return;
  }
  if (fresh.degenerate || test.dof < 3) {
    const Eigen::Vector3d& w = fresh.observability.weakest;
    char direction[128];
    std::snprintf(direction, sizeof(direction),
                  "(%.2f, %.2f, %.2f) in (x, y, theta x %.1f m)", w(0), w(1),
                  w(2), fresh.observability.length_m);
    result->moved = Moved::kCannotTell;
    result->reason =
        std::string("the walls in view do not fix the pose along ") +
        direction + ", so a move along it would not show" +
        (test.dof > 0 ? std::string("; the other directions did not move (") +
                            figures + ")"
                      : std::string());
    return;
  }
  result->moved = Moved::kNo;
  result->reason = "no move beyond the noise: shift " + shift + ", " + figures;
}

}  // namespace

bool CheckOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(level > 0.0 && level < 1.0)) return fail("level must be in (0, 1)");
  if (!(position_std_m > 0.0 && std::isfinite(position_std_m)) ||
      !(heading_std_rad > 0.0 && std::isfinite(heading_std_rad))) {
    return fail("the guess's stds must be positive and finite");
  }
  return true;
}

const char* MovedName(Moved moved) {
  switch (moved) {
    case Moved::kNo:
      return "no";
    case Moved::kYes:
      return "yes";
    case Moved::kCannotTell:
      return "cannot_tell";
  }
  return "cannot_tell";
}

CheckResult CheckPose(const Calibrator& calibrator, const Scans& scans,
                      const SensorModel& model,
                      const EarlierCalibration& earlier,
                      const CheckOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  InitialGuess guess;
  guess.x = earlier.pose.x();
  guess.y = earlier.pose.y();
  guess.theta_rad = earlier.pose.theta();
  guess.position_std_m = options.position_std_m;
  guess.heading_std_rad = options.heading_std_rad;
  CheckResult result;
  result.fresh = calibrator.Calibrate(scans, model, guess);
  const CalibrationResult& fresh = result.fresh;
  result.p_value = std::numeric_limits<double>::quiet_NaN();
  result.shift_std = {kInf, kInf, kInf};
  if (fresh.status == CalibrationStatus::kNoWallsInView) {
    result.reason = "no fresh pose: " + fresh.reason;
    return result;
  }
  result.shift = Eigen::Vector3d(
      fresh.pose.x() - earlier.pose.x(), fresh.pose.y() - earlier.pose.y(),
      NormalizeAngle(fresh.pose.theta() - earlier.pose.theta()));
  const std::vector<Eigen::Vector2d> points = fresh.preprocessed.Points();
  const MapIndex& index = calibrator.index();
  result.changed_fraction =
      UnexplainedFraction(points, fresh.preprocessed.range_std_m,
                          fresh.noise.map_m, fresh.pose, index);
  result.unexplained_at_earlier_fraction =
      UnexplainedFraction(points, fresh.preprocessed.range_std_m,
                          fresh.noise.map_m, earlier.pose, index);
  if (fresh.status == CalibrationStatus::kBadFit ||
      fresh.status == CalibrationStatus::kAmbiguous ||
      fresh.status == CalibrationStatus::kNotConverged) {
    // No pose to compare: the shift would be a guess's.
    result.reason = std::string("the fresh sweeps give no pose to compare (") +
                    StatusName(fresh.status) + ": " + fresh.reason + ")";
    return result;
  }
  const bool full_rank = !fresh.degenerate && fresh.covariance_valid &&
                         earlier.covariance.has_value();
  const Test test =
      full_rank
          ? FullRankTest(result.shift, *earlier.covariance, fresh.covariance)
          : ObservableSubspaceTest(result.shift, fresh, earlier);
  result.statistic = test.statistic;
  result.dof = test.dof;
  if (test.dof > 0) {
    result.p_value = internal::ChiSquareSurvival(test.statistic, test.dof);
    result.shift_std = {std::sqrt(test.covariance(0, 0)),
                        std::sqrt(test.covariance(1, 1)),
                        std::sqrt(test.covariance(2, 2))};
  }
  // A component the walls do not fix has no std (CalibrationResult::std).
  const PoseStd& bound = fresh.observability.bound_std;
  if (!std::isfinite(bound.x_m)) result.shift_std.x_m = kInf;
  if (!std::isfinite(bound.y_m)) result.shift_std.y_m = kInf;
  if (!std::isfinite(bound.theta_rad)) result.shift_std.theta_rad = kInf;
  Decide(test, options.level, &result);
  return result;
}

}  // namespace lrfcal
