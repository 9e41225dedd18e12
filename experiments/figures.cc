// Plots like the paper's Figures 5, 6 and 10, made by lrfcal: for one
// sensor at the paper's true pose on the asymmetric map (one sim180 sweep),
// scenario A's ICP path from the paper's guess (Figure 5), the votes of
// scenario C's voting at the true heading (Figure 6), the features vertex
// matching extracts in scenario D, the grid ICP search's candidates
// (Figure 10), and what lrfcal adds: scenario D on the basement map of
// repeated rooms, where the look-alike rooms come out as candidates and the
// result says ambiguous.

#include <string>
#include <vector>

#include "core/simulator.h"
#include "experiments/studies.h"
#include "features/internal/features.h"
#include "plot/calibration_plot.h"
#include "solvers/internal/voting.h"

namespace lrfcal {
namespace {

struct Figure {
  std::string file;
  std::string caption;
};

}  // namespace

ExperimentReport FiguresStudy(const ExperimentOptions& options) {
  ExperimentReport report;
  report.csv = Table({"figure", "map", "scenario", "method", "x", "y",
                      "theta_deg", "error_mm", "ambiguous", "candidates"});
  const SensorModel model = SensorModel::Sim180();
  std::vector<Figure> figures;
  auto run =
      [&](const ShippedMap& shipped, const Pose2& truth,
          const Pose2& guess_pose, char scenario, Method method,
          const std::string& name, const std::string& caption,
          const std::function<void(Plot*, const CalibrationResult&)>& extra) {
        SimulatorOptions sim;
        sim.seed = options.seed;
        const Scans scans = Simulate(shipped.map, truth, model, sim);
        CalibrationSettings calibration;
        calibration.num_threads = options.num_threads;
        calibration.method = method;
        const InitialGuess guess = GuessFrom(scenario, guess_pose);
        const CalibrationResult r =
            Calibrate(*shipped.index, scans, model, guess, calibration);
        CalibrationPlotContext context;
        context.guess = guess;
        context.truth = truth;
        context.title = caption;
        Plot plot = PlotCalibration(shipped.map, r, context, PlotOptions());
        if (extra) extra(&plot, r);
        const PoseError e = ComparePoses(truth, r.pose);
        report.csv.AddRow(
            {name, shipped.name, std::string(1, scenario), MethodName(method),
             Format("%.4f", r.pose.x()), Format("%.4f", r.pose.y()),
             Format("%.3f", RadToDeg(r.pose.theta())),
             Format("%.2f", e.position_m * 1e3), r.ambiguous ? "1" : "0",
             std::to_string(r.candidates.size())});
        const std::string file = "figure_" + name + ".png";
        if (!options.out_dir.empty()) {
          plot.Write(options.out_dir + "/" + file);
          report.files.push_back(options.out_dir + "/" + file);
        }
        figures.push_back({file, caption});
        if (options.progress) options.progress(figures.size() / 5.0);
      };

  const ShippedMap asymmetric = LoadShippedMap(options.maps_dir, "asymmetric");
  const Pose2 truth(75.0, 0.0, DegToRad(90.0));
  const Pose2 guess(73.55, -5.28, DegToRad(73.0));
  run(asymmetric, truth, guess, 'A', Method::kIcp, "icp_path",
      "Scenario A (Figure 5): ICP from the paper's guess, 5.5 m and 17 deg "
      "off",
      nullptr);
  run(asymmetric, truth, guess, 'C', Method::kVoting, "votes",
      "Scenario C (Figure 6): the votes at the true heading, from a guess 17 "
      "deg off",
      [&](Plot* plot, const CalibrationResult& r) {
        const VoteGrid votes =
            VotesAtHeading(r.preprocessed.Points(), *asymmetric.index,
                           truth.theta(), CalibrationSettings().voting);
        plot->map_view().DrawVotes(votes);
        plot->AddLegend(LegendSymbol::kPatch, PlotColours().outlier,
                        "votes at the true heading (darker: more)");
      });
  run(asymmetric, truth, guess, 'D', Method::kVertex, "features",
      "Scenario D: the segments and corners vertex matching extracted, at "
      "the estimate",
      [&](Plot* plot, const CalibrationResult& r) {
        const ScanFeatures features = ExtractFeatures(
            r.preprocessed.Points(), FeatureOptions::FromSensor(model));
        plot->map_view().DrawFeatures(r.pose, features);
        plot->AddLegend(
            LegendSymbol::kLine, PlotColours().feature_segment,
            Format("features: %zu segments, %zu corners",
                   features.segments.size(), features.vertices.size()));
      });
  run(asymmetric, truth, guess, 'D', Method::kGrid, "grid",
      "Scenario D (Figure 10): ICP from the grid of poses, its candidates",
      nullptr);
  const ShippedMap basement = LoadShippedMap(options.maps_dir, "iter_basement");
  // A pose in one of the basement's repeated rooms (scenario study trial
  // 13 of seed 1).
  run(basement, Pose2(36.0378, 20.645, DegToRad(165.44)), guess, 'D',
      Method::kAuto, "look_alike_rooms",
      "Scenario D in a basement of repeated rooms: every look-alike room is a "
      "candidate, and the result says ambiguous",
      nullptr);

  report.markdown = "# Figures\n\n" +
                    Format(
                        "One `sim180` sweep (seed %llu) at the paper's true "
                        "pose (75, 0, 90 deg) on the asymmetric map from the "
                        "paper's guess (73.55, -5.28, 73 deg), and one in the "
                        "basement's repeated rooms.\n\n",
                        static_cast<unsigned long long>(options.seed));
  for (const Figure& f : figures) {
    report.markdown +=
        "## " + f.caption + "\n\n![" + f.caption + "](" + f.file + ")\n\n";
  }
  report.markdown += report.csv.Markdown();
  return report;
}

}  // namespace lrfcal
