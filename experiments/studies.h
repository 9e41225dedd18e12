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
// The same with each test sweep's map made of points: the end points of
// its revisit sweeps' beams at their recorded poses, a map recorded
// earlier, which LoadMap would make walls (WallsFromPoints).
ExperimentReport FieldPointsStudy(const ExperimentOptions& options);
enum class FieldMapKind { kWallPieces, kPoints };
ExperimentReport FieldStudyOfSweeps(
    const ExperimentOptions& options, const std::vector<int>& test_sweeps,
    FieldMapKind kind = FieldMapKind::kWallPieces);
ExperimentReport OutliersStudy(const ExperimentOptions& options);
ExperimentReport GridSweepStudy(const ExperimentOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_STUDIES_H_
