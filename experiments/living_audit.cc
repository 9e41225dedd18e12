// The living study's audit (issue 18, living.cc): which walls of a map
// disagree with what a sensor sees? One sensor of 100 sweeps of sim180 at a
// random pose on each shipped map, calibrated (scenario A) on the map it is
// given, then audited (AuditMap, run-wise level 1%) with that map:
//   correct:   the map is the world;
//   shifted:   one wall the sensor sees drawn 50 mm off along its normal;
//   removed:   one wall it sees missing from the map (the world has it);
//   phantom:   one wall it sees drawn but not built (the world lacks it).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/simulator.h"
#include "experiments/studies.h"
#include "solvers/internal/parallel.h"
#include "solvers/monitor.h"

namespace lrfcal {
namespace {

constexpr int kAuditSweeps = 100;  // the issue's: one 100-sweep sensor
constexpr double kShiftM = 0.05;

const char* const kAuditCases[] = {"correct", "shifted", "removed", "phantom"};

struct AuditRow {
  std::string map, kase;
  int trial = 0;
  int wall = -1;       // the wall changed; -1 for the correct map
  std::string status;  // of the calibration on the map given
  int tested = 0, suspects = 0, phantoms = 0, missing = 0;
  bool found = false;  // the changed wall found as what it is
  // Shifted: a suspect wall named it as the one that may be off instead
  // (the beams cannot tell which: WallAudit::confounded_with).
  bool confounded = false;
  double offset_error_m = std::nan("");  // shifted: estimate - truth
  double offset_std_m = std::nan("");
  double seconds = 0.0;  // the audit's
};

// A wall 'pose' sees well: one hit first by at least twice min_beams of
// the model's rays, drawn at random; -1 when none is.
int SeenWall(const Map& map, const Pose2& pose, const SensorModel& model,
             std::mt19937_64* rng) {
  std::vector<int> hits(map.segments().size(), 0);
  for (int i = 0; i < model.NumBeams(); ++i) {
    const double a = pose.theta() + model.BeamAngle(i);
    const RayHit hit = CastRay(map, pose.translation(),
                               Eigen::Vector2d(std::cos(a), std::sin(a)));
    if (hit.segment >= 0 && hit.range_m < model.max_range_m)
      ++hits[hit.segment];
  }
  std::vector<int> seen;
  for (size_t k = 0; k < hits.size(); ++k) {
    if (hits[k] >= 2 * AuditOptions().min_beams) seen.push_back(k);
  }
  if (seen.empty()) return -1;
  return seen[std::uniform_int_distribution<size_t>(0, seen.size() - 1)(*rng)];
}

// 'map' without its wall 'wall'.
Map Drop(const Map& map, int wall) {
  std::vector<bool> drop(map.segments().size(), false);
  drop[wall] = true;
  return map.Without(drop);
}

// Whether a missing wall the audit reports lies on 'wall': its midpoint
// within 3 of the beams' stds (100 sweeps of sim180: 5 mm) of the wall and
// parallel to it within 2 degrees.
bool OnWall(const AuditResult& r, const Segment& wall) {
  const Eigen::Vector2d along = (wall.b - wall.a).normalized();
  for (const MissingWall& m : r.missing_walls) {
    const Eigen::Vector2d mid = 0.5 * (m.segment.a + m.segment.b);
    const double d = (ClosestPointOnSegment(wall, mid).point - mid).norm();
    const Eigen::Vector2d dir = (m.segment.b - m.segment.a).normalized();
    if (d < 0.015 && std::abs(along.dot(dir)) > std::cos(DegToRad(2.0)))
      return true;
  }
  return false;
}

AuditRow RunAuditTrial(const std::string& kase, const std::string& map_name,
                       const Map& truth_map, const SensorModel& model,
                       int trial, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const MapIndex index(truth_map, MapIndexOptions());
  AuditRow row;
  row.map = map_name;
  row.kase = kase;
  row.trial = trial;
  const Pose2 truth = RandomTruePose(index, &rng);
  Map world = truth_map, drawn = truth_map;
  double expected_offset = 0.0;
  if (kase != "correct") {
    row.wall = SeenWall(truth_map, truth, model, &rng);
    if (row.wall < 0) return row;  // nothing seen well enough to change
    std::vector<Segment> walls = truth_map.segments();
    if (kase == "shifted") {
      Segment& s = walls[row.wall];
      const Eigen::Vector2d along = (s.b - s.a).normalized();
      const double sign =
          std::uniform_int_distribution<int>(0, 1)(rng) ? 1 : -1;
      const Eigen::Vector2d move =
          sign * kShiftM * Eigen::Vector2d(-along.y(), along.x());
      s.a += move;
      s.b += move;
      // The wall stands where it was: -move along the drawn wall's normal.
      expected_offset = -sign * kShiftM;
      drawn = Map(walls);
    } else if (kase == "removed") {
      drawn = Drop(truth_map, row.wall);
    } else {
      world = Drop(truth_map, row.wall);
    }
  }
  SimulatorOptions sim;
  sim.num_scans = kAuditSweeps;
  sim.seed = seed;
  CalibrationOptions options;
  options.num_threads = 1;
  const Calibrator calibrator(drawn, options);
  AuditedSensor sensor;
  sensor.name = "trial";
  sensor.scans = Simulate(world, truth, model, sim);
  sensor.model = model;
  const CalibrationResult fit =
      calibrator.Calibrate(sensor.scans, model, GuessFrom('A', truth));
  row.status = StatusName(fit.status);
  sensor.pose = fit.pose;
  const auto start = std::chrono::steady_clock::now();
  const AuditResult r = AuditMap(calibrator, {sensor});
  row.seconds = SecondsSince(start);
  for (const WallAudit& w : r.walls) {
    row.tested += w.dof > 0;
    row.suspects += w.suspect;
    if (kase == "shifted" && w.wall == row.wall && w.dof > 0) {
      row.found = w.suspect;
      row.offset_error_m = w.offset_m - expected_offset;
      row.offset_std_m = w.offset_std_m;
    }
    if (kase == "shifted" && w.suspect) {
      for (int j : w.confounded_with) row.confounded |= j == row.wall;
    }
  }
  row.phantoms = static_cast<int>(r.phantom_walls.size());
  row.missing = static_cast<int>(r.missing_walls.size());
  if (kase == "removed") row.found = OnWall(r, truth_map.segments()[row.wall]);
  if (kase == "phantom") {
    for (const PhantomWall& p : r.phantom_walls)
      row.found |= p.wall == row.wall;
  }
  return row;
}

Table AuditTable(const std::vector<AuditRow>& rows) {
  Table csv({"map", "case", "trial", "wall", "calibration_status", "tested",
             "suspects", "phantoms", "missing", "found", "confounded",
             "offset_error_mm", "offset_std_mm", "audit_s"});
  for (const AuditRow& r : rows) {
    csv.AddRow(
        {r.map, r.kase, Format("%d", r.trial), Format("%d", r.wall), r.status,
         Format("%d", r.tested), Format("%d", r.suspects),
         Format("%d", r.phantoms), Format("%d", r.missing), r.found ? "1" : "0",
         r.confounded ? "1" : "0", Format("%.2f", r.offset_error_m * 1e3),
         Format("%.2f", r.offset_std_m * 1e3), Format("%.4f", r.seconds)});
  }
  return csv;
}

// The share of 'rows' (one map, one case) that meet the case's target, of
// all and of those whose calibration was ok (the audit's pose is the
// calibration's: a wrong pose makes walls look wrong).
std::string AuditCell(const std::vector<const AuditRow*>& rows, bool only_ok) {
  int runs = 0, hits = 0, within = 0, confounded = 0, untold = 0;
  for (const AuditRow* r : rows) {
    if (only_ok && r->status != "ok") continue;
    ++runs;
    hits += r->kase == "correct" ? r->suspects == 0 : r->found;
    within += r->found && std::abs(r->offset_error_m) <= 0.01;
    confounded += !r->found && r->confounded;
    // Shifted: the wall alone fixed the pose along its normal, and no
    // suspect named it (the data cannot tell).
    untold += r->kase == "shifted" && !r->found && !r->confounded &&
              std::isnan(r->offset_error_m);
  }
  if (runs == 0) return "-";
  std::string cell = Format("%.1f%% (%d/%d)", 100.0 * hits / runs, hits, runs);
  if (rows[0]->kase == "shifted") {
    cell += Format(
        "; within 10 mm %.1f%%; named as the other wall of a suspect %.1f%%; "
        "untold %.1f%%",
        100.0 * within / runs, 100.0 * confounded / runs,
        100.0 * untold / runs);
  }
  return cell;
}

std::string AuditSummary(const std::vector<AuditRow>& rows) {
  std::string text =
      "| map | case | target | runs with an ok calibration | all runs | "
      "suspect walls a run | phantoms, missing walls a run | median audit "
      "|\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string& map : ShippedMapNames()) {
    for (const char* kase : kAuditCases) {
      std::vector<const AuditRow*> these;
      double suspects = 0, phantoms = 0, missing = 0;
      std::vector<double> seconds;
      for (const AuditRow& r : rows) {
        if (r.map != map || r.kase != kase) continue;
        if (r.kase != "correct" && r.wall < 0) continue;  // nothing to change
        these.push_back(&r);
        suspects += r.suspects;
        phantoms += r.phantoms;
        missing += r.missing;
        seconds.push_back(r.seconds);
      }
      if (these.empty()) continue;
      const std::string k = kase;
      const char* target = k == "correct"   ? "no suspect wall in >= 99%"
                           : k == "shifted" ? "found, within 10 mm"
                           : k == "removed" ? "found (a missing wall on it)"
                                            : "(extra) found as a phantom";
      const double n = these.size();
      text +=
          Format("| %s | %s | %s | %s | %s | %.2f | %.2f, %.2f | %.1f ms |\n",
                 map.c_str(), kase, target, AuditCell(these, true).c_str(),
                 AuditCell(these, false).c_str(), suspects / n, phantoms / n,
                 missing / n, 1e3 * Percentile(seconds, 0.5));
    }
  }
  return text;
}

}  // namespace

std::string LivingAuditSection(const ExperimentOptions& options, int trials,
                               const SensorModel& model, Table* csv) {
  const std::vector<std::string> names = ShippedMapNames();
  std::vector<Map> maps;
  for (const std::string& name : names) {
    maps.push_back(LoadShippedMap(options.maps_dir, name).map);
  }
  const int cases = static_cast<int>(std::size(kAuditCases));
  std::vector<AuditRow> rows(names.size() * cases * trials);
  ParallelFor(static_cast<int>(rows.size()), options.num_threads, [&](int i) {
    const int m = i / (cases * trials), c = (i / trials) % cases,
              k = i % trials;
    // One seed per (map, trial): every case of a trial starts from the
    // same pose.
    const uint64_t seed = options.seed * 104729ULL + 0xa0d17ULL +
                          static_cast<uint64_t>(m) * 10007ULL +
                          static_cast<uint64_t>(k);
    rows[i] = RunAuditTrial(kAuditCases[c], names[m], maps[m], model, k, seed);
  });
  *csv = AuditTable(rows);
  return Format(
             "\n## Which walls are wrong? (`lrfcal audit`)\n\n%d random poses "
             "a map and case, one sensor of %d sweeps of sim180, calibrated "
             "(scenario A) on the map it is given and audited with it "
             "(`AuditMap`, false-alarm rate 1%% for the run, shared among "
             "its tests). Cases: the correct map; one wall the sensor sees "
             "(hit by at least 10 rays) drawn 50 mm off along its normal; "
             "that wall missing from the map; that wall drawn but not built "
             "(rows: `living_audit.csv`). A missing wall is found when one "
             "reported lies on it (midpoint within 15 mm, parallel within 2 "
             "deg).\n\n",
             trials, kAuditSweeps) +
         AuditSummary(rows);
}

}  // namespace lrfcal
