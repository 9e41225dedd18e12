#ifndef LRFCAL_EXPERIMENTS_STUDIES_H_
#define LRFCAL_EXPERIMENTS_STUDIES_H_

#include "experiments/experiment.h"

namespace lrfcal {

// One function per experiment of Experiments(); each file of experiments/
// holds one.
ExperimentReport Table1Study(const ExperimentOptions& options);
ExperimentReport MonteCarloStudy(const ExperimentOptions& options);
ExperimentReport ScalingStudy(const ExperimentOptions& options);
ExperimentReport OutliersStudy(const ExperimentOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_STUDIES_H_
