#ifndef LRFCAL_CORE_POSE2_H_
#define LRFCAL_CORE_POSE2_H_

#include <Eigen/Core>
#include <string>

namespace lrfcal {

// Wraps an angle to (-pi, pi]. The one place angles are normalised.
double NormalizeAngle(double radians);

double DegToRad(double degrees);
double RadToDeg(double radians);

// The largest heading an input pose may give (a guess, --pose, a network
// sensor's theta_deg), in degrees: 10,000 (28 turns). Nobody means more;
// 1e308 degrees overflowed to an infinite angle and printed "-nan deg".
// Below it a double still holds the heading to 1e-12 rad, far finer than
// any sensor's beams (1e-3 rad).
constexpr double kMaxHeadingDeg = 1e4;

// A rigid transform of the plane, SE(2): rotation by 'theta' radians, then
// translation by (x, y). As a sensor pose it is T_map_sensor: it maps points
// from the sensor frame into the map frame. Theta is kept normalised.
class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double theta_radians);
  Pose2(const Eigen::Vector2d& translation, double theta_radians);

  double x() const { return translation_.x(); }
  double y() const { return translation_.y(); }
  double theta() const { return theta_; }
  const Eigen::Vector2d& translation() const { return translation_; }
  Eigen::Matrix2d rotation() const;

  // (this * other)(p) == this(other(p)).
  Pose2 operator*(const Pose2& other) const;
  Pose2 inverse() const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& point) const;

  // "x, y, theta_deg" with millimetre and millidegree precision, for humans.
  std::string ToString() const;

 private:
  Eigen::Vector2d translation_ = Eigen::Vector2d::Zero();
  double theta_ = 0.0;
};

// Position error in metres and absolute heading error in radians of
// 'estimate' relative to 'truth'.
struct PoseError {
  double position_m = 0.0;
  double heading_rad = 0.0;
};
PoseError ComparePoses(const Pose2& truth, const Pose2& estimate);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_POSE2_H_
