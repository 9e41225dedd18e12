#ifndef LRFCAL_CORE_INTERNAL_PREPROCESS_H_
#define LRFCAL_CORE_INTERNAL_PREPROCESS_H_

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
  // Eq. 2's window, in sample stds. The paper averages the returns within
  // 1 std of their mean; that throws away a third of good Gaussian returns,
  // and with 100 sweeps it left the pose 1.25-1.45x its Cramer-Rao bound in
  // position, against 1.10-1.20x with 3 stds, which still drops the gross
  // outliers Eq. 2 is for (lrfcal_accuracy_study --window_sigmas=1|3).
  double window_sigmas = 3.0;
  // Below this many returns the test has no power; the beam is kept.
  int min_returns_for_normality_test = 8;
  // Before the test, a return farther than this many robust stds from its
  // beam's median is a stray (a spurious return, a passer-by) and is left
  // out: with 5% spurious returns nearly every beam of 100 sweeps has some,
  // and the test would drop it (the outliers study). The std is 1.4826 x
  // the MAD, at least the model's std_m; 5 of them leave a Gaussian return
  // out with probability 6e-7. Needs min_returns_for_normality_test
  // returns; a beam whose returns are mostly astray keeps a wide MAD and
  // fails the test as before. 0: no stray removal (the paper).
  double stray_sigmas = 5.0;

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

// The paper's Eq. 2 average: the mean of the samples within
// 'window_sigmas' standard deviations of the sample mean (the paper: 1).
// 'samples' must not be empty.
double SigmaWindowMean(const std::vector<double>& samples,
                       double window_sigmas = 1.0);

// Paper §3.1 over the K sweeps of 'scans': per beam, the valid returns
// (strays left out, see PreprocessOptions::stray_sigmas) are tested for
// normality, then averaged by SigmaWindowMean (window from the options). With K
// = 1 the valid beams pass through with the model's std. A return below the
// model's min_range_m is no return. Beams are dropped (and
// counted) for too few returns or a failed normality test.
PreprocessedScan Preprocess(const Scans& scans, const SensorModel& model,
                            const PreprocessOptions& options);

// The beams of an upside-down sensor (CalibrationOptions::mirrored): each
// angle negated, and the order reversed so that angles still ascend (the
// features walk the scan in order).
void MirrorBeams(PreprocessedScan* scan);

}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_PREPROCESS_H_
