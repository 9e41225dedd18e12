// Scenarios A-D over random true poses on both shipped maps: how often the
// pose is right, how often a wrong one is flagged, error and time
// percentiles, and for the right ones the RMS error over the Cramer-Rao
// bound (one sweep each, so the bound is one sweep's).

#include <cmath>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "experiments/studies.h"

namespace lrfcal {

ExperimentReport MonteCarloStudy(const ExperimentOptions& options) {
  const int trials = options.trials > 0 ? options.trials : 100;
  const SensorModel model = SensorModel::Sim180();
  ExperimentReport report;
  report.csv = Table({"map", "scenario", "trial", "true_x", "true_y",
                      "true_theta_deg", "x", "y", "theta_deg", "error_mm",
                      "error_deg", "crlb_x_mm", "crlb_y_mm", "crlb_theta_deg",
                      "right", "ambiguous", "bad_fit", "method", "runtime_s"});
  Table table({"map", "scen.", "right", "wrong, flagged", "silently wrong",
               "err. p50 / p90 [mm]", "err. p50 / p90 [deg]",
               "RMS / CRLB x, y, theta", "RT p50 / p95 / max [ms]"});
  const std::vector<std::string> maps = ShippedMapNames();
  const std::string scenarios = "ABCD";
  const size_t total = maps.size() * scenarios.size() * trials;
  size_t done = 0;
  for (const std::string& name : maps) {
    const ShippedMap shipped = LoadShippedMap(options.maps_dir, name);
    CalibrationSettings calibration;
    calibration.num_threads = options.num_threads;
    for (char scenario : scenarios) {
      // The same poses for every scenario, as in scenario_study.
      std::mt19937_64 rng(options.seed);
      int right = 0, flagged = 0;
      std::vector<double> error_mm, error_deg, ms;
      Eigen::Vector3d normalized = Eigen::Vector3d::Zero();
      int normalized_count = 0;
      for (int trial = 0; trial < trials; ++trial) {
        const Pose2 truth = RandomTruePose(*shipped.index, &rng);
        const InitialGuess guess = RandomGuess(scenario, truth, &rng);
        SimulatorOptions sim;
        sim.seed = options.seed * 100000 + trial;
        const Scans scans = Simulate(shipped.map, truth, model, sim);
        const CalibrationResult r =
            Calibrate(*shipped.index, scans, model, guess, calibration);
        const PoseError e = ComparePoses(truth, r.pose);
        const bool ok = IsRight(truth, r);
        right += ok;
        flagged += !ok && !r.IsUsable();
        error_mm.push_back(e.position_m * 1e3);
        error_deg.push_back(RadToDeg(e.heading_rad));
        ms.push_back(r.runtime_s * 1e3);
        const PoseStd& bound = r.observability.bound_std;
        if (ok && !r.degenerate && bound.x_m > 0 && bound.y_m > 0 &&
            bound.theta_rad > 0) {
          const Eigen::Vector3d d(
              (r.pose.x() - truth.x()) / bound.x_m,
              (r.pose.y() - truth.y()) / bound.y_m,
              NormalizeAngle(r.pose.theta() - truth.theta()) / bound.theta_rad);
          normalized += d.cwiseProduct(d);
          ++normalized_count;
        }
        report.csv.AddRow(
            {name, std::string(1, scenario), std::to_string(trial),
             Format("%.4f", truth.x()), Format("%.4f", truth.y()),
             Format("%.3f", RadToDeg(truth.theta())),
             Format("%.4f", r.pose.x()), Format("%.4f", r.pose.y()),
             Format("%.3f", RadToDeg(r.pose.theta())),
             Format("%.2f", error_mm.back()), Format("%.4f", error_deg.back()),
             Format("%.2f", bound.x_m * 1e3), Format("%.2f", bound.y_m * 1e3),
             Format("%.4f", RadToDeg(bound.theta_rad)), ok ? "1" : "0",
             r.ambiguous ? "1" : "0", r.bad_fit ? "1" : "0", r.method,
             Format("%.4f", r.runtime_s)});
        if (options.progress) options.progress(double(++done) / total);
      }
      const Eigen::Vector3d rms =
          (normalized / std::max(1, normalized_count)).cwiseSqrt();
      table.AddRow(
          {name, std::string(1, scenario),
           Format("%.0f%% (%d/%d)", 100.0 * right / trials, right, trials),
           std::to_string(flagged), std::to_string(trials - right - flagged),
           Format("%.1f / %.1f", Percentile(error_mm, 0.5),
                  Percentile(error_mm, 0.9)),
           Format("%.3f / %.3f", Percentile(error_deg, 0.5),
                  Percentile(error_deg, 0.9)),
           normalized_count > 0
               ? Format("%.2f, %.2f, %.2f", rms.x(), rms.y(), rms.z())
               : std::string("-"),
           Format("%.1f / %.1f / %.1f", Percentile(ms, 0.5),
                  Percentile(ms, 0.95), Percentile(ms, 1.0))});
    }
  }
  report.markdown =
      "# Monte Carlo: scenarios A-D over random poses\n\n" +
      Format(
          "%d random true poses per map (inside the walls, at least 0.5 m "
          "from any wall, any heading; the same poses for every scenario), "
          "one `sim180` sweep each, guesses 1-5 m and up to 15 deg off where "
          "given (seed %llu). right = within 20 mm and 0.2 deg, or 5 times the "
          "Cramer-Rao bound where that is larger; flagged = "
          "the report said ambiguous, bad fit or not converged; silently "
          "wrong = neither. Error percentiles over all trials. RMS / CRLB: "
          "the error of the right trials in each component over the "
          "Cramer-Rao bound at the estimate, RMS (1 is the limit for an "
          "unbiased estimator).\n\n",
          trials, static_cast<unsigned long long>(options.seed)) +
      table.Markdown();
  return report;
}

}  // namespace lrfcal
