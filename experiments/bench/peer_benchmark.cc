// Scenario A against the ICP of two libraries (issue 6): lrfcal's scenario A
// side by side with PCL's pcl::IterativeClosestPoint (with
// pcl::registration::TransformationEstimation2D) and, when CMake found MRPT,
// mrpt::slam::CICP. The data sets are calibrate_benchmark.cc's: kDatasets
// simulations of one and of 100 sim180 sweeps at the paper's true poses on
// both shipped maps, from its scenario A guesses.
//
// Every iteration takes the next data set and runs both on it:
// - lrfcal: Calibrate with verify_guess off (the paper's scenario A: our ICP
//   from the guess, then the Ceres refiner; the exact segment grid; the
//   covariance and the Cramer-Rao bound included), as ScenarioA/.../segment
//   in calibrate_benchmark.cc;
// - the peer, on the same inputs: the walls sampled at
//   MapIndexOptions::points_per_metre (50 per metre: the very points of
//   MapIndex::sampled()), the averaged sweep (Preprocess with
//   CalibrationSettings' defaults, as Calibrate does) as beam end points in
//   the sensor frame, and the same guess as the initial T_map_sensor.
// Timed as each library is used for many scans on one map: the map's
// kd-tree (ours, PCL's, MRPT's) is built once before the timing; the
// preprocessing and the scan's point cloud are timed for every scan.
//
// The benchmark's times (wall and CPU) are the peer's: lrfcal's runs are
// paused out. Counters: 'lrfcal_ms' Calibrate's mean wall time;
// 'time_ratio' the peer's total wall time over lrfcal's, both measured in
// the same iterations; 'lrfcal_cpu_ms' and 'cpu_ratio' the same in
// processor time, steadier on a shared machine; the peer's errors
// ('rms_err_mm', 'max_err_mm', 'rms_err_deg', 'max_err_deg') and lrfcal's
// ('lrfcal_...') against the truth, over the data sets; 'converged_pct' the
// peer stopping on its own tolerance before its iteration cap; 'iterations' its
// mean ICP iterations, beside lrfcal's 'lrfcal_icp_iterations'.
//
//   make bench   (or build/experiments/lrfcal_peer_bench, which takes
//                 --benchmark_filter=...)

#include <benchmark/benchmark.h>

// MRPT before PCL: with PCL seen first, CPointsMap.h defines PCD file
// helpers that need PCL's io component.
#ifdef LRFCAL_WITH_MRPT
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDFGaussian.h>
#include <mrpt/slam/CICP.h>
#endif

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/internal/preprocess.h"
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

// What a peer returns.
struct PeerResult {
  Pose2 pose;  // T_map_sensor
  bool converged = false;
  int iterations = 0;
};

// Both peers stop like our ICP (IcpOptions' defaults): at most 200
// iterations, or when an iteration moves the pose less than 1 mm and
// 1e-4 rad. Neither is given a correspondence threshold that ends tighter
// than the noise: the walls are the whole scene here, there are no
// outliers to reject.
const IcpOptions& StoppingRule() {
  static const IcpOptions options;
  return options;
}

// pcl::IterativeClosestPoint, which keeps its iteration count protected.
class CountingIcp
    : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  int iterations() const { return nr_iterations_; }
};

// PCL's point-to-point ICP in the plane (z = 0), with the closed-form 2D
// rigid transform. Settings: 200 iterations at most; converged when one
// step moves under 1 mm (transformation epsilon = its square, PCL compares
// the squared translation) and under 1e-4 rad (rotation epsilon =
// cos(1e-4)); PCL's default maximum correspondence distance, which is no
// limit: every scan point is paired with its nearest map point, as in our
// ICP and the paper's. That converges from both of the paper's guesses
// (5.5 m and 17 degrees off on the asymmetric map) in about as many
// iterations as ours. With a limit it is slower or lost there: 2 m took 65
// iterations, 1 m 140, and at 0.5 m it stayed at the guess.
class PclIcp {
 public:
  static constexpr const char* kName = "pcl";

  explicit PclIcp(const SampledMap& map)
      : target_(new pcl::PointCloud<pcl::PointXYZ>),
        tree_(new pcl::search::KdTree<pcl::PointXYZ>) {
    target_->reserve(map.points.size());
    for (const Eigen::Vector2d& p : map.points) {
      target_->push_back(pcl::PointXYZ(p.x(), p.y(), 0.0f));
    }
    tree_->setInputCloud(target_);
    icp_.setTransformationEstimation(
        std::make_shared<pcl::registration::TransformationEstimation2D<
            pcl::PointXYZ, pcl::PointXYZ>>());
    icp_.setMaximumIterations(StoppingRule().max_iterations);
    icp_.setTransformationEpsilon(StoppingRule().min_step_m *
                                  StoppingRule().min_step_m);
    icp_.setTransformationRotationEpsilon(
        std::cos(StoppingRule().min_step_rad));
    icp_.setInputTarget(target_);
    // The map's kd-tree, built once: without force_no_recompute PCL
    // rebuilds it in every align().
    icp_.setSearchMethodTarget(tree_, /*force_no_recompute=*/true);
  }

  PeerResult Align(const std::vector<Eigen::Vector2d>& points_sensor,
                   const Pose2& guess) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr source(
        new pcl::PointCloud<pcl::PointXYZ>);
    source->reserve(points_sensor.size());
    for (const Eigen::Vector2d& p : points_sensor) {
      source->push_back(pcl::PointXYZ(p.x(), p.y(), 0.0f));
    }
    icp_.setInputSource(source);
    Eigen::Matrix4f T_map_sensor = Eigen::Matrix4f::Identity();
    T_map_sensor.topLeftCorner<2, 2>() = guess.rotation().cast<float>();
    T_map_sensor.block<2, 1>(0, 3) = guess.translation().cast<float>();
    pcl::PointCloud<pcl::PointXYZ> aligned;
    icp_.align(aligned, T_map_sensor);

    const Eigen::Matrix4f T = icp_.getFinalTransformation();
    PeerResult result;
    result.pose = Pose2(T(0, 3), T(1, 3), std::atan2(T(1, 0), T(0, 0)));
    result.iterations = icp_.iterations();
    // hasConverged() is also true when the iteration cap stopped it.
    result.converged = icp_.hasConverged() &&
                       result.iterations < StoppingRule().max_iterations;
    return result;
  }

 private:
  pcl::PointCloud<pcl::PointXYZ>::Ptr target_;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree_;
  CountingIcp icp_;
};

#ifdef LRFCAL_WITH_MRPT
// MRPT's classic ICP: the scan as a CSimplePointsMap aligned to a
// CSimplePointsMap of the sampled map, from the guess as the mean of a
// CPosePDFGaussian; the answer is the mean of the returned PDF. CICP pairs a
// point with its nearest map point within a threshold (thresholdDist plus
// thresholdAng times the point's distance from the sensor), and each time
// the pose stops moving it multiplies the threshold by ALFA, until it falls
// under smallestThresholdDist. Settings: 200 iterations at most and our
// 1 mm / 1e-4 rad step tolerance (minAbsStep_trans, minAbsStep_rot);
// thresholdDist 8 m, over the 5.5 m between the paper's guess and the truth
// on the asymmetric map, so that the first passes pair every point as PCL
// and our ICP do (the default 0.75 m converges too, but took 180 iterations
// there instead of 39, and with 100 sweeps ended 2.2 mm RMS off, not 1.1);
// thresholdAng (0.15 degrees), ALFA (0.5) and smallestThresholdDist (0.1 m)
// left at their defaults, so the last pass pairs within 0.125 m, 2.5 sigma
// of one sweep; every scan point matched (corresponding_points_decimation
// 1; MRPT's default 5 matches every fifth); no covariance
// (skip_cov_calculation: PCL gives none).
class MrptIcp {
 public:
  static constexpr const char* kName = "mrpt";

  explicit MrptIcp(const SampledMap& map) {
    map_.reserve(map.points.size());
    for (const Eigen::Vector2d& p : map.points) {
      map_.insertPoint(p.x(), p.y(), 0.0f);
    }
    icp_.options.ICP_algorithm = mrpt::slam::icpClassic;
    icp_.options.maxIterations = StoppingRule().max_iterations;
    icp_.options.minAbsStep_trans = StoppingRule().min_step_m;
    icp_.options.minAbsStep_rot = StoppingRule().min_step_rad;
    icp_.options.thresholdDist = 8.0;
    icp_.options.corresponding_points_decimation = 1;
    icp_.options.skip_cov_calculation = true;
  }

  PeerResult Align(const std::vector<Eigen::Vector2d>& points_sensor,
                   const Pose2& guess) {
    mrpt::maps::CSimplePointsMap scan;
    scan.reserve(points_sensor.size());
    for (const Eigen::Vector2d& p : points_sensor) {
      scan.insertPoint(p.x(), p.y(), 0.0f);
    }
    const mrpt::poses::CPosePDFGaussian initial(
        mrpt::poses::CPose2D(guess.x(), guess.y(), guess.theta()));
    mrpt::slam::CICP::TReturnInfo info;
    const mrpt::poses::CPosePDF::Ptr pdf =
        icp_.AlignPDF(&map_, &scan, initial, info);
    const mrpt::poses::CPose2D mean = pdf->getMeanVal();

    PeerResult result;
    result.pose = Pose2(mean.x(), mean.y(), mean.phi());
    result.iterations = static_cast<int>(info.nIterations);
    result.converged =
        result.iterations < static_cast<int>(icp_.options.maxIterations);
    return result;
  }

 private:
  mrpt::maps::CSimplePointsMap map_;  // keeps its kd-tree between calls
  mrpt::slam::CICP icp_;
};
#endif  // LRFCAL_WITH_MRPT

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// Processor time of the process (every thread) since 'start'.
double CpuSecondsSince(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

template <typename Peer>
void BM_Peer(benchmark::State& state, const Case& c, int sweeps) {
  const Map map = LoadMap(MapPath(c.map_name));
  const SensorModel model = SensorModel::Sim180();
  CalibrationSettings options;
  options.verify_guess = false;
  const MapIndex index(map, options.map_index);
  const std::vector<Scans> datasets =
      bench::SimulateDatasets(map, c, model, sweeps);
  const InitialGuess guess = bench::GuessOf(c);
  Peer peer(index.sampled());

  auto run_peer = [&](const Scans& scans) {
    const PreprocessedScan scan = Preprocess(scans, model, options.preprocess);
    return peer.Align(scan.Points(), c.guess);
  };
  // Untimed warm-up: MRPT builds its kd-tree on the first call.
  run_peer(datasets[0]);

  bench::DatasetErrors peer_errors(c.truth), lrfcal_errors(c.truth);
  double peer_seconds = 0.0, lrfcal_seconds = 0.0;
  double peer_cpu_seconds = 0.0, lrfcal_cpu_seconds = 0.0;
  int converged = 0, peer_iterations = 0, lrfcal_iterations = 0, runs = 0;
  int next = 0;
  for (auto _ : state) {
    state.PauseTiming();  // the benchmark times the peer alone
    auto start = std::chrono::steady_clock::now();
    std::clock_t cpu_start = std::clock();
    const CalibrationResult ours =
        Calibrate(index, datasets[next], model, guess, options);
    benchmark::DoNotOptimize(ours.pose);
    lrfcal_cpu_seconds += CpuSecondsSince(cpu_start);
    lrfcal_seconds += SecondsSince(start);
    state.ResumeTiming();

    start = std::chrono::steady_clock::now();
    cpu_start = std::clock();
    const PeerResult theirs = run_peer(datasets[next]);
    benchmark::DoNotOptimize(theirs.pose);
    peer_cpu_seconds += CpuSecondsSince(cpu_start);
    peer_seconds += SecondsSince(start);

    state.PauseTiming();
    lrfcal_errors.Record(next, ours.pose);
    peer_errors.Record(next, theirs.pose);
    converged += theirs.converged ? 1 : 0;
    peer_iterations += theirs.iterations;
    lrfcal_iterations += ours.icp_iterations;
    ++runs;
    next = (next + 1) % kDatasets;
    state.ResumeTiming();
  }
  peer_errors.SetCounters(&state);
  lrfcal_errors.SetCounters(&state, "lrfcal_");
  state.counters["lrfcal_ms"] = 1e3 * lrfcal_seconds / runs;
  state.counters["time_ratio"] = peer_seconds / lrfcal_seconds;
  state.counters["lrfcal_cpu_ms"] = 1e3 * lrfcal_cpu_seconds / runs;
  state.counters["cpu_ratio"] = peer_cpu_seconds / lrfcal_cpu_seconds;
  state.counters["converged_pct"] = 100.0 * converged / runs;
  state.counters["iterations"] = static_cast<double>(peer_iterations) / runs;
  state.counters["lrfcal_icp_iterations"] =
      static_cast<double>(lrfcal_iterations) / runs;
}

template <typename Peer>
void Register(const Case& c, int sweeps) {
  const std::string name = "Peers/" + c.map_name +
                           "/sweeps:" + std::to_string(sweeps) + "/" +
                           Peer::kName;
  benchmark::RegisterBenchmark(name.c_str(), BM_Peer<Peer>, c, sweeps)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(kDatasets)  // each data set once per repetition
      ->Repetitions(5)
      ->ReportAggregatesOnly(true);
}

void RegisterAll() {
  for (const Case& c : Cases()) {
    for (int sweeps : {1, 100}) {
      Register<PclIcp>(c, sweeps);
#ifdef LRFCAL_WITH_MRPT
      Register<MrptIcp>(c, sweeps);
#endif
    }
  }
}

}  // namespace
}  // namespace lrfcal

int main(int argc, char** argv) {
#ifndef LRFCAL_WITH_MRPT
  std::cerr << "lrfcal_peer_bench: built without MRPT, mrpt::slam::CICP not "
               "compared (scripts/install_deps.sh with LRFCAL_WITH_MRPT=1, "
               "then reconfigure)\n";
#endif
  lrfcal::RegisterAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
