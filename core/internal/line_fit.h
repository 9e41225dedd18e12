#ifndef LRFCAL_CORE_INTERNAL_LINE_FIT_H_
#define LRFCAL_CORE_INTERNAL_LINE_FIT_H_

// A set of 2D points as the moments a total least squares line needs, and
// that line: walls from points (core/internal/map_points.cc), scan lines
// (features/internal/features.cc) and the field study's walls from logs
// (experiments/field_map.cc) keep one kind of running sums.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace lrfcal {
namespace internal {

// Count, sum and sum of outer products of a set of points. They grow one
// point at a time and add up (two sets' union) or subtract (a range of a
// prefix sum) exactly.
struct LineMoments {
  double count = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_outer = Eigen::Matrix2d::Zero();

  void Add(const Eigen::Vector2d& p) {
    count += 1.0;
    sum += p;
    sum_outer += p * p.transpose();
  }
  LineMoments& operator+=(const LineMoments& o) {
    count += o.count;
    sum += o.sum;
    sum_outer += o.sum_outer;
    return *this;
  }
  LineMoments operator-(const LineMoments& o) const {
    LineMoments d;
    d.count = count - o.count;
    d.sum = sum - o.sum;
    d.sum_outer = sum_outer - o.sum_outer;
    return d;
  }
  Eigen::Vector2d Centroid() const { return sum / count; }
  // The points' covariance (over 'count', not 'count' - 1).
  Eigen::Matrix2d Covariance() const {
    const Eigen::Vector2d c = Centroid();
    return sum_outer / count - c * c.transpose();
  }
  // Sum of squared distances to the best line: the smaller eigenvalue of
  // the scatter matrix, in closed form (0 for fewer than 2 points). The
  // sums of squares lose precision far from the origin: centre the points
  // first when they lie far from it.
  double LineCost() const {
    if (count < 2.0) return 0.0;
    const double cxx = sum_outer(0, 0) - sum.x() * sum.x() / count;
    const double cxy = sum_outer(0, 1) - sum.x() * sum.y() / count;
    const double cyy = sum_outer(1, 1) - sum.y() * sum.y() / count;
    const double half_trace = 0.5 * (cxx + cyy);
    const double half_diff = 0.5 * (cxx - cyy);
    return std::max(0.0, half_trace - std::hypot(half_diff, cxy));
  }
};

// A total least squares line: through 'centroid' along 'direction'.
struct LineFit {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d(1, 0);
  double across_m2 = 0.0;  // variance across the line
  double along_m2 = 0.0;   // variance along it

  double Distance(const Eigen::Vector2d& p) const {
    return direction.x() * (p.y() - centroid.y()) -
           direction.y() * (p.x() - centroid.x());
  }
  double Along(const Eigen::Vector2d& p) const {
    return direction.dot(p - centroid);
  }
};

// The line of 'm' (at least 1 point): the principal axis of its covariance.
inline LineFit FitLine(const LineMoments& m) {
  LineFit fit;
  fit.centroid = m.Centroid();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(m.Covariance());
  fit.direction = eigen.eigenvectors().col(1);
  fit.across_m2 = std::max(0.0, eigen.eigenvalues()(0));
  fit.along_m2 = std::max(0.0, eigen.eigenvalues()(1));
  return fit;
}

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_LINE_FIT_H_
