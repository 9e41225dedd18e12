#include "core/map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::RoomMap;
using test::ThrowsInputError;

constexpr char kFile[] = "walls.csv";

Map Parse(const std::string& text, std::vector<std::string>* warnings) {
  std::istringstream in(text);
  return ParseMap(in, kFile, warnings);
}

Map Parse(const std::string& text) { return Parse(text, nullptr); }

void ExpectSegment(const Segment& s, double x1, double y1, double x2,
                   double y2) {
  EXPECT_EQ(s.a, Eigen::Vector2d(x1, y1));
  EXPECT_EQ(s.b, Eigen::Vector2d(x2, y2));
}

TEST(ParseMap, ReadsHeaderCommentsBlanksCommasAndSpaces) {
  const std::string text =
      "x1,y1,x2,y2\n"
      "# a comment line\n"
      "\n"
      "0,0,10,0\n"
      "  10 , 0 , 10 , 5   # trailing comment\n"
      "10 5 0 5\n"
      "\t0\t5\t0\t0\n"
      "   \n"
      "1.5e0,2.25,-3,4\r\n";
  std::vector<std::string> warnings;
  const Map map = Parse(text, &warnings);
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(map.segments().size(), 5u);
  ExpectSegment(map.segments()[0], 0, 0, 10, 0);
  ExpectSegment(map.segments()[1], 10, 0, 10, 5);
  ExpectSegment(map.segments()[2], 10, 5, 0, 5);
  ExpectSegment(map.segments()[3], 0, 5, 0, 0);
  ExpectSegment(map.segments()[4], 1.5, 2.25, -3, 4);
  EXPECT_EQ(map.bounds().min, Eigen::Vector2d(-3, 0));
  EXPECT_EQ(map.bounds().max, Eigen::Vector2d(10, 5));
  EXPECT_NEAR(map.TotalLength(), 30.0 + std::hypot(4.5, 1.75), 1e-12);
}

TEST(ParseMap, HeaderIsOptionalAndMayBeBlankSeparated) {
  EXPECT_EQ(Parse("0,0,1,0\n1,0,1,1\n").segments().size(), 2u);
  EXPECT_EQ(Parse("x1 y1 x2 y2\n0 0 1 0\n").segments().size(), 1u);
  EXPECT_EQ(
      Parse("# walls of room 3\nx1,y1,x2,y2\n0,0,1,0\n").segments().size(), 1u);
}

// A bad line and what the error must say about it. The bad line is always
// line 3, after a header and one good wall.
struct BadMapLine {
  const char* name;
  std::string line;
  const char* problem;
};

void PrintTo(const BadMapLine& bad, std::ostream* os) { *os << bad.name; }

class ParseMapBadLine : public ::testing::TestWithParam<BadMapLine> {};

TEST_P(ParseMapBadLine, ThrowsNamingFileLineAndProblem) {
  const std::string text = "x1,y1,x2,y2\n0,0,1,0\n" + GetParam().line + "\n";
  EXPECT_TRUE(ThrowsInputError([&] { Parse(text); },
                               {"walls.csv:3:", GetParam().problem}));
  try {
    Parse(text);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(e.line(), 3);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, ParseMapBadLine,
    ::testing::Values(
        BadMapLine{"ThreeColumns", "0,0,1", "expected 4 fields"},
        BadMapLine{"FiveColumns", "0,0,1,1,2", "expected 4 fields"},
        BadMapLine{"FiveBlankSeparated", "0 0 1 1 2", "expected 4 fields"},
        BadMapLine{"TrailingComma", "0,0,1,1,", "expected 4 fields"},
        BadMapLine{"NonNumeric", "0,0,abc,1", "x2 'abc' is not a number"},
        BadMapLine{"EmptyField", "0,,1,1", "y1 '' is not a number"},
        BadMapLine{"Overflow", "0,0,1e400,1", "is not a number"},
        BadMapLine{"NaN", "0,nan,1,1", "y1 is nan"},
        BadMapLine{"Inf", "inf,0,1,1", "x1 is inf"},
        BadMapLine{"MinusInf", "0,0,1,-inf", "y2 is -inf"},
        BadMapLine{"HugeCoordinate", "0,0,1e9,1", "beyond 1e8 m"},
        BadMapLine{"HugeNegative", "-2e8,0,1,1", "beyond 1e8 m"},
        BadMapLine{"ControlBytes",
                   std::string("\x7f"
                               "ELF\x02\x01",
                               6),
                   "binary"},
        BadMapLine{"NulByte", std::string("0,0,\0,1", 7), "binary"}),
    [](const ::testing::TestParamInfo<BadMapLine>& info) {
      return std::string(info.param.name);
    });

TEST(ParseMap, BinaryBytesAreCaughtEvenInsideAComment) {
  EXPECT_TRUE(
      ThrowsInputError([] { Parse(std::string("0,0,1,0\n# \x01\x02\n", 13)); },
                       {"walls.csv:2:", "binary"}));
}

TEST(ParseMap, AFirstLineWithSomeNumbersIsDataNotAHeader) {
  // Only a line without any number is taken for a header; a typo on the
  // first wall must not drop that wall silently.
  EXPECT_TRUE(ThrowsInputError([] { Parse("0,0,1O,0\n1,0,1,1\n"); },
                               {"walls.csv:1:", "x2 '1O' is not a number"}));
  EXPECT_TRUE(ThrowsInputError([] { Parse("0,0,1\n"); },
                               {"walls.csv:1:", "expected 4 fields"}));
}

TEST(ParseMap, NoWallsIsAnError) {
  for (const std::string text : {"", "\n\n", "# only\n# comments\n",
                                 "x1,y1,x2,y2\n", "x1,y1,x2,y2\n# nothing\n"}) {
    EXPECT_TRUE(
        ThrowsInputError([&] { Parse(text); }, {"walls.csv", "no walls"}))
        << "input: '" << text << "'";
  }
}

TEST(ParseMap, OnlySkippedWallsIsAnError) {
  std::vector<std::string> warnings;
  EXPECT_TRUE(ThrowsInputError([&] { Parse("1,1,1,1\n", &warnings); },
                               {"walls.csv", "no walls"}));
  EXPECT_EQ(warnings.size(), 1u);
}

TEST(ParseMap, SkipsZeroLengthAndDuplicateWallsWithWarnings) {
  const std::string text =
      "x1,y1,x2,y2\n"  // 1
      "0,0,4,0\n"      // 2
      "2,2,2,2\n"      // 3: zero length
      "0,0,4,0\n"      // 4: duplicate
      "4,0,0,0\n"      // 5: duplicate, reversed
      "4,0,4,3\n";     // 6
  std::vector<std::string> warnings;
  const Map map = Parse(text, &warnings);
  ASSERT_EQ(map.segments().size(), 2u);
  ExpectSegment(map.segments()[0], 0, 0, 4, 0);
  ExpectSegment(map.segments()[1], 4, 0, 4, 3);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0], "walls.csv:3: zero-length wall skipped");
  EXPECT_EQ(warnings[1], "walls.csv:4: duplicate wall skipped");
  EXPECT_EQ(warnings[2], "walls.csv:5: duplicate wall skipped");
  // Without a warnings sink the same walls are skipped.
  EXPECT_EQ(Parse(text).segments().size(), 2u);
}

class LoadMapTest : public ::testing::Test {
 protected:
  std::string WriteFile(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    return path;
  }
};

TEST_F(LoadMapTest, ReadsAFileAndNamesItInErrors) {
  const std::string good = WriteFile("lrfcal_good_map.csv", "0,0,3,4\n");
  const Map map = LoadMap(good);
  ASSERT_EQ(map.segments().size(), 1u);
  EXPECT_DOUBLE_EQ(map.TotalLength(), 5.0);

  const std::string bad =
      WriteFile("lrfcal_bad_map.csv", "0,0,3,4\n\n0,0,x,4\n");
  EXPECT_TRUE(ThrowsInputError([&] { LoadMap(bad); },
                               {bad + ":3:", "x2 'x' is not a number"}));

  const std::string empty = WriteFile("lrfcal_empty_map.csv", "");
  EXPECT_TRUE(ThrowsInputError([&] { LoadMap(empty); }, {empty, "no walls"}));
}

TEST_F(LoadMapTest, MissingFileIsAnInputError) {
  const std::string path = ::testing::TempDir() + "lrfcal_no_such_map.csv";
  EXPECT_TRUE(
      ThrowsInputError([&] { LoadMap(path); }, {path, "cannot open map file"}));
}

TEST_F(LoadMapTest, WarningsNameTheFile) {
  const std::string path =
      WriteFile("lrfcal_dup_map.csv", "0,0,1,0\n0,0,1,0\n");
  std::vector<std::string> warnings;
  LoadMap(path, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], path + ":2: duplicate wall skipped");
}

std::string DataFile(const std::string& name) {
  return std::string(LRFCAL_SOURCE_DIR) + "/tests/data/" + name;
}

TEST(LoadMap, EveryFormatOfOnePlanGivesTheSameWalls) {
  const Map csv = LoadMap(DataFile("plan.csv"));
  ASSERT_EQ(csv.segments().size(), 5u);
  std::vector<std::string> warnings;
  EXPECT_TRUE(
      test::SameWalls(csv, LoadMap(DataFile("plan.dxf"), &warnings), 1e-12));
  // The label is skipped, and with no layers chosen the layers are listed.
  EXPECT_EQ(warnings,
            (std::vector<std::string>{
                DataFile("plan.dxf") + ": skipped 1 TEXT entity (not walls)",
                DataFile("plan.dxf") +
                    ": every layer was read; the layers (entities): TEXT (1), "
                    "WALLS (2). Choose the walls' with --dxf_layers=A,B "
                    "(DxfOptions::layers)"}));
  // Millimetres ($INSUNITS 4), as dxflib's writer wrote it.
  EXPECT_TRUE(
      test::SameWalls(csv, LoadMap(DataFile("plan_dxflib.dxf")), 1e-12));
  // The occupancy grid's cell centres lie on the walls.
  warnings.clear();
  EXPECT_TRUE(
      test::SameWalls(csv, LoadMap(DataFile("plan.yaml"), &warnings), 1e-12));
  EXPECT_TRUE(warnings.empty());
}

TEST_F(LoadMapTest, ChoosesTheReaderByExtensionIgnoringCase) {
  const std::string dxf =
      "0\nSECTION\n2\nENTITIES\n0\nLINE\n8\nWALLS\n10\n0\n20\n0\n11\n2\n"
      "21\n0\n0\nLINE\n8\nDOORS\n10\n0\n20\n1\n11\n2\n21\n1\n0\nENDSEC\n0\n"
      "EOF\n";
  const std::string path = WriteFile("lrfcal_walls.DXF", dxf);
  EXPECT_EQ(LoadMap(path).segments().size(), 2u);
  MapLoadOptions options;
  options.dxf.layers = {"walls"};
  EXPECT_EQ(LoadMap(path, options).segments().size(), 1u);
  // A .txt or unknown extension is the CSV format.
  EXPECT_EQ(
      LoadMap(WriteFile("lrfcal_walls.txt", "0 0 1 0\n")).segments().size(),
      1u);
  EXPECT_EQ(LoadMap(WriteFile("lrfcal_walls", "0 0 1 0\n")).segments().size(),
            1u);
  // The same text as CSV is a CSV error, naming the line.
  const std::string as_csv = WriteFile("lrfcal_dxf_as.csv", dxf);
  EXPECT_TRUE(ThrowsInputError([&] { LoadMap(as_csv); },
                               {as_csv + ":1:", "expected 4 fields"}));
}

TEST_F(LoadMapTest, ErrorsOfEachReaderNameTheFileAndLine) {
  const std::string dxf = WriteFile(
      "lrfcal_bad.dxf",
      "0\nSECTION\n2\nENTITIES\n0\nLINE\n5\nA1\n10\nx\n0\nENDSEC\n0\nEOF\n");
  EXPECT_TRUE(
      ThrowsInputError([&] { LoadMap(dxf); },
                       {dxf + ":10:", "LINE A1: x1 'x' is not a number"}));
  const std::string yaml =
      WriteFile("lrfcal_bad.yaml", "image: a.pgm\nresolution: x\n");
  EXPECT_TRUE(
      ThrowsInputError([&] { LoadMap(yaml); },
                       {yaml + ":2:", "resolution 'x' is not a number"}));
  const std::string missing = ::testing::TempDir() + "lrfcal_no_such.dxf";
  EXPECT_TRUE(ThrowsInputError([&] { LoadMap(missing); },
                               {missing, "cannot open map file"}));
}

TEST_F(LoadMapTest, PointsUsersFromImagesAndDwgToWhatIsRead) {
  EXPECT_TRUE(ThrowsInputError([] { LoadMap("map.pgm"); },
                               {"map.pgm", "give the map_server .yaml file"}));
  EXPECT_TRUE(ThrowsInputError([] { LoadMap("plan.dwg"); },
                               {"plan.dwg", "save the drawing as DXF"}));
}

TEST(MapSample, SpacingAtMostInverseDensityWithEndPoints) {
  const Map map({{{0, 0}, {1, 0}},
                 {{1, 0}, {1, 0.3}},
                 {{1, 0.3}, {-2.17, 4.05}},
                 {{5, 5}, {5.001, 5}}});  // shorter than the spacing
  for (double density : {1.0, 7.3, 50.0}) {
    const SampledMap sampled = map.Sample(density);
    ASSERT_EQ(sampled.points.size(), sampled.segment.size());

    size_t k = 0;
    for (size_t i = 0; i < map.segments().size(); ++i) {
      const Segment& s = map.segments()[i];
      const size_t first = k;
      while (k < sampled.points.size() &&
             sampled.segment[k] == static_cast<int>(i)) {
        const Eigen::Vector2d& p = sampled.points[k];
        EXPECT_LT((ClosestPointOnSegment(s, p).point - p).norm(), 1e-12);
        if (k > first) {
          EXPECT_LE((p - sampled.points[k - 1]).norm(), 1.0 / density + 1e-12);
        }
        ++k;
      }
      ASSERT_GE(k - first, 2u) << "segment " << i;
      EXPECT_EQ(sampled.points[first], s.a);
      EXPECT_NEAR((sampled.points[k - 1] - s.b).norm(), 0.0, 1e-12);
    }
    EXPECT_EQ(k, sampled.points.size());
  }
}

TEST(ClosestPointOnSegment, ProjectsAndClamps) {
  const Segment s{{0, 0}, {10, 0}};
  const SegmentPoint middle = ClosestPointOnSegment(s, {4, 3});
  EXPECT_EQ(middle.point, Eigen::Vector2d(4, 0));
  EXPECT_DOUBLE_EQ(middle.t, 0.4);
  const SegmentPoint before = ClosestPointOnSegment(s, {-3, 4});
  EXPECT_EQ(before.point, Eigen::Vector2d(0, 0));
  EXPECT_EQ(before.t, 0.0);
  const SegmentPoint after = ClosestPointOnSegment(s, {12, -1});
  EXPECT_EQ(after.point, Eigen::Vector2d(10, 0));
  EXPECT_EQ(after.t, 1.0);
}

TEST(MapFindClosest, HandPickedQueries) {
  const Map map({{{0, 0}, {10, 0}}, {{10, 0}, {10, 10}}});
  const ClosestPoint interior = map.FindClosest({5, 1});
  EXPECT_EQ(interior.segment, 0);
  EXPECT_TRUE(interior.interior);
  EXPECT_EQ(interior.point, Eigen::Vector2d(5, 0));
  EXPECT_DOUBLE_EQ(interior.distance, 1.0);

  const ClosestPoint end = map.FindClosest({-3, 4});
  EXPECT_EQ(end.segment, 0);
  EXPECT_FALSE(end.interior);
  EXPECT_EQ(end.point, Eigen::Vector2d(0, 0));
  EXPECT_DOUBLE_EQ(end.distance, 5.0);

  const ClosestPoint corner = map.FindClosest({13, -4});
  EXPECT_FALSE(corner.interior);
  EXPECT_EQ(corner.point, Eigen::Vector2d(10, 0));
  EXPECT_DOUBLE_EQ(corner.distance, 5.0);

  const ClosestPoint on_wall = map.FindClosest({10, 7});
  EXPECT_EQ(on_wall.segment, 1);
  EXPECT_DOUBLE_EQ(on_wall.distance, 0.0);
}

TEST(MapFindClosest, EmptyMapHasNoClosestWall) {
  const Map empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(empty.FindClosest({1, 2}).segment, -1);
  EXPECT_TRUE(empty.Sample(10.0).points.empty());
}

// The oracle: distance to every segment, by the end points and the
// perpendicular foot computed independently of ClosestPointOnSegment.
struct OracleHit {
  double distance;
  bool interior;
};
OracleHit OracleDistance(const Segment& s, const Eigen::Vector2d& q) {
  const double to_a = (q - s.a).norm(), to_b = (q - s.b).norm();
  OracleHit best{std::min(to_a, to_b), false};
  const Eigen::Vector2d u = (s.b - s.a) / s.Length();
  const double along = (q - s.a).dot(u);
  if (along > 0.0 && along < s.Length()) {
    const Eigen::Vector2d normal(-u.y(), u.x());
    const double across = std::abs((q - s.a).dot(normal));
    if (across < best.distance) best = {across, true};
  }
  return best;
}

TEST(MapFindClosest, MatchesBruteForceOnRandomQueries) {
  const Map map = RoomMap();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(-4.0, 16.0), y(-4.0, 13.0);
  int interior_checked = 0, endpoint_checked = 0;
  for (int n = 0; n < 5000; ++n) {
    const Eigen::Vector2d q(x(rng), y(rng));
    std::vector<OracleHit> hits;
    for (const Segment& s : map.segments())
      hits.push_back(OracleDistance(s, q));
    std::vector<size_t> order(hits.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return hits[a].distance < hits[b].distance;
    });
    const OracleHit& best = hits[order[0]];

    const ClosestPoint found = map.FindClosest(q);
    EXPECT_NEAR(found.distance, best.distance, 1e-12);
    ASSERT_GE(found.segment, 0);
    // The reported point lies on the reported segment at that distance.
    const Segment& s = map.segments()[found.segment];
    EXPECT_LT(
        (ClosestPointOnSegment(s, found.point).point - found.point).norm(),
        1e-12);
    EXPECT_NEAR((found.point - q).norm(), found.distance, 1e-12);
    // Segment and interior flag, where the nearest wall is not a near tie
    // (at a shared corner two walls are equally near).
    if (hits[order[1]].distance - best.distance > 1e-9) {
      EXPECT_EQ(found.segment, static_cast<int>(order[0]));
      EXPECT_EQ(found.interior, best.interior) << q.transpose();
      (best.interior ? interior_checked : endpoint_checked)++;
    }
  }
  // The query box reaches past the corners, so both kinds occur.
  EXPECT_GT(interior_checked, 1000);
  EXPECT_GT(endpoint_checked, 100);
}

}  // namespace
}  // namespace lrfcal
