// lrfcal calibrate: one sensor's pose from its scans and the map
// (apps/commands.h).

#include <gflags/gflags.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "apps/commands.h"
#include "apps/network_resume.h"
#include "apps/report.h"
#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/map_index.h"
#include "plot/calibration_plot.h"
#include "plot/plot.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"

DEFINE_double(x, 0.0, "calibrate: guessed x (m); leave out if unknown.");
DEFINE_double(y, 0.0, "calibrate: guessed y (m); leave out if unknown.");
DEFINE_double(theta_deg, 0.0,
              "calibrate: guessed heading (deg); leave out if unknown.");
DEFINE_double(map_std_m, 0.0,
              "calibrate: how far the map's walls may lie from the real ones "
              "(m, one std). Default: a grid map's from its cell size, a map "
              "of points' from their scatter, a drawing (CSV, DXF) 0, taken "
              "as built.");
DEFINE_bool(mirrored, false,
            "calibrate: the sensor is mounted upside down (its beam angles "
            "run clockwise in the map). A pose that fails gets a note when "
            "the mirrored beams fit decisively better.");
DEFINE_string(loss, "trimmed",
              "calibrate: robust loss: trimmed, huber, cauchy, or none (the "
              "paper's method end to end: plain ICP, plain least squares; "
              "the robust ones also trim ICP).");
DEFINE_string(correspondence, "segment",
              "calibrate: match beams to the exact wall ('segment') or to the "
              "nearest sampled map point ('sampled_point', the paper).");
DEFINE_string(icp, "point_to_point",
              "calibrate: how ICP solves each iteration: 'point_to_point' (the "
              "paper's closed form by SVD; alias 'svd') or 'point_to_line' "
              "(to the matched wall, a fifth of the iterations; segment "
              "correspondence only).");
DEFINE_double(points_per_metre, 50.0,
              "calibrate: density of the sampled map points (the paper: 50; "
              "at most 1000). Left at its default, over 100 km of walls are "
              "sampled as densely as the 5 million points the index holds "
              "allow (exact for --correspondence=segment).");
DEFINE_string(
    method, "auto",
    "calibrate: initialiser: auto (by the guess: icp, sweep, voting or "
    "vertex, with fallbacks), or one forced alone: icp, sweep, voting, "
    "vertex, grid, bnb.");
DEFINE_string(estimate, "",
              "calibrate: also estimate the sensor's range error with the "
              "pose: 'range_bias', or 'range_bias,range_scale' (the ranges "
              "read as scale x true + bias). Off by default: with an "
              "unbiased sensor it only widens the pose's std.");
DEFINE_string(truth, "",
              "calibrate: true pose X,Y,THETA_DEG when known (simulated "
              "scans): the errors are printed and reported.");

namespace lrfcal {
namespace {

void PrintComparison(const char* label, const Pose2& pose, const Pose2& truth) {
  const PoseError e = ComparePoses(truth, pose);
  std::printf("  %-9s %-32s error %9.1f mm %8.3f deg\n", label,
              pose.ToString().c_str(), e.position_m * 1e3,
              RadToDeg(e.heading_rad));
}

// The inputs, read and checked: the map, the model and the scans, with
// every warning on stderr.
struct CalibrateInputs {
  Map map;
  SensorModel model;
  Scans scans;
};

CalibrateInputs LoadCalibrateInputs(const CalibrateArgs& args) {
  const ReportContext& context = args.context;
  CalibrateInputs in{LoadMapWarning(context.map_path, args.map_options),
                     LoadSensorModel(context.sensor),
                     {}};
  std::vector<std::string> scan_warnings;
  in.scans = LoadScans(context.scans_path, &scan_warnings);
  for (const std::string& w : scan_warnings) {
    std::fprintf(stderr, "lrfcal: warning: %s: %s\n",
                 context.scans_path.c_str(), w.c_str());
  }
  CheckScansWithModel(in.scans, in.model, context.scans_path, context.sensor);
  // Before Calibrate, whose global search over a map in the wrong units
  // may stop at its raster cap.
  for (const std::string& w : MapScaleWarnings(in.scans, in.map.bounds())) {
    std::fprintf(stderr, "lrfcal: warning: %s: %s\n", context.map_path.c_str(),
                 w.c_str());
  }
  return in;
}

// Runs the calibration; 'context' learns the map's actual sampling.
CalibrationResult Fit(const CalibrateInputs& in, ReportContext* context) {
  const Calibrator calibrator(in.map, context->options);
  const MapIndex& index = calibrator.index();
  const double asked_per_metre =
      calibrator.settings().map_index.points_per_metre;
  if (index.points_per_metre() < asked_per_metre) {
    std::fprintf(stderr,
                 "lrfcal: warning: %s: %.0f km of walls sampled at %.3g points "
                 "per metre, not %g: the most the map index holds "
                 "(exact for the segment correspondence)\n",
                 context->map_path.c_str(), in.map.TotalLength() / 1e3,
                 index.points_per_metre(), asked_per_metre);
    context->points_per_metre_used = index.points_per_metre();
  }
  return calibrator.Calibrate(in.scans, in.model, context->guess);
}

// What a user sees: the summary line, notes, the errors against a known
// truth, where the report and plot went.
void PrintCalibration(const CalibrationResult& result,
                      const CalibrateArgs& args) {
  const ReportContext& context = args.context;
  std::printf("lrfcal: %s\n", SummaryLine(result).c_str());
  for (const std::string& note : result.notes) {
    std::printf("  note      %s\n", note.c_str());
  }
  if (context.truth) {
    if (ScenarioOf(context.guess) == Scenario::kA) {
      const Pose2 guess(*context.guess.x, *context.guess.y,
                        *context.guess.theta_rad);
      PrintComparison("guess", guess, *context.truth);
    }
    PrintComparison("estimate", result.pose, *context.truth);
    std::printf("  %-9s %s\n", "truth", context.truth->ToString().c_str());
  }
  if (!args.out_path.empty())
    std::printf("  report    %s\n", args.out_path.c_str());
  if (!args.plot_path.empty())
    std::printf("  plot      %s\n", args.plot_path.c_str());
}

// 0 for a pose to use, 1 for one not to use as it is; no walls in view is
// bad input (2), thrown.
int ExitCodeOf(const CalibrationResult& result, const ReportContext& context) {
  switch (result.status) {
    case CalibrationStatus::kOk:
      return kExitOk;
    case CalibrationStatus::kNoWallsInView:
      // No walls in view is unusable input, not a pose: the scans' when
      // they hold too few beams, else the map's (no wall near the guess).
      throw InputError(
          result.beams_used < kMinBeams ? context.scans_path : context.map_path,
          0, result.reason);
    default:
      // A pose, but not one to use as it stands: the summary line and the
      // report say why (ambiguous, degenerate, bad fit, not converged).
      std::fprintf(stderr,
                   "lrfcal: warning: do not use this pose as it is: %s\n",
                   result.reason.c_str());
      return kExitUntrusted;
  }
}

}  // namespace

CalibrateArgs CalibrateArgsFromFlags() {
  CalibrateArgs args;
  ReportContext& context = args.context;
  context.map_path = RequiredFlag("map", FLAGS_map);
  context.scans_path = RequiredFlag("scans", FLAGS_scans);
  context.sensor = FLAGS_sensor;
  if (FlagGiven("x")) context.guess.x = FLAGS_x;
  if (FlagGiven("y")) context.guess.y = FLAGS_y;
  if (FlagGiven("theta_deg"))
    context.guess.theta_rad = cli::HeadingRad("theta_deg", FLAGS_theta_deg);
  const cli::GuessStd guess_std = cli::ParseGuessStd(FLAGS_guess_std);
  context.guess.position_std_m = guess_std.position_m;
  context.guess.heading_std_rad = guess_std.heading_rad;
  if (FLAGS_truth.size()) context.truth = cli::ParsePose("truth", FLAGS_truth);
  // A plot format is checked before the calibration runs, not after.
  if (!FLAGS_plot.empty()) PlotFormatOf(FLAGS_plot);
  args.plot_path = FLAGS_plot;
  args.out_path = FLAGS_out;

  CalibrationOptions& options = context.options;
  if (!ParseLoss(FLAGS_loss, &options.loss)) {
    FlagError("loss", "'" + FLAGS_loss + "' is not one of " + LossNames());
  }
  if (!ParseCorrespondence(FLAGS_correspondence, &options.correspondence)) {
    FlagError("correspondence", "'" + FLAGS_correspondence +
                                    "' is not one of " + CorrespondenceNames());
  }
  if (!ParseIcpMetric(FLAGS_icp, &options.icp_metric)) {
    FlagError("icp", "'" + FLAGS_icp + "' is not one of " + IcpMetricNames());
  }
  if (options.icp_metric == IcpMetric::kPointToLine &&
      options.correspondence != Correspondence::kSegment) {
    FlagError("icp", "point_to_line needs the walls: --correspondence=segment");
  }
  if (!ParseMethod(FLAGS_method, &options.method)) {
    FlagError("method",
              "'" + FLAGS_method + "' is not one of " + MethodNames());
  }
  const std::string missing = MissingGuessFor(options.method, context.guess);
  if (!missing.empty()) {
    FlagError("method", "'" + FLAGS_method + "' needs " + missing +
                            " in the guess (--x, --y, --theta_deg)");
  }
  if (FLAGS_threads < 0) FlagError("threads", "must be >= 0");
  options.num_threads = FLAGS_threads;
  if (isatty(fileno(stderr))) {
    // Long searches tell how far they are, on a terminal only.
    options.progress = [](const std::string& stage, double fraction) {
      std::fprintf(stderr, "\r%s %3.0f%%%s", stage.c_str(), 100.0 * fraction,
                   fraction >= 1.0 ? "\n" : "");
    };
  }
  if (FlagGiven("map_std_m")) {
    if (!(FLAGS_map_std_m >= 0.0 && FLAGS_map_std_m < 1e3)) {
      FlagError("map_std_m", "must be a number of metres >= 0");
    }
    options.map_std_m = FLAGS_map_std_m;
  }
  options.mirrored = FLAGS_mirrored;
  std::stringstream parts(FLAGS_estimate);
  for (std::string part; std::getline(parts, part, ',');) {
    if (part == "range_bias") {
      options.estimate_range_bias = true;
    } else if (part == "range_scale") {
      options.estimate_range_scale = true;
    } else {
      FlagError("estimate",
                "'" + part + "' is not one of range_bias, range_scale");
    }
  }
  if (FlagGiven("points_per_metre")) {
    options.points_per_metre = FLAGS_points_per_metre;
  }
  options.map_name = context.map_path;
  std::string error;
  if (!options.IsValid(&error)) FlagError("points_per_metre", error);
  args.map_options = MapOptionsFromFlags(context.map_path);
  return args;
}

int RunCalibrate(const CalibrateArgs& args) {
  const ReportContext& given = args.context;
  std::vector<InputFile> inputs = {{"map file", given.map_path},
                                   {"scans file", given.scans_path},
                                   SensorInput(given.sensor)};
  CheckOutput("out", args.out_path, inputs);
  inputs.push_back({"report (--out)", args.out_path});
  CheckOutput("plot", args.plot_path, inputs);

  const CalibrateInputs in = LoadCalibrateInputs(args);
  ReportContext context = given;
  // Digests of what was read, so that lrfcal check can tell another map or
  // model from this one.
  context.map_digest = FileDigest(context.map_path);
  const std::string model_file = SensorInput(context.sensor).path;
  if (!model_file.empty()) context.sensor_digest = FileDigest(model_file);
  const CalibrationResult result = Fit(in, &context);
  if (!args.out_path.empty()) {
    WriteFileAtomically(args.out_path,
                        CalibrationReport(result, context).dump(2) + "\n");
  }
  if (!args.plot_path.empty()) {
    CalibrationPlotContext plot_context;
    plot_context.guess = context.guess;
    plot_context.truth = context.truth;
    plot_context.title = "lrfcal calibrate: " + context.scans_path + " (" +
                         in.model.name + ") on " + context.map_path;
    PlotCalibration(in.map, result, plot_context, PlotOptions())
        .Write(args.plot_path);
  }
  PrintCalibration(result, args);
  return ExitCodeOf(result, context);
}

}  // namespace lrfcal
