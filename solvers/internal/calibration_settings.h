#ifndef LRFCAL_SOLVERS_INTERNAL_CALIBRATION_SETTINGS_H_
#define LRFCAL_SOLVERS_INTERNAL_CALIBRATION_SETTINGS_H_

// Every stage's settings of a calibration, and the one function that makes
// them from what a user chooses (CalibrationOptions, solvers/calibrate.h).
// The fields that CalibrationOptions also has mean what they mean there
// (see its comments); the rest are the stages' own, with working defaults.
// Per scan, the dispatcher then derives from these and the sensor model
// what depends on the beams (each stage's thread count and truncation, the
// refiner's map std and jitter; Dispatcher in calibrate.cc).

#include <functional>
#include <optional>
#include <string>

#include "core/internal/map_index.h"
#include "core/internal/preprocess.h"
#include "solvers/calibrate.h"
#include "solvers/internal/angle_sweep.h"
#include "solvers/internal/branch_and_bound.h"
#include "solvers/internal/grid_search.h"
#include "solvers/internal/icp.h"
#include "solvers/internal/refiner.h"
#include "solvers/internal/vertex_matching.h"
#include "solvers/internal/voting.h"

namespace lrfcal {

struct CalibrationSettings {
  PreprocessOptions preprocess;
  MapIndexOptions map_index;
  IcpOptions icp;
  RefinerOptions refiner;
  AngleSweepOptions sweep;
  VotingOptions voting;
  VertexMatchingOptions vertex;
  GridSearchOptions grid;
  BranchAndBoundOptions bnb;
  // As CalibrationOptions' fields of the same names.
  Method method = Method::kAuto;
  std::optional<double> map_std_m;
  double through_wall_rate = 0.05;
  bool verify_guess = true;
  bool mirrored = false;
  bool suggest_mirrored = true;
  bool estimate_range_bias = false;
  bool estimate_range_scale = false;
  int num_threads = 0;  // sets each initialiser's num_threads
  std::function<void(const std::string&, double)> progress;
  // Candidates are compared by Eq. 1 with each beam's squared distance
  // capped at this many expected stds (NoiseModel::ExpectedM(), one sweep;
  // TruncatedErrorStats; refined ones also pay the cap for each beam that
  // would pass through a wall), so that unmapped objects cost the cap
  // instead of deciding the ranking. Sets the initialisers' truncation_m.
  double truncation_sigmas = 5.0;
  // How many distinct candidates of an initialiser are refined. Ranking
  // on unrefined scores loses the truth now and then on a cluttered map;
  // refining all 8 that voting proposes recovered every such case (voting
  // study over 200 poses on the basement map).
  int refine_candidates = 8;

  bool IsValid(std::string* error) const;
};

// Sets the refiner's 'loss' and whether the final ICP trims: kNone is the
// paper's method end to end (plain ICP, plain least squares); every robust
// loss gets trimmed ICP, which hands it a start the clutter did not pull.
void UseLoss(LossType loss, CalibrationSettings* options);

// How far the walls of 'map' may lie from the real ones, one std, under
// 'settings' (NoiseModel::map_m): the option when set, else the map's own.
double MapStdOf(const CalibrationSettings& settings, const Map& map);

// The settings that 'options' asks for: the loss (UseLoss), one
// correspondence for ICP and the refiner, ICP's metric, the map's sampling
// (thinned to fit unless a density was asked for), and the choices both
// structs share. The CLI, a network config and the library all calibrate
// through this; ResolveSettings(CalibrationOptions()) is
// CalibrationSettings().
CalibrationSettings ResolveSettings(const CalibrationOptions& options);

// One calibration on an index the caller keeps (what Calibrator::Calibrate
// runs on its own).
CalibrationResult Calibrate(const MapIndex& index, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationSettings& options);

// One calibration, building the map's index first, with 'settings'.
CalibrationResult Calibrate(const Map& map, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationSettings& settings);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_INTERNAL_CALIBRATION_SETTINGS_H_
