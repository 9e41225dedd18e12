#ifndef LRFCAL_EXPERIMENTS_BENCH_BENCH_CASES_H_
#define LRFCAL_EXPERIMENTS_BENCH_BENCH_CASES_H_

// Shared by the benchmarks: the paper's scenario A cases, their simulated
// data sets, and the error counters over those data sets.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"

namespace lrfcal {
namespace bench {

// Simulated data sets per case: each benchmark iteration takes the next.
constexpr int kDatasets = 20;

struct Case {
  std::string map_name;
  Pose2 truth;
  Pose2 guess;
};

// Table 1's simulated poses and scenario A guesses.
inline const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      {"asymmetric", Pose2(75.0, 0.0, DegToRad(90.0)),
       Pose2(73.55, -5.28, DegToRad(73.0))},
      {"iter_basement", Pose2(33.75, 1.0, DegToRad(90.0)),
       Pose2(32.75, 2.0, DegToRad(80.0))},
  };
  return cases;
}

// data/maps/'name'.csv; needs LRFCAL_SOURCE_DIR.
inline std::string MapPath(const std::string& name) {
  return std::string(LRFCAL_SOURCE_DIR) + "/data/maps/" + name + ".csv";
}

// kDatasets simulations of 'sweeps' sweeps of 'model' at 'c.truth' on 'map',
// seeds 1000, 1001, ...
inline std::vector<Scans> SimulateDatasets(const Map& map, const Case& c,
                                           const SensorModel& model,
                                           int sweeps) {
  std::vector<Scans> datasets;
  for (int k = 0; k < kDatasets; ++k) {
    SimulatorOptions sim;
    sim.num_scans = sweeps;
    sim.seed = 1000 + k;
    datasets.push_back(Simulate(map, c.truth, model, sim));
  }
  return datasets;
}

// The full scenario A guess of 'c'.
inline InitialGuess GuessOf(const Case& c) {
  InitialGuess guess;
  guess.x = c.guess.x();
  guess.y = c.guess.y();
  guess.theta_rad = c.guess.theta();
  return guess;
}

// The errors of the last estimate of each data set, against the truth.
class DatasetErrors {
 public:
  explicit DatasetErrors(const Pose2& truth)
      : truth_(truth), position_m_(kDatasets), heading_rad_(kDatasets) {}

  // The estimate for data set 'dataset' (< kDatasets).
  void Record(int dataset, const Pose2& estimate) {
    const PoseError e = ComparePoses(truth_, estimate);
    position_m_[dataset] = e.position_m;
    heading_rad_[dataset] = e.heading_rad;
    recorded_ = std::max(recorded_, dataset + 1);
  }

  // RMS and maximum over the data sets recorded, as counters 'prefix' +
  // "rms_err_mm", "max_err_mm", "rms_err_deg" and "max_err_deg".
  void SetCounters(benchmark::State* state,
                   const std::string& prefix = "") const {
    if (recorded_ == 0) return;
    const auto first = position_m_.begin();
    state->counters[prefix + "rms_err_mm"] = Rms(position_m_) * 1e3;
    state->counters[prefix + "max_err_mm"] =
        *std::max_element(first, first + recorded_) * 1e3;
    const auto first_heading = heading_rad_.begin();
    state->counters[prefix + "rms_err_deg"] = RadToDeg(Rms(heading_rad_));
    state->counters[prefix + "max_err_deg"] =
        RadToDeg(*std::max_element(first_heading, first_heading + recorded_));
  }

 private:
  double Rms(const std::vector<double>& v) const {
    double s = 0.0;
    for (int i = 0; i < recorded_; ++i) s += v[i] * v[i];
    return std::sqrt(s / recorded_);
  }

  Pose2 truth_;
  std::vector<double> position_m_;
  std::vector<double> heading_rad_;
  int recorded_ = 0;
};

}  // namespace bench
}  // namespace lrfcal

#endif  // LRFCAL_EXPERIMENTS_BENCH_BENCH_CASES_H_
