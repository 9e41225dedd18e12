// How run time grows with the map and the scan: scenario A (ICP and the
// refiner; the search around the guess off, so that the local cost is
// measured) and scenario D (the global search) on synthetic buildings of
// k x k rooms (walls ~ 8 k^2), on the asymmetric map with beams from 91 to
// 1441, and scenario D on campuses from 12 to 480 m across (issue 16's
// map-area axis).

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "experiments/studies.h"

namespace lrfcal {
namespace {

// k x k rooms of random widths (5-9 m) and depths (4-7 m); a 1 m door in
// every inner wall, and a box of random size in every room, so that no two
// rooms look alike.
Map Building(int k, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xs = {0.0}, ys = {0.0};
  for (int i = 0; i < k; ++i) xs.push_back(xs.back() + 5.0 + 4.0 * u(*rng));
  for (int i = 0; i < k; ++i) ys.push_back(ys.back() + 4.0 + 3.0 * u(*rng));
  std::vector<Segment> walls;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b, bool door) {
    if (!door) {
      walls.push_back({a, b});
      return;
    }
    // A 1 m gap somewhere along the wall, away from its ends.
    const double length = (b - a).norm();
    const Eigen::Vector2d d = (b - a) / length;
    const double at = 1.0 + (length - 3.0) * u(*rng);
    walls.push_back({a, a + at * d});
    walls.push_back({a + (at + 1.0) * d, b});
  };
  for (int i = 0; i <= k; ++i) {
    for (int j = 0; j < k; ++j) {
      // Vertical wall at xs[i] across room row j; horizontal likewise.
      const bool outer = i == 0 || i == k;
      wall({xs[i], ys[j]}, {xs[i], ys[j + 1]}, !outer);
      wall({xs[j], ys[i]}, {xs[j + 1], ys[i]}, !outer);
    }
  }
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      const double w = 0.4 + 0.8 * u(*rng), h = 0.4 + 0.8 * u(*rng);
      const double x = xs[i] + 1.0 + (xs[i + 1] - xs[i] - 2.0 - w) * u(*rng);
      const double y = ys[j] + 1.0 + (ys[j + 1] - ys[j] - 2.0 - h) * u(*rng);
      wall({x, y}, {x + w, y}, false);
      wall({x + w, y}, {x + w, y + h}, false);
      wall({x + w, y + h}, {x, y + h}, false);
      wall({x, y + h}, {x, y}, false);
    }
  }
  return Map(walls);
}

// A fenced site 'width_m' x 3/4 'width_m' (the size of issue 16's 400 x
// 300 m campus at 480 m): blocks of 30 m (the whole site when smaller), each
// with a building of 2 x 2 rooms (1 x 1 in a smaller site; Building) at a
// random place in it, so that the walls grow with the area and the open yards
// between the buildings do too.
Map Campus(double width_m, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double height_m = 0.75 * width_m;
  const double block = std::min(30.0, width_m);
  std::vector<Segment> walls = {{{0, 0}, {width_m, 0}},
                                {{width_m, 0}, {width_m, height_m}},
                                {{width_m, height_m}, {0, height_m}},
                                {{0, height_m}, {0, 0}}};
  for (double y = 0.0; y + 0.75 * block <= height_m + 1e-9; y += 0.75 * block) {
    for (double x = 0.0; x + block <= width_m + 1e-9; x += block) {
      const int k = block < 30.0 ? 1 : 2;
      const Map building = Building(k, rng);
      const Bounds b = building.bounds();
      const Eigen::Vector2d size = b.max - b.min;
      const Eigen::Vector2d room(std::max(0.0, block - size.x()),
                                 std::max(0.0, 0.75 * block - size.y()));
      const Eigen::Vector2d at =
          Eigen::Vector2d(x, y) - b.min +
          Eigen::Vector2d(room.x() * u(*rng), room.y() * u(*rng));
      for (const Segment& s : building.segments())
        walls.push_back({s.a + at, s.b + at});
    }
  }
  return Map(walls);
}

struct Timing {
  double a_ms = 0.0, d_ms = 0.0;
  int d_right = 0;
  int d_flagged = 0;  // wrong, and said so (ambiguous, bad fit)
};

Timing TimeScenarios(const MapIndex& index, const SensorModel& model,
                     int trials, const ExperimentOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::vector<double> a_ms, d_ms;
  int d_right = 0, d_flagged = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose2 truth = RandomTruePose(index, &rng);
    const InitialGuess near = RandomGuess('A', truth, &rng);
    SimulatorOptions sim;
    sim.seed = options.seed * 100000 + trial;
    const Scans scans = Simulate(index.map(), truth, model, sim);
    CalibrationSettings calibration;
    calibration.num_threads = options.num_threads;
    // A guess 1 m and a few degrees off: within ICP's reach everywhere.
    InitialGuess guess = near;
    guess.x = truth.x() + 0.2 * (*near.x - truth.x());
    guess.y = truth.y() + 0.2 * (*near.y - truth.y());
    guess.theta_rad = truth.theta() + 0.3 * (*near.theta_rad - truth.theta());
    calibration.verify_guess = false;
    a_ms.push_back(
        Calibrate(index, scans, model, guess, calibration).runtime_s * 1e3);
    calibration.verify_guess = true;
    const CalibrationResult d =
        Calibrate(index, scans, model, InitialGuess(), calibration);
    d_ms.push_back(d.runtime_s * 1e3);
    const bool right = IsRight(truth, d);
    d_right += right;
    d_flagged += !right && !d.IsUsable();
  }
  return {Percentile(a_ms, 0.5), Percentile(d_ms, 0.5), d_right, d_flagged};
}

// Scenario D on a campus: the default dispatcher, and the global branch
// and bound alone (method bnb: the search every fallback ends in), whose
// first call also builds the map's search rasters.
struct AreaTiming {
  double index_ms = 0.0;
  Timing d;
  Timing global;
  double global_first_ms = 0.0;
};

AreaTiming TimeArea(const Map& map, const SensorModel& model, int trials,
                    const ExperimentOptions& options) {
  AreaTiming t;
  const auto start = std::chrono::steady_clock::now();
  const MapIndex index(map, CalibrationSettings().map_index);
  t.index_ms = std::chrono::duration<double, std::milli>(
                   std::chrono::steady_clock::now() - start)
                   .count();
  std::mt19937_64 rng(options.seed);
  std::vector<double> d_ms, global_ms;
  for (int trial = 0; trial < trials; ++trial) {
    const Pose2 truth = RandomTruePose(index, &rng);
    SimulatorOptions sim;
    sim.seed = options.seed * 100000 + trial;
    const Scans scans = Simulate(map, truth, model, sim);
    CalibrationSettings calibration;
    calibration.num_threads = options.num_threads;
    for (const Method method : {Method::kAuto, Method::kBnb}) {
      calibration.method = method;
      const CalibrationResult r =
          Calibrate(index, scans, model, InitialGuess(), calibration);
      const bool right = IsRight(truth, r);
      Timing& timing = method == Method::kAuto ? t.d : t.global;
      (method == Method::kAuto ? d_ms : global_ms).push_back(r.runtime_s * 1e3);
      timing.d_right += right;
      timing.d_flagged += !right && !r.IsUsable();
    }
  }
  t.global_first_ms = global_ms.empty() ? 0.0 : global_ms[0];
  t.d.d_ms = Percentile(d_ms, 0.5);
  t.global.d_ms = Percentile(global_ms, 0.5);
  return t;
}

}  // namespace

ExperimentReport ScalingStudy(const ExperimentOptions& options) {
  const int trials = options.trials > 0 ? options.trials : 10;
  ExperimentReport report;
  report.csv =
      Table({"series", "map", "walls", "beams", "a_median_ms", "d_median_ms",
             "d_right", "d_flagged", "trials", "global_first_ms",
             "global_median_ms", "global_right", "global_flagged"});
  Table walls_table({"rooms", "walls", "A median [ms]", "D median [ms]",
                     "D right", "D wrong, flagged"});
  Table beams_table({"angular resolution [deg]", "beams", "A median [ms]",
                     "D median [ms]", "D right", "D wrong, flagged"});
  Table area_table({"site [m]", "walls", "index [ms]", "D median [ms]",
                    "D right", "D wrong, flagged", "global: first call [ms]",
                    "global median [ms]", "global right",
                    "global wrong, flagged"});
  const std::vector<int> ks = {1, 2, 4, 8, 16};
  const std::vector<double> resolutions = {2.0, 1.0, 0.5, 0.25, 0.125};
  const std::vector<double> sites = {12.0, 30.0, 60.0, 120.0, 240.0, 480.0};
  const size_t total = ks.size() + resolutions.size() + sites.size();
  size_t done = 0;
  for (int k : ks) {
    std::mt19937_64 rng(options.seed + k);
    const Map map = Building(k, &rng);
    const MapIndex index(map, CalibrationSettings().map_index);
    const SensorModel model = SensorModel::Sim180();
    const Timing t = TimeScenarios(index, model, trials, options);
    const std::string walls = std::to_string(map.segments().size());
    walls_table.AddRow({Format("%d x %d", k, k), walls, Format("%.1f", t.a_ms),
                        Format("%.1f", t.d_ms),
                        Format("%d/%d", t.d_right, trials),
                        std::to_string(t.d_flagged)});
    report.csv.AddRow({"walls", Format("building_%dx%d", k, k), walls,
                       std::to_string(model.NumBeams()), Format("%.2f", t.a_ms),
                       Format("%.2f", t.d_ms), std::to_string(t.d_right),
                       std::to_string(t.d_flagged), std::to_string(trials), "",
                       "", "", ""});
    if (options.progress) options.progress(double(++done) / total);
  }
  const ShippedMap shipped = LoadShippedMap(options.maps_dir, "asymmetric");
  for (double resolution : resolutions) {
    SensorModel model = SensorModel::Sim180();
    model.angular_resolution_rad = DegToRad(resolution);
    const Timing t = TimeScenarios(*shipped.index, model, trials, options);
    const std::string beams = std::to_string(model.NumBeams());
    beams_table.AddRow({Format("%.3f", resolution), beams,
                        Format("%.1f", t.a_ms), Format("%.1f", t.d_ms),
                        Format("%d/%d", t.d_right, trials),
                        std::to_string(t.d_flagged)});
    report.csv.AddRow({"beams", "asymmetric",
                       std::to_string(shipped.map.segments().size()), beams,
                       Format("%.2f", t.a_ms), Format("%.2f", t.d_ms),
                       std::to_string(t.d_right), std::to_string(t.d_flagged),
                       std::to_string(trials), "", "", "", ""});
    if (options.progress) options.progress(double(++done) / total);
  }
  for (double site : sites) {
    std::mt19937_64 rng(options.seed + static_cast<uint64_t>(site));
    const Map map = Campus(site, &rng);
    const SensorModel model = SensorModel::Sim180();
    const AreaTiming t = TimeArea(map, model, trials, options);
    const std::string walls = std::to_string(map.segments().size());
    area_table.AddRow(
        {Format("%.0f x %.0f", site, 0.75 * site), walls,
         Format("%.0f", t.index_ms), Format("%.1f", t.d.d_ms),
         Format("%d/%d", t.d.d_right, trials), std::to_string(t.d.d_flagged),
         Format("%.0f", t.global_first_ms), Format("%.1f", t.global.d_ms),
         Format("%d/%d", t.global.d_right, trials),
         std::to_string(t.global.d_flagged)});
    report.csv.AddRow(
        {"area", Format("campus_%.0f", site), walls,
         std::to_string(model.NumBeams()), "", Format("%.2f", t.d.d_ms),
         std::to_string(t.d.d_right), std::to_string(t.d.d_flagged),
         std::to_string(trials), Format("%.2f", t.global_first_ms),
         Format("%.2f", t.global.d_ms), std::to_string(t.global.d_right),
         std::to_string(t.global.d_flagged)});
    if (options.progress) options.progress(double(++done) / total);
  }
  report.markdown =
      "# Scaling: run time against walls, beams and the map's area\n\n" +
      Format(
          "Medians over %d random poses each (seed %llu), one `sim180` "
          "sweep. A: ICP and the refiner from a guess about 1 m and 3 deg "
          "off, without the search around the guess (verify_guess off), so "
          "that the local cost shows. D: no guess, the default dispatcher "
          "(vertex matching, then the global branch and bound when the fit "
          "is suspect or look-alike places are found); a wrong D pose flagged "
          "ambiguous is a look-alike place (the 1 x 1 building is a room "
          "with a box, symmetric unless the box is in view). The first call on "
          "a "
          "map also builds its search rasters (kept for later calls).\n\n",
          trials, static_cast<unsigned long long>(options.seed)) +
      "## Walls: buildings of k x k rooms of random sizes, a door in every "
      "inner wall, a box in every room\n\n" +
      walls_table.Markdown() +
      "\n## Beams: the asymmetric map, the sweep's angular resolution "
      "varied\n\n" +
      beams_table.Markdown() +
      "\n## Area: a fenced campus of 30 m blocks, each with a building of "
      "2 x 2 rooms (a box in each), scenario D\n\n"
      "D as above, and the global branch and bound alone (`--method=bnb`, "
      "what every fallback ends in) from no guess; its first call on a map "
      "builds the map's search rasters, the later ones reuse them. The index "
      "is the segment grid, its near lists and the kd-tree.\n\n" +
      area_table.Markdown();
  return report;
}

}  // namespace lrfcal
