// The earlier field study, kept for `lrfcal_study --name=field_points`
// and FieldStudyOfSweeps (`--name=field` is now field_study.cc: three logs,
// random sweeps, occupancy grids). The field half of the paper's Table 1
// (issue 6) on real recorded scans:
// single sweeps of the SICK LMS 200 on the robot that mapped the Intel
// Research Lab, each calibrated as if it were a fixed sensor, in the four
// scenarios, against a wall map made from the other sweeps of the same log,
// and compared with the sweep's recorded (SLAM-corrected) pose. The paper
// measured its sensor's pose by hand (P_m) and reports the relative error
// against it; here the recorded pose is P_m, good to a few centimetres
// (experiments/data/README.md), so a pose counts as right within 10 cm and
// 2 degrees of it.
//
// Maps: for each test sweep its own, made by MergeWallPieces from the
// sweeps that RevisitSweeps allows (none within 60 s of it, none from the
// same visit), so that only the robot's revisits map the walls the sweep
// sees and the SLAM that aligned it with its neighbours cannot flatter it.

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/internal/carmen_log.h"
#include "core/internal/map_index.h"
#include "core/internal/map_points.h"
#include "experiments/field_map.h"
#include "experiments/studies.h"
#include "plot/plot.h"

namespace lrfcal {
namespace {

// One row of the real half of the paper's Table 1 (Hokuyo URG-04LX, 100+
// averaged sweeps, pose measured by hand).
struct PaperFieldRow {
  const char* map;
  char scenario;
  Pose2 measured;
  Pose2 guess;  // only the scenario's parts count
  Pose2 estimate;
  double pp_err_mm;
  double rel_err_mm, rel_err_deg;
  double runtime_s;  // on an i5
};

Pose2 P(double x, double y, double theta_deg) {
  return Pose2(x, y, DegToRad(theta_deg));
}

const std::vector<PaperFieldRow>& PaperFieldRows() {
  static const std::vector<PaperFieldRow> rows = {
      {"Balcony", 'A', P(1.7, 1.4, 330), P(1.7, 1.4, 330),
       P(1.699, 1.452, 329.2), 44.6, 52.5, 0.8, 0.38},
      {"Balcony", 'B', P(1.7, 1.4, 330), P(1.7, 1.4, 330),
       P(1.699, 1.452, 329.2), 44.6, 52.5, 0.8, 4.3},
      {"Balcony", 'C', P(1.7, 1.4, 330), P(1.7, 1.4, 330),
       P(1.667, 1.457, 330.0), 79.6, 66.1, 0.0, 135},
      {"Balcony", 'D', P(1.7, 1.4, 330), P(1.7, 1.4, 330),
       P(1.599, 1.490, 330.7), 70.8, 64.3, 0.7, 1.4},
      {"IPFN", 'A', P(14.75, 0.7, 180), P(14.75, 0.7, 180),
       P(14.713, 0.665, 178.7), 26.3, 51.0, 1.3, 0.44},
      {"IPFN", 'B', P(14.75, 0.7, 180), P(14.75, 0.7, 180),
       P(14.713, 0.665, 178.7), 26.3, 53.0, 1.3, 6.4},
      {"IPFN", 'C', P(14.75, 0.7, 180), P(14.75, 0.7, 180),
       P(14.728, 0.707, 180.0), 41.6, 23.0, 0.0, 279},
      {"IPFN", 'D', P(14.75, 0.7, 180), P(14.75, 0.7, 180),
       P(14.720, 0.665, 178.7), 26.4, 46.7, 1.3, 7},
  };
  return rows;
}

// Angles of the recorded log are in (-180, 180]; the paper's in [0, 360).
std::string PoseText(const Pose2& p) {
  double deg = RadToDeg(p.theta());
  if (deg < 0.0) deg += 360.0;
  return Format("(%.3f, %.3f, %.1f)", p.x(), p.y(), deg);
}

std::string GuessText(const InitialGuess& g) {
  auto part = [](const std::optional<double>& v) {
    return v ? Format("%.3f", *v) : std::string("-");
  };
  std::string heading = "-";
  if (g.theta_rad) {
    double deg = RadToDeg(*g.theta_rad);
    if (deg < 0.0) deg += 360.0;
    heading = Format("%.1f", deg);
  }
  return "(" + part(g.x) + ", " + part(g.y) + ", " + heading + ")";
}

// A row of the study: a scenario as the dispatcher runs it, or the paper's
// scenario A (ICP from the full guess alone).
struct Variant {
  char scenario;
  bool icp_alone;
  const char* label;
  const char* csv_name;
  const char* guess;
};

const std::vector<Variant>& Variants() {
  static const std::vector<Variant> variants = {
      {'A', false, "A", "A", "odometry x, y, theta"},
      {'B', false, "B", "B", "odometry x, y"},
      {'C', false, "C", "C", "odometry theta"},
      {'D', false, "D", "D", "none"},
      {'A', true, "A, ICP alone", "A_icp", "odometry x, y, theta"},
  };
  return variants;
}

// What one calibration of one test sweep gave.
struct Outcome {
  CalibrationResult result;
  PoseError error;
  bool right = false;
  bool flagged = false;  // ambiguous, bad fit or not converged
};

// "error mm, deg", bold when not right, with the result's flags.
std::string OutcomeCell(const Outcome& o) {
  std::string cell = Format("%.0f, %.2f", o.error.position_m * 1e3,
                            RadToDeg(o.error.heading_rad));
  if (!o.right) cell = "**" + cell + "**";
  if (o.result.ambiguous) cell += " amb.";
  if (o.result.bad_fit) cell += " bad";
  if (!o.result.converged) cell += " n.c.";
  return cell;
}

// What the outcomes say, counted: the well-mapped sweeps' failures one by
// one, the rest in sums, the flags' false alarms, and where the paper's
// ICP-only scenario A ends when the dispatcher's does not.
std::string Reading(const std::vector<Variant>& variants,
                    const std::vector<std::vector<Outcome>>& outcomes,
                    const std::vector<double>& explained,
                    const std::vector<int>& sweeps) {
  const size_t count = explained.size();
  std::string text = "Reading it:\n\n";
  std::string failures;
  int poorly = 0;
  for (size_t k = 0; k < count; ++k) {
    if (explained[k] < kWellMapped) {
      ++poorly;
      continue;
    }
    for (size_t v = 0; v < variants.size(); ++v) {
      const Outcome& o = outcomes[v][k];
      if (o.right) continue;
      failures += Format(
          "%s k %zu (sweep %d) %s %.2f m and %.1f deg off (%s)",
          failures.empty() ? "" : ";", k, sweeps[k], variants[v].label,
          o.error.position_m, RadToDeg(o.error.heading_rad),
          o.result.ambiguous ? "flagged ambiguous: another place fits as well"
          : o.flagged        ? "flagged"
                             : "not flagged");
    }
  }
  text += Format("- Well mapped (%zu sweeps): %s.\n", count - poorly,
                 count == static_cast<size_t>(poorly) ? "none"
                 : failures.empty() ? "right in every scenario"
                                    : ("wrong in" + failures).c_str());
  int poor_wrong = 0, poor_flagged = 0, poor_right = 0;
  for (size_t k = 0; k < count; ++k) {
    if (explained[k] >= kWellMapped) continue;
    for (size_t v = 0; v + 1 < variants.size(); ++v) {  // A-D
      const Outcome& o = outcomes[v][k];
      poor_right += o.right;
      poor_wrong += !o.right;
      poor_flagged += !o.right && o.flagged;
    }
  }
  text += Format(
      "- Poorly mapped (%d sweeps: what they see no revisit mapped, or only "
      "in passing): %d of %d scenario runs right; %d of the %d wrong ones "
      "flagged. Matching cannot place a sweep whose walls the map lacks: "
      "lrfcal returns the best-fitting pose it finds elsewhere, and the "
      "flags say whether to trust it.\n",
      poorly, poor_right, 4 * poorly, poor_flagged, poor_wrong);
  int right = 0, right_bad = 0;
  std::vector<double> unexplained;
  for (size_t v = 0; v + 1 < variants.size(); ++v) {
    for (size_t k = 0; k < count; ++k) {
      const Outcome& o = outcomes[v][k];
      right += o.right;
      right_bad += o.right && o.result.bad_fit;
      if (o.right) unexplained.push_back(1.0 - explained[k]);
    }
  }
  text += Format(
      "- Bad fit is a false alarm on real scans: %d of the %d right runs "
      "say it, because e_pp is over all beams and those on unmapped "
      "furniture, people and open doors (a median %.0f%% of the beams of "
      "the right runs' sweeps) lift it over 10 sigma. `ambiguous` is the "
      "flag to read here.\n",
      right_bad, right, 100.0 * Percentile(unexplained, 0.5));
  std::vector<double> dispatcher_m, icp_m;
  int dispatcher_flagged = 0;
  const Variant& last = variants.back();
  CHECK(last.icp_alone && last.scenario == 'A');
  for (size_t k = 0; k < count; ++k) {
    if (outcomes[0][k].right) continue;
    dispatcher_m.push_back(outcomes[0][k].error.position_m);
    dispatcher_flagged += outcomes[0][k].flagged;
    icp_m.push_back(outcomes.back()[k].error.position_m);
  }
  if (!dispatcher_m.empty()) {
    text += Format(
        "- Where scenario A is wrong (%zu sweeps), the dispatcher's answer "
        "lies a median %.1f m from P_m, ICP alone (the paper's A) %.2f m: "
        "when the fit at the guess is poor, lrfcal searches further and "
        "returns the best-fitting pose it finds (%d of the %zu flagged) "
        "rather than the poor fit near the guess.\n",
        dispatcher_m.size(), Percentile(dispatcher_m, 0.5),
        Percentile(icp_m, 0.5), dispatcher_flagged, dispatcher_m.size());
  }
  return text + "\n";
}

// The map of all sweeps with the recorded poses of the test sweeps and
// what scenario D made of them.
void PlotField(const Map& map, const std::vector<Pose2>& recorded,
               const std::vector<Outcome>& d, const std::string& path) {
  std::vector<Eigen::Vector2d> points;
  for (const Pose2& p : recorded) points.push_back(p.translation());
  PlotOptions options;
  options.width_px = 1100;
  options.max_view_height_px = 1100;
  options.wall_width_px = 1.0;
  options.arrow_px = 22.0;
  Plot plot(PlotBounds(map, points), options);
  plot.SetTitle(
      "Intel Research Lab: the map of all sweeps, the test sweeps' recorded "
      "poses and scenario D's estimates");
  PlotView& view = plot.map_view();
  view.DrawAxes();
  view.DrawWalls(map);
  const PlotColours& c = options.colours;
  for (size_t k = 0; k < recorded.size(); ++k) {
    view.DrawPose(recorded[k], c.truth, Fill::kHollow, 1.4);
    const Rgb colour = d[k].right ? c.estimate : c.outlier;
    view.DrawPose(d[k].result.pose, colour);
    view.DrawLabel(recorded[k].translation(), std::to_string(k), c.text);
    if (!d[k].right) {
      view.DrawPath({recorded[k].translation(), d[k].result.pose.translation()},
                    c.outlier);
      view.DrawLabel(d[k].result.pose.translation(), std::to_string(k),
                     c.outlier);
    }
  }
  view.DrawScaleBar();
  plot.AddLegend(LegendSymbol::kLine, c.wall,
                 "walls made from all the log's sweeps (intel_map.csv); each "
                 "test sweep was matched against a map without its own visit");
  plot.AddLegend(LegendSymbol::kHollowArrow, c.truth,
                 "recorded pose (P_m) of test sweep k, labelled k");
  plot.AddLegend(LegendSymbol::kArrow, c.estimate,
                 "scenario D estimate within 10 cm and 2 deg of P_m");
  plot.AddLegend(LegendSymbol::kArrow, c.outlier,
                 "scenario D estimate off, dashed from its P_m, labelled k");
  plot.Write(path);
}

}  // namespace

ExperimentReport FieldPointsStudy(const ExperimentOptions& options) {
  return FieldStudyOfSweeps(options, {}, FieldMapKind::kPoints);
}

ExperimentReport FieldStudyOfSweeps(const ExperimentOptions& options,
                                    const std::vector<int>& test_sweeps,
                                    FieldMapKind kind) {
  const bool of_points = kind == FieldMapKind::kPoints;
  const std::string log_name = "intel_field.log";
  const std::string log_path = options.data_dir + "/" + log_name;
  const CarmenLog log = LoadCarmenLog(log_path);
  const std::vector<std::optional<Pose2>> odometry =
      OdometryBeforeSweeps(log_path, log);
  const SensorModel model =
      LoadSensorModel(options.sensors_dir + "/sick_lms200.yaml");
  const int n = static_cast<int>(log.scans.size());
  std::vector<int> sweeps = test_sweeps;
  if (sweeps.empty()) {
    const int spread = std::min(n, options.trials > 0 ? options.trials : 30);
    for (int k = 0; k < spread; ++k) {
      sweeps.push_back(
          static_cast<int>((2 * k + 1) * static_cast<long>(n) / (2 * spread)));
    }
  }
  for (int sweep : sweeps) {
    CHECK(sweep >= 0 && sweep < n) << "the log has no sweep " << sweep;
  }
  const int count = static_cast<int>(sweeps.size());

  // Each sweep's pieces once; each test's map takes those of its revisits.
  const FieldMapOptions map_options;
  const RevisitOptions revisit;
  std::vector<std::vector<WallPiece>> pieces(n);
  // Or each sweep's beam end points in the world, within the same range.
  std::vector<std::vector<Eigen::Vector2d>> points(n);
  for (int j = 0; j < n; ++j) {
    if (!of_points) {
      pieces[j] =
          ExtractWallPieces(log.scans[j], log.laser_poses[j], j, map_options);
      continue;
    }
    const Scan& scan = log.scans[j];
    for (size_t i = 0; i < scan.size(); ++i) {
      const double r = scan.ranges_m[i];
      if (!Scan::IsValidRange(r) || !(r <= map_options.max_range_m)) continue;
      points[j].push_back(log.laser_poses[j] *
                          Eigen::Vector2d(r * std::cos(scan.angles_rad[i]),
                                          r * std::sin(scan.angles_rad[i])));
    }
  }
  PointMapStats point_stats;
  std::vector<double> tolerance_of, unexplained_of;

  // The four scenarios by lrfcal's dispatcher, and the paper's scenario A
  // (ICP from the guess alone, no search around it, no fallback).
  const std::vector<Variant>& variants = Variants();
  std::vector<CalibrationSettings> calibration(variants.size());
  for (size_t v = 0; v < variants.size(); ++v) {
    calibration[v].num_threads = options.num_threads;
    if (variants[v].icp_alone) {
      calibration[v].method = Method::kIcp;
      calibration[v].verify_guess = false;
    }
  }

  ExperimentReport report;
  report.csv =
      Table({"test",       "sweep",     "log_line",        "t_s",
             "scenario",   "ref_x",     "ref_y",           "ref_theta_deg",
             "guess_x",    "guess_y",   "guess_theta_deg", "x",
             "y",          "theta_deg", "e_pp_mm",         "error_mm",
             "error_deg",  "right",     "ambiguous",       "bad_fit",
             "converged",  "method",    "runtime_s",       "map_walls",
             "map_sweeps", "explained"});
  std::vector<std::string> per_sweep_header = {
      "k",        "sweep", "t [s]", "P_m [m, m, deg]", "map walls / sweeps",
      "explained"};
  for (const Variant& v : variants) {
    per_sweep_header.push_back(std::string(v.label) + " [mm, deg]");
  }
  Table per_sweep(per_sweep_header);
  std::vector<std::vector<Outcome>> outcomes(variants.size());
  std::vector<double> explained_of(count), walls_of, sweeps_of;
  std::vector<InitialGuess> guesses(count * variants.size());
  std::vector<Pose2> recorded(count);
  for (int k = 0; k < count; ++k) {
    const int sweep = sweeps[k];
    const Pose2& reference = log.laser_poses[sweep];
    recorded[k] = reference;
    const std::vector<bool> use =
        RevisitSweeps(log.timestamps_s, log.laser_poses, sweep, revisit);
    std::vector<WallPiece> mapping;
    std::vector<Eigen::Vector2d> mapped_points;
    int map_sweeps = 0;
    for (int j = 0; j < n; ++j) {
      if (!use[j]) continue;
      ++map_sweeps;
      mapping.insert(mapping.end(), pieces[j].begin(), pieces[j].end());
      mapped_points.insert(mapped_points.end(), points[j].begin(),
                           points[j].end());
    }
    Map map;
    if (of_points) {
      map =
          Map(WallsFromPoints(mapped_points, PointMapOptions(), &point_stats));
      tolerance_of.push_back(point_stats.tolerance_m);
      unexplained_of.push_back(double(point_stats.unexplained_points) /
                               point_stats.points);
    } else {
      map = MergeWallPieces(mapping, map_options);
    }
    walls_of.push_back(map.segments().size());
    sweeps_of.push_back(map_sweeps);
    const MapIndex index(map, calibration[0].map_index);
    const double explained =
        ExplainedFraction(log.scans[sweep], reference, index, kExplainedM);
    explained_of[k] = explained;
    // The raw odometry is a realistic guess; the reference itself when a
    // sweep has none before it (not so in this log).
    const Pose2 guess_pose = odometry[sweep].value_or(reference);
    const Scans scans = {log.scans[sweep]};
    std::vector<std::string> cells = {
        std::to_string(k),
        std::to_string(sweep),
        Format("%.0f", log.timestamps_s[sweep]),
        PoseText(reference),
        Format("%zu / %d", map.segments().size(), map_sweeps),
        Format("%.0f%%", 100.0 * explained)};
    for (size_t v = 0; v < variants.size(); ++v) {
      const InitialGuess guess = GuessFrom(variants[v].scenario, guess_pose);
      guesses[k * variants.size() + v] = guess;
      Outcome o;
      o.result = Calibrate(index, scans, model, guess, calibration[v]);
      o.error = ComparePoses(reference, o.result.pose);
      o.right = o.error.position_m <= kRightPositionM &&
                RadToDeg(o.error.heading_rad) <= kRightHeadingDeg;
      o.flagged = o.result.ambiguous || o.result.bad_fit || !o.result.converged;
      const CalibrationResult& r = o.result;
      report.csv.AddRow({std::to_string(k),
                         std::to_string(sweep),
                         std::to_string(log.lines[sweep]),
                         Format("%.3f", log.timestamps_s[sweep]),
                         variants[v].csv_name,
                         Format("%.4f", reference.x()),
                         Format("%.4f", reference.y()),
                         Format("%.3f", RadToDeg(reference.theta())),
                         Optional(guess.x, 1.0),
                         Optional(guess.y, 1.0),
                         Optional(guess.theta_rad, 180.0 / M_PI),
                         Format("%.4f", r.pose.x()),
                         Format("%.4f", r.pose.y()),
                         Format("%.3f", RadToDeg(r.pose.theta())),
                         Format("%.2f", r.rms_error_m * 1e3),
                         Format("%.2f", o.error.position_m * 1e3),
                         Format("%.4f", RadToDeg(o.error.heading_rad)),
                         o.right ? "1" : "0",
                         r.ambiguous ? "1" : "0",
                         r.bad_fit ? "1" : "0",
                         r.converged ? "1" : "0",
                         r.method,
                         Format("%.4f", r.runtime_s),
                         std::to_string(map.segments().size()),
                         std::to_string(map_sweeps),
                         Format("%.4f", explained)});
      cells.push_back(OutcomeCell(o));
      outcomes[v].push_back(std::move(o));
      if (options.progress) {
        options.progress(double(k * variants.size() + v + 1) /
                         (count * variants.size()));
      }
    }
    per_sweep.AddRow(cells);
  }

  // The example row of Table 1's layout: the first well-mapped test sweep.
  int example = 0;
  while (example + 1 < count && explained_of[example] < kWellMapped) {
    ++example;
  }
  int well_mapped = 0;
  for (double e : explained_of) well_mapped += e >= kWellMapped;

  Table table({"map", "scen.", "who", "P_m [m, m, deg]", "P_i [m, m, deg]",
               "P_f [m, m, deg]", "pp err. [mm]", "Rel. err. [mm, deg]",
               "RT [s]", "right"});
  for (const PaperFieldRow& row : PaperFieldRows()) {
    table.AddRow({row.map, std::string(1, row.scenario), "paper",
                  PoseText(row.measured),
                  GuessText(GuessFrom(row.scenario, row.guess)),
                  PoseText(row.estimate), Format("%.1f", row.pp_err_mm),
                  Format("(%.1f, %.1f)", row.rel_err_mm, row.rel_err_deg),
                  Format("%g", row.runtime_s), ""});
  }
  Table summary({"scen.", "guess", "right", "wrong, flagged (ambiguous)",
                 "wrong, unflagged", "rel. err. p50 / p90 [mm]",
                 "rel. err. p50 / p90 [deg]", "pp err. p50 [mm]",
                 "RT p50 / max [s]", "right, well mapped",
                 "right: rel. err. p50 / p90 [mm, deg]"});
  for (size_t v = 0; v < variants.size(); ++v) {
    const std::vector<Outcome>& os = outcomes[v];
    std::vector<double> mm, deg, pp, rt, right_mm, right_deg;
    int right = 0, flagged = 0, ambiguous = 0, right_well = 0;
    for (size_t k = 0; k < os.size(); ++k) {
      const Outcome& o = os[k];
      mm.push_back(o.error.position_m * 1e3);
      deg.push_back(RadToDeg(o.error.heading_rad));
      pp.push_back(o.result.rms_error_m * 1e3);
      rt.push_back(o.result.runtime_s);
      right += o.right;
      flagged += !o.right && o.flagged;
      ambiguous += !o.right && o.result.ambiguous;
      right_well += o.right && explained_of[k] >= kWellMapped;
      if (o.right) {
        right_mm.push_back(mm.back());
        right_deg.push_back(deg.back());
      }
    }
    const int wrong = count - right;
    const std::string scen(1, variants[v].scenario);
    if (!variants[v].icp_alone) {
      table.AddRow(
          {"Intel Lab", scen, "**lrfcal**", PoseText(recorded[example]),
           GuessText(guesses[example * variants.size() + v]),
           PoseText(os[example].result.pose),
           Format("%.1f", Percentile(pp, 0.5)),
           Format("(%.1f, %.2f)", Percentile(mm, 0.5), Percentile(deg, 0.5)),
           Format("%.3f", Percentile(rt, 0.5)), Format("%d/%d", right, count)});
    }
    summary.AddRow(
        {variants[v].label, variants[v].guess, Format("%d/%d", right, count),
         Format("%d (%d)", flagged, ambiguous), Format("%d", wrong - flagged),
         Format("%.0f / %.0f", Percentile(mm, 0.5), Percentile(mm, 0.9)),
         Format("%.2f / %.2f", Percentile(deg, 0.5), Percentile(deg, 0.9)),
         Format("%.1f", Percentile(pp, 0.5)),
         Format("%.3f / %.3f", Percentile(rt, 0.5), Percentile(rt, 1.0)),
         Format("%d/%d", right_well, well_mapped),
         Format("%.0f / %.0f, %.2f / %.2f", Percentile(right_mm, 0.5),
                Percentile(right_mm, 0.9), Percentile(right_deg, 0.5),
                Percentile(right_deg, 0.9))});
  }

  if (!options.out_dir.empty() && !of_points) {
    const Map all = MakeFieldMap(log.scans, log.laser_poses, {}, map_options);
    const std::string png = options.out_dir + "/field.png";
    PlotField(all, recorded, outcomes[3], png);  // Variants()[3]: D
    report.files.push_back(png);
  }

  std::string text =
      std::string(of_points ? "# Table 1, field half, on maps of points: "
                            : "# Table 1, field half: ") +
      "real scans of the Intel Research Lab\n\n" +
      (of_points ? "Written by `lrfcal_study --name=field_points "
                   "--out=experiments/results`"
                 : "Written by FieldStudyOfSweeps (the earlier Intel-only "
                   "field study on wall pieces; `--name=field` is now the "
                   "three-log study on occupancy grids)") +
      " (no randomness: the seed is unused; RT is the machine's that ran "
      "it, the paper's an i5's).\n\n";
  text += Format(
      "What: %d single sweeps of the SICK LMS 200 (180 beams over 180 deg) "
      "of experiments/data/%s (the Intel Research Lab log, D. Haehnel, via "
      "Radish; %d sweeps over %.0f s), %s, each "
      "calibrated alone as if it were a fixed sensor (`sick_lms200.yaml`: "
      "sigma %.0f mm, the datasheet's systematic plus statistical error). "
      "P_m is the sweep's recorded laser pose (SLAM-corrected, good to a "
      "few cm: experiments/data/README.md); P_i is the raw odometry, the "
      "last ODOM before the sweep (which starts at the previous sweep's "
      "recorded pose), the parts the scenario gives; `-` a part not given. "
      "A pose is right within %.0f cm and %.0f deg of P_m; flagged = "
      "ambiguous, bad fit (e_pp over 10 sigma) or not converged.\n\n",
      count, log_name.c_str(), n,
      log.timestamps_s.back() - log.timestamps_s.front(),
      test_sweeps.empty() ? "evenly spread over the log" : "chosen by hand",
      model.std_m * 1e3, kRightPositionM * 100, kRightHeadingDeg);
  if (of_points) {
    text += Format(
        "Map: one per test sweep, from the sweeps that revisit its place and "
        "nothing else: every sweep recorded over %.0f s from it and outside "
        "its visit (the run of sweeps around it within %.0f m of it) is "
        "mapped (median %.0f of %d sweeps). The map is a map of points, as "
        "a user would record one: the end points of the mapping sweeps' "
        "beams within %.0f m, moved into the world by their recorded poses "
        "(no line extraction per sweep, no incidence or sweep-count filter), "
        "made walls as LoadMap makes a CSV of x,y points walls "
        "(WallsFromPoints: tolerance from the points' own scatter, median "
        "%.0f mm; median %.0f%% of the points on no wall: people, chairs, "
        "passes that disagree). Median %.0f walls a map. `explained`: the "
        "test sweep's beams that end within %.0f cm of a wall of its map at "
        "P_m; well mapped = %.0f%% or more (%d of %d). Compare the same "
        "sweeps on maps made of wall pieces (FieldStudyOfSweeps, "
        "FieldMapKind::kWallPieces).\n\n",
        revisit.min_separation_s, revisit.visit_radius_m,
        Percentile(sweeps_of, 0.5), n, map_options.max_range_m,
        Percentile(tolerance_of, 0.5) * 1e3,
        Percentile(unexplained_of, 0.5) * 100, Percentile(walls_of, 0.5),
        kExplainedM * 100, 100 * kWellMapped, well_mapped, count);
  } else {
    text += Format(
        "Map: one per test sweep, from the sweeps that revisit its place and "
        "nothing else: every sweep recorded over %.0f s from it and outside "
        "its visit (the run of sweeps around it within %.0f m of it) is "
        "mapped (median %.0f of %d sweeps). Each mapping sweep's straight "
        "pieces (split and merge, the paper's field thresholds, merge slope "
        "3 deg; beams within %.0f m and %.0f deg of the wall normal; pieces of "
        "%.1f m or more) are moved into the world by its recorded pose; "
        "pieces within %.0f deg, %.0f cm of each other's line, overlapping or "
        "less than %.1f m apart and seen from the same side are merged into "
        "walls (total least squares over all their points); walls seen by "
        "fewer than %d sweeps are dropped; wall ends within %.1f m of another "
        "wall's line are joined to it (corners for scenario D). Median %.0f "
        "walls a map. `explained`: the test sweep's beams that end within "
        "%.0f cm of a wall of its map at P_m; well mapped = %.0f%% or more "
        "(%d of %d). experiments/data/intel_map.csv is the map of all %d "
        "sweeps made the same way (for looking at, and drawn in field.png), "
        "never the one a sweep was tested against.\n\n",
        revisit.min_separation_s, revisit.visit_radius_m,
        Percentile(sweeps_of, 0.5), n, map_options.max_range_m,
        RadToDeg(map_options.max_incidence_rad), map_options.min_piece_length_m,
        RadToDeg(map_options.merge_angle_rad), map_options.merge_offset_m * 100,
        map_options.merge_gap_m, map_options.min_sweeps,
        map_options.corner_join_m, Percentile(walls_of, 0.5), kExplainedM * 100,
        100 * kWellMapped, well_mapped, count, n);
  }
  text +=
      "The paper's rows: its real half (Hokuyo URG-04LX, 100+ averaged "
      "sweeps, pose measured by hand, one pose per map). Ours: P_m, P_i and "
      "P_f of test sweep " +
      std::to_string(example) +
      " (the first well mapped); pp err. (root of Eq. 1 over all beams, "
      "unmapped ones included), rel. err. and RT are medians over all test "
      "sweeps; right over all.\n\n" +
      table.Markdown() + "\n" + summary.Markdown() + "\n" +
      Reading(variants, outcomes, explained_of, sweeps) +
      "Per test sweep: rel. err. of each scenario, bold when not right; "
      "amb. = ambiguous, bad = bad fit, n.c. = not converged.\n\n" +
      per_sweep.Markdown();
  report.markdown = text;
  return report;
}

}  // namespace lrfcal
