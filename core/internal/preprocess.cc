#include "core/internal/preprocess.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/internal/statistics.h"

namespace lrfcal {

using internal::Median;
namespace {

double Mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

double SampleStd(const std::vector<double>& v, double mean) {
  if (v.size() < 2) return 0.0;
  double sum = 0.0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / (v.size() - 1));
}

// Leaves out the returns farther than 'sigmas' robust stds (1.4826 x the
// MAD, at least 'min_std_m') from the median (PreprocessOptions).
void RemoveStrays(std::vector<double>* returns, double sigmas,
                  double min_std_m) {
  const double median = Median(*returns);
  std::vector<double> deviations;
  deviations.reserve(returns->size());
  for (double r : *returns) deviations.push_back(std::abs(r - median));
  const double scale = std::max(1.4826 * Median(deviations), min_std_m);
  returns->erase(std::remove_if(returns->begin(), returns->end(),
                                [&](double r) {
                                  return std::abs(r - median) > sigmas * scale;
                                }),
                 returns->end());
}

double StandardNormalCdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

}  // namespace

bool PreprocessOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(min_return_fraction > 0.0 && min_return_fraction <= 1.0)) {
    return fail("min_return_fraction must be in (0, 1]");
  }
  if (!(normality_alpha >= 0.0 && normality_alpha < 1.0)) {
    return fail("normality_alpha must be in [0, 1)");
  }
  if (!(window_sigmas > 0.0)) return fail("window_sigmas must be positive");
  if (min_returns_for_normality_test < 3) {
    return fail("min_returns_for_normality_test must be >= 3");
  }
  if (!(stray_sigmas == 0.0 || stray_sigmas >= 3.0)) {
    return fail("stray_sigmas must be 0 (off) or at least 3");
  }
  return true;
}

NormalityTest AndersonDarlingTest(std::vector<double> samples) {
  NormalityTest result;
  const size_t n = samples.size();
  if (n < 3) return result;
  const double mean = Mean(samples);
  const double std = SampleStd(samples, mean);
  if (!(std > 0.0)) return result;
  std::sort(samples.begin(), samples.end());
  // log F(z_i) and log(1 - F(z_i)) of the sorted sample, one erfc each;
  // clamped so that far outliers keep the logs finite.
  std::vector<double> log_cdf(n), log_sf(n);
  for (size_t i = 0; i < n; ++i) {
    const double f = std::clamp(StandardNormalCdf((samples[i] - mean) / std),
                                1e-300, 1.0 - 1e-16);
    log_cdf[i] = std::log(f);
    log_sf[i] = std::log1p(-f);
  }
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sum += (2.0 * i + 1.0) * (log_cdf[i] + log_sf[n - 1 - i]);
  }
  const double a2 = -static_cast<double>(n) - sum / n;
  const double a = a2 * (1.0 + 0.75 / n + 2.25 / (static_cast<double>(n) * n));
  // p-value approximations of D'Agostino and Stephens (1986), Table 4.9.
  double p;
  if (a >= 0.6) {
    p = std::exp(1.2937 - 5.709 * a + 0.0186 * a * a);
  } else if (a >= 0.34) {
    p = std::exp(0.9177 - 4.279 * a - 1.38 * a * a);
  } else if (a >= 0.2) {
    p = 1.0 - std::exp(-8.318 + 42.796 * a - 59.938 * a * a);
  } else {
    p = 1.0 - std::exp(-13.436 + 101.14 * a - 223.73 * a * a);
  }
  result.statistic = a;
  result.p_value = std::clamp(p, 0.0, 1.0);
  result.tested = true;
  return result;
}

double SigmaWindowMean(const std::vector<double>& samples,
                       double window_sigmas) {
  CHECK(!samples.empty());
  CHECK_GT(window_sigmas, 0.0);
  const double mean = Mean(samples);
  const double std = SampleStd(samples, mean);
  double sum = 0.0;
  int count = 0;
  for (double x : samples) {
    if (std::abs(x - mean) <= window_sigmas * std) {
      sum += x;
      ++count;
    }
  }
  // Only when every sample is more than one std from the mean, which needs
  // two clusters of equal weight: the mean is then the honest summary.
  return count > 0 ? sum / count : mean;
}

std::vector<Eigen::Vector2d> PreprocessedScan::Points() const {
  std::vector<Eigen::Vector2d> points(size());
  for (size_t i = 0; i < size(); ++i) {
    points[i] = ranges_m[i] * Eigen::Vector2d(std::cos(angles_rad[i]),
                                              std::sin(angles_rad[i]));
  }
  return points;
}

PreprocessedScan Preprocess(const Scans& scans, const SensorModel& model,
                            const PreprocessOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(!scans.empty());
  const size_t num_beams = scans.front().size();
  for (const Scan& s : scans) CHECK_EQ(s.size(), num_beams);

  PreprocessedScan out;
  out.num_sweeps = static_cast<int>(scans.size());
  out.beams_total = static_cast<int>(num_beams);
  const int min_returns = std::max(
      1, static_cast<int>(
             std::ceil(options.min_return_fraction * scans.size() - 1e-9)));
  // The test is meaningless when rounding to the linear resolution makes the
  // sample nearly discrete; only test when the spread dwarfs the resolution.
  const double min_testable_std = 4.0 * model.linear_resolution_m;

  std::vector<double> returns;
  double pooled_variance = 0.0;
  int pooled_dof = 0;
  for (size_t i = 0; i < num_beams; ++i) {
    returns.clear();
    for (const Scan& s : scans) {
      const double r = s.ranges_m[i];
      if (!Scan::IsValidRange(r)) continue;
      // Below the model's min range a sensor reports no distance (the
      // URG-04LX's 0-19 mm are error codes; others see their own window):
      // no return, as NaN is.
      if (r < model.min_range_m) {
        ++out.returns_below_min_range;
        continue;
      }
      returns.push_back(r);
    }
    if (returns.empty()) continue;  // no echo: not a beam to use or count
    if (static_cast<int>(returns.size()) < min_returns) {
      ++out.beams_dropped_few_returns;
      continue;
    }
    if (options.stray_sigmas > 0.0 &&
        static_cast<int>(returns.size()) >=
            options.min_returns_for_normality_test) {
      const size_t before = returns.size();
      RemoveStrays(&returns, options.stray_sigmas, model.std_m);
      out.returns_dropped_stray += static_cast<int>(before - returns.size());
    }
    const double mean = Mean(returns);
    const double std = SampleStd(returns, mean);
    if (static_cast<int>(returns.size()) >=
            options.min_returns_for_normality_test &&
        std > min_testable_std) {
      const NormalityTest test = AndersonDarlingTest(returns);
      if (test.tested && test.p_value < options.normality_alpha) {
        ++out.beams_dropped_non_normal;
        continue;
      }
    }
    if (returns.size() >= 2) {
      pooled_variance += std * std * (returns.size() - 1);
      pooled_dof += static_cast<int>(returns.size()) - 1;
    }
    out.angles_rad.push_back(scans.front().angles_rad[i]);
    out.ranges_m.push_back(
        returns.size() == 1 ? returns[0]
                            : SigmaWindowMean(returns, options.window_sigmas));
    out.num_returns.push_back(static_cast<int>(returns.size()));
  }
  if (pooled_dof > 0)
    out.sigma_one_return_m = std::sqrt(pooled_variance / pooled_dof);
  // The model's std, averaged down by the returns: the sample std of a
  // single beam would be noisy itself, and with one sweep there is none.
  for (int n : out.num_returns) {
    out.range_std_m.push_back(model.std_m / std::sqrt(static_cast<double>(n)));
  }
  return out;
}

void MirrorBeams(PreprocessedScan* scan) {
  for (double& angle : scan->angles_rad) angle = -angle;
  std::reverse(scan->angles_rad.begin(), scan->angles_rad.end());
  std::reverse(scan->ranges_m.begin(), scan->ranges_m.end());
  std::reverse(scan->range_std_m.begin(), scan->range_std_m.end());
  std::reverse(scan->num_returns.begin(), scan->num_returns.end());
}

}  // namespace lrfcal
