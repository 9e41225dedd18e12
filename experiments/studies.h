#ifndef LRFCAL_EXPERIMENTS_STUDIES_H_
#define LRFCAL_EXPERIMENTS_STUDIES_H_

#include <vector>

#include "experiments/experiment.h"

namespace lrfcal {

// One function per experiment of Experiments(); each file of experiments/
// holds one.
ExperimentReport Table1Study(const ExperimentOptions& options);
ExperimentReport MonteCarloStudy(const ExperimentOptions& options);
ExperimentReport ScalingStudy(const ExperimentOptions& options);
ExperimentReport FiguresStudy(const ExperimentOptions& options);
ExperimentReport FieldStudy(const ExperimentOptions& options);
// The field study on the sweeps 'test_sweeps' (indices into the log)
// instead of options.trials sweeps spread over it (empty: those); for
// short runs.
ExperimentReport FieldStudyOfSweeps(const ExperimentOptions& options,
                                    const std::vector<int>& test_sweeps);
ExperimentReport OutliersStudy(const ExperimentOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_STUDIES_H_
