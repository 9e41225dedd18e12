// Scenarios A-D on the shipped maps over random true poses (the dispatcher
// issue's figures): for each map and scenario, one sim180 sweep per trial at
// a random pose inside the walls (at least 0.5 m from any wall, any
// heading), guesses 1-5 m and up to 15 degrees off where given. Prints a
// Markdown table: how often the pose is right (error < 20 mm and < 0.2
// degrees), how often it is wrong but flagged (ambiguous, a bad fit, or not
// converged), how often silently wrong, and the median and
// 95th-percentile time of Calibrate.
//
//   build/experiments/lrfcal_scenario_study [--trials=50] [--threads=0]
//       [--csv=F] [--scenarios=ABCD] [--method=auto|vertex|...]
//       [--require_corner]

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/map.h"
#include "core/simulator.h"
#include "features/internal/features.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/internal/grid_search.h"

DEFINE_int32(trials, 50, "Random true poses per map and scenario.");
DEFINE_int32(threads, 0, "Threads for the searches (0: every core).");
DEFINE_uint64(seed, 1, "Seed of the random poses and noise.");
DEFINE_string(csv, "", "Optional CSV file with one row per trial.");
DEFINE_string(scenarios, "ABCD", "Which scenarios to run.");
DEFINE_string(method, "auto",
              "Initialiser: auto, or one forced alone (e.g. vertex).");
DEFINE_int32(vertex_full_score,
             lrfcal::VertexMatchingOptions().full_score_hypotheses,
             "Vertex matching: hypotheses scored on every beam.");
DEFINE_int32(vertex_icp_starts, lrfcal::VertexMatchingOptions().icp_starts,
             "Vertex matching: ICP starts.");
DEFINE_int32(vertex_prune_beams, lrfcal::VertexMatchingOptions().prune_beams,
             "Vertex matching: beams of the first, cheap score.");
DEFINE_int32(bnb_peaks, lrfcal::BranchAndBoundOptions().peaks,
             "Branch and bound: distinct peaks kept.");
DEFINE_double(bnb_blur_cells, lrfcal::BranchAndBoundOptions().blur_cells,
              "Branch and bound: score blur in cells.");
DEFINE_int32(bnb_beams, lrfcal::BranchAndBoundOptions().max_beams,
             "Branch and bound: beams searched.");
DEFINE_bool(require_corner, false,
            "Only true poses that see a map corner (a vertex in the field of "
            "view, unobstructed, within range).");
DEFINE_int32(grid_icp_starts, lrfcal::GridSearchOptions().icp_starts,
             "Grid search: ICP starts after the distance-field stage.");
DEFINE_int32(grid_icp_iterations,
             lrfcal::GridSearchOptions().icp.max_iterations,
             "Grid search: ICP iteration cap per start.");
DEFINE_int32(sweep_headings, lrfcal::AngleSweepOptions().num_headings,
             "Headings of scenario B's angle sweep.");

namespace lrfcal {
namespace {

struct Outcome {
  bool right = false;
  bool flagged =
      false;  // wrong, but said so: ambiguous, bad fit, not converged
  // Wrong, and the scan fits the chosen pose at least as well as the truth
  // (within 3 standard errors): no method could have told them apart.
  bool indistinguishable = false;
  // Wrong and flagged ambiguous, with the truth (within 0.1 m and 1 degree)
  // among the candidates the report lists: the answer holds the truth and
  // says it is one of several.
  bool truth_listed = false;
  double seconds = 0.0;
};

// Whether a corner of 'corners' is in the field of view of 'model' at
// 'pose', within range and not hidden behind a wall.
bool SeesCorner(const Map& map, const std::vector<Vertex>& corners,
                const Pose2& pose, const SensorModel& model) {
  for (const Vertex& v : corners) {
    const Eigen::Vector2d d = v.point - pose.translation();
    const double range = d.norm();
    if (range < model.min_range_m || range > model.max_range_m) continue;
    const double bearing =
        NormalizeAngle(std::atan2(d.y(), d.x()) - pose.theta());
    if (std::abs(bearing) > 0.5 * model.fov_rad) continue;
    const RayHit hit = CastRay(map, pose.translation(), d / range);
    if (hit.range_m >= range - 0.05) return true;
  }
  return false;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

int Run() {
  const SensorModel model = SensorModel::Sim180();
  std::ofstream csv;
  if (!FLAGS_csv.empty()) {
    csv.open(FLAGS_csv);
    csv << "map,scenario,trial,true_x,true_y,true_theta_deg,x,y,theta_deg,"
           "error_mm,error_deg,right,ambiguous,bad_fit,method,seconds\n";
  }
  std::printf(
      "| map | scen. | right | wrong, flagged | of which the truth fits "
      "no better | truth among the candidates | silently wrong | median ms | "
      "p95 ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string name : {"asymmetric", "iter_basement"}) {
    const Map map =
        LoadMap(std::string(LRFCAL_SOURCE_DIR) + "/data/maps/" + name + ".csv");
    CalibrationSettings options;
    options.num_threads = FLAGS_threads;
    options.vertex.full_score_hypotheses = FLAGS_vertex_full_score;
    options.vertex.icp_starts = FLAGS_vertex_icp_starts;
    options.vertex.prune_beams = FLAGS_vertex_prune_beams;
    options.bnb.peaks = FLAGS_bnb_peaks;
    options.bnb.blur_cells = FLAGS_bnb_blur_cells;
    options.bnb.max_beams = FLAGS_bnb_beams;
    if (!ParseMethod(FLAGS_method, &options.method)) {
      std::fprintf(stderr, "unknown --method=%s\n", FLAGS_method.c_str());
      return 2;
    }
    // A forced method that needs a part of the guess a scenario lacks
    // (voting: the heading) is refused before any trial, as lrfcal
    // calibrate refuses it, rather than thrown from the first trial.
    for (char scenario : FLAGS_scenarios) {
      InitialGuess parts;
      if (scenario == 'A' || scenario == 'B') parts.x = parts.y = 0.0;
      if (scenario == 'A' || scenario == 'C') parts.theta_rad = 0.0;
      const std::string missing = MissingGuessFor(options.method, parts);
      if (!missing.empty()) {
        std::fprintf(stderr,
                     "--method=%s needs %s in the guess: scenario %c has "
                     "none (drop it from --scenarios)\n",
                     FLAGS_method.c_str(), missing.c_str(), scenario);
        return 2;
      }
    }
    options.sweep.num_headings = FLAGS_sweep_headings;
    options.grid.icp_starts = FLAGS_grid_icp_starts;
    options.grid.icp.max_iterations = FLAGS_grid_icp_iterations;
    const MapIndex index(map, options.map_index);
    const std::vector<Vertex> corners = MapVertices(map, DegToRad(20.0));
    for (char scenario : FLAGS_scenarios) {
      std::mt19937_64 rng(FLAGS_seed);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      const Bounds b = map.bounds();
      std::vector<Outcome> outcomes;
      for (int trial = 0; trial < FLAGS_trials; ++trial) {
        Pose2 truth;
        while (true) {
          const Eigen::Vector2d p(b.min.x() + u(rng) * (b.max.x() - b.min.x()),
                                  b.min.y() + u(rng) * (b.max.y() - b.min.y()));
          if (index.NearestOnSegments(p).distance < 0.5 ||
              !InsideWalls(index, p))
            continue;
          truth = Pose2(p, 2.0 * M_PI * u(rng));
          if (FLAGS_require_corner && !SeesCorner(map, corners, truth, model))
            continue;
          break;
        }
        const double distance = 1.0 + 4.0 * u(rng),
                     direction = 2.0 * M_PI * u(rng);
        const double turn = DegToRad(15.0) * (2.0 * u(rng) - 1.0);
        InitialGuess guess;
        if (scenario == 'A' || scenario == 'B') {
          guess.x = truth.x() + distance * std::cos(direction);
          guess.y = truth.y() + distance * std::sin(direction);
        }
        if (scenario == 'A' || scenario == 'C')
          guess.theta_rad = truth.theta() + turn;
        SimulatorOptions sim;
        sim.seed = FLAGS_seed * 100000 + trial;
        const Scans scans = Simulate(map, truth, model, sim);
        const CalibrationResult r =
            Calibrate(index, scans, model, guess, options);
        const PoseError e = ComparePoses(truth, r.pose);
        Outcome o;
        o.right = e.position_m < 0.02 && e.heading_rad < DegToRad(0.2);
        o.flagged = !o.right && !r.IsUsable();
        if (o.flagged && r.ambiguous) {
          for (const RefinedCandidate& c : r.candidates) {
            const PoseError ce = ComparePoses(truth, c.pose);
            // Looser than 'right': a candidate's refinement is one of
            // several and noisier (one sweep); 0.1 m is well inside the
            // 0.5 m that separates distinct places.
            o.truth_listed |=
                ce.position_m < 0.1 && ce.heading_rad < DegToRad(1.0);
          }
        }
        if (!o.right) {
          const double truncation = options.truncation_sigmas * model.std_m;
          const std::vector<Eigen::Vector2d> points = r.preprocessed.Points();
          const TruncatedError at_truth =
              TruncatedErrorStats(points, truth, index, truncation, true);
          const TruncatedError at_estimate =
              TruncatedErrorStats(points, r.pose, index, truncation, true);
          o.indistinguishable =
              at_truth.mean >=
              at_estimate.mean - 3.0 * at_estimate.standard_error;
        }
        o.seconds = r.runtime_s;
        outcomes.push_back(o);
        if (csv) {
          csv << name << ',' << scenario << ',' << trial << ',' << truth.x()
              << ',' << truth.y() << ',' << RadToDeg(truth.theta()) << ','
              << r.pose.x() << ',' << r.pose.y() << ','
              << RadToDeg(r.pose.theta()) << ',' << e.position_m * 1e3 << ','
              << RadToDeg(e.heading_rad) << ',' << o.right << ',' << r.ambiguous
              << ',' << r.bad_fit << ',' << r.method << ',' << r.runtime_s
              << '\n';
        }
      }
      int right = 0, flagged = 0, indistinguishable = 0, listed = 0;
      std::vector<double> times;
      for (const Outcome& o : outcomes) {
        right += o.right;
        flagged += o.flagged;
        indistinguishable += o.flagged && o.indistinguishable;
        listed += o.truth_listed;
        times.push_back(o.seconds * 1e3);
      }
      const int n = static_cast<int>(outcomes.size());
      std::printf(
          "| %s | %c | %.0f%% (%d/%d) | %d | %d | %d | %d | %.1f | %.1f |\n",
          name.c_str(), scenario, 100.0 * right / n, right, n, flagged,
          indistinguishable, listed, n - right - flagged,
          Percentile(times, 0.5), Percentile(times, 0.95));
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace
}  // namespace lrfcal

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel =
      google::GLOG_FATAL;  // Ceres on rank-deficient covariances
  return lrfcal::Run();
}
