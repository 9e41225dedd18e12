#include "core/pose2.h"

#include <cmath>
#include <cstdio>

namespace lrfcal {

double NormalizeAngle(double radians) {
  double a = std::remainder(radians, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

double DegToRad(double degrees) { return degrees * M_PI / 180.0; }
double RadToDeg(double radians) { return radians * 180.0 / M_PI; }

Pose2::Pose2(double x, double y, double theta_radians)
    : translation_(x, y), theta_(NormalizeAngle(theta_radians)) {}

Pose2::Pose2(const Eigen::Vector2d& translation, double theta_radians)
    : translation_(translation), theta_(NormalizeAngle(theta_radians)) {}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::operator*(const Pose2& other) const {
  return Pose2(rotation() * other.translation_ + translation_,
               theta_ + other.theta_);
}

Pose2 Pose2::inverse() const {
  const Eigen::Matrix2d rt = rotation().transpose();
  return Pose2(-(rt * translation_), -theta_);
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& point) const {
  return rotation() * point + translation_;
}

std::string Pose2::ToString() const {
  // Values that round to zero print as 0.000, not -0.000.
  auto shown = [](double v) { return std::abs(v) < 5e-4 ? 0.0 : v; };
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "(%.3f, %.3f, %.3f deg)", shown(x()),
                shown(y()), shown(RadToDeg(theta_)));
  return buffer;
}

PoseError ComparePoses(const Pose2& truth, const Pose2& estimate) {
  PoseError error;
  error.position_m = (truth.translation() - estimate.translation()).norm();
  error.heading_rad =
      std::abs(NormalizeAngle(estimate.theta() - truth.theta()));
  return error;
}

}  // namespace lrfcal
