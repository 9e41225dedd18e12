// The field study (`lrfcal_study --name=field`): single real sweeps of
// three classic CARMEN logs (Intel Research Lab, ACES, Freiburg 079), each
// calibrated as if it were a fixed sensor against a ROS-style occupancy
// grid made only from the robot's other passes, and compared with the
// sweep's recorded (SLAM-corrected) pose, good to a few centimetres
// (experiments/data/README.md): right within 10 cm and 2 degrees.
//
// Test sweeps: options.trials per log (default 100), drawn uniformly without
// replacement from all of the log's sweeps by std::mt19937_64 seeded with
// (options.seed, log number); none filtered out, but each carries the
// fraction of its beams its map explains, so the report can tell well
// mapped sweeps from the others.
//
// Rows: A (the full pose guessed, 0.3-0.8 m and 5-15 degrees off), A by
// plain ICP from the same guess (no search around it), D (no guess), and
// per sweep the "D ceiling": whether the sweep's best fit over the whole map
// is unique at all (see UniqueBestFit). Built with -DLRFCAL_WITH_MRPT=ON
// (and MRPT found), also "A, MRPT CICP": mrpt::slam::CICP from the same
// guess, as experiments/bench/peer_benchmark.cc runs it (see CicpAndJudge).

// MRPT before anything that might include PCL (peer_benchmark.cc says why).
#ifdef LRFCAL_WITH_MRPT
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/slam/CICP.h>
#endif

#include <glog/logging.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/internal/carmen_log.h"
#include "core/internal/map_index.h"
#include "core/internal/map_ros.h"
#include "experiments/field_grid.h"
#include "experiments/field_map.h"
#include "experiments/studies.h"

namespace lrfcal {
namespace {

// Scenario A's guess: the reference moved this far in a random direction
// and turned by this much, either way (the measurement).
constexpr double kGuessMinM = 0.3, kGuessMaxM = 0.8;
constexpr double kGuessMinDeg = 5.0, kGuessMaxDeg = 15.0;

// What the study tells Calibrate of that guess (InitialGuess's stds): the
// RMS of the perturbation it draws. A distance uniform in [a, b] has mean
// square (b^3 - a^3) / (3 (b - a)), spread over two axes; a turn uniform in
// [c, d] the same in one.
InitialGuess GuessWithItsStd(const Pose2& guess) {
  InitialGuess g = GuessFrom('A', guess);
  auto rms = [](double a, double b) {
    return std::sqrt((b * b * b - a * a * a) / (3.0 * (b - a)));
  };
  g.position_std_m = rms(kGuessMinM, kGuessMaxM) / std::sqrt(2.0);
  g.heading_std_rad = DegToRad(rms(kGuessMinDeg, kGuessMaxDeg));
  return g;
}
// The D ceiling: a candidate farther than this from the reference is
// another place, and it ties the truth's fit within this many standard
// errors of the score.
constexpr double kOtherPlaceM = 0.5, kOtherPlaceDeg = 5.0;
constexpr double kTieStandardErrors = 3.0;
constexpr int kDefaultTrials = 100;

struct FieldLogSpec {
  const char* name;    // for FieldStudyOfLogs and the CSV
  const char* label;   // for the report
  const char* file;    // in options.data_dir
  const char* sensor;  // in options.sensors_dir
};

const std::vector<FieldLogSpec>& FieldLogs() {
  static const std::vector<FieldLogSpec> logs = {
      {"intel", "Intel Research Lab", "intel_field.log", "sick_lms200.yaml"},
      {"aces", "ACES (UT Austin)", "aces_field.log", "sick_lms200_aces.yaml"},
      {"fr079", "Freiburg 079", "fr079_field.log", "sick_lms200_half_deg.yaml"},
  };
  return logs;
}

bool IsRightPose(const Pose2& reference, const Pose2& estimate) {
  const PoseError e = ComparePoses(reference, estimate);
  return e.position_m <= kRightPositionM &&
         RadToDeg(e.heading_rad) <= kRightHeadingDeg;
}

// Whether a user may take the result's pose: the pipeline's own verdict
// (what `lrfcal calibrate` exits 0 for).
bool Usable(const CalibrationResult& r) { return r.IsUsable(); }

// The result says "ambiguous" and the truth is among its candidates (the
// user is told to choose, and one of the choices is right): the one place
// the study decides it.
bool AmbiguousWithTruth(const CalibrationResult& r, const Pose2& reference) {
  if (r.status != CalibrationStatus::kAmbiguous) return false;
  for (const RefinedCandidate& c : r.candidates) {
    if (IsRightPose(reference, c.pose)) return true;
  }
  return false;
}

// The D ceiling: whether the sweep's best fit over the whole map is the
// truth, alone. 'global' is Calibrate forced to branch and bound over the
// whole map (its best distinct peaks, each refined), 'from_truth' Calibrate
// by plain ICP from the reference pose. Unique when 'from_truth' has a fit
// and no candidate of 'global' that is another place (over kOtherPlaceM or
// kOtherPlaceDeg from the reference) scores better than it or within
// kTieStandardErrors of its score's standard error.
bool UniqueBestFit(const CalibrationResult& global,
                   const CalibrationResult& from_truth,
                   const Pose2& reference) {
  if (from_truth.candidates.empty()) return false;
  const RefinedCandidate& truth = from_truth.candidates[0];
  const double tie =
      truth.score + kTieStandardErrors * truth.score_standard_error;
  for (const RefinedCandidate& c : global.candidates) {
    const PoseError e = ComparePoses(reference, c.pose);
    if (e.position_m <= kOtherPlaceM &&
        RadToDeg(e.heading_rad) <= kOtherPlaceDeg) {
      continue;  // the truth's own basin
    }
    if (c.score <= tie) return false;
  }
  return true;
}

// Random numbers the same on every standard library (the distributions of
// <random> are not).
double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

// 'count' distinct sweeps of 'n', uniformly (a partial Fisher-Yates
// shuffle), ascending.
std::vector<int> SampleSweeps(int n, int count, std::mt19937_64* rng) {
  std::vector<int> all(n);
  for (int j = 0; j < n; ++j) all[j] = j;
  count = std::min(count, n);
  for (int k = 0; k < count; ++k) {
    const int pick = k + static_cast<int>((*rng)() % (n - k));
    std::swap(all[k], all[pick]);
  }
  all.resize(count);
  std::sort(all.begin(), all.end());
  return all;
}

Pose2 PerturbedGuess(const Pose2& reference, std::mt19937_64* rng) {
  const double direction = 2.0 * M_PI * Uniform01(rng);
  const double distance =
      kGuessMinM + (kGuessMaxM - kGuessMinM) * Uniform01(rng);
  const double sign = ((*rng)() & 1) ? 1.0 : -1.0;
  const double turn =
      sign * (kGuessMinDeg + (kGuessMaxDeg - kGuessMinDeg) * Uniform01(rng));
  return Pose2(reference.x() + distance * std::cos(direction),
               reference.y() + distance * std::sin(direction),
               reference.theta() + DegToRad(turn));
}

// The rows of the summary, in its order.
#ifdef LRFCAL_WITH_MRPT
enum Row { kA = 0, kAIcp = 1, kAMrpt = 2, kD = 3, kNumRows = 4 };
const char* const kRowLabel[kNumRows] = {"A", "A, plain ICP", "A, MRPT CICP",
                                         "D"};
const char* const kRowCsv[kNumRows] = {"A", "A_icp", "A_mrpt_cicp", "D"};
#else
enum Row { kA = 0, kAIcp = 1, kD = 2, kNumRows = 3 };
const char* const kRowLabel[kNumRows] = {"A", "A, plain ICP", "D"};
const char* const kRowCsv[kNumRows] = {"A", "A_icp", "D"};
#endif

struct Run {
  CalibrationResult result;
  PoseError error;
  bool right = false;
  bool usable = false;
  bool ambiguous_with_truth = false;
  // Position error over the reported position std; NaN unless usable
  // with a valid covariance.
  double error_over_std = std::numeric_limits<double>::quiet_NaN();
  std::string failure;  // an InputError's text, when Calibrate threw
  // The CSV's flags when not Calibrate's (the MRPT row).
  std::string peer_flags;
};

Run Judge(CalibrationResult result, const Pose2& reference) {
  Run run;
  run.result = std::move(result);
  const CalibrationResult& r = run.result;
  run.error = ComparePoses(reference, r.pose);
  run.right = IsRightPose(reference, r.pose);
  run.usable = Usable(r);
  run.ambiguous_with_truth = AmbiguousWithTruth(r, reference);
  const double std_m = std::hypot(r.std.x_m, r.std.y_m);
  if (run.usable && r.covariance_valid && std_m > 0.0) {
    run.error_over_std = run.error.position_m / std_m;
  }
  return run;
}

Run CalibrateAndJudge(const MapIndex& index, const Scan& scan,
                      const SensorModel& model, const InitialGuess& guess,
                      const CalibrationSettings& options,
                      const Pose2& reference) {
  try {
    return Judge(Calibrate(index, {scan}, model, guess, options), reference);
  } catch (const InputError& e) {
    CalibrationResult failed;
    failed.converged = false;
    failed.reason = e.what();
    Run run = Judge(std::move(failed), reference);
    run.right = false;  // no pose at all
    run.failure = e.what();
    return run;
  }
}

#ifdef LRFCAL_WITH_MRPT
// MRPT's classic ICP with peer_benchmark.cc's settings (MrptIcp there, which
// says why): 200 iterations at most, our 1 mm / 1e-4 rad step tolerance,
// thresholdDist 8 m, thresholdAng, ALFA and smallestThresholdDist at MRPT's
// defaults (the last pass pairs within 0.125 m), every scan point matched,
// no covariance.
void SetCicpOptions(mrpt::slam::CICP* icp) {
  const IcpOptions stopping;
  icp->options.ICP_algorithm = mrpt::slam::icpClassic;
  icp->options.maxIterations = stopping.max_iterations;
  icp->options.minAbsStep_trans = stopping.min_step_m;
  icp->options.minAbsStep_rot = stopping.min_step_rad;
  icp->options.thresholdDist = 8.0;
  icp->options.corresponding_points_decimation = 1;
  icp->options.skip_cov_calculation = true;
}

// The "A, MRPT CICP" row: CICP aligns the sweep's beam end points (the
// sweep preprocessed as Calibrate does, sensor frame) to the map's walls
// sampled as the MapIndex samples them (index.sampled(): points_per_metre,
// 50 per metre), from 'guess' as the mean of a CPosePDFGaussian; the pose
// is the mean of the PDF it returns. Usable = converged as peer_benchmark
// reads it: CICP stopped before its iteration cap (nIterations <
// maxIterations); it has no other verdict. The map's point cloud and its
// kd-tree are built untimed, as the MapIndex is for Calibrate; runtime_s
// times the preprocessing, the scan's cloud and the alignment.
Run CicpAndJudge(const MapIndex& index, const Scan& scan,
                 const SensorModel& model, const PreprocessOptions& preprocess,
                 const Pose2& guess, const Pose2& reference) {
  mrpt::maps::CSimplePointsMap map;
  map.reserve(index.sampled().points.size());
  for (const Eigen::Vector2d& p : index.sampled().points) {
    map.insertPoint(p.x(), p.y(), 0.0f);
  }
  float x, y, squared_distance;  // one query builds the 2D kd-tree
  map.kdTreeClosestPoint2D(0.0f, 0.0f, x, y, squared_distance);

  const auto start = std::chrono::steady_clock::now();
  CalibrationResult r;
  r.method = "mrpt_cicp";
  r.preprocessed = Preprocess({scan}, model, preprocess);
  const std::vector<Eigen::Vector2d> points = r.preprocessed.Points();
  const double preprocess_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  mrpt::slam::CICP icp;
  SetCicpOptions(&icp);
  mrpt::slam::CICP::TReturnInfo info;
  if (!points.empty()) {
    mrpt::maps::CSimplePointsMap cloud;
    cloud.reserve(points.size());
    for (const Eigen::Vector2d& p : points) {
      cloud.insertPoint(p.x(), p.y(), 0.0f);
    }
    const mrpt::poses::CPosePDFGaussian initial(
        mrpt::poses::CPose2D(guess.x(), guess.y(), guess.theta()));
    const mrpt::poses::CPosePDF::Ptr pdf =
        icp.AlignPDF(&map, &cloud, initial, info);
    const mrpt::poses::CPose2D mean = pdf->getMeanVal();
    r.pose = Pose2(mean.x(), mean.y(), mean.phi());
    r.icp_iterations = static_cast<int>(info.nIterations);
    r.converged =
        r.icp_iterations < static_cast<int>(icp.options.maxIterations);
  } else {
    r.pose = guess;
  }
  r.beams_used = static_cast<int>(points.size());
  r.runtime_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  r.timings = {{"preprocess", preprocess_s},
               {"cicp", r.runtime_s - preprocess_s}};
  r.status = r.converged ? CalibrationStatus::kOk
                         : (points.empty() ? CalibrationStatus::kNoWallsInView
                                           : CalibrationStatus::kNotConverged);
  r.reason = points.empty() ? "no beam end points"
             : r.converged  ? "CICP converged"
                            : "CICP stopped at its iteration cap";
  Run run = Judge(std::move(r), reference);
  if (points.empty()) {
    run.right = false;  // no pose at all
    run.peer_flags = "no_points";
  } else {
    run.peer_flags =
        Format("%s:iterations=%u;goodness=%.4f",
               run.usable ? "converged" : "iteration_cap", info.nIterations,
               static_cast<double>(info.goodness));
  }
  return run;
}
#endif  // LRFCAL_WITH_MRPT

// One test sweep: its map, the rows and the ceiling.
struct SweepOutcome {
  int sweep = 0;
  Pose2 reference;
  Pose2 guess;  // scenario A's
  double explained = 0.0;
  int map_sweeps = 0;
  int map_walls = 0;
  int occupied_cells = 0;
  Run runs[kNumRows];
  Run global;      // the ceiling's branch and bound
  Run from_truth;  // the ceiling's ICP from the reference
  bool unique = false;
};

struct LogOutcome {
  const FieldLogSpec* spec = nullptr;
  int sweeps_in_log = 0;
  double duration_s = 0.0;
  int beams = 0;
  double beam_step_deg = 0.0;
  std::string sensor_name;
  double sensor_std_m = 0.0;
  int grid_width = 0, grid_height = 0;
  std::vector<SweepOutcome> tests;
  double seconds = 0.0;  // wall time of this log's part
};

std::string Flags(const CalibrationResult& r, const std::string& failure) {
  if (!failure.empty()) return "error";
  std::string flags;
  auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!flags.empty()) flags += ";";
    flags += name;
  };
  add(!r.converged, "not_converged");
  add(r.bad_fit, "bad_fit");
  add(r.ambiguous, "ambiguous");
  add(r.degenerate, "degenerate");
  // The verdict first, then the facts behind it.
  return std::string(StatusName(r.status)) + (flags.empty() ? "" : ":" + flags);
}

// "stage=seconds;..." of 'r', a stage that ran twice added up.
std::string Timings(const CalibrationResult& r) {
  std::vector<std::pair<std::string, double>> total;
  for (const StageTime& t : r.timings) {
    auto it = std::find_if(total.begin(), total.end(),
                           [&](const auto& p) { return p.first == t.stage; });
    if (it == total.end()) {
      total.push_back({t.stage, t.seconds});
    } else {
      it->second += t.seconds;
    }
  }
  std::string text;
  for (const auto& [stage, seconds] : total) {
    text += (text.empty() ? "" : ";") + stage + Format("=%.3f", seconds);
  }
  return text;
}

void AddCsvRow(const LogOutcome& log, const SweepOutcome& t,
               const std::string& scenario, const InitialGuess& guess,
               const Run& run, Table* csv) {
  const CalibrationResult& r = run.result;
  const double candidate_score = r.candidates.empty()
                                     ? std::numeric_limits<double>::quiet_NaN()
                                     : r.candidates[0].score;
  const double candidate_se = r.candidates.empty()
                                  ? std::numeric_limits<double>::quiet_NaN()
                                  : r.candidates[0].score_standard_error;
  csv->AddRow(
      {log.spec->name,
       std::to_string(t.sweep),
       scenario,
       Format("%.4f", t.reference.x()),
       Format("%.4f", t.reference.y()),
       Format("%.3f", RadToDeg(t.reference.theta())),
       Optional(guess.x, 1.0),
       Optional(guess.y, 1.0),
       Optional(guess.theta_rad, 180.0 / M_PI),
       Format("%.4f", r.pose.x()),
       Format("%.4f", r.pose.y()),
       Format("%.3f", RadToDeg(r.pose.theta())),
       Format("%.2f", run.error.position_m * 1e3),
       Format("%.4f", RadToDeg(run.error.heading_rad)),
       run.right ? "1" : "0",
       run.usable ? "1" : "0",
       run.ambiguous_with_truth ? "1" : "0",
       run.peer_flags.empty() ? Flags(r, run.failure) : run.peer_flags,
       r.method,
       Format("%.4f", r.runtime_s),
       r.covariance_valid ? "1" : "0",
       Format("%.2f", r.std.x_m * 1e3),
       Format("%.2f", r.std.y_m * 1e3),
       Format("%.4f", RadToDeg(r.std.theta_rad)),
       std::isnan(run.error_over_std) ? std::string()
                                      : Format("%.3f", run.error_over_std),
       std::to_string(r.candidates.size()),
       Format("%.6g", candidate_score),
       Format("%.6g", candidate_se),
       Format("%.4f", t.explained),
       std::to_string(t.map_walls),
       std::to_string(t.map_sweeps),
       t.unique ? "1" : "0",
       r.candidates.empty() ? std::string()
                            : Format("%.4f", r.candidates[0].inlier_fraction),
       r.candidates.empty()
           ? std::string()
           : Format("%.4f", r.candidates[0].through_wall_fraction),
       Format("%.2f", r.noise.estimated_m * 1e3),
       Format("%.2f", r.noise.ExpectedM() * 1e3),
       Timings(r)});
}

// Counts over a set of runs of one row.
struct Tally {
  int n = 0, right = 0, right_usable = 0, flagged = 0, silent_wrong = 0;
  int ambiguous_with_truth = 0;
  int unique = 0, unique_solved = 0;  // the D ceiling
  std::vector<double> runtime_s, error_over_std;

  void Add(const Run& run, const SweepOutcome& t) {
    ++n;
    right += run.right;
    right_usable += run.right && run.usable;
    flagged += !run.usable;
    silent_wrong += !run.right && run.usable;
    ambiguous_with_truth += run.ambiguous_with_truth;
    runtime_s.push_back(run.result.runtime_s);
    if (!std::isnan(run.error_over_std)) {
      error_over_std.push_back(run.error_over_std);
    }
    if (t.unique) {
      ++unique;
      unique_solved += run.right || run.ambiguous_with_truth;
    }
  }
};

std::string Median(const std::vector<double>& values, const char* format) {
  return values.empty() ? std::string("-")
                        : Format(format, Percentile(values, 0.5));
}

void AddSummaryRow(const std::string& log, int row, const Tally& t,
                   Table* table) {
  table->AddRow({log, kRowLabel[row], std::to_string(t.n),
                 std::to_string(t.right), std::to_string(t.right_usable),
                 std::to_string(t.flagged), std::to_string(t.silent_wrong),
                 Median(t.runtime_s, "%.3f"),
                 Median(t.error_over_std, "%.2f") +
                     Format(" (%zu)", t.error_over_std.size()),
                 row == kD ? std::to_string(t.unique) : "",
                 row == kD ? Format("%d/%d", t.unique_solved, t.unique) : ""});
}

// Runs 'count' tasks on 'threads' threads, each task once, any order.
void ParallelFor(int count, int threads, const std::function<void(int)>& task) {
  threads = std::max(1, std::min(threads, count));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k; (k = next++) < count;) task(k);
  };
  if (threads == 1) {
    worker();
    return;
  }
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
}

LogOutcome RunLog(const ExperimentOptions& options, const FieldLogSpec& spec,
                  int log_number, int trials, int threads,
                  const std::function<void(double)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  LogOutcome out;
  out.spec = &spec;
  const std::string path = options.data_dir + "/" + spec.file;
  const CarmenLog log = LoadCarmenLog(path);
  const SensorModel model =
      LoadSensorModel(options.sensors_dir + "/" + spec.sensor);
  const int n = static_cast<int>(log.scans.size());
  CHECK_GE(n, 2) << path;
  const Scan& first = log.scans[0];
  CHECK_GE(first.size(), 2u) << path;
  out.sweeps_in_log = n;
  out.duration_s = log.timestamps_s.back() - log.timestamps_s.front();
  out.beams = static_cast<int>(first.size());
  out.beam_step_deg = RadToDeg(first.angles_rad[1] - first.angles_rad[0]);
  out.sensor_name = model.name;
  out.sensor_std_m = model.std_m;
  // The model must be the log's sensor: its beam step is the scans'.
  CHECK(std::abs(first.angles_rad[1] - first.angles_rad[0] -
                 model.angular_resolution_rad) < 1e-6)
      << spec.sensor << " does not match the beams of " << path;

  // Every sweep traced once; each test's grid removes its own visit.
  const FieldGridOptions grid_options;
  HitMissGrid all =
      HitMissGrid::Covering(log.scans, log.laser_poses, grid_options);
  for (int j = 0; j < n; ++j) all.Trace(log.scans[j], log.laser_poses[j], 1);
  out.grid_width = all.width();
  out.grid_height = all.height();

  std::seed_seq seq{static_cast<uint32_t>(options.seed),
                    static_cast<uint32_t>(options.seed >> 32),
                    static_cast<uint32_t>(log_number)};
  std::mt19937_64 rng(seq);
  const std::vector<int> sweeps = SampleSweeps(n, trials, &rng);
  out.tests.resize(sweeps.size());
  for (size_t k = 0; k < sweeps.size(); ++k) {
    out.tests[k].sweep = sweeps[k];
    out.tests[k].reference = log.laser_poses[sweeps[k]];
    out.tests[k].guess = PerturbedGuess(out.tests[k].reference, &rng);
  }

  CalibrationSettings rows[kNumRows];
  rows[kAIcp].method = Method::kIcp;
  rows[kAIcp].verify_guess = false;
  CalibrationSettings global;
  global.method = Method::kBnb;
  CalibrationSettings from_truth = rows[kAIcp];
  // Parallel over sweeps, so one thread each: the results do not depend on
  // it (nor on the order the sweeps are run in).
  for (CalibrationSettings* o :
       {&rows[kA], &rows[kAIcp], &rows[kD], &global, &from_truth}) {
    o->num_threads = 1;
  }
  const RevisitOptions revisit;
  std::mutex mutex;
  int done = 0;
  ParallelFor(static_cast<int>(sweeps.size()), threads, [&](int k) {
    SweepOutcome& t = out.tests[k];
    HitMissGrid grid = all;
    const std::vector<bool> use =
        RevisitSweeps(log.timestamps_s, log.laser_poses, t.sweep, revisit);
    for (int j = 0; j < n; ++j) {
      if (use[j]) {
        ++t.map_sweeps;
      } else {
        grid.Trace(log.scans[j], log.laser_poses[j], -1);
      }
    }
    const OccupancyGrid occupancy = grid.Occupancy();
    for (uint8_t c : occupancy.occupied) t.occupied_cells += c;
    std::vector<std::string> warnings;
    const Map map = WallsFromGrid(
        occupancy, std::string(spec.file) + " grid without its visit",
        &warnings);
    t.map_walls = static_cast<int>(map.segments().size());
    const MapIndex index(map, rows[kA].map_index);
    const Scan& scan = log.scans[t.sweep];
    t.explained = ExplainedFraction(scan, t.reference, index, kExplainedM);
    const InitialGuess a = GuessWithItsStd(t.guess);
    t.runs[kA] =
        CalibrateAndJudge(index, scan, model, a, rows[kA], t.reference);
    t.runs[kAIcp] =
        CalibrateAndJudge(index, scan, model, a, rows[kAIcp], t.reference);
#ifdef LRFCAL_WITH_MRPT
    t.runs[kAMrpt] = CicpAndJudge(index, scan, model, rows[kA].preprocess,
                                  t.guess, t.reference);
#endif
    t.runs[kD] = CalibrateAndJudge(index, scan, model, InitialGuess(), rows[kD],
                                   t.reference);
    t.global = CalibrateAndJudge(index, scan, model, InitialGuess(), global,
                                 t.reference);
    t.from_truth =
        CalibrateAndJudge(index, scan, model, GuessFrom('A', t.reference),
                          from_truth, t.reference);
    t.unique = UniqueBestFit(t.global.result, t.from_truth.result, t.reference);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (progress) progress(static_cast<double>(done) / sweeps.size());
  });
  out.seconds = SecondsSince(start);
  return out;
}

}  // namespace

ExperimentReport FieldStudy(const ExperimentOptions& options) {
  return FieldStudyOfLogs(options, {});
}

ExperimentReport FieldStudyOfLogs(const ExperimentOptions& options,
                                  const std::vector<std::string>& log_names) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<const FieldLogSpec*> specs;
  for (const FieldLogSpec& spec : FieldLogs()) {
    if (log_names.empty() || std::find(log_names.begin(), log_names.end(),
                                       spec.name) != log_names.end()) {
      specs.push_back(&spec);
    }
  }
  CHECK(!specs.empty()) << "no such field log";
  const int trials = options.trials > 0 ? options.trials : kDefaultTrials;
  const int threads = options.num_threads > 0
                          ? options.num_threads
                          : std::max(1u, std::thread::hardware_concurrency());

  std::vector<LogOutcome> logs;
  for (size_t l = 0; l < specs.size(); ++l) {
    const int log_number = static_cast<int>(specs[l] - &FieldLogs()[0]);
    auto progress = [&](double fraction) {
      if (options.progress) options.progress((l + fraction) / specs.size());
    };
    logs.push_back(
        RunLog(options, *specs[l], log_number, trials, threads, progress));
    fprintf(stderr, "field study: %s, %zu sweeps, %.0f s\n", specs[l]->name,
            logs.back().tests.size(), logs.back().seconds);
  }
  const double seconds = SecondsSince(start);
  fprintf(stderr, "field study: %zu logs in %.0f s (%.1f min)\n", logs.size(),
          seconds, seconds / 60.0);

  ExperimentReport report;
  report.csv = Table({"log",
                      "sweep",
                      "scenario",
                      "ref_x",
                      "ref_y",
                      "ref_theta_deg",
                      "guess_x",
                      "guess_y",
                      "guess_theta_deg",
                      "x",
                      "y",
                      "theta_deg",
                      "error_mm",
                      "error_deg",
                      "right",
                      "usable",
                      "ambiguous_with_truth",
                      "flags",
                      "method",
                      "runtime_s",
                      "covariance_valid",
                      "std_x_mm",
                      "std_y_mm",
                      "std_theta_deg",
                      "error_over_std",
                      "candidates",
                      "best_score",
                      "best_score_se",
                      "explained",
                      "map_walls",
                      "map_sweeps",
                      "unique_best",
                      "inlier_fraction",
                      "through_wall_fraction",
                      "noise_estimated_mm",
                      "noise_expected_mm",
                      "timings_s"});
  Table summary({"log", "row", "n", "right", "right, usable",
                 "flagged (not usable)", "silent wrong (usable, not right)",
                 "time p50 [s]", "error / std p50 (runs)",
                 "D ceiling: unique best",
                 "D right or ambiguous with truth, of unique best"});
  std::vector<std::string> breakdown_columns = {"log", "sweeps", "n"};
  for (int row = 0; row < kNumRows; ++row) {
    breakdown_columns.push_back(std::string(kRowLabel[row]) +
                                ": right / flagged / silent wrong");
  }
  breakdown_columns.push_back("unique best");
  breakdown_columns.push_back("D right or amb. with truth, of unique");
  Table breakdown(breakdown_columns);
  Tally combined[kNumRows];
  std::string what;
  for (const LogOutcome& log : logs) {
    Tally tally[kNumRows];
    Tally by_mapping[2][kNumRows];  // [well mapped][row]
    std::vector<double> explained, walls, map_sweeps;
    int well = 0;
    for (const SweepOutcome& t : log.tests) {
      const bool is_well = t.explained >= kWellMapped;
      well += is_well;
      explained.push_back(t.explained);
      walls.push_back(t.map_walls);
      map_sweeps.push_back(t.map_sweeps);
      for (int row = 0; row < kNumRows; ++row) {
        tally[row].Add(t.runs[row], t);
        combined[row].Add(t.runs[row], t);
        by_mapping[is_well][row].Add(t.runs[row], t);
      }
      for (int row = 0; row < kNumRows; ++row) {
        // Scenario D has no guess; every A row has the guess and its std.
        const InitialGuess guess =
            row == kD ? InitialGuess() : GuessWithItsStd(t.guess);
        AddCsvRow(log, t, kRowCsv[row], guess, t.runs[row], &report.csv);
      }
      AddCsvRow(log, t, "ceiling_bnb", InitialGuess(), t.global, &report.csv);
      AddCsvRow(log, t, "ceiling_truth", GuessFrom('A', t.reference),
                t.from_truth, &report.csv);
    }
    for (int row = 0; row < kNumRows; ++row) {
      AddSummaryRow(log.spec->label, row, tally[row], &summary);
    }
    for (int is_well = 1; is_well >= 0; --is_well) {
      const Tally* t = by_mapping[is_well];
      std::vector<std::string> cells = {
          log.spec->label,
          is_well ? "well mapped (>= 80% explained)" : "not (< 80%)",
          std::to_string(t[kA].n)};
      for (int row = 0; row < kNumRows; ++row) {
        cells.push_back(Format("%d / %d / %d", t[row].right, t[row].flagged,
                               t[row].silent_wrong));
      }
      cells.push_back(std::to_string(t[kD].unique));
      cells.push_back(Format("%d/%d", t[kD].unique_solved, t[kD].unique));
      breakdown.AddRow(cells);
    }
    what += Format(
        "- **%s** (experiments/data/%s): %d sweeps over %.0f s, %d beams at "
        "%.2f deg steps, sensor model `%s` (sigma %.0f mm). %zu test sweeps; "
        "grid %d x %d cells; each test's map holds a median %.0f sweeps "
        "(the others are within 60 s of it or of its visit) and %.0f walls; "
        "explained: median %.0f%%, %d of %zu well mapped. %.0f s.\n",
        log.spec->label, log.spec->file, log.sweeps_in_log, log.duration_s,
        log.beams, log.beam_step_deg, log.sensor_name.c_str(),
        log.sensor_std_m * 1e3, log.tests.size(), log.grid_width,
        log.grid_height, Percentile(map_sweeps, 0.5), Percentile(walls, 0.5),
        100.0 * Percentile(explained, 0.5), well, log.tests.size(),
        log.seconds);
  }
  if (logs.size() > 1) {
    for (int row = 0; row < kNumRows; ++row) {
      AddSummaryRow("**all**", row, combined[row], &summary);
    }
  }

  const FieldGridOptions grid;
  const RevisitOptions revisit;
  std::string text =
      "# Field study: single real sweeps of three buildings, on occupancy "
      "grids of the robot's other passes\n\n";
  text += Format(
      "Written by `lrfcal_study --name=field --seed=%llu%s "
      "--out=DIR`. Same seed, same tables (times aside); the thread count "
      "(%d here) changes nothing but the time. **The whole study took %.0f "
      "s (%.1f min).**\n\n",
      static_cast<unsigned long long>(options.seed),
      options.trials > 0 ? Format(" --trials=%d", options.trials).c_str() : "",
      threads, seconds, seconds / 60.0);
  text += "What was run:\n\n" + what + "\n";
  text += Format(
      "- **Test sweeps**: %d per log (or all of a smaller log), drawn "
      "uniformly without replacement from all of its sweeps (none filtered "
      "out) by std::mt19937_64 seeded with (seed %llu, log number). Each is "
      "calibrated alone, as if it were a fixed sensor, against its own "
      "map; its recorded laser pose (SLAM-corrected, good to a few cm) is "
      "the reference.\n",
      trials, static_cast<unsigned long long>(options.seed));
  text += Format(
      "- **Maps**: one ROS-style occupancy grid per test sweep (%.0f cm "
      "cells) from the sweeps RevisitSweeps allows: none recorded within "
      "%.0f s of it, none of its visit (the run of sweeps around it within "
      "%.0f m of it). Every sweep of the log is ray traced once from its "
      "recorded pose into hit and miss counts (a return of at most %.0f m: "
      "a hit in its end cell, a miss in each cell crossed before it, but "
      "for the cells entered in the last %.0f cm, which a beam grazing a "
      "wall crosses; no return or a longer one: nothing), and each test "
      "subtracts the re-traced sweeps it excludes. A cell is occupied when "
      "hits / (hits + misses) > %.2f (slam_gmapping's occ_thresh, its rule "
      "for the same counts; map_server's 0.65 on them erases corridor walls "
      "seen at grazing angles) and it has %d hit(s) or more. The occupied "
      "cells become walls by WallsFromGrid (core/map_ros.h), as `lrfcal` "
      "reads a ROS map. `explained`: the fraction of the test sweep's valid "
      "beams that end within %.0f cm of a wall of its map at the reference "
      "pose; well mapped = %.0f%% or more.\n",
      grid.resolution_m * 100, revisit.min_separation_s, revisit.visit_radius_m,
      grid.max_range_m, grid.free_margin_m * 100, grid.occupied_ratio,
      grid.min_hits, kExplainedM * 100, kWellMapped * 100);
  text += Format(
      "- **Rows**: **A**: the default pipeline with the full pose guessed, "
      "the reference moved %.1f-%.1f m (uniform) in a random direction and "
      "turned %.0f-%.0f deg (uniform) either way (random sign), and told "
      "so: the guess's std is the RMS of that draw (%.2f m a coordinate, "
      "%.1f deg). **A, plain ICP**: from the same guess, `method = icp`, "
      "`verify_guess = false` (no search around the guess, no fallback). "
      "**D**: the default pipeline with no guess.\n",
      kGuessMinM, kGuessMaxM, kGuessMinDeg, kGuessMaxDeg,
      GuessWithItsStd(Pose2()).position_std_m,
      RadToDeg(GuessWithItsStd(Pose2()).heading_std_rad));
#ifdef LRFCAL_WITH_MRPT
  {
    mrpt::slam::CICP icp;
    SetCicpOptions(&icp);
    text += Format(
        "- **A, MRPT CICP** (built with `-DLRFCAL_WITH_MRPT=ON`): MRPT's "
        "`mrpt::slam::CICP` (icpClassic) from the same guess, as "
        "`experiments/bench/peer_benchmark.cc` runs it: the sweep "
        "preprocessed as Calibrate does, its beam end points (sensor "
        "frame) aligned to the walls of the test's map sampled at %.0f "
        "points per metre (MapIndex::sampled(), the points lrfcal's "
        "kd-tree holds), the guess as the initial pose, the mean of the "
        "returned PDF as the answer. At most %u iterations, steps under "
        "%.0f mm and %.0e rad stop a pass; pairing threshold %.1f m plus "
        "%.2f deg times the range, multiplied by %.2f at each stop until "
        "under %.2f m; every point matched; no covariance. *usable* for "
        "it: converged, stopped before its iteration cap (it has no other "
        "verdict); its time: the preprocessing, the scan's cloud and the "
        "alignment (the map's cloud and kd-tree built beforehand, as the "
        "MapIndex is for Calibrate). CSV flags: converged or "
        "iteration_cap, its iterations and goodness (the fraction of "
        "points paired in its last pass).\n",
        CalibrationSettings().map_index.points_per_metre,
        icp.options.maxIterations, icp.options.minAbsStep_trans * 1e3,
        icp.options.minAbsStep_rot, icp.options.thresholdDist,
        RadToDeg(icp.options.thresholdAng), icp.options.ALFA,
        icp.options.smallestThresholdDist);
  }
#endif
  text += Format(
      "- **Judged**: *right* = within %.0f cm and %.0f deg of the "
      "reference. *usable* = the verdict says so (CalibrationResult::"
      "IsUsable(), status ok: what `lrfcal calibrate` exits 0 for). "
      "*flagged* = not usable; "
      "*silent wrong* = usable but not right. *error / std* = the position "
      "error over the reported position std (sqrt(std_x^2 + std_y^2)), "
      "median over the usable runs with a valid covariance (their count in "
      "brackets). Time = Calibrate's runtime_s, one thread.\n",
      kRightPositionM * 100, kRightHeadingDeg);
  text += Format(
      "- **D ceiling** (per test sweep, whether its best fit over the whole "
      "map is unique): Calibrate forced to `method = bnb` with no guess "
      "(global branch and bound over the whole map; its best distinct "
      "peaks, each refined), and Calibrate by `method = icp`, "
      "`verify_guess = false` from the reference pose itself. *Unique "
      "best* when no candidate of the branch and bound that is more than "
      "%.1f m or %.0f deg from the reference has a score (truncated, "
      "free-space-checked Eq. 1) below the truth-started fit's "
      "candidates[0].score plus %.0f of its standard errors: then only the "
      "truth fits this well, and D can at best be right there. The last "
      "column counts, among those sweeps, the D runs that are right or "
      "ambiguous with the truth among their candidates. It ran on every "
      "test sweep (they are D's).\n\n",
      kOtherPlaceM, kOtherPlaceDeg, kTieStandardErrors);
  text += "## Summary\n\n" + summary.Markdown() + "\n";
  text +=
      "## By how well the map explains the sweep\n\n"
      "Each cell: right / flagged / silent wrong.\n\n" +
      breakdown.Markdown() + "\n";
#ifdef LRFCAL_WITH_MRPT
  text +=
      "Every run is a row of field.csv (scenario A, A_icp, A_mrpt_cicp, D, "
      "and the ceiling's ceiling_bnb and ceiling_truth; unique_best is the "
      "sweep's ceiling verdict).\n";
#else
  text +=
      "Every run is a row of field.csv (scenario A, A_icp, D, and the "
      "ceiling's ceiling_bnb and ceiling_truth; unique_best is the sweep's "
      "ceiling verdict).\n";
#endif
  report.markdown = text;
  return report;
}

}  // namespace lrfcal
