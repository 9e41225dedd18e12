#ifndef LRFCAL_CORE_INTERNAL_STATISTICS_H_
#define LRFCAL_CORE_INTERNAL_STATISTICS_H_

#include <glog/logging.h>

#include <algorithm>
#include <vector>

namespace lrfcal {
namespace internal {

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
// (one nth_element, no mean). CHECKs that there is one.
inline double UpperMedian(std::vector<double> values) {
  CHECK(!values.empty());
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_STATISTICS_H_
