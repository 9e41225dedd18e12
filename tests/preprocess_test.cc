#include "core/internal/preprocess.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"
#include "core/simulator.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::RoomMap;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> NormalSample(int n, double mean, double std,
                                 uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(mean, std);
  std::vector<double> samples(n);
  for (double& x : samples) x = normal(rng);
  return samples;
}

// Half the samples around 'mean', half 'separation' above it.
std::vector<double> BimodalSample(int n, double mean, double std,
                                  double separation, uint64_t seed) {
  std::vector<double> samples = NormalSample(n, mean, std, seed);
  for (int i = 0; i < n; i += 2) samples[i] += separation;
  return samples;
}

TEST(SigmaWindowMean, AveragesTheSamplesWithinOneStd) {
  // Mean 4; squared deviations 9 + 4 + 1 + 0 + 36 = 50, std sqrt(50 / 4) =
  // 3.54: 10 is outside the window, the mean of the rest is 2.5.
  EXPECT_DOUBLE_EQ(SigmaWindowMean({1, 2, 3, 4, 10}), 2.5);
  // Mean 2, std 1 (n - 1): the window [1, 3] is closed, everything stays.
  EXPECT_DOUBLE_EQ(SigmaWindowMean({1, 2, 3}), 2.0);
  // Mean 5, std sqrt(34 / 4) = 2.92: window [2.08, 7.92] keeps 4, 5, 6.
  EXPECT_DOUBLE_EQ(SigmaWindowMean({1, 4, 5, 6, 9}), 5.0);
  // Mean 2.4, std sqrt(5.2 / 4) = 1.14: window [1.26, 3.54] keeps 2, 2, 3.
  EXPECT_DOUBLE_EQ(SigmaWindowMean({1, 2, 2, 3, 4}), 7.0 / 3.0);
  // One sample, or all equal: that value.
  EXPECT_DOUBLE_EQ(SigmaWindowMean({7.25}), 7.25);
  EXPECT_DOUBLE_EQ(SigmaWindowMean({3, 3, 3}), 3.0);
}

TEST(SigmaWindowMean, IgnoresAFarOutlier) {
  std::vector<double> samples = NormalSample(99, 5.0, 0.05, 3);
  samples.push_back(50.0);  // a far reflection
  double plain = 0.0;
  for (double x : samples) plain += x;
  plain /= samples.size();
  EXPECT_GT(std::abs(plain - 5.0), 0.4);
  EXPECT_NEAR(SigmaWindowMean(samples), 5.0, 0.02);
}

TEST(AndersonDarlingTest, MatchesAHandComputedValue) {
  // A*^2 and p computed independently from D'Agostino and Stephens (1986):
  // A^2 = -n - (1/n) sum (2i - 1) [ln F(y_i) + ln(1 - F(y_{n+1-i}))],
  // A*^2 = A^2 (1 + 0.75/n + 2.25/n^2), p from their Table 4.9.
  const NormalityTest near_normal =
      AndersonDarlingTest({2.1, 3.4, 1.9, 5.6, 4.2, 3.3, 2.8, 4.9, 3.0, 3.7});
  EXPECT_TRUE(near_normal.tested);
  EXPECT_NEAR(near_normal.statistic, 0.20175559638555554, 1e-12);
  EXPECT_NEAR(near_normal.p_value, 0.8803833230225377, 1e-12);

  const NormalityTest skewed =
      AndersonDarlingTest({1, 1.1, 1.2, 1.3, 1.5, 1.8, 2.5, 4, 7, 12});
  EXPECT_NEAR(skewed.statistic, 1.3736733053998478, 1e-12);
  EXPECT_NEAR(skewed.p_value, 0.0014832745474080019, 1e-12);
}

TEST(AndersonDarlingTest, AcceptsANormalSample) {
  const NormalityTest test =
      AndersonDarlingTest(NormalSample(100, 5.0, 0.05, 1));
  EXPECT_TRUE(test.tested);
  EXPECT_GT(test.p_value, 0.01);
  // The order of the samples does not matter.
  std::vector<double> reversed = NormalSample(100, 5.0, 0.05, 1);
  std::reverse(reversed.begin(), reversed.end());
  EXPECT_NEAR(AndersonDarlingTest(reversed).statistic, test.statistic, 1e-12);
}

TEST(AndersonDarlingTest, FalseRejectionRateIsAlpha) {
  // Over many normal samples p is about uniform: p < 0.01 in ~1% and
  // p < 0.5 in ~half of them. Binomial bounds, > 4 sigma wide.
  const int trials = 400;
  int below_001 = 0, below_05 = 0;
  for (int t = 0; t < trials; ++t) {
    const NormalityTest test =
        AndersonDarlingTest(NormalSample(100, 0.0, 1.0, 1000 + t));
    below_001 += test.p_value < 0.01;
    below_05 += test.p_value < 0.5;
  }
  EXPECT_LE(below_001, 14);  // expected 4
  EXPECT_GT(below_05, 150);  // expected 200, sd 10
  EXPECT_LT(below_05, 250);
}

TEST(AndersonDarlingTest, RejectsABimodalSample) {
  // Two modes 6 sigma apart.
  const NormalityTest test =
      AndersonDarlingTest(BimodalSample(100, 5.0, 0.05, 0.3, 2));
  EXPECT_TRUE(test.tested);
  EXPECT_LT(test.p_value, 0.01);
  EXPECT_GT(test.statistic, 1.0);
}

TEST(AndersonDarlingTest, UntestableSamples) {
  EXPECT_FALSE(AndersonDarlingTest({}).tested);
  EXPECT_FALSE(AndersonDarlingTest({1.0, 2.0}).tested);
  const NormalityTest constant = AndersonDarlingTest({2.0, 2.0, 2.0, 2.0});
  EXPECT_FALSE(constant.tested);
  EXPECT_EQ(constant.p_value, 1.0);
  // A far outlier does not make the statistic infinite.
  std::vector<double> outlier = NormalSample(50, 0.0, 1.0, 4);
  outlier.push_back(1e6);
  const NormalityTest far = AndersonDarlingTest(outlier);
  EXPECT_TRUE(std::isfinite(far.statistic));
  EXPECT_LT(far.p_value, 1e-6);
}

TEST(PreprocessOptions, IsValid) {
  PreprocessOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.min_return_fraction = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(error.empty());
  options = PreprocessOptions();
  options.normality_alpha = 1.0;
  EXPECT_FALSE(options.IsValid(nullptr));
  options = PreprocessOptions();
  options.min_returns_for_normality_test = 2;
  EXPECT_FALSE(options.IsValid(nullptr));
  options = PreprocessOptions();
  options.stray_sigmas = 2.0;  // would cut good returns
  EXPECT_FALSE(options.IsValid(nullptr));
  options.stray_sigmas = 0.0;  // off
  EXPECT_TRUE(options.IsValid(nullptr));
}

// Sweeps of one sensor with fixed beam angles and the given per-beam ranges:
// ranges[beam][sweep].
Scans MakeScans(const std::vector<std::vector<double>>& ranges) {
  const size_t num_sweeps = ranges.front().size();
  Scans scans(num_sweeps);
  for (size_t k = 0; k < num_sweeps; ++k) {
    for (size_t i = 0; i < ranges.size(); ++i) {
      scans[k].angles_rad.push_back(DegToRad(-10.0 + i));
      scans[k].ranges_m.push_back(ranges[i][k]);
    }
  }
  return scans;
}

TEST(Preprocess, OneSweepPassesValidBeamsThrough) {
  const SensorModel model = SensorModel::Sim180();
  SimulatorOptions simulator;
  simulator.seed = 5;
  const Scans scans =
      Simulate(RoomMap(), Pose2(6.0, 4.0, 0.3), model, simulator);
  const PreprocessedScan out = Preprocess(scans, model, PreprocessOptions());
  EXPECT_EQ(out.num_sweeps, 1);
  EXPECT_EQ(out.beams_total, model.NumBeams());
  EXPECT_EQ(out.beams_dropped_few_returns, 0);
  EXPECT_EQ(out.beams_dropped_non_normal, 0);
  EXPECT_EQ(out.sigma_one_return_m, 0.0);
  ASSERT_EQ(static_cast<int>(out.size()), scans[0].NumValid());
  size_t j = 0;
  for (size_t i = 0; i < scans[0].size(); ++i) {
    if (!Scan::IsValidRange(scans[0].ranges_m[i])) continue;
    EXPECT_EQ(out.angles_rad[j], scans[0].angles_rad[i]);
    EXPECT_EQ(out.ranges_m[j], scans[0].ranges_m[i]);
    EXPECT_EQ(out.num_returns[j], 1);
    EXPECT_DOUBLE_EQ(out.range_std_m[j], model.std_m);
    ++j;
  }
  // Points() is the polar to Cartesian conversion.
  const std::vector<Eigen::Vector2d> points = out.Points();
  ASSERT_EQ(points.size(), out.size());
  for (size_t k = 0; k < points.size(); ++k) {
    EXPECT_NEAR(points[k].norm(), out.ranges_m[k], 1e-12);
    EXPECT_NEAR(std::atan2(points[k].y(), points[k].x()), out.angles_rad[k],
                1e-12);
  }
}

TEST(Preprocess, AveragingKSweepsShrinksTheErrorBySqrtK) {
  const SensorModel model = SensorModel::Sim180();
  const Map world = RoomMap();
  const Pose2 pose(6.0, 4.0, 0.3);
  const int k = 100;
  SimulatorOptions simulator;
  simulator.num_scans = k;
  simulator.seed = 9;
  const Scans scans = Simulate(world, pose, model, simulator);
  SimulatorOptions exact = simulator;
  exact.num_scans = 1;
  exact.add_noise = false;
  const Scan truth = Simulate(world, pose, model, exact)[0];

  const PreprocessedScan out = Preprocess(scans, model, PreprocessOptions());
  ASSERT_GT(out.size(), 300u);
  EXPECT_EQ(out.beams_dropped_few_returns, 0);
  // alpha = 0.01 over ~360 normal beams: a few false rejections at most.
  EXPECT_LE(out.beams_dropped_non_normal, 12);

  double averaged_squares = 0.0, single_squares = 0.0;
  int single_count = 0;
  for (size_t j = 0; j < out.size(); ++j) {
    const int i = static_cast<int>(
        std::lround(out.angles_rad[j] / model.angular_resolution_rad +
                    0.5 * (model.NumBeams() - 1)));
    ASSERT_EQ(out.angles_rad[j], truth.angles_rad[i]);
    ASSERT_TRUE(Scan::IsValidRange(truth.ranges_m[i]));
    const double error = out.ranges_m[j] - truth.ranges_m[i];
    averaged_squares += error * error;
    if (Scan::IsValidRange(scans[0].ranges_m[i])) {
      const double e = scans[0].ranges_m[i] - truth.ranges_m[i];
      single_squares += e * e;
      ++single_count;
    }
    EXPECT_EQ(out.num_returns[j], k);
    EXPECT_DOUBLE_EQ(out.range_std_m[j], model.std_m / std::sqrt(k));
  }
  const double single_rms = std::sqrt(single_squares / single_count);
  const double averaged_rms = std::sqrt(averaged_squares / out.size());
  // One sweep has the model's noise (~360 beams: within 15%); the average
  // of K is ~sqrt(K) better (the sigma-window mean is a little less
  // efficient than the plain mean, hence the factor 3 of margin).
  EXPECT_NEAR(single_rms, model.std_m, 0.15 * model.std_m);
  EXPECT_LT(averaged_rms, 3.0 * model.std_m / std::sqrt(k));
  EXPECT_LT(averaged_rms, single_rms / 3.0);
  // The pooled std of one return estimates the model's, from ~36000
  // returns: within 3%.
  EXPECT_NEAR(out.sigma_one_return_m, model.std_m, 0.03 * model.std_m);
}

TEST(Preprocess, DropsAndCountsBeamsWithTooFewReturns) {
  // Ten sweeps, default min_return_fraction 0.5: a beam needs 5 returns.
  std::vector<double> all(10, 2.0), four(10, kNaN), five(10, kNaN),
      none(10, kNaN);
  for (int k = 0; k < 4; ++k) four[k] = 3.0;
  for (int k = 0; k < 5; ++k) five[2 * k] = 4.0;
  const Scans scans = MakeScans({all, four, five, none});
  const PreprocessedScan out =
      Preprocess(scans, SensorModel::Sim180(), PreprocessOptions());
  EXPECT_EQ(out.beams_total, 4);
  EXPECT_EQ(out.beams_dropped_few_returns, 1);
  EXPECT_EQ(out.beams_dropped_non_normal, 0);
  // The beam with no return at all is neither used nor counted.
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.angles_rad[0], scans[0].angles_rad[0]);
  EXPECT_DOUBLE_EQ(out.ranges_m[0], 2.0);
  EXPECT_EQ(out.num_returns[0], 10);
  EXPECT_EQ(out.angles_rad[1], scans[0].angles_rad[2]);
  EXPECT_DOUBLE_EQ(out.ranges_m[1], 4.0);
  EXPECT_EQ(out.num_returns[1], 5);

  // Asking for every sweep drops the five-return beam too.
  PreprocessOptions strict;
  strict.min_return_fraction = 1.0;
  const PreprocessedScan strict_out =
      Preprocess(scans, SensorModel::Sim180(), strict);
  EXPECT_EQ(strict_out.beams_dropped_few_returns, 2);
  EXPECT_EQ(strict_out.size(), 1u);
}

TEST(Preprocess, DropsAndCountsABimodalBeam) {
  // 100 sweeps of three beams: two normal, one that alternates between two
  // surfaces 0.5 m apart (10 sigma), as at an edge.
  const SensorModel model = SensorModel::Sim180();
  const std::vector<double> bimodal = BimodalSample(100, 3.0, 0.05, 0.5, 21);
  const Scans scans = MakeScans({NormalSample(100, 2.0, 0.05, 20), bimodal,
                                 NormalSample(100, 4.0, 0.05, 22)});
  const PreprocessedScan out = Preprocess(scans, model, PreprocessOptions());
  EXPECT_EQ(out.beams_dropped_non_normal, 1);
  EXPECT_EQ(out.beams_dropped_few_returns, 0);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.angles_rad[0], scans[0].angles_rad[0]);
  EXPECT_EQ(out.angles_rad[1], scans[0].angles_rad[2]);
  EXPECT_NEAR(out.ranges_m[0], 2.0, 3.0 * 0.05 / std::sqrt(100));
  EXPECT_NEAR(out.ranges_m[1], 4.0, 3.0 * 0.05 / std::sqrt(100));

  // With the test switched off (alpha = 0) the beam is kept.
  PreprocessOptions no_test;
  no_test.normality_alpha = 0.0;
  EXPECT_EQ(Preprocess(scans, model, no_test).size(), 3u);
}

TEST(Preprocess, LeavesOutStrayReturnsBeforeTheNormalityTest) {
  // 100 sweeps of beams on walls 2-6 m away, 5 of each beam's returns
  // spurious (uniform over 0-30 m, as a dusty window or crosstalk gives):
  // every beam would fail the normality test. Without the strays each is
  // its wall's Gaussian, and its average as good as a clean beam's.
  const SensorModel model = SensorModel::Sim180();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> spurious(0.0, 30.0);
  std::vector<std::vector<double>> ranges;
  for (int i = 0; i < 20; ++i) {
    std::vector<double> beam = NormalSample(100, 2.0 + 0.2 * i, 0.05, 30 + i);
    for (int k = 0; k < 5; ++k) beam[17 * k + i % 7] = spurious(rng);
    ranges.push_back(beam);
  }
  const Scans scans = MakeScans(ranges);
  PreprocessOptions paper;
  paper.stray_sigmas = 0.0;
  const PreprocessedScan without = Preprocess(scans, model, paper);
  EXPECT_GE(without.beams_dropped_non_normal, 18);
  const PreprocessedScan out = Preprocess(scans, model, PreprocessOptions());
  // The test's own false rejections (alpha = 1%) aside, every beam stays.
  EXPECT_LE(out.beams_dropped_non_normal, 1);
  // A spurious return within 5 sigmas of the wall stays, and is harmless.
  EXPECT_GE(out.returns_dropped_stray, 90);
  EXPECT_LE(out.returns_dropped_stray, 100);
  for (size_t j = 0; j < out.size(); ++j) {
    const int i =
        static_cast<int>(std::lround(RadToDeg(out.angles_rad[j]) + 10));
    EXPECT_NEAR(out.ranges_m[j], 2.0 + 0.2 * i, 4.0 * 0.05 / std::sqrt(95.0));
  }
  // An edge beam split evenly between two surfaces has no majority to
  // call the rest strays: still dropped.
  const Scans edge = MakeScans({BimodalSample(100, 3.0, 0.05, 0.5, 21)});
  EXPECT_EQ(Preprocess(edge, model, PreprocessOptions()).size(), 0u);
}

TEST(Preprocess, SkipsTheNormalityTestBelowTheResolution) {
  // Returns that differ only by the 1 mm rounding are as good as constant:
  // not tested, not dropped, though the two values are far from normal.
  std::vector<double> two_values(50);
  for (int k = 0; k < 50; ++k) two_values[k] = k % 2 ? 2.000 : 2.001;
  const PreprocessedScan out = Preprocess(
      MakeScans({two_values}), SensorModel::Sim180(), PreprocessOptions());
  EXPECT_EQ(out.beams_dropped_non_normal, 0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out.ranges_m[0], 2.0005, 1e-12);
}

}  // namespace
}  // namespace lrfcal
