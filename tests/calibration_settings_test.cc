// ResolveSettings: the one function that turns what a user chooses
// (CalibrationOptions, the CLI's flags, a network YAML's keys) into every
// stage's settings (issue 17).

#include "solvers/internal/calibration_settings.h"

#include <gtest/gtest.h>

#include <string>

namespace lrfcal {
namespace {

TEST(ResolveSettings, TheDefaultOptionsAreTheDefaultSettings) {
  const CalibrationSettings resolved = ResolveSettings(CalibrationOptions());
  const CalibrationSettings defaults;
  EXPECT_EQ(resolved.refiner.loss, defaults.refiner.loss);
  EXPECT_EQ(resolved.icp.trim_sigmas, defaults.icp.trim_sigmas);
  EXPECT_EQ(resolved.icp.correspondence, defaults.icp.correspondence);
  EXPECT_EQ(resolved.refiner.residual, defaults.refiner.residual);
  EXPECT_EQ(resolved.icp.metric, defaults.icp.metric);
  EXPECT_EQ(resolved.map_index.points_per_metre,
            defaults.map_index.points_per_metre);
  EXPECT_EQ(resolved.map_index.thin_to_fit, defaults.map_index.thin_to_fit);
  EXPECT_EQ(resolved.map_index.map_name, defaults.map_index.map_name);
  EXPECT_EQ(resolved.method, defaults.method);
  EXPECT_EQ(resolved.map_std_m, defaults.map_std_m);
  EXPECT_EQ(resolved.through_wall_rate, defaults.through_wall_rate);
  EXPECT_EQ(resolved.verify_guess, defaults.verify_guess);
  EXPECT_EQ(resolved.mirrored, defaults.mirrored);
  EXPECT_EQ(resolved.suggest_mirrored, defaults.suggest_mirrored);
  EXPECT_EQ(resolved.num_threads, defaults.num_threads);
}

// 'none' is the paper's method end to end; every robust loss also trims the
// final ICP. A network config's 'loss: none' once still trimmed ICP while
// calibrate --loss=none did not: both now fill 'loss' and resolve here.
TEST(ResolveSettings, OnlyTheLossNoneLeavesIcpUntrimmed) {
  for (LossType loss : {LossType::kNone, LossType::kHuber, LossType::kCauchy,
                        LossType::kTrimmed}) {
    CalibrationOptions options;
    options.loss = loss;
    const CalibrationSettings s = ResolveSettings(options);
    EXPECT_EQ(s.refiner.loss, loss) << LossName(loss);
    if (loss == LossType::kNone) {
      EXPECT_EQ(s.icp.trim_sigmas, 0.0);
    } else {
      EXPECT_GT(s.icp.trim_sigmas, 0.0) << LossName(loss);
    }
  }
}

// ICP and the refiner match beams one way: a caller sets it once.
TEST(ResolveSettings, OneCorrespondenceForIcpAndTheRefiner) {
  for (Correspondence c :
       {Correspondence::kSampledPoint, Correspondence::kSegment}) {
    CalibrationOptions options;
    options.correspondence = c;
    const CalibrationSettings s = ResolveSettings(options);
    EXPECT_EQ(s.icp.correspondence, c);
    EXPECT_EQ(s.refiner.residual, c);
    // Thinned samples are exact only where they are not the matches.
    EXPECT_EQ(s.map_index.thin_to_fit, c == Correspondence::kSegment);
  }
}

TEST(ResolveSettings, ADensityAskedForIsKeptNotThinned) {
  CalibrationOptions options;
  options.points_per_metre = 20.0;
  options.map_name = "site.dxf";
  const CalibrationSettings s = ResolveSettings(options);
  EXPECT_EQ(s.map_index.points_per_metre, 20.0);
  EXPECT_FALSE(s.map_index.thin_to_fit);
  EXPECT_EQ(s.map_index.map_name, "site.dxf");
}

TEST(ResolveSettings, TheSharedChoicesPassThrough) {
  CalibrationOptions options;
  options.method = Method::kBnb;
  options.map_std_m = 0.02;
  options.through_wall_rate = 0.1;
  options.verify_guess = false;
  options.mirrored = true;
  options.suggest_mirrored = false;
  options.num_threads = 3;
  options.icp_metric = IcpMetric::kPointToLine;
  const CalibrationSettings s = ResolveSettings(options);
  EXPECT_EQ(s.method, Method::kBnb);
  EXPECT_EQ(s.map_std_m, 0.02);
  EXPECT_EQ(s.through_wall_rate, 0.1);
  EXPECT_FALSE(s.verify_guess);
  EXPECT_TRUE(s.mirrored);
  EXPECT_FALSE(s.suggest_mirrored);
  EXPECT_EQ(s.num_threads, 3);
  EXPECT_EQ(s.icp.metric, IcpMetric::kPointToLine);
}

TEST(CalibrationOptions, RefusesWhatNoStageCanRun) {
  std::string error;
  EXPECT_TRUE(CalibrationOptions().IsValid(&error)) << error;

  CalibrationOptions point_to_line;
  point_to_line.icp_metric = IcpMetric::kPointToLine;
  point_to_line.correspondence = Correspondence::kSampledPoint;
  EXPECT_FALSE(point_to_line.IsValid(&error));
  EXPECT_NE(error.find("point_to_line"), std::string::npos) << error;

  CalibrationOptions density;
  density.points_per_metre = -1.0;
  EXPECT_FALSE(density.IsValid(&error));
  EXPECT_NE(error.find("points_per_metre"), std::string::npos) << error;

  CalibrationOptions rate;
  rate.through_wall_rate = 1.0;
  EXPECT_FALSE(rate.IsValid(&error));
  EXPECT_NE(error.find("through_wall_rate"), std::string::npos) << error;
}

}  // namespace
}  // namespace lrfcal
