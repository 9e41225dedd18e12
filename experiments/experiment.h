#ifndef LRFCAL_EXPERIMENTS_EXPERIMENT_H_
#define LRFCAL_EXPERIMENTS_EXPERIMENT_H_

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/map.h"
#include "core/pose2.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"

namespace lrfcal {

// data/maps of the source tree this was built from.
std::string DefaultMapsDir();
// experiments/data (real logs) and data/sensors (sensor model files)
// of that tree.
std::string DefaultDataDir();
std::string DefaultSensorsDir();

// What every experiment takes (`build/experiments/lrfcal_study --name=...`).
struct ExperimentOptions {
  uint64_t seed = 1;  // same seed, same tables (timings aside)
  int trials = 0;     // 0: the experiment's own default
  // Where <name>.md, <name>.csv and plots are written; empty: nowhere.
  std::string out_dir;
  // The shipped maps (asymmetric.csv, iter_basement.csv, depot.yaml).
  std::string maps_dir = DefaultMapsDir();
  // The real logs and their sensors' models (the field study).
  std::string data_dir = DefaultDataDir();
  std::string sensors_dir = DefaultSensorsDir();
  int num_threads = 0;  // for Calibrate (0: every core)
  // Told the fraction done; may be empty.
  std::function<void(double)> progress;
};

// Rows of text cells under a header: written as Markdown and as CSV.
class Table {
 public:
  explicit Table(std::vector<std::string> header);
  // CHECKs that 'cells' has one cell per header column.
  void AddRow(std::vector<std::string> cells);

  const std::vector<std::string>& header() const { return header_; }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }
  std::string Markdown() const;
  // RFC 4180: a cell holding a comma, quote or line break is quoted.
  std::string Csv() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

struct ExperimentReport {
  std::string markdown;  // the whole text: what was run, tables, remarks
  Table csv{{}};         // the rows behind it, one per trial or case
  std::vector<std::string> files;  // plots and other files written
};

struct Experiment {
  std::string name;
  std::string summary;
  std::function<ExperimentReport(const ExperimentOptions&)> run;
};
const std::vector<Experiment>& Experiments();
// Nullptr for an unknown name.
const Experiment* FindExperiment(const std::string& name);

// Runs 'experiment' and, when options.out_dir is set, writes
// <out_dir>/<name>.md and .csv (atomically).
ExperimentReport RunExperiment(const Experiment& experiment,
                               const ExperimentOptions& options);

// ---- Pieces the experiments share ----

// A shipped map and its index.
struct ShippedMap {
  std::string name;
  Map map;
  std::unique_ptr<MapIndex> index;
};
// Loads <maps_dir>/<name>.csv; throws InputError when it cannot.
ShippedMap LoadShippedMap(const std::string& maps_dir, const std::string& name);
// The two maps of the studies: "asymmetric" and "iter_basement".
std::vector<std::string> ShippedMapNames();

// A true pose uniformly inside the walls, at least 'min_wall_distance_m'
// from every wall, any heading.
Pose2 RandomTruePose(const MapIndex& index, std::mt19937_64* rng,
                     double min_wall_distance_m = 0.5);
// The guess of 'scenario' ('A'..'D') for 'truth': the parts it has, the
// position 1-5 m off and the heading up to 15 degrees off.
InitialGuess RandomGuess(char scenario, const Pose2& truth,
                         std::mt19937_64* rng);
// The guess with the parts of 'scenario' taken from 'pose' exactly.
InitialGuess GuessFrom(char scenario, const Pose2& pose);

// The q-quantile (0..1) of 'values' (nearest rank); NaN when empty.
double Percentile(std::vector<double> values, double q);
// printf into a std::string.
// Seconds of the steady clock since 'start': what a study's row times.
double SecondsSince(std::chrono::steady_clock::time_point start);
std::string Format(const char* format, ...)
    __attribute__((format(printf, 1, 2)));

// A trial counts as right when its error is within the larger of a fixed
// tolerance (20 mm and 0.2 degrees: what one sim180 sweep of 361 beams
// gives a few times over) and 'bound_stds' times the Cramer-Rao bound of
// the result (a sweep of few beams, or a far-off sensor, is noisier).
// A wrong pose is another place: metres or degrees away.
struct RightTolerance {
  double position_m = 0.02;
  double heading_rad = 0.2 * M_PI / 180.0;
  double bound_stds = 5.0;
};
bool IsRight(const Pose2& truth, const CalibrationResult& result,
             const RightTolerance& tolerance = RightTolerance());

}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_EXPERIMENT_H_
