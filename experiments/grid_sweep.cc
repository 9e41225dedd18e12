// Grid maps, one simulated sweep: is the reported std honest on an
// occupancy grid? Random poses inside the nav2 depot map (a ROS map, 5 cm
// cells), one sim180 sweep simulated on that same map at each, a scenario A
// guess 0.3 m and 5 degrees off; the error over the reported std, with the
// map's std from its cells (the default) and with the map taken as exact
// (map_std_m = 0, the old behaviour).

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "experiments/studies.h"

namespace lrfcal {
namespace {

// The fraction of 'rays' directions all round 'p' that hit a wall within
// the sensor's range: near 1 inside the building, about half or less
// outside its outer wall.
double EnclosedFraction(const Map& map, const Eigen::Vector2d& p,
                        double max_range_m, int rays = 360) {
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    const double a = 2.0 * M_PI * i / rays;
    const RayHit hit =
        CastRay(map, p, Eigen::Vector2d(std::cos(a), std::sin(a)));
    hits += hit.segment >= 0 && hit.range_m <= max_range_m;
  }
  return static_cast<double>(hits) / rays;
}

// A true pose in the map's free space: in its bounds, at least
// 'min_wall_distance_m' from every wall, walls all round (90% of the
// directions hit one) and 90% of the sensor's beams returning at the
// drawn heading (a noise-free sweep). Counts the positions rejected.
Pose2 RandomPoseInside(const MapIndex& index, const SensorModel& model,
                       std::mt19937_64* rng, int* rejected,
                       double min_wall_distance_m = 0.5,
                       double min_return_fraction = 0.9) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Map& map = index.map();
  const Bounds b = map.bounds();
  SimulatorOptions exact;
  exact.add_noise = false;
  while (true) {
    const Eigen::Vector2d p(b.min.x() + u(*rng) * (b.max.x() - b.min.x()),
                            b.min.y() + u(*rng) * (b.max.y() - b.min.y()));
    const Pose2 pose(p, 2.0 * M_PI * u(*rng));
    if (index.NearestOnSegments(p).distance >= min_wall_distance_m &&
        EnclosedFraction(map, p, model.max_range_m) >= min_return_fraction &&
        Simulate(map, pose, model, exact)[0].NumValid() >=
            min_return_fraction * model.NumBeams()) {
      return pose;
    }
    ++*rejected;
  }
}

// One configuration of the calibration: a row of the summary.
struct Variant {
  std::string name;
  std::optional<double> map_std_m;  // CalibrationOptions::map_std_m
};

struct Tally {
  int trials = 0, both_below = 0, position_below = 0, heading_below = 0,
      right = 0;
  std::vector<double> error_mm, error_deg, std_mm, std_deg, ms;
  std::vector<double> ratio_position, ratio_heading;
  std::vector<double> model_mm, map_mm, estimated_mm;
  std::map<std::string, int> statuses;
};

std::string Percent(int count, int total) {
  return Format("%.1f%% (%d/%d)", total > 0 ? 100.0 * count / total : 0.0,
                count, total);
}

std::string P50P90(const std::vector<double>& values, const char* format) {
  const std::string f = std::string(format) + " / " + format;
  return Format(f.c_str(), Percentile(values, 0.5), Percentile(values, 0.9));
}

// A ratio for the tables: "inf" when there was no std.
std::string RatioCell(double ratio) {
  return std::isfinite(ratio) ? Format("%.3f", ratio) : std::string("inf");
}

}  // namespace

ExperimentReport GridSweepStudy(const ExperimentOptions& options) {
  const int trials = options.trials > 0 ? options.trials : 200;
  const SensorModel model = SensorModel::Sim180();
  const std::string map_file = "depot.yaml";
  const Map map = LoadMap(options.maps_dir + "/" + map_file);
  const MapIndex index(map, CalibrationSettings().map_index);
  const double ratio_limit = 3.0;
  const double offset_m = 0.3, turn_rad = DegToRad(5.0);
  const std::vector<Variant> variants = {
      {Format("map std from the grid (%.1f mm)", map.std_m() * 1e3),
       std::nullopt},
      {"map_std_m = 0 (map taken as exact)", 0.0},
  };

  ExperimentReport report;
  report.csv = Table({"variant",
                      "trial",
                      "true_x",
                      "true_y",
                      "true_theta_deg",
                      "x",
                      "y",
                      "theta_deg",
                      "error_mm",
                      "error_deg",
                      "std_x_mm",
                      "std_y_mm",
                      "std_theta_deg",
                      "std_position_mm",
                      "ratio_position",
                      "ratio_heading",
                      "status",
                      "right",
                      "method",
                      "candidates",
                      "noise_model_mm",
                      "noise_map_mm",
                      "noise_estimated_mm",
                      "runtime_s",
                      "reason"});
  std::vector<Tally> tallies(variants.size());
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int rejected = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose2 truth = RandomPoseInside(index, model, &rng, &rejected);
    const double direction = 2.0 * M_PI * u(rng);
    const double turn = u(rng) < 0.5 ? -turn_rad : turn_rad;
    const InitialGuess guess =
        GuessFrom('A', Pose2(truth.x() + offset_m * std::cos(direction),
                             truth.y() + offset_m * std::sin(direction),
                             truth.theta() + turn));
    SimulatorOptions sim;
    sim.seed = options.seed * 100000 + trial;
    const Scans scans = Simulate(map, truth, model, sim);
    for (size_t v = 0; v < variants.size(); ++v) {
      CalibrationSettings calibration;
      calibration.num_threads = options.num_threads;
      calibration.map_std_m = variants[v].map_std_m;
      const CalibrationResult r =
          Calibrate(index, scans, model, guess, calibration);
      const PoseError e = ComparePoses(truth, r.pose);
      const double std_position_m = std::hypot(r.std.x_m, r.std.y_m);
      const double inf = std::numeric_limits<double>::infinity();
      const bool has_std =
          r.covariance_valid && std_position_m > 0.0 && r.std.theta_rad > 0.0;
      const double ratio_position =
          has_std ? e.position_m / std_position_m : inf;
      const double ratio_heading =
          has_std ? e.heading_rad / r.std.theta_rad : inf;
      const bool right = IsRight(truth, r);
      Tally& t = tallies[v];
      ++t.trials;
      t.ratio_position.push_back(ratio_position);
      t.ratio_heading.push_back(ratio_heading);
      t.position_below += ratio_position < ratio_limit;
      t.heading_below += ratio_heading < ratio_limit;
      t.both_below +=
          ratio_position < ratio_limit && ratio_heading < ratio_limit;
      t.right += right;
      t.error_mm.push_back(e.position_m * 1e3);
      t.error_deg.push_back(RadToDeg(e.heading_rad));
      if (has_std) {
        t.std_mm.push_back(std_position_m * 1e3);
        t.std_deg.push_back(RadToDeg(r.std.theta_rad));
      }
      t.ms.push_back(r.runtime_s * 1e3);
      t.model_mm.push_back(r.noise.model_m * 1e3);
      t.map_mm.push_back(r.noise.map_m * 1e3);
      t.estimated_mm.push_back(r.noise.estimated_m * 1e3);
      ++t.statuses[StatusName(r.status)];
      report.csv.AddRow({variants[v].map_std_m ? "map_std_0" : "map_std_grid",
                         std::to_string(trial),
                         Format("%.4f", truth.x()),
                         Format("%.4f", truth.y()),
                         Format("%.3f", RadToDeg(truth.theta())),
                         Format("%.4f", r.pose.x()),
                         Format("%.4f", r.pose.y()),
                         Format("%.3f", RadToDeg(r.pose.theta())),
                         Format("%.2f", e.position_m * 1e3),
                         Format("%.4f", RadToDeg(e.heading_rad)),
                         Format("%.3f", r.std.x_m * 1e3),
                         Format("%.3f", r.std.y_m * 1e3),
                         Format("%.5f", RadToDeg(r.std.theta_rad)),
                         Format("%.3f", std_position_m * 1e3),
                         RatioCell(ratio_position),
                         RatioCell(ratio_heading),
                         StatusName(r.status),
                         right ? "1" : "0",
                         r.method,
                         std::to_string(r.candidates.size()),
                         Format("%.2f", r.noise.model_m * 1e3),
                         Format("%.2f", r.noise.map_m * 1e3),
                         Format("%.2f", r.noise.estimated_m * 1e3),
                         Format("%.4f", r.runtime_s),
                         r.reason});
    }
    if (options.progress) options.progress(double(trial + 1) / trials);
  }

  Table table({"variant", "both ratios < 3", "position ratio < 3",
               "heading ratio < 3", "ratio p50 / p90 / max: position; heading",
               "right", "error p50 / p90 [mm]", "error p50 / p90 [deg]",
               "reported std p50 / p90 [mm]", "reported std p50 / p90 [deg]",
               "noise model / map / estimated p50 [mm]", "status",
               "RT p50 [ms]"});
  std::string verdicts;
  for (size_t v = 0; v < variants.size(); ++v) {
    const Tally& t = tallies[v];
    std::string statuses;
    for (const auto& [name, count] : t.statuses) {
      statuses +=
          (statuses.empty() ? "" : ", ") + name + " " + std::to_string(count);
    }
    table.AddRow(
        {variants[v].name, Percent(t.both_below, t.trials),
         Percent(t.position_below, t.trials),
         Percent(t.heading_below, t.trials),
         Format("%.2f / %.2f / %.2f; %.2f / %.2f / %.2f",
                Percentile(t.ratio_position, 0.5),
                Percentile(t.ratio_position, 0.9),
                Percentile(t.ratio_position, 1.0),
                Percentile(t.ratio_heading, 0.5),
                Percentile(t.ratio_heading, 0.9),
                Percentile(t.ratio_heading, 1.0)),
         Percent(t.right, t.trials), P50P90(t.error_mm, "%.1f"),
         P50P90(t.error_deg, "%.3f"), P50P90(t.std_mm, "%.1f"),
         P50P90(t.std_deg, "%.3f"),
         Format("%.1f / %.1f / %.1f", Percentile(t.model_mm, 0.5),
                Percentile(t.map_mm, 0.5), Percentile(t.estimated_mm, 0.5)),
         statuses, Format("%.1f", Percentile(t.ms, 0.5))});
    const bool met = t.both_below >= 0.95 * t.trials;
    verdicts += "- " + variants[v].name + ": " +
                Format("%.1f%%", 100.0 * t.both_below / t.trials) +
                " of the trials have both ratios below 3, " +
                (met ? "meeting" : "**short of**") + " the 95% target.\n";
  }

  report.markdown =
      "# Grid maps, one simulated sweep\n\n"
      "The claim measured: on an occupancy-grid map, one simulated sweep of "
      "the paper's `sim180` sensor (361 beams, 50 mm), calibrated in "
      "scenario A, gives an error whose ratio to the reported std is below "
      "3 in at least 95% of the trials.\n\n" +
      Format(
          "Map: `%s` (nav2's depot, 5 cm cells, %zu walls by WallsFromGrid, "
          "its std %.1f mm = resolution / sqrt(3)). %d random true poses "
          "(seed %llu) at least 0.5 m from every wall, with walls in 90%% "
          "of the directions all round and 90%% of the beams returning "
          "(inside the building; %d positions rejected), any heading. One "
          "sweep simulated on the same map at each; scenario A guess: the "
          "truth moved %.1f m in a random direction and turned %.0f degrees "
          "either way; default CalibrationSettings but for the map's std. "
          "Ratio = error over the reported std (position: over "
          "sqrt(std_x^2 + std_y^2); a trial without a std counts as over). "
          "right = within 20 mm and 0.2 deg, or 5 Cramer-Rao bounds "
          "(IsRight). Percentiles of the std over the trials that have "
          "one.\n\n",
          map_file.c_str(), map.segments().size(), map.std_m() * 1e3, trials,
          static_cast<unsigned long long>(options.seed), rejected, offset_m,
          RadToDeg(turn_rad)) +
      table.Markdown() + "\n" + verdicts +
      "\nThe map's std is shared by every beam on one wall, so it does not "
      "average away over the sweep's beams as the beams' own noise does: the "
      "first row's std holds both, the second row's (the map taken as exact, "
      "as before this change) the beams' noise alone. With an honest std (a "
      "normal error) the "
      "heading ratio would be below 3 in 99.7% of the trials and the position "
      "ratio, |e| / sqrt(std_x^2 + std_y^2), in 99.7-99.99% (its median "
      "0.67-0.83, from one dominant component to equal ones): the 95% "
      "target leaves room for a std somewhat short. right counts the "
      "trials within IsRight's fixed 20 mm, which is tighter than a 5 cm "
      "grid allows: it is not the study's measure, the ratios are.\n";
  return report;
}

}  // namespace lrfcal
