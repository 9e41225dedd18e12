// The simulated half of the paper's Table 1: the paper's true poses and
// guesses on our two maps (the paper's asymmetric map, and our basement
// model standing in for its ITER map), the paper's simulated sensor, one
// sweep per run (the paper's pp errors of 51-53 mm are one sweep's noise
// of 50 mm), fresh noise per run. Our row beside the paper's.

#include <cmath>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "experiments/studies.h"

namespace lrfcal {
namespace {

// One row of the paper's Table 1 (simulated scenarios).
struct PaperRow {
  const char* map;
  char scenario;
  Pose2 truth;
  Pose2 guess;  // only the scenario's parts count
  Pose2 estimate;
  double pp_err_mm;
  double abs_err_mm, abs_err_deg;
  double runtime_s;  // on an i5
};

Pose2 P(double x, double y, double theta_deg) {
  return Pose2(x, y, DegToRad(theta_deg));
}

const std::vector<PaperRow>& PaperRows() {
  static const std::vector<PaperRow> rows = {
      {"asymmetric", 'A', P(75, 0, 90), P(73.55, -5.28, 73),
       P(75.004, 0.002, 90.0), 53.1, 4.1, 0.0, 4.2},
      {"asymmetric", 'B', P(75, 0, 90), P(73.55, -5.28, 73),
       P(75.008, 0.007, 90.0), 53.1, 10.4, 0.0, 59},
      {"asymmetric", 'C', P(75, 0, 90), P(73.55, -5.28, 73),
       P(65.752, 0.852, 73.0), 4050.3, 9286.9, 17.0, 212},
      {"asymmetric", 'D', P(75, 0, 90), P(73.55, -5.28, 73),
       P(75.013, 0.011, 90.0), 53.4, 17.4, 0.0, 5},
      {"iter_basement", 'A', P(33.75, 1, 90), P(32.75, 2, 80),
       P(33.750, 1.002, 89.9), 50.6, 2.0, 0.1, 4.3},
      {"iter_basement", 'B', P(33.75, 1, 90), P(32.75, 2, 80),
       P(33.750, 1.002, 89.9), 50.6, 2.0, 0.1, 48},
      {"iter_basement", 'C', P(33.75, 1, 90), P(32.75, 2, 80),
       P(27.303, 1.716, 80.0), 1928.5, 6487.0, 10.0, 1143},
      {"iter_basement", 'D', P(33.75, 1, 90), P(32.75, 2, 80),
       P(33.713, 0.989, 90.0), 82.8, 38.5, 0.0, 33},
  };
  return rows;
}

std::string PoseText(const Pose2& p) {
  return Format("(%.3f, %.3f, %.1f)", p.x(), p.y(), RadToDeg(p.theta()));
}

std::string GuessText(char scenario, const Pose2& p) {
  const InitialGuess g = GuessFrom(scenario, p);
  auto part = [](const std::optional<double>& v, const char* format) {
    return v ? Format(format, *v) : std::string("-");
  };
  return "(" + part(g.x, "%.3f") + ", " + part(g.y, "%.3f") + ", " +
         (g.theta_rad ? Format("%.1f", RadToDeg(*g.theta_rad))
                      : std::string("-")) +
         ")";
}

}  // namespace

ExperimentReport Table1Study(const ExperimentOptions& options) {
  const int trials = options.trials > 0 ? options.trials : 20;
  const SensorModel model = SensorModel::Sim180();
  ExperimentReport report;
  report.csv = Table({"map", "scenario", "trial", "x", "y", "theta_deg",
                      "e_pp_mm", "error_mm", "error_deg", "right", "ambiguous",
                      "method", "runtime_s"});
  Table table({"map", "scen.", "who", "P_t [m, m, deg]", "P_i [m, m, deg]",
               "P_f [m, m, deg]", "pp err. [mm]", "abs. err. [mm, deg]",
               "RT [s]", "right"});
  std::string current_map;
  std::unique_ptr<ShippedMap> shipped;
  const size_t total = PaperRows().size() * trials;
  size_t done = 0;
  for (const PaperRow& row : PaperRows()) {
    if (row.map != current_map) {
      shipped = std::make_unique<ShippedMap>(
          LoadShippedMap(options.maps_dir, row.map));
      current_map = row.map;
    }
    CalibrationSettings calibration;
    calibration.num_threads = options.num_threads;
    const InitialGuess guess = GuessFrom(row.scenario, row.guess);
    std::vector<double> e_pp, error_mm, error_deg, runtime;
    int right = 0;
    Pose2 first;
    for (int trial = 0; trial < trials; ++trial) {
      SimulatorOptions sim;
      sim.seed = options.seed * 100000 + trial;
      const Scans scans = Simulate(shipped->map, row.truth, model, sim);
      const CalibrationResult r =
          Calibrate(*shipped->index, scans, model, guess, calibration);
      const PoseError e = ComparePoses(row.truth, r.pose);
      if (trial == 0) first = r.pose;
      e_pp.push_back(r.rms_error_m * 1e3);
      error_mm.push_back(e.position_m * 1e3);
      error_deg.push_back(RadToDeg(e.heading_rad));
      runtime.push_back(r.runtime_s);
      const bool ok = IsRight(row.truth, r);
      right += ok;
      report.csv.AddRow(
          {row.map, std::string(1, row.scenario), std::to_string(trial),
           Format("%.4f", r.pose.x()), Format("%.4f", r.pose.y()),
           Format("%.3f", RadToDeg(r.pose.theta())),
           Format("%.2f", e_pp.back()), Format("%.2f", error_mm.back()),
           Format("%.4f", error_deg.back()), ok ? "1" : "0",
           r.ambiguous ? "1" : "0", r.method, Format("%.4f", r.runtime_s)});
      if (options.progress) options.progress(double(++done) / total);
    }
    const std::string scen(1, row.scenario);
    table.AddRow({row.map, scen, "paper", PoseText(row.truth),
                  GuessText(row.scenario, row.guess), PoseText(row.estimate),
                  Format("%.1f", row.pp_err_mm),
                  Format("(%.1f, %.1f)", row.abs_err_mm, row.abs_err_deg),
                  Format("%g", row.runtime_s), ""});
    table.AddRow({"", "", "**lrfcal**", PoseText(row.truth),
                  GuessText(row.scenario, row.guess), PoseText(first),
                  Format("%.1f", Percentile(e_pp, 0.5)),
                  Format("(%.1f, %.2f)", Percentile(error_mm, 0.5),
                         Percentile(error_deg, 0.5)),
                  Format("%.3f", Percentile(runtime, 0.5)),
                  Format("%d/%d", right, trials)});
  }
  report.markdown =
      "# Table 1, simulated half: the paper's and ours\n\n" +
      Format(
          "The paper's true poses P_t and guesses P_i (a `-` is a part not "
          "given: scenario A has all three, B the position, C the heading, D "
          "nothing), its simulated sensor (`sim180`: 180 deg, sigma 50 mm, "
          "0.5 deg), one sweep per run. Our rows: P_f of the first run; pp "
          "err. (the root of Eq. 1), abs. err. and RT are medians over %d "
          "runs with fresh noise (seed %llu); right = within 20 mm and 0.2 "
          "deg (or 5 Cramer-Rao bounds if larger). The paper's ITER map is not "
          "public: `iter_basement` is our "
          "model of a basement with repeated rooms, so its rows compare "
          "methods, not maps. The paper's times are from an i5; ours from "
          "the machine that ran this (see RT).\n\n",
          trials, static_cast<unsigned long long>(options.seed)) +
      table.Markdown();
  return report;
}

}  // namespace lrfcal
