// Scenario A speed and accuracy (foundation issue): one sim180 sweep and 100
// averaged sweeps at the paper's true poses on both shipped maps, from the
// paper's guesses, with the exact segment grid (default) and the paper's
// kd-tree over sampled points; ICP and the refiner only (verify_guess off),
// and once with the default search around the guess. Each iteration calibrates
// the next of kDatasets simulated data sets (different seeds); the counters
// give the errors over those data sets. Also the cost of one nearest-wall
// query, and of reading a map of points.
//
//   make bench   (or build/experiments/lrfcal_bench --benchmark_filter=...)

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/map_index.h"
#include "core/map_points.h"
#include "experiments/bench/bench_cases.h"
#include "solvers/calibrate.h"

namespace lrfcal {
namespace {

using bench::Case;
using bench::Cases;
using bench::kDatasets;
using bench::MapPath;

void BM_ScenarioA(benchmark::State& state, const Case& c, int sweeps,
                  Correspondence correspondence, bool verify_guess) {
  const Map map = LoadMap(MapPath(c.map_name));
  const SensorModel model = SensorModel::Sim180();
  CalibrationOptions options;
  options.icp.correspondence = correspondence;
  options.refiner.residual = correspondence;
  options.verify_guess = verify_guess;
  const MapIndex index(map, options.map_index);
  const std::vector<Scans> datasets =
      bench::SimulateDatasets(map, c, model, sweeps);
  const InitialGuess guess = bench::GuessOf(c);

  bench::DatasetErrors errors(c.truth);
  int converged = 0, runs = 0;
  int next = 0;
  for (auto _ : state) {
    const CalibrationResult result =
        Calibrate(index, datasets[next], model, guess, options);
    benchmark::DoNotOptimize(result.pose);
    state.PauseTiming();
    errors.Record(next, result.pose);
    converged += result.converged ? 1 : 0;
    ++runs;
    next = (next + 1) % kDatasets;
    state.ResumeTiming();
  }
  errors.SetCounters(&state);
  state.counters["converged_pct"] = 100.0 * converged / runs;
}

// Cost of one nearest-wall query near the walls, as the refiner makes them.
void BM_NearestWall(benchmark::State& state, const std::string& map_name,
                    Correspondence correspondence) {
  const Map map = LoadMap(MapPath(map_name));
  const MapIndex index(map, MapIndexOptions());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> offset(0.0, 0.05);
  std::uniform_int_distribution<size_t> pick(0,
                                             index.sampled().points.size() - 1);
  std::vector<Eigen::Vector2d> queries(4096);
  for (auto& q : queries) {
    q = index.sampled().points[pick(rng)] +
        Eigen::Vector2d(offset(rng), offset(rng));
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(index.Match(queries[i], correspondence));
    i = (i + 1) % queries.size();
  }
}

// Reading a map of points: WallsFromPoints on a shipped map's walls
// sampled at 'per_metre' points a metre, each moved by 10 mm noise.
void BM_WallsFromPoints(benchmark::State& state, const std::string& map_name,
                        double per_metre) {
  std::vector<Eigen::Vector2d> points =
      LoadMap(MapPath(map_name)).Sample(per_metre).points;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (Eigen::Vector2d& p : points)
    p += Eigen::Vector2d(noise(rng), noise(rng));
  PointMapStats stats;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        WallsFromPoints(points, PointMapOptions(), &stats));
  }
  state.counters["points"] = stats.points;
  state.counters["walls"] = stats.walls;
}

void RegisterAll() {
  for (double per_metre : {50.0, 500.0}) {
    const std::string name = "WallsFromPoints/iter_basement/per_metre:" +
                             std::to_string(static_cast<int>(per_metre));
    benchmark::RegisterBenchmark(name.c_str(), BM_WallsFromPoints,
                                 "iter_basement", per_metre)
        ->Unit(benchmark::kMillisecond);
  }
  for (const Case& c : Cases()) {
    // The paper's scenario A: ICP from the guess, then the refiner.
    for (int sweeps : {1, 100}) {
      for (Correspondence corr :
           {Correspondence::kSegment, Correspondence::kSampledPoint}) {
        const std::string name = "ScenarioA/" + c.map_name +
                                 "/sweeps:" + std::to_string(sweeps) + "/" +
                                 CorrespondenceName(corr);
        benchmark::RegisterBenchmark(name.c_str(), BM_ScenarioA, c, sweeps,
                                     corr,
                                     /*verify_guess=*/false)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(kDatasets)  // each data set once per repetition
            ->Repetitions(5)
            ->ReportAggregatesOnly(true);
      }
    }
    // The default: also searched around the guess for a look-alike pose.
    const std::string verified =
        "ScenarioA/" + c.map_name + "/sweeps:1/verified";
    benchmark::RegisterBenchmark(verified.c_str(), BM_ScenarioA, c, 1,
                                 Correspondence::kSegment,
                                 /*verify_guess=*/true)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(kDatasets)
        ->Repetitions(5)
        ->ReportAggregatesOnly(true);
    for (Correspondence corr :
         {Correspondence::kSegment, Correspondence::kSampledPoint}) {
      const std::string name =
          "NearestWall/" + c.map_name + "/" + CorrespondenceName(corr);
      benchmark::RegisterBenchmark(name.c_str(), BM_NearestWall, c.map_name,
                                   corr);
    }
  }
}

}  // namespace
}  // namespace lrfcal

int main(int argc, char** argv) {
  lrfcal::RegisterAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
