#ifndef LRFCAL_CORE_INTERNAL_STATISTICS_H_
#define LRFCAL_CORE_INTERNAL_STATISTICS_H_

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lrfcal {
namespace internal {

// 1 / Phi^-1(3/4): the median absolute deviation of a zero-mean normal
// residual times this is its std.
constexpr double kMadToStd = 1.4826;

// Marks 'kept' the smallest half of 'values' (ties kept) when a cut kept
// fewer ('count'): the median scale behind the cut holds below half
// outliers, so a cut that keeps fewer is no inlier test; the best-fitting
// half is least trimmed squares' choice at its breakdown point (Rousseeuw
// 1984). Returns the new count. Trimmed ICP and the refiner's trimmed
// rounds both end their cuts with it.
inline int KeepAtLeastHalf(const std::vector<double>& values, int count,
                           std::vector<char>* kept) {
  const size_t half = (values.size() + 1) / 2;
  if (static_cast<size_t>(count) >= half) return count;
  std::vector<double> sorted = values;
  std::nth_element(sorted.begin(), sorted.begin() + (half - 1), sorted.end());
  const double bound = sorted[half - 1];
  count = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    (*kept)[i] = values[i] <= bound;
    count += (*kept)[i];
  }
  return count;
}

// The median of 'values': the middle one, or the mean of the middle two for
// an even count. CHECKs that there is one.
inline double Median(std::vector<double> values) {
  CHECK(!values.empty());
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 *
         (upper + *std::max_element(values.begin(), values.begin() + mid));
}

// The upper of the middle two for an even count, the middle one for an odd
// (one nth_element, no mean), reordering 'values' in place: for the loops
// that keep a scratch vector rather than copy. CHECKs that there is one.
template <typename T>
T UpperMedianInPlace(std::vector<T>* values) {
  CHECK(!values->empty());
  const size_t mid = values->size() / 2;
  std::nth_element(values->begin(), values->begin() + mid, values->end());
  return (*values)[mid];
}

// The same of a copy.
inline double UpperMedian(std::vector<double> values) {
  return UpperMedianInPlace(&values);
}

// The smallest k with P(X <= k) >= 0.99 for X ~ Binomial(n, p): summed
// term by term while the variance is small (P(X = 0) stays far from
// underflow), else the normal approximation's 99% point (z = 2.326).
inline int BinomialQuantile99(int n, double p) {
  const double variance = n * p * (1.0 - p);
  if (variance > 25.0) {
    return static_cast<int>(std::ceil(n * p + 2.326 * std::sqrt(variance)));
  }
  double term = std::pow(1.0 - p, n);  // P(X = 0)
  double sum = term;
  int k = 0;
  while (sum < 0.99 && k < n) {
    term *= (n - k) / (k + 1.0) * p / (1.0 - p);
    sum += term;
    ++k;
  }
  return k;
}

// P(X >= k) for X ~ Binomial(n, p), summed in logs from k up (every term
// finite for n in the millions): an audit's p-value of k beams through a
// wall that lets through a share p of them.
inline double BinomialSurvival(int k, int n, double p) {
  if (k <= 0) return 1.0;
  if (k > n) return 0.0;
  if (!(p > 0.0)) return 0.0;
  if (!(p < 1.0)) return 1.0;
  const double log_p = std::log(p), log_q = std::log1p(-p);
  const double log_n = std::lgamma(n + 1.0);
  double sum = 0.0;
  for (int i = k; i <= n; ++i) {
    const double term =
        std::exp(log_n - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                 i * log_p + (n - i) * log_q);
    sum += term;
    // The terms fall geometrically past the mean: the rest is negligible.
    if (i > n * p && term < 1e-17 * sum) break;
  }
  return std::min(1.0, sum);
}

// P(X > x) for X ~ chi-square with 'dof' >= 1 degrees of freedom: the
// p-value of a squared Mahalanobis length. Closed forms for one and two
// degrees of freedom, then Q(x; k + 2) = Q(x; k) + (x/2)^(k/2) e^(-x/2) /
// Gamma(k/2 + 1) (Abramowitz and Stegun 26.4.8).
inline double ChiSquareSurvival(double x, int dof) {
  if (!(x > 0.0)) return 1.0;
  const double half = 0.5 * x;
  double q = dof % 2 == 1 ? std::erfc(std::sqrt(half)) : std::exp(-half);
  for (int k = dof % 2 == 1 ? 1 : 2; k + 2 <= dof; k += 2) {
    q += std::exp(0.5 * k * std::log(half) - half - std::lgamma(0.5 * k + 1.0));
  }
  return std::min(1.0, q);
}

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_STATISTICS_H_
