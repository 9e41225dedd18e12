#ifndef LRFCAL_CORE_PREPROCESS_H_
#define LRFCAL_CORE_PREPROCESS_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/scan.h"
#include "core/sensor_model.h"

namespace lrfcal {

struct PreprocessOptions {
  // A beam needs at least this fraction of the sweeps to return; fewer and
  // it is dropped (a beam that mostly sees nothing is an edge or a window).
  double min_return_fraction = 0.5;
  // Significance level of the normality test: a beam whose returns are not
  // normal (p < alpha) is dropped, its mean would describe no surface.
  double normality_alpha = 0.01;
  // Below this many returns the test has no power; the beam is kept.
  int min_returns_for_normality_test = 8;

  bool IsValid(std::string* error) const;
};

// Result of the Anderson-Darling test for normality with mean and variance
// estimated from the sample (D'Agostino and Stephens 1986, case 3).
struct NormalityTest {
  double statistic = 0.0;  // A*^2, small-sample corrected
  double p_value = 1.0;
  bool tested = false;  // false: too few samples or no spread to test
};
NormalityTest AndersonDarlingTest(std::vector<double> samples);

// The paper's Eq. 2 average: the mean of the samples within one standard
// deviation of the sample mean. 'samples' must not be empty.
double SigmaWindowMean(const std::vector<double>& samples);

// One averaged sweep: the beams that survived, each with its range and that
// range's standard deviation.
struct PreprocessedScan {
  std::vector<double> angles_rad;
  std::vector<double> ranges_m;
  std::vector<double> range_std_m;
  std::vector<int> num_returns;  // valid returns averaged per beam

  int num_sweeps = 0;
  int beams_total = 0;
  int beams_dropped_few_returns = 0;
  int beams_dropped_non_normal = 0;
  // Pooled sample standard deviation of one return, from beams with enough
  // returns (0 when there were none): to compare with the model's std_m.
  double sigma_one_return_m = 0.0;
  static constexpr const char* kNormalityTest = "Anderson-Darling";

  size_t size() const { return ranges_m.size(); }
  // Beam end points in the sensor frame.
  std::vector<Eigen::Vector2d> Points() const;
};

// Paper §3.1 over the K sweeps of 'scans': per beam, the valid returns are
// tested for normality, then averaged by SigmaWindowMean. With K = 1 the
// valid beams pass through with the model's std. Beams are dropped (and
// counted) for too few returns or a failed normality test.
PreprocessedScan Preprocess(const Scans& scans, const SensorModel& model,
                            const PreprocessOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_PREPROCESS_H_
