#include "experiments/experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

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
  ASSERT_EQ(r.csv.rows().size(), 10u);  // 5 building sizes, 5 resolutions
  double previous_walls = 0.0;
  for (size_t i = 0; i < 5; ++i) {
    const double walls = Cell(r.csv, i, "walls");
    EXPECT_GT(walls, previous_walls);
    previous_walls = walls;
    EXPECT_GT(Cell(r.csv, i, "a_median_ms"), 0.0);
    EXPECT_GT(Cell(r.csv, i, "d_median_ms"), 0.0);
  }
  EXPECT_EQ(Cell(r.csv, 9, "beams"), 1441.0);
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
    // One trial: right exactly when its error is within 20 mm and 0.2 deg.
    ASSERT_EQ(Cell(t, i, "trials"), 1.0);
    const bool right = Cell(t, i, "position_p50_mm") < 20.0 &&
                       Cell(t, i, "heading_p50_deg") < 0.2;
    EXPECT_EQ(Cell(t, i, "right"), right ? 1.0 : 0.0) << "row " << i;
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
