#include "experiments/experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "experiments/studies.h"

namespace lrfcal {
namespace {

TEST(Table, MarkdownAndCsvHoldEveryCellAndCsvQuotes) {
  Table t({"a", "b"});
  t.AddRow({"1", "x, y"});
  t.AddRow({"say \"hi\"", ""});
  EXPECT_EQ(t.Markdown(),
            "| a | b |\n|---|---|\n| 1 | x, y |\n| say \"hi\" |  |\n");
  EXPECT_EQ(t.Csv(), "a,b\n1,\"x, y\"\n\"say \"\"hi\"\"\",\n");
}

TEST(Table, ARowOfTheWrongWidthIsAProgrammerError) {
  Table t({"a", "b"});
  EXPECT_DEATH(t.AddRow({"1"}), "one cell a column");
}

TEST(Percentile, NearestRank) {
  EXPECT_EQ(Percentile({3, 1, 2, 4}, 0.5), 2);
  EXPECT_EQ(Percentile({3, 1, 2, 4}, 1.0), 4);
  EXPECT_EQ(Percentile({3, 1, 2, 4}, 0.0), 1);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

TEST(Experiments, NamesAreUniqueAndFound) {
  std::set<std::string> names;
  for (const Experiment& e : Experiments()) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_EQ(FindExperiment(e.name), &e);
  }
  EXPECT_EQ(FindExperiment("no such"), nullptr);
}

double Cell(const Table& t, size_t row, const std::string& column) {
  for (size_t c = 0; c < t.header().size(); ++c) {
    if (t.header()[c] == column) return std::stod(t.rows()[row][c]);
  }
  ADD_FAILURE() << "no column " << column;
  return NAN;
}

// Short runs: the tables have their rows, and the values are sane.
TEST(Table1Study, TwoRunsGiveEveryPaperRowAndOursRight) {
  ExperimentOptions options;
  options.trials = 2;
  const ExperimentReport r = RunExperiment(*FindExperiment("table1"), options);
  // 2 maps x 4 scenarios x 2 trials.
  ASSERT_EQ(r.csv.rows().size(), 16u);
  for (size_t i = 0; i < r.csv.rows().size(); ++i) {
    // Paper's poses, one sim180 sweep: the error is a few mm.
    EXPECT_LT(Cell(r.csv, i, "error_mm"), 20.0) << i;
    EXPECT_EQ(Cell(r.csv, i, "right"), 1.0) << i;
    EXPECT_GT(Cell(r.csv, i, "e_pp_mm"), 30.0) << i;  // one sweep, 50 mm
  }
  // Ours beside each of the paper's 8 rows.
  EXPECT_NE(r.markdown.find("| iter_basement | C | paper |"),
            std::string::npos);
  size_t ours = 0;
  for (size_t at = 0;
       (at = r.markdown.find("**lrfcal**", at)) != std::string::npos; ++at) {
    ++ours;
  }
  EXPECT_EQ(ours, 8u);
}

TEST(MonteCarloStudy, SuccessIsCountedFromTheTrials) {
  ExperimentOptions options;
  options.trials = 3;
  const ExperimentReport r =
      RunExperiment(*FindExperiment("montecarlo"), options);
  ASSERT_EQ(r.csv.rows().size(), 2u * 4u * 3u);
  int right = 0;
  for (size_t i = 0; i < r.csv.rows().size(); ++i) {
    const double error = Cell(r.csv, i, "error_mm");
    EXPECT_TRUE(std::isfinite(error));
    const bool ok = Cell(r.csv, i, "right") == 1.0;
    right += ok;
    if (ok) {
      EXPECT_LT(error, 20.0);
    }
    EXPECT_GT(Cell(r.csv, i, "crlb_x_mm"), 0.0);
  }
  // Random poses on maps with look-alike rooms: most, not necessarily all.
  EXPECT_GE(right, 20);
  // The summary's "right" cells add up to the trials' count.
  int summed = 0;
  for (size_t at = 0; (at = r.markdown.find("% (", at)) != std::string::npos;
       ++at) {
    summed += std::stoi(r.markdown.substr(at + 3));
  }
  EXPECT_EQ(summed, right);
}

TEST(ScalingStudy, OneRunPerSizeAndTimesPositive) {
  ExperimentOptions options;
  options.trials = 1;
  const ExperimentReport r = RunExperiment(*FindExperiment("scaling"), options);
  // 5 building sizes, 5 resolutions, 6 campus sizes
  ASSERT_EQ(r.csv.rows().size(), 16u);
  double previous_walls = 0.0;
  for (size_t i = 0; i < 5; ++i) {
    const double walls = Cell(r.csv, i, "walls");
    EXPECT_GT(walls, previous_walls);
    previous_walls = walls;
    EXPECT_GT(Cell(r.csv, i, "a_median_ms"), 0.0);
    EXPECT_GT(Cell(r.csv, i, "d_median_ms"), 0.0);
  }
  EXPECT_EQ(Cell(r.csv, 9, "beams"), 1441.0);
  // The campus's walls grow with its area, and the global search runs.
  previous_walls = 0.0;
  for (size_t i = 10; i < 16; ++i) {
    const double walls = Cell(r.csv, i, "walls");
    EXPECT_GT(walls, previous_walls);
    previous_walls = walls;
    EXPECT_GT(Cell(r.csv, i, "global_median_ms"), 0.0);
  }
}

TEST(FiguresStudy, WritesEveryFigureAndTheLookAlikeRoomIsAmbiguous) {
  ExperimentOptions options;
  options.out_dir = ::testing::TempDir();
  const ExperimentReport r = RunExperiment(*FindExperiment("figures"), options);
  ASSERT_EQ(r.csv.rows().size(), 5u);
  // .md, .csv, then one PNG a figure, each a real PNG.
  ASSERT_EQ(r.files.size(), 7u);
  for (size_t i = 2; i < r.files.size(); ++i) {
    std::ifstream in(r.files[i], std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << r.files[i];
  }
  // The paper's pose from the paper's guess: every method right.
  for (size_t i = 0; i < 4; ++i) EXPECT_LT(Cell(r.csv, i, "error_mm"), 20.0);
  // The look-alike room: wrong, but said so, with the rooms as candidates.
  EXPECT_EQ(Cell(r.csv, 4, "ambiguous"), 1.0);
  EXPECT_GE(Cell(r.csv, 4, "candidates"), 2.0);
}

// Two well-mapped sweeps of the Intel log (every scenario finds them
// within a second): a row per sweep and scenario, finite values, right,
// on maps of wall pieces and on maps of points.
class FieldStudyTest : public ::testing::TestWithParam<FieldMapKind> {};

INSTANTIATE_TEST_SUITE_P(
    MapKinds, FieldStudyTest,
    ::testing::Values(FieldMapKind::kWallPieces, FieldMapKind::kPoints),
    [](const ::testing::TestParamInfo<FieldMapKind>& info) {
      return info.param == FieldMapKind::kPoints ? "Points" : "WallPieces";
    });

TEST_P(FieldStudyTest, TwoSweepsGiveARowPerScenarioFiniteAndRight) {
  ExperimentOptions options;
  const ExperimentReport r =
      FieldStudyOfSweeps(options, {136, 530}, GetParam());
  // 2 sweeps x (A, B, C, D and the paper's ICP-only A).
  ASSERT_EQ(r.csv.rows().size(), 10u);
  for (size_t i = 0; i < r.csv.rows().size(); ++i) {
    for (const char* column :
         {"t_s", "ref_x", "ref_y", "ref_theta_deg", "x", "y", "theta_deg",
          "e_pp_mm", "error_mm", "error_deg", "runtime_s", "map_walls",
          "map_sweeps", "explained"}) {
      EXPECT_TRUE(std::isfinite(Cell(r.csv, i, column))) << i << " " << column;
    }
    // The maps leave out the sweep's own visit and minute.
    EXPECT_LT(Cell(r.csv, i, "map_sweeps"), 910.0);
    EXPECT_GT(Cell(r.csv, i, "map_walls"), 100.0);
    EXPECT_GT(Cell(r.csv, i, "explained"), 0.8);
    EXPECT_LT(Cell(r.csv, i, "error_mm"), 100.0) << i;
    EXPECT_EQ(Cell(r.csv, i, "right"), 1.0) << i;
  }
  // Scenario D has no guess; A has all of it.
  EXPECT_EQ(r.csv.rows()[3][4], "D");
  EXPECT_EQ(r.csv.rows()[3][8], "");
  EXPECT_NE(r.csv.rows()[0][10], "");
  // The paper's field rows beside ours.
  EXPECT_NE(r.markdown.find("| IPFN | D | paper |"), std::string::npos);
  EXPECT_NE(r.markdown.find("| Intel Lab | D | **lrfcal** |"),
            std::string::npos);
}

// The field study on two random sweeps of the Intel log: a row per sweep
// and run, A's guess as drawn, D's none, the ceiling's ICP from the
// reference; and the same tables on one thread as on two.
TEST(FieldStudyOfLogs, TwoIntelSweepsGiveEveryRunAndTheSameOnAnyThreadCount) {
  ExperimentOptions options;
  options.trials = 2;
  options.seed = 3;
  options.num_threads = 2;
  const ExperimentReport r = FieldStudyOfLogs(options, {"intel"});
  const Table& t = r.csv;
  // 2 sweeps x (A, A_icp, D, ceiling_bnb, ceiling_truth).
  ASSERT_EQ(t.rows().size(), 10u);
  auto text = [&](size_t row, const std::string& column) {
    for (size_t c = 0; c < t.header().size(); ++c) {
      if (t.header()[c] == column) return t.rows()[row][c];
    }
    ADD_FAILURE() << "no column " << column;
    return std::string();
  };
  const std::vector<std::string> scenarios = {"A", "A_icp", "D", "ceiling_bnb",
                                              "ceiling_truth"};
  for (size_t i = 0; i < t.rows().size(); ++i) {
    EXPECT_EQ(text(i, "log"), "intel");
    EXPECT_EQ(text(i, "scenario"), scenarios[i % 5]) << i;
    EXPECT_EQ(text(i, "sweep"), text(i - i % 5, "sweep")) << i;
    for (const char* column :
         {"ref_x", "ref_y", "ref_theta_deg", "x", "y", "theta_deg", "error_mm",
          "error_deg", "runtime_s", "explained"}) {
      EXPECT_TRUE(std::isfinite(Cell(t, i, column))) << i << " " << column;
    }
    const double explained = Cell(t, i, "explained");
    EXPECT_TRUE(explained >= 0.0 && explained <= 1.0) << i;
    // The map leaves out the sweep's own visit and minute.
    EXPECT_LT(Cell(t, i, "map_sweeps"), 910.0);
    EXPECT_GT(Cell(t, i, "map_sweeps"), 100.0);
    EXPECT_GT(Cell(t, i, "map_walls"), 100.0);
    // Usable exactly when no flag is raised; right within 10 cm and 2 deg.
    EXPECT_EQ(text(i, "usable") == "1", text(i, "flags") == "ok") << i;
    EXPECT_EQ(text(i, "right") == "1",
              Cell(t, i, "error_mm") <= 100.0 && Cell(t, i, "error_deg") <= 2.0)
        << i;
  }
  for (size_t k = 0; k < 2; ++k) {
    const size_t a = 5 * k;
    // A's guess: 0.3-0.8 m and 5-15 deg off the reference; plain ICP the
    // same; D none; the ceiling's ICP starts at the reference.
    const double dx = Cell(t, a, "guess_x") - Cell(t, a, "ref_x");
    const double dy = Cell(t, a, "guess_y") - Cell(t, a, "ref_y");
    EXPECT_GE(std::hypot(dx, dy), 0.3 - 1e-3);
    EXPECT_LE(std::hypot(dx, dy), 0.8 + 1e-3);
    const double turn = std::abs(std::remainder(
        Cell(t, a, "guess_theta_deg") - Cell(t, a, "ref_theta_deg"), 360.0));
    EXPECT_GE(turn, 5.0 - 1e-2);
    EXPECT_LE(turn, 15.0 + 1e-2);
    for (const char* column : {"guess_x", "guess_y", "guess_theta_deg"}) {
      EXPECT_EQ(text(a + 1, column), text(a, column));
      EXPECT_EQ(text(a + 2, column), "");
      EXPECT_EQ(text(a + 3, column), "");
    }
    EXPECT_NEAR(Cell(t, a + 4, "guess_x"), Cell(t, a, "ref_x"), 1e-3);
    // The ceiling's verdict is the sweep's, on each of its rows.
    for (size_t j = 1; j < 5; ++j) {
      EXPECT_EQ(text(a + j, "unique_best"), text(a, "unique_best"));
    }
  }
  EXPECT_NE(r.markdown.find("| Intel Research Lab | A, plain ICP | 2 |"),
            std::string::npos);
  EXPECT_NE(r.markdown.find("The whole study took"), std::string::npos);

  // One thread: the same rows but for the times.
  options.num_threads = 1;
  const ExperimentReport one = FieldStudyOfLogs(options, {"intel"});
  ASSERT_EQ(one.csv.rows().size(), t.rows().size());
  for (size_t i = 0; i < t.rows().size(); ++i) {
    for (size_t c = 0; c < t.header().size(); ++c) {
      if (t.header()[c] == "runtime_s" || t.header()[c] == "timings_s")
        continue;
      EXPECT_EQ(one.csv.rows()[i][c], t.rows()[i][c])
          << "row " << i << " " << t.header()[c];
    }
  }
}

TEST(OutliersStudy, EveryKindLevelAndLossHasFiniteRowsAndSuccessCounted) {
  ExperimentOptions options;
  options.trials = 1;
  options.out_dir = ::testing::TempDir();
  const ExperimentReport r =
      RunExperiment(*FindExperiment("outliers"), options);
  // Each (kind, level, loss) once per pose set (4) and sweep count (2).
  std::map<std::string, int> cases;
  const Table& t = r.csv;
  auto text = [&](size_t row, const std::string& column) {
    for (size_t c = 0; c < t.header().size(); ++c) {
      if (t.header()[c] == column) return t.rows()[row][c];
    }
    ADD_FAILURE() << "no column " << column;
    return std::string();
  };
  for (size_t i = 0; i < t.rows().size(); ++i) {
    ++cases[text(i, "kind") + "/" + text(i, "level") + "/" + text(i, "loss")];
    for (const char* column :
         {"position_p50_mm", "position_p90_mm", "heading_p50_deg",
          "heading_p90_deg", "outlier_fraction", "runtime_p50_ms"}) {
      const double v = Cell(t, i, column);
      EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << column << " row " << i;
    }
    // One trial: right when its error is within 20 mm and 0.2 deg, and
    // perhaps a little beyond (5 Cramer-Rao bounds, when those are wider),
    // never metres or degrees off.
    ASSERT_EQ(Cell(t, i, "trials"), 1.0);
    const bool within = Cell(t, i, "position_p50_mm") < 20.0 &&
                        Cell(t, i, "heading_p50_deg") < 0.2;
    if (within) {
      EXPECT_EQ(Cell(t, i, "right"), 1.0) << "row " << i;
    }
    if (Cell(t, i, "right") == 1.0) {
      EXPECT_LT(Cell(t, i, "position_p50_mm"), 200.0) << "row " << i;
      EXPECT_LT(Cell(t, i, "heading_p50_deg"), 2.0) << "row " << i;
    }
    EXPECT_EQ(Cell(t, i, "success_rate"), Cell(t, i, "right"));
    EXPECT_LE(Cell(t, i, "flagged"), 1.0);
  }
  const std::vector<std::string> losses = {"none", "huber", "cauchy", "trimmed",
                                           "huber_plain_icp"};
  // Objects 0-40% (7), map errors (6), spurious 1-40% (6).
  EXPECT_EQ(cases.size(), 19u * losses.size());
  for (const auto& [key, count] : cases) EXPECT_EQ(count, 8) << key;
  for (const std::string& loss : losses) {
    EXPECT_EQ(cases.count("objects/20%/" + loss), 1u) << loss;
    EXPECT_EQ(cases.count("map/wall missing/" + loss), 1u) << loss;
    EXPECT_EQ(cases.count("spurious/5%/" + loss), 1u) << loss;
  }
  // The chart is written and listed.
  EXPECT_NE(std::find(r.files.begin(), r.files.end(),
                      options.out_dir + "/outliers.png"),
            r.files.end());
  EXPECT_TRUE(std::ifstream(options.out_dir + "/outliers.png").good());
  EXPECT_NE(r.markdown.find("At 20% of the beams on unmapped objects"),
            std::string::npos);
}

// A few trials: the study runs on the shipped depot grid, a row per trial
// and variant with every column, and its summary has a row per variant
// (the figures themselves are the study's, not the test's).
TEST(GridSweepStudy, AFewTrialsGiveEveryColumnAndBothVariants) {
  ExperimentOptions options;
  options.trials = 3;
  const ExperimentReport r =
      RunExperiment(*FindExperiment("grid_sweep"), options);
  const std::vector<std::string> columns = {"variant",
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
                                            "reason"};
  EXPECT_EQ(r.csv.header(), columns);
  ASSERT_EQ(r.csv.rows().size(), 2u * 3u);  // 2 variants x 3 trials
  std::map<std::string, int> variants;
  for (size_t i = 0; i < r.csv.rows().size(); ++i) {
    ++variants[r.csv.rows()[i][0]];
    for (const char* column : {"true_x", "true_y", "error_mm", "error_deg",
                               "noise_model_mm", "runtime_s"}) {
      EXPECT_TRUE(std::isfinite(Cell(r.csv, i, column))) << i << " " << column;
    }
    EXPECT_FALSE(r.csv.rows()[i][16].empty()) << i;  // status
  }
  EXPECT_EQ(variants, (std::map<std::string, int>{{"map_std_0", 3},
                                                  {"map_std_grid", 3}}));
  // The map's std: the grid's in one variant, none in the other.
  EXPECT_NEAR(Cell(r.csv, 0, "noise_map_mm"), 50.0 / std::sqrt(3.0), 0.01);
  EXPECT_EQ(Cell(r.csv, 1, "noise_map_mm"), 0.0);
  for (const char* heading :
       {"| variant | both ratios < 3 | position ratio < 3 |",
        "| map std from the grid (28.9 mm) |",
        "| map_std_m = 0 (map taken as exact) |"}) {
    EXPECT_NE(r.markdown.find(heading), std::string::npos) << heading;
  }
}

TEST(RunExperiment, WritesMarkdownAndCsvIntoTheFolder) {
  ExperimentOptions options;
  options.trials = 1;
  options.out_dir = ::testing::TempDir();
  const ExperimentReport r = RunExperiment(*FindExperiment("table1"), options);
  ASSERT_GE(r.files.size(), 2u);
  EXPECT_EQ(r.files[0], options.out_dir + "/table1.md");
  EXPECT_EQ(r.files[1], options.out_dir + "/table1.csv");
}

}  // namespace
}  // namespace lrfcal
