// Living with a calibrated network (issue 18): has a sensor moved? On the
// shipped maps at random poses, each sensor is calibrated from 10 sweeps of
// sim180, then checked (CheckPose) against 10 fresh sweeps: unmoved, unmoved
// with a fifth of its beams on a new object, moved 20 mm, turned 0.3 deg;
// and in a corridor with no end in view, moved 50 mm along it (which no
// scan can see) and 20 mm across it.

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "core/internal/file_io.h"
#include "core/simulator.h"
#include "experiments/studies.h"
#include "solvers/internal/parallel.h"
#include "solvers/monitor.h"

namespace lrfcal {
namespace {

constexpr int kSweeps = 10;  // the issue's: 10 sweeps of sim180

// A case of the check: how the fresh sweeps differ from the earlier ones,
// the answer whose share the target bounds, and the bound: false alarms
// ('yes' of an unmoved sensor) at most, detections (or 'cannot_tell' of a
// move no scan can see) at least. A 'cannot_tell' of an unmoved sensor is
// no false alarm, but no answer either: the table counts it apart.
struct Case {
  const char* name;
  const char* map;  // a shipped map, or "corridor"
  Moved counted;
  bool at_most;
  double target;
  const char* target_text;
};

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      {"unmoved", "shipped", Moved::kYes, true, 0.015,
       "false alarms <= 1.5% at the 1% level"},
      {"unmoved, 20% of beams on a new object", "shipped", Moved::kYes, true,
       0.02, "false alarms <= 2%"},
      {"moved 20 mm", "shipped", Moved::kYes, false, 0.95, "detected >= 95%"},
      {"turned 0.3 deg", "shipped", Moved::kYes, false, 0.95,
       "detected >= 95%"},
      {"corridor, moved 50 mm along it", "corridor", Moved::kCannotTell, false,
       0.95, "cannot_tell >= 95%"},
      {"corridor, moved 20 mm across it", "corridor", Moved::kYes, false, 0.95,
       "detected >= 95%"},
  };
  return cases;
}

// Two walls 2 m apart and 200 m long: from near the middle, no beam of
// sim180 (100 m) reaches an end, so a shift along it changes no range.
Map CorridorMap() {
  return Map({{Eigen::Vector2d(-100, 0), Eigen::Vector2d(100, 0)},
              {Eigen::Vector2d(-100, 2), Eigen::Vector2d(100, 2)}});
}

// 'world' with a screen the map lacks across the beams of 'model' from
// 'pose' in a random arc of a fifth of its field of view, at 60% of the
// range each beam reaches there: a new object catching 20% of the beams.
Map WithScreen(const Map& world, const Pose2& pose, const SensorModel& model,
               std::mt19937_64* rng) {
  const int beams = model.NumBeams(), arc = beams / 5;
  std::uniform_int_distribution<int> first_beam(0, beams - arc);
  const int first = first_beam(*rng);
  std::vector<Segment> walls = world.segments();
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  for (int i = first; i <= first + arc; i += 2) {
    const double angle = pose.theta() + model.BeamAngle(std::min(i, beams - 1));
    const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
    const RayHit hit = CastRay(world, pose.translation(), u);
    const double range = hit.segment < 0
                             ? 0.6 * model.max_range_m
                             : 0.6 * std::min(hit.range_m, model.max_range_m);
    const Eigen::Vector2d p = pose.translation() + range * u;
    if (i > first) walls.push_back({previous, p});
    previous = p;
  }
  return Map(walls);
}

struct Row {
  std::string map;
  int trial = 0;
  std::string case_name;
  std::string moved;  // the answer
  bool is_counted = false;
  double p_value = 0.0;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_shift = Eigen::Vector3d::Zero();
  double changed_fraction = 0.0;
  // Each fit's error against the truth in its own covariance's units
  // (squared Mahalanobis, chi-square(3) when the covariance is right): which
  // of the two a false alarm comes from. NaN without a covariance.
  double earlier_z2 = std::nan("");
  double fresh_z2 = std::nan("");
  double seconds = 0.0;
  std::string skipped;  // why the trial has no check ("" when it has)
};

// The true pose of a trial on 'map' and the fresh pose of 'c' from it.
struct Trial {
  Pose2 truth, fresh;
  Map world;  // what the fresh sweeps see
};

Trial MakeTrial(const Case& c, const Map& map, const MapIndex& index,
                const SensorModel& model, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Trial t;
  t.world = map;
  const std::string name = c.name;
  if (std::string(c.map) == "corridor") {
    t.truth = Pose2(-20.0 + 40.0 * u(*rng), 0.5 + u(*rng),
                    DegToRad(20.0 + 140.0 * u(*rng)));
    const bool along = name.find("along") != std::string::npos;
    t.fresh = Pose2(t.truth.x() + (along ? 0.05 : 0.0),
                    t.truth.y() + (along ? 0.0 : 0.02), t.truth.theta());
    return t;
  }
  t.truth = RandomTruePose(index, rng);
  t.fresh = t.truth;
  if (name == "moved 20 mm") {
    const double a = 2.0 * M_PI * u(*rng);
    t.fresh = Pose2(t.truth.x() + 0.02 * std::cos(a),
                    t.truth.y() + 0.02 * std::sin(a), t.truth.theta());
  } else if (name == "turned 0.3 deg") {
    t.fresh = Pose2(t.truth.translation(),
                    t.truth.theta() + (u(*rng) < 0.5 ? -1 : 1) * DegToRad(0.3));
  } else if (name.find("new object") != std::string::npos) {
    t.world = WithScreen(map, t.truth, model, rng);
  }
  return t;
}

// The squared Mahalanobis length of 'fit''s error from 'truth'.
double ErrorZ2(const CalibrationResult& fit, const Pose2& truth) {
  if (!fit.covariance_valid || fit.degenerate) return std::nan("");
  const Eigen::Vector3d e(fit.pose.x() - truth.x(), fit.pose.y() - truth.y(),
                          NormalizeAngle(fit.pose.theta() - truth.theta()));
  return e.dot(fit.covariance.ldlt().solve(e));
}

Row RunTrial(const Case& c, const std::string& map_name,
             const Calibrator& calibrator, const SensorModel& model, int trial,
             uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Trial t =
      MakeTrial(c, calibrator.index().map(), calibrator.index(), model, &rng);
  Row row;
  row.map = map_name;
  row.trial = trial;
  row.case_name = c.name;
  row.true_shift =
      Eigen::Vector3d(t.fresh.x() - t.truth.x(), t.fresh.y() - t.truth.y(),
                      t.fresh.theta() - t.truth.theta());
  SimulatorOptions sim;
  sim.num_scans = kSweeps;
  sim.seed = seed;
  const CalibrationResult first = calibrator.Calibrate(
      Simulate(calibrator.index().map(), t.truth, model, sim), model,
      GuessFrom('A', t.truth));
  const bool corridor = std::string(c.map) == "corridor";
  // The check starts from a usable calibration (or, in the corridor, the
  // degenerate one a corridor gives).
  if (!(first.IsUsable() ||
        (corridor && first.status == CalibrationStatus::kDegenerate))) {
    row.skipped =
        std::string("earlier calibration ") + StatusName(first.status);
    return row;
  }
  EarlierCalibration earlier;
  earlier.pose = first.pose;
  if (first.covariance_valid && !first.degenerate)
    earlier.covariance = first.covariance;
  earlier.num_sweeps = first.preprocessed.num_sweeps;
  sim.seed = seed ^ 0x9e3779b97f4a7c15ULL;
  const auto start = std::chrono::steady_clock::now();
  const CheckResult r = CheckPose(
      calibrator, Simulate(t.world, t.fresh, model, sim), model, earlier);
  row.seconds = SecondsSince(start);
  row.moved = MovedName(r.moved);
  row.is_counted = r.moved == c.counted;
  row.p_value = r.p_value;
  row.shift = r.shift;
  row.changed_fraction = r.changed_fraction;
  row.earlier_z2 = ErrorZ2(first, t.truth);
  row.fresh_z2 = ErrorZ2(r.fresh, t.fresh);
  return row;
}

Table RowsTable(const std::vector<Row>& rows) {
  Table csv({"map", "trial", "case", "moved", "counted", "p_value",
             "shift_x_mm", "shift_y_mm", "shift_theta_deg", "true_x_mm",
             "true_y_mm", "true_theta_deg", "changed_fraction", "earlier_z2",
             "fresh_z2", "seconds", "skipped"});
  for (const Row& r : rows) {
    csv.AddRow(
        {r.map, Format("%d", r.trial), r.case_name, r.moved,
         r.skipped.empty() ? (r.is_counted ? "1" : "0") : "",
         Format("%.4g", r.p_value), Format("%.2f", r.shift(0) * 1e3),
         Format("%.2f", r.shift(1) * 1e3), Format("%.4f", RadToDeg(r.shift(2))),
         Format("%.2f", r.true_shift(0) * 1e3),
         Format("%.2f", r.true_shift(1) * 1e3),
         Format("%.4f", RadToDeg(r.true_shift(2))),
         Format("%.3f", r.changed_fraction), Format("%.3f", r.earlier_z2),
         Format("%.3f", r.fresh_z2), Format("%.4f", r.seconds), r.skipped});
  }
  return csv;
}

std::string Summary(const std::vector<Row>& rows) {
  std::string text =
      "| case | checks | yes | no | cannot_tell | rate | target | met "
      "| median ms |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const Case& c : Cases()) {
    int checks = 0, yes = 0, no = 0, cannot = 0, counted = 0;
    std::vector<double> ms;
    for (const Row& r : rows) {
      if (r.case_name != c.name || !r.skipped.empty()) continue;
      ++checks;
      yes += r.moved == "yes";
      no += r.moved == "no";
      cannot += r.moved == "cannot_tell";
      counted += r.is_counted;
      ms.push_back(r.seconds * 1e3);
    }
    const double share = checks > 0 ? static_cast<double>(counted) / checks : 0;
    const bool met = c.at_most ? share <= c.target : share >= c.target;
    text += Format("| %s | %d | %d | %d | %d | %.1f%% %s | %s | %s | %.1f |\n",
                   c.name, checks, yes, no, cannot, 100.0 * share,
                   MovedName(c.counted), c.target_text, met ? "yes" : "**no**",
                   Percentile(ms, 0.5));
  }
  return text;
}

// The range bias: a sensor that reads every range 20 mm long, 100 sweeps at
// a random pose, calibrated with the estimate and without it.
constexpr double kRangeBiasM = 0.02;
constexpr int kBiasSweeps = 100;

struct BiasRow {
  std::string map;
  int trial = 0;
  bool usable_with = false, usable_without = false;
  std::string status_with, status_without;
  double bias_error_m = 0.0, bias_std_m = 0.0;
  // Each fit's pose error, and its bound's std (the joint bound with the
  // estimate, the pose's own without).
  Eigen::Vector3d error_with = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_without = Eigen::Vector3d::Zero();
  Eigen::Vector3d bound_with = Eigen::Vector3d::Zero();
  Eigen::Vector3d bound_without = Eigen::Vector3d::Zero();
};

Eigen::Vector3d ErrorOf(const Pose2& estimate, const Pose2& truth) {
  return Eigen::Vector3d(estimate.x() - truth.x(), estimate.y() - truth.y(),
                         NormalizeAngle(estimate.theta() - truth.theta()));
}

BiasRow RunBiasTrial(const std::string& map_name, const Calibrator& with,
                     const Calibrator& without, const SensorModel& model,
                     int trial, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Pose2 truth = RandomTruePose(with.index(), &rng);
  SimulatorOptions sim;
  sim.num_scans = kBiasSweeps;
  sim.seed = seed;
  sim.range_bias_m = kRangeBiasM;
  const Scans scans = Simulate(with.index().map(), truth, model, sim);
  const CalibrationResult a =
      with.Calibrate(scans, model, GuessFrom('A', truth));
  const CalibrationResult b =
      without.Calibrate(scans, model, GuessFrom('A', truth));
  BiasRow row;
  row.map = map_name;
  row.trial = trial;
  row.usable_with = a.IsUsable() && a.range_model &&
                    !a.range_model->degenerate && a.range_model->settled;
  row.usable_without = b.IsUsable();
  row.status_with = StatusName(a.status);
  row.status_without = StatusName(b.status);
  if (row.usable_with) {
    row.bias_error_m = a.range_model->bias_m - kRangeBiasM;
    row.bias_std_m = a.range_model->bias_std_m;
    const PoseStd& s = a.range_model->pose_bound_std;
    row.bound_with = Eigen::Vector3d(s.x_m, s.y_m, s.theta_rad);
  }
  row.error_with = ErrorOf(a.pose, truth);
  row.error_without = ErrorOf(b.pose, truth);
  const PoseStd& s = b.observability.bound_std;
  row.bound_without = Eigen::Vector3d(s.x_m, s.y_m, s.theta_rad);
  return row;
}

Table BiasTable(const std::vector<BiasRow>& rows) {
  Table csv({"map", "trial", "status_with", "status_without", "bias_error_mm",
             "bias_std_mm", "error_with_x_mm", "error_with_y_mm",
             "error_with_theta_deg", "crlb_with_x_mm", "crlb_with_y_mm",
             "crlb_with_theta_deg", "error_without_x_mm", "error_without_y_mm",
             "error_without_theta_deg", "crlb_without_x_mm",
             "crlb_without_y_mm", "crlb_without_theta_deg"});
  auto mm = [](double v) { return Format("%.3f", v * 1e3); };
  auto deg = [](double v) { return Format("%.5f", RadToDeg(v)); };
  for (const BiasRow& r : rows) {
    csv.AddRow({r.map, Format("%d", r.trial), r.status_with, r.status_without,
                mm(r.bias_error_m), mm(r.bias_std_m), mm(r.error_with(0)),
                mm(r.error_with(1)), deg(r.error_with(2)), mm(r.bound_with(0)),
                mm(r.bound_with(1)), deg(r.bound_with(2)),
                mm(r.error_without(0)), mm(r.error_without(1)),
                deg(r.error_without(2)), mm(r.bound_without(0)),
                mm(r.bound_without(1)), deg(r.bound_without(2))});
  }
  return csv;
}

// Per map: how often the bias is within 3 mm, and the RMS pose error over
// the RMS bound, with the estimate (its joint bound) and without it (the
// pose's own bound): what the bias does to a fit that ignores it.
std::string BiasSummary(const std::vector<BiasRow>& rows) {
  std::string text =
      "| map | fits | usable with / without | bias within 3 mm | RMS bias "
      "error | with: RMS error / CRLB (x, y, theta) | with: RMS of each fit's "
      "error / its CRLB | without: RMS error (x mm, y mm, theta deg) | "
      "without: RMS error / CRLB |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& map : ShippedMapNames()) {
    int fits = 0, with = 0, without = 0, within = 0;
    double bias2 = 0.0;
    Eigen::Vector3d e_with = Eigen::Vector3d::Zero(),
                    b_with = Eigen::Vector3d::Zero(),
                    z_with = Eigen::Vector3d::Zero(),
                    e_without = Eigen::Vector3d::Zero(),
                    b_without = Eigen::Vector3d::Zero();
    for (const BiasRow& r : rows) {
      if (r.map != map) continue;
      ++fits;
      without += r.usable_without;
      if (!r.usable_with) continue;
      ++with;
      within += std::abs(r.bias_error_m) <= 0.003;
      bias2 += r.bias_error_m * r.bias_error_m;
      e_with += r.error_with.cwiseAbs2();
      b_with += r.bound_with.cwiseAbs2();
      z_with += r.error_with.cwiseQuotient(r.bound_with).cwiseAbs2();
      e_without += r.error_without.cwiseAbs2();
      b_without += r.bound_without.cwiseAbs2();
    }
    if (with == 0) continue;
    const Eigen::Vector3d ratio_with = e_with.cwiseQuotient(b_with).cwiseSqrt();
    // Each fit's error in its own bound's units: the pooled ratio above is
    // led by the fits with the widest bounds.
    const Eigen::Vector3d z_rms = (z_with / with).cwiseSqrt();
    const Eigen::Vector3d rms_without = (e_without / with).cwiseSqrt();
    const Eigen::Vector3d ratio_without =
        e_without.cwiseQuotient(b_without).cwiseSqrt();
    text += Format(
        "| %s | %d | %d / %d | %.1f%% | %.2f mm | %.2f, %.2f, %.2f | %.3f, "
        "%.3f, %.3f | %.2f, %.2f, %.4f | %.1f, %.1f, %.1f |\n",
        map.c_str(), fits, with, without, 100.0 * within / with,
        1e3 * std::sqrt(bias2 / with), ratio_with(0), ratio_with(1),
        ratio_with(2), z_rms(0), z_rms(1), z_rms(2), 1e3 * rms_without(0),
        1e3 * rms_without(1), RadToDeg(rms_without(2)), ratio_without(0),
        ratio_without(1), ratio_without(2));
  }
  return text;
}

std::vector<BiasRow> RangeBiasRows(const ExperimentOptions& options, int trials,
                                   const SensorModel& model) {
  CalibrationOptions with_options;
  with_options.num_threads = 1;
  with_options.estimate_range_bias = true;
  CalibrationOptions without_options;
  without_options.num_threads = 1;
  const std::vector<std::string> names = ShippedMapNames();
  std::vector<std::unique_ptr<Calibrator>> with, without;
  for (const std::string& name : names) {
    const Map map = LoadShippedMap(options.maps_dir, name).map;
    with.push_back(std::make_unique<Calibrator>(map, with_options));
    without.push_back(std::make_unique<Calibrator>(map, without_options));
  }
  std::vector<BiasRow> rows(names.size() * trials);
  ParallelFor(static_cast<int>(rows.size()), options.num_threads, [&](int i) {
    const int m = i / trials, k = i % trials;
    const uint64_t seed = options.seed * 7919ULL + 0xb1a5ULL +
                          static_cast<uint64_t>(m) * 10007ULL +
                          static_cast<uint64_t>(k);
    rows[i] = RunBiasTrial(names[m], *with[m], *without[m], model, k, seed);
  });
  return rows;
}

}  // namespace

ExperimentReport LivingStudy(const ExperimentOptions& options) {
  const int trials = options.trials > 0 ? options.trials : 100;
  const SensorModel model = SensorModel::Sim180();
  struct Job {
    const Case* c;
    std::string map_name;
    const Calibrator* calibrator;
    int map_index;
    int trial;
  };
  CalibrationOptions calibration;
  calibration.num_threads = 1;  // the trials run in parallel
  std::vector<std::unique_ptr<Calibrator>> calibrators;
  std::vector<std::string> names = ShippedMapNames();
  for (const std::string& name : names) {
    calibrators.push_back(std::make_unique<Calibrator>(
        LoadShippedMap(options.maps_dir, name).map, calibration));
  }
  calibrators.push_back(
      std::make_unique<Calibrator>(CorridorMap(), calibration));
  names.push_back("corridor");
  std::vector<Job> jobs;
  for (const Case& c : Cases()) {
    for (size_t m = 0; m < names.size(); ++m) {
      if ((names[m] == "corridor") != (std::string(c.map) == "corridor"))
        continue;
      for (int k = 0; k < trials; ++k)
        jobs.push_back(
            {&c, names[m], calibrators[m].get(), static_cast<int>(m), k});
    }
  }
  std::vector<Row> rows(jobs.size());
  std::atomic<int> done{0};
  ParallelFor(static_cast<int>(jobs.size()), options.num_threads, [&](int i) {
    const Job& j = jobs[i];
    // One seed per (map, trial): every case of a trial starts from the
    // same pose and earlier sweeps.
    const uint64_t seed = options.seed * 1000003ULL +
                          static_cast<uint64_t>(j.map_index) * 10007ULL +
                          static_cast<uint64_t>(j.trial);
    rows[i] = RunTrial(*j.c, j.map_name, *j.calibrator, model, j.trial, seed);
    if (options.progress) options.progress(++done / double(jobs.size()));
  });
  int skipped = 0;
  for (const Row& r : rows) skipped += !r.skipped.empty();

  const int bias_trials = std::max(1, trials / 5);
  const std::vector<BiasRow> bias_rows =
      RangeBiasRows(options, bias_trials, model);
  Table audit_csv({});
  const std::string audit =
      LivingAuditSection(options, trials, model, &audit_csv);

  ExperimentReport report;
  report.csv = RowsTable(rows);
  if (!options.out_dir.empty()) {
    const std::string path = options.out_dir + "/living_range_bias.csv";
    WriteFileAtomically(path, BiasTable(bias_rows).Csv());
    report.files.push_back(path);
    const std::string audit_path = options.out_dir + "/living_audit.csv";
    WriteFileAtomically(audit_path, audit_csv.Csv());
    report.files.push_back(audit_path);
  }
  report.markdown =
      "# Has a sensor moved? (`lrfcal check`, issue 18)\n\n"
      "Written by `build/experiments/lrfcal_study --name=living --seed=" +
      Format("%llu", static_cast<unsigned long long>(options.seed)) +
      " --trials=" + Format("%d", trials) +
      "`. Each trial calibrates a sensor at a random pose from 10 sweeps of "
      "sim180 (scenario A), then checks it against 10 fresh sweeps "
      "(`CheckPose`, level 1%) on the shipped maps (" +
      ShippedMapNames()[0] + ", " + ShippedMapNames()[1] +
      ") and in a corridor of two 200 m walls 2 m apart, whose ends no beam "
      "reaches. The new object is a screen across a random fifth of the "
      "field of view at 60% of the range the beams reach there.\n\n" +
      Summary(rows) +
      Format(
          "\n%d trials had no usable earlier calibration and are left "
          "out (`skipped` in the CSV).\n",
          skipped) +
      Format(
          "\n## Range bias (`--estimate=range_bias`)\n\n%d random poses "
          "a map, %d sweeps of sim180 whose every range reads %.0f mm long, "
          "calibrated from the scenario A guess with the estimate and "
          "without it (rows: `living_range_bias.csv`). The bound with the "
          "estimate is the joint one (the pose with the bias unknown); "
          "without, the pose's own.\n\n",
          bias_trials, kBiasSweeps, kRangeBiasM * 1e3) +
      BiasSummary(bias_rows) + audit;
  return report;
}

}  // namespace lrfcal
