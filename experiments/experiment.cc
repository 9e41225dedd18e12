#include "experiments/experiment.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

#include "core/internal/file_io.h"
#include "experiments/studies.h"
#include "solvers/internal/grid_search.h"

namespace lrfcal {

Table::Table(std::vector<std::string> header) : header_(std::move(header)) {}

void Table::AddRow(std::vector<std::string> cells) {
  CHECK_EQ(cells.size(), header_.size()) << "a row needs one cell a column";
  rows_.push_back(std::move(cells));
}

std::string Table::Markdown() const {
  auto line = [](const std::vector<std::string>& cells) {
    std::string text = "|";
    for (const std::string& c : cells) text += " " + c + " |";
    return text + "\n";
  };
  std::string text = line(header_) + "|";
  for (size_t i = 0; i < header_.size(); ++i) text += "---|";
  text += "\n";
  for (const auto& row : rows_) text += line(row);
  return text;
}

std::string Table::Csv() const {
  auto cell = [](const std::string& c) {
    if (c.find_first_of(",\"\n\r") == std::string::npos) return c;
    std::string quoted = "\"";
    for (char ch : c) {
      if (ch == '"') quoted += '"';
      quoted += ch;
    }
    return quoted + "\"";
  };
  auto line = [&](const std::vector<std::string>& cells) {
    std::string text;
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) text += ',';
      text += cell(cells[i]);
    }
    return text + "\n";
  };
  std::string text = line(header_);
  for (const auto& row : rows_) text += line(row);
  return text;
}

const std::vector<Experiment>& Experiments() {
  static const std::vector<Experiment> experiments = {
      {"table1",
       "the simulated half of the paper's Table 1, ours beside the paper's",
       Table1Study},
      {"montecarlo",
       "scenarios A-D over random poses: success, error and time "
       "percentiles, RMS error over the Cramer-Rao bound",
       MonteCarloStudy},
      {"scaling",
       "run time against the number of walls, of beams and the map's area",
       ScalingStudy},
      {"figures",
       "plots like the paper's Figures 5, 6 and 10, and a look-alike room",
       FiguresStudy},
      {"field",
       "random real sweeps of the Intel, ACES and FR079 logs on occupancy "
       "grids of the other passes: A, plain ICP, D and D's ceiling",
       FieldStudy},
      {"field_points",
       "the field half again, each map made of the revisits' points",
       FieldPointsStudy},
      {"living",
       "has a calibrated sensor moved? lrfcal check's false alarms and "
       "detections, and a corridor's move it cannot see",
       LivingStudy},
      {"outliers",
       "scenario A with unmapped objects, map errors and spurious returns: "
       "error and success per loss",
       OutliersStudy},
      {"grid_sweep",
       "grid maps, one simulated sweep: scenario A's error over its "
       "reported std on the nav2 depot map, with and without the map's std",
       GridSweepStudy},
  };
  return experiments;
}

const Experiment* FindExperiment(const std::string& name) {
  for (const Experiment& e : Experiments()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

ExperimentReport RunExperiment(const Experiment& experiment,
                               const ExperimentOptions& options) {
  ExperimentReport report = experiment.run(options);
  // Times mean little without the machine's load: these machines are shared.
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1) {
    report.markdown +=
        Format("\n_Times measured with a load average of %.1f on %u cores._\n",
               load[0], std::thread::hardware_concurrency());
  }
  if (!options.out_dir.empty()) {
    const std::string base = options.out_dir + "/" + experiment.name;
    WriteFileAtomically(base + ".md", report.markdown);
    WriteFileAtomically(base + ".csv", report.csv.Csv());
    report.files.insert(report.files.begin(), {base + ".md", base + ".csv"});
  }
  return report;
}

ShippedMap LoadShippedMap(const std::string& maps_dir,
                          const std::string& name) {
  ShippedMap shipped;
  shipped.name = name;
  shipped.map = LoadMap(maps_dir + "/" + name + ".csv");
  shipped.index =
      std::make_unique<MapIndex>(shipped.map, CalibrationSettings().map_index);
  return shipped;
}

std::string DefaultMapsDir() {
  return std::string(LRFCAL_SOURCE_DIR) + "/data/maps";
}

std::string DefaultDataDir() {
  return std::string(LRFCAL_SOURCE_DIR) + "/experiments/data";
}

std::string DefaultSensorsDir() {
  return std::string(LRFCAL_SOURCE_DIR) + "/data/sensors";
}

std::vector<std::string> ShippedMapNames() {
  return {"asymmetric", "iter_basement"};
}

Pose2 RandomTruePose(const MapIndex& index, std::mt19937_64* rng,
                     double min_wall_distance_m) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Bounds b = index.map().bounds();
  while (true) {
    const Eigen::Vector2d p(b.min.x() + u(*rng) * (b.max.x() - b.min.x()),
                            b.min.y() + u(*rng) * (b.max.y() - b.min.y()));
    if (index.NearestOnSegments(p).distance < min_wall_distance_m ||
        !InsideWalls(index, p)) {
      continue;
    }
    return Pose2(p, 2.0 * M_PI * u(*rng));
  }
}

InitialGuess RandomGuess(char scenario, const Pose2& truth,
                         std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double distance = 1.0 + 4.0 * u(*rng), direction = 2.0 * M_PI * u(*rng);
  const double turn = DegToRad(15.0) * (2.0 * u(*rng) - 1.0);
  const Pose2 off(truth.x() + distance * std::cos(direction),
                  truth.y() + distance * std::sin(direction),
                  truth.theta() + turn);
  return GuessFrom(scenario, off);
}

InitialGuess GuessFrom(char scenario, const Pose2& pose) {
  CHECK(scenario >= 'A' && scenario <= 'D') << "scenario " << scenario;
  InitialGuess guess;
  if (scenario == 'A' || scenario == 'B') {
    guess.x = pose.x();
    guess.y = pose.y();
  }
  if (scenario == 'A' || scenario == 'C') guess.theta_rad = pose.theta();
  return guess;
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * values.size());
  return values[std::clamp<size_t>(static_cast<size_t>(rank), 1,
                                   values.size()) -
                1];
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

std::string Format(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string text(n > 0 ? n : 0, '\0');
  if (n > 0) std::vsnprintf(text.data(), n + 1, format, args);
  va_end(args);
  return text;
}

bool IsRight(const Pose2& truth, const CalibrationResult& result,
             const RightTolerance& tolerance) {
  const PoseError e = ComparePoses(truth, result.pose);
  const PoseStd& bound = result.observability.bound_std;
  // An infinite bound (a degenerate pose) widens nothing: its unknown
  // component is not an estimate.
  auto widened = [&](double fixed, double bound_std) {
    return std::isfinite(bound_std)
               ? std::max(fixed, tolerance.bound_stds * bound_std)
               : fixed;
  };
  return e.position_m <
             widened(tolerance.position_m, std::hypot(bound.x_m, bound.y_m)) &&
         e.heading_rad < widened(tolerance.heading_rad, bound.theta_rad);
}

}  // namespace lrfcal
