// Scenario A against the statistical limit: at the paper's true poses on
// both shipped maps, 'trials' runs with fresh noise, 'sweeps' sim180 sweeps
// averaged each, from the paper's guesses. Prints, per map and for x, y and
// theta: the RMS error over the Cramer-Rao bound (1 is the limit), and the
// mean reported std over the empirical std (1 is an honest std).
//
//   build/experiments/lrfcal_accuracy_study [--trials=200] [--sweeps=100]

#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/internal/map_index.h"
#include "core/map.h"
#include "core/simulator.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"

DEFINE_int32(trials, 200, "Runs per map, each with fresh noise.");
DEFINE_int32(sweeps, 100, "Sweeps averaged per run.");
DEFINE_uint64(seed, 1, "Seed of the noise.");
DEFINE_double(window_sigmas, lrfcal::PreprocessOptions().window_sigmas,
              "Preprocessing: Eq. 2's window in stds.");
DEFINE_double(min_incidence_factor,
              lrfcal::RefinerOptions().min_incidence_factor,
              "Refiner: floor of a residual's std, in range stds.");

namespace lrfcal {
namespace {

int Run() {
  struct Case {
    const char* map;
    Pose2 truth, guess;
  };
  const Case cases[] = {
      {"asymmetric", Pose2(75.0, 0.0, DegToRad(90.0)),
       Pose2(73.55, -5.28, DegToRad(73.0))},
      {"iter_basement", Pose2(33.75, 1.0, DegToRad(90.0)),
       Pose2(32.75, 2.0, DegToRad(80.0))},
  };
  const SensorModel model = SensorModel::Sim180();
  std::printf("%d trials of %d averaged sweeps each\n\n", FLAGS_trials,
              FLAGS_sweeps);
  std::printf("| map | | x | y | theta |\n|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const Map map = LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/" +
                            c.map + ".csv");
    CalibrationSettings options;
    options.verify_guess = false;  // the pose, not the search, is measured here
    options.refiner.min_incidence_factor = FLAGS_min_incidence_factor;
    options.preprocess.window_sigmas = FLAGS_window_sigmas;
    const MapIndex index(map, options.map_index);
    InitialGuess guess;
    guess.x = c.guess.x();
    guess.y = c.guess.y();
    guess.theta_rad = c.guess.theta();
    Eigen::Vector3d sum_squared = Eigen::Vector3d::Zero(),
                    sum_std = Eigen::Vector3d::Zero();
    Eigen::Vector3d crlb = Eigen::Vector3d::Zero();
    int with_std = 0;
    for (int trial = 0; trial < FLAGS_trials; ++trial) {
      SimulatorOptions sim;
      sim.num_scans = FLAGS_sweeps;
      sim.seed = FLAGS_seed * 1000003 + trial;
      const CalibrationResult r = Calibrate(
          index, Simulate(map, c.truth, model, sim), model, guess, options);
      const Eigen::Vector3d e(r.pose.x() - c.truth.x(),
                              r.pose.y() - c.truth.y(),
                              NormalizeAngle(r.pose.theta() - c.truth.theta()));
      sum_squared += e.cwiseProduct(e);
      if (r.covariance_valid) {
        sum_std += Eigen::Vector3d(r.std.x_m, r.std.y_m, r.std.theta_rad);
        ++with_std;
      }
      crlb = Eigen::Vector3d(r.observability.bound_std.x_m,
                             r.observability.bound_std.y_m,
                             r.observability.bound_std.theta_rad);
    }
    const Eigen::Vector3d rms = (sum_squared / FLAGS_trials).cwiseSqrt();
    const Eigen::Vector3d mean_std = sum_std / std::max(1, with_std);
    std::printf("| %s | RMS error | %.3f mm | %.3f mm | %.5f deg |\n", c.map,
                rms(0) * 1e3, rms(1) * 1e3, RadToDeg(rms(2)));
    std::printf("| | CRLB | %.3f mm | %.3f mm | %.5f deg |\n", crlb(0) * 1e3,
                crlb(1) * 1e3, RadToDeg(crlb(2)));
    std::printf("| | RMS error / CRLB | %.2f | %.2f | %.2f |\n",
                rms(0) / crlb(0), rms(1) / crlb(1), rms(2) / crlb(2));
    std::printf("| | mean reported std / empirical | %.2f | %.2f | %.2f |\n",
                mean_std(0) / rms(0), mean_std(1) / rms(1),
                mean_std(2) / rms(2));
  }
  return 0;
}

}  // namespace
}  // namespace lrfcal

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return lrfcal::Run();
}
