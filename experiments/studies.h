#ifndef LRFCAL_EXPERIMENTS_STUDIES_H_
#define LRFCAL_EXPERIMENTS_STUDIES_H_

#include <string>
#include <vector>

#include "experiments/experiment.h"

namespace lrfcal {

// One function per experiment of Experiments(); each file of experiments/
// holds one.
ExperimentReport Table1Study(const ExperimentOptions& options);
ExperimentReport MonteCarloStudy(const ExperimentOptions& options);
ExperimentReport ScalingStudy(const ExperimentOptions& options);
ExperimentReport FiguresStudy(const ExperimentOptions& options);
// The field study (field_study.cc): random sweeps of the Intel, ACES and
// FR079 logs on occupancy grids of the robot's other passes.
ExperimentReport FieldStudy(const ExperimentOptions& options);
// The same on the logs named in 'logs' ("intel", "aces", "fr079"; empty:
// all three), for short runs.
ExperimentReport FieldStudyOfLogs(const ExperimentOptions& options,
                                  const std::vector<std::string>& logs);
// The earlier field study (field.cc), Intel only: options.trials sweeps
// spread evenly over the log (default 30), or the sweeps 'test_sweeps'
// (indices into the log) when not empty, each against a map made from its
// revisits' wall pieces (kWallPieces) or of points: the end points of its
// revisit sweeps' beams at their recorded poses, a map recorded earlier,
// which LoadMap would make walls (WallsFromPoints; `--name=field_points`).
ExperimentReport FieldPointsStudy(const ExperimentOptions& options);
enum class FieldMapKind { kWallPieces, kPoints };
ExperimentReport FieldStudyOfSweeps(
    const ExperimentOptions& options, const std::vector<int>& test_sweeps,
    FieldMapKind kind = FieldMapKind::kWallPieces);
ExperimentReport OutliersStudy(const ExperimentOptions& options);
ExperimentReport GridSweepStudy(const ExperimentOptions& options);
// Living with a calibrated network (living.cc): has a sensor moved?
ExperimentReport LivingStudy(const ExperimentOptions& options);
// Its audit part (living_audit.cc): the markdown section, and its rows in
// 'csv'.
std::string LivingAuditSection(const ExperimentOptions& options, int trials,
                               const SensorModel& model, Table* csv);

}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_STUDIES_H_
