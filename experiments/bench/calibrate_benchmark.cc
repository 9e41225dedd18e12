// Scenario A speed and accuracy (foundation issue): one sim180 sweep and 100
// averaged sweeps at the paper's true poses on both shipped maps, from the
// paper's guesses, with the exact segment grid (default) and the paper's
// kd-tree over sampled points; ICP and the refiner only (verify_guess off),
// and once with the default search around the guess. Each iteration calibrates
// the next of kDatasets simulated data sets (different seeds); the counters
// give the errors over those data sets. Also the cost of one nearest-wall
// query, of reading a map of points, and of reading a 10 MB DXF drawing.
//
//   make bench   (or build/experiments/lrfcal_bench --benchmark_filter=...)

#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/internal/map_dxf.h"
#include "core/internal/map_index.h"
#include "core/internal/map_points.h"
#include "core/map.h"
#include "experiments/bench/bench_cases.h"
#include "solvers/calibrate.h"
#include "solvers/internal/calibration_settings.h"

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
  CalibrationSettings options;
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

// Reading a DXF drawing of 'lines' LINEs as AutoCAD writes them (handle,
// subclass markers, layer, 3D points; 12 bytes a coordinate), 10 MB at the
// default 121,612: issue 15's target is under 1 s. The text is parsed from
// memory, so the figure is the reader's, not the disk's.
void BM_ReadDxf(benchmark::State& state) {
  const int lines = static_cast<int>(state.range(0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> at(0.0, 500.0), step(-2.0, 2.0);
  std::string text =
      "0\nSECTION\n2\nHEADER\n9\n$ACADVER\n1\nAC1015\n9\n$INSUNITS\n70\n6\n"
      "0\nENDSEC\n0\nSECTION\n2\nENTITIES\n";
  char entity[400];
  for (int i = 0; i < lines; ++i) {
    const double x = at(rng), y = at(rng);
    std::snprintf(entity, sizeof(entity),
                  "0\nLINE\n5\n%X\n100\nAcDbEntity\n8\nWALLS\n100\nAcDbLine\n"
                  "10\n%.6f\n20\n%.6f\n30\n0.0\n11\n%.6f\n21\n%.6f\n31\n0.0\n",
                  i + 256, x, y, x + step(rng), y + step(rng));
    text += entity;
  }
  text += "0\nENDSEC\n0\nEOF\n";
  size_t walls = 0;
  for (auto _ : state) {
    std::istringstream in(text);
    walls =
        ParseDxfMap(in, "bench.dxf", DxfOptions(), nullptr).segments().size();
  }
  state.counters["MB"] = text.size() / 1e6;
  state.counters["walls"] = static_cast<double>(walls);
}

void RegisterAll() {
  benchmark::RegisterBenchmark("ReadDxf/lines:121612", BM_ReadDxf)
      ->Arg(121612)
      ->Unit(benchmark::kMillisecond);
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
