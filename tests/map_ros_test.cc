#include "core/internal/map_ros.h"

#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::SameWalls;
using test::ThrowsInputError;

// A grid from rows of text, top row first: '#' occupied, '.' free.
OccupancyGrid Grid(const std::vector<std::string>& rows,
                   double resolution = 1.0, Pose2 origin = Pose2()) {
  OccupancyGrid grid;
  grid.height = static_cast<int>(rows.size());
  grid.width = static_cast<int>(rows[0].size());
  grid.resolution_m = resolution;
  grid.origin = origin;
  grid.occupied.assign(grid.width * grid.height, 0);
  for (int r = 0; r < grid.height; ++r) {
    for (int c = 0; c < grid.width; ++c) {
      grid.occupied[(grid.height - 1 - r) * grid.width + c] = rows[r][c] == '#';
    }
  }
  return grid;
}

Map Walls(std::vector<Segment> segments) { return Map(std::move(segments)); }

TEST(WallsFromGrid, RunsThroughCellCentres) {
  // An L: a row of 4 cells and a column of 3 sharing the corner cell.
  const OccupancyGrid grid = Grid({
      "#...",
      "#...",
      "####",
  });
  EXPECT_TRUE(
      SameWalls(Walls({{{0.5, 0.5}, {3.5, 0.5}}, {{0.5, 0.5}, {0.5, 2.5}}}),
                WallsFromGrid(grid, "g.pgm"), 1e-12));
}

TEST(WallsFromGrid, TheMapKnowsItsOwnStd) {
  // A wall face lies anywhere in its edge cell, half a cell from the line
  // through the cell centres on average: RMS r / sqrt(3).
  const OccupancyGrid grid = Grid({"####"}, 0.05);
  EXPECT_NEAR(WallsFromGrid(grid, "g.pgm").std_m(), 0.05 / std::sqrt(3.0),
              1e-15);
  // A drawing says nothing of its own error.
  EXPECT_EQ(Walls({{{0, 0}, {1, 0}}}).std_m(), 0.0);
}

TEST(WallsFromGrid, AThickWallGivesWallsAlongItOnly) {
  const OccupancyGrid grid = Grid({
      "..........",
      "##########",
      "##########",
      "##########",
  });
  const Map map = WallsFromGrid(grid, "g.pgm");
  EXPECT_TRUE(SameWalls(Walls({{{0.5, 0.5}, {9.5, 0.5}},
                               {{0.5, 1.5}, {9.5, 1.5}},
                               {{0.5, 2.5}, {9.5, 2.5}}}),
                        map, 1e-12));
}

TEST(WallsFromGrid, BumpsOfOneCellOnAWallAreNoWalls) {
  // A wall with bumps of one cell on both faces and one of two cells: the
  // one-cell bumps would be walls a cell long across the wall's face.
  const OccupancyGrid grid = Grid({
      "...#......",
      "...#..#...",
      "##########",
      ".#......#.",
  });
  EXPECT_TRUE(
      SameWalls(Walls({{{0.5, 1.5}, {9.5, 1.5}}, {{3.5, 1.5}, {3.5, 3.5}}}),
                WallsFromGrid(grid, "g.pgm"), 1e-12));
  // An L whose arms are two cells is a corner, not a bump.
  EXPECT_TRUE(
      SameWalls(Walls({{{0.5, 0.5}, {1.5, 0.5}}, {{0.5, 0.5}, {0.5, 1.5}}}),
                WallsFromGrid(Grid({"#.", "##"}), "g.pgm"), 1e-12));
}

TEST(WallsFromGrid, DiagonalsAndIsolatedCells) {
  std::vector<std::string> warnings;
  const Map map = WallsFromGrid(Grid({
                                    "...#......",
                                    "..#.......",
                                    ".#......#.",
                                    "#.........",
                                }),
                                "g.pgm", &warnings);
  EXPECT_TRUE(SameWalls(Walls({{{0.5, 0.5}, {3.5, 3.5}}}), map, 1e-12));
  EXPECT_EQ(warnings, (std::vector<std::string>{
                          "g.pgm: 1 isolated occupied cells skipped (no "
                          "occupied neighbour to make a wall with)"}));
  EXPECT_TRUE(ThrowsInputError(
      [] {
        WallsFromGrid(Grid({"#.#", "...", "#.."}), "g.pgm");
      },
      {"g.pgm: map has no walls (no two neighbouring occupied cells)"}));
}

TEST(WallsFromGrid, WallsAtOtherAnglesStayWithinACell) {
  // A wall at atan(1/2), rasterised with a cell a step: one wall now (it
  // was a staircase of 8 runs), within half a cell of the true one.
  std::vector<std::string> rows(8, std::string(16, '.'));
  for (int c = 0; c < 16; ++c) rows[7 - c / 2][c] = '#';
  const Map map = WallsFromGrid(Grid(rows, 0.1), "g.pgm");
  const Segment truth{{0.05, 0.05}, {1.55, 0.75}};
  ASSERT_EQ(map.segments().size(), 1u);
  for (const Segment& s : map.segments()) {
    for (const Eigen::Vector2d& p : {s.a, s.b}) {
      EXPECT_LT((ClosestPointOnSegment(truth, p).point - p).norm(), 0.05);
    }
  }
}

// How a wall becomes cells in a test grid.
enum class Raster {
  kRounded,  // one cell per column (or row, for a steep wall): Bresenham
  kCovered,  // every cell the wall's line passes through
};

// A grid of 'resolution' cells, 'width' x 'height', with the wall a-b
// rasterised into it, 'thickness_m' thick (0: a line).
OccupancyGrid Rasterised(const std::vector<Segment>& truth, double resolution,
                         int width, int height, Raster raster,
                         double thickness_m = 0.0) {
  OccupancyGrid grid;
  grid.width = width;
  grid.height = height;
  grid.resolution_m = resolution;
  grid.occupied.assign(static_cast<size_t>(width) * height, 0);
  auto mark = [&](int c, int r) {
    if (c >= 0 && c < width && r >= 0 && r < height) {
      grid.occupied[static_cast<size_t>(r) * width + c] = 1;
    }
  };
  for (const Segment& s : truth) {
    const Eigen::Vector2d d = s.b - s.a;
    if (thickness_m > 0.0) {
      // Every cell whose centre is within half the thickness of the wall's
      // line, between its square ends.
      const Eigen::Vector2d along = d.normalized();
      for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) {
          const Eigen::Vector2d p =
              Eigen::Vector2d((c + 0.5) * resolution, (r + 0.5) * resolution) -
              s.a;
          const double t = along.dot(p);
          if (t >= 0.0 && t <= d.norm() &&
              std::abs(along.x() * p.y() - along.y() * p.x()) <=
                  thickness_m / 2) {
            mark(c, r);
          }
        }
      }
    } else if (raster == Raster::kRounded) {
      const bool steep = std::abs(d.y()) > std::abs(d.x());
      const double a0 = (steep ? s.a.y() : s.a.x()) / resolution;
      const double a1 = (steep ? s.b.y() : s.b.x()) / resolution;
      for (int k = static_cast<int>(std::floor(std::min(a0, a1)));
           k <= static_cast<int>(std::floor(std::max(a0, a1))); ++k) {
        const double t = (k + 0.5 - a0) / (a1 - a0);
        const Eigen::Vector2d p = s.a + std::clamp(t, 0.0, 1.0) * d;
        const int other =
            static_cast<int>(std::floor((steep ? p.x() : p.y()) / resolution));
        steep ? mark(other, k) : mark(k, other);
      }
    } else {
      const int steps = static_cast<int>(std::ceil(d.norm() / resolution)) * 64;
      for (int i = 0; i <= steps; ++i) {
        const Eigen::Vector2d p = s.a + d * (static_cast<double>(i) / steps);
        mark(static_cast<int>(std::floor(p.x() / resolution)),
             static_cast<int>(std::floor(p.y() / resolution)));
      }
    }
  }
  return grid;
}

// The distance of p from the line through s.
double FromLine(const Segment& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = (s.b - s.a).normalized();
  return std::abs(d.x() * (p - s.a).y() - d.y() * (p - s.a).x());
}

double Degrees(const Segment& s) {
  return std::atan2(s.b.y() - s.a.y(), s.b.x() - s.a.x()) * 180.0 / M_PI;
}

// The angle between two directions, in [0, 90] degrees.
double AngleBetween(double a_deg, double b_deg) {
  const double d = std::fmod(std::abs(a_deg - b_deg), 180.0);
  return std::min(d, 180.0 - d);
}

TEST(WallsFromGrid, WallsAtAnyAngleComeBackStraight) {
  constexpr double kCell = 0.05;
  for (const Raster raster : {Raster::kRounded, Raster::kCovered}) {
    for (double degrees = 1.0; degrees < 180.0; degrees += 1.0) {
      if (std::fmod(degrees, 45.0) == 0.0) continue;
      SCOPED_TRACE(::testing::Message()
                   << degrees << " degrees, "
                   << (raster == Raster::kRounded ? "rounded" : "covered"));
      const double a = degrees * M_PI / 180.0;
      const Eigen::Vector2d centre(2.51, 2.47);
      const Eigen::Vector2d half =
          1.8 * Eigen::Vector2d(std::cos(a), std::sin(a));
      const Segment truth{centre - half, centre + half};
      const Map map =
          WallsFromGrid(Rasterised({truth}, kCell, 100, 100, raster), "g.pgm");
      // One wall, or a few along the same line: each within half a cell of
      // the true wall all along it (both ends are), so its direction is
      // within atan(cell / length) of the true one. Half a cell: the
      // rounded cells' centres are within it; the covered ones' within
      // (r/2)(|cos a| + |sin a|), and no fit can tell lines apart by less.
      const double near =
          raster == Raster::kRounded
              ? kCell / 2
              : kCell / 2 * (std::abs(std::cos(a)) + std::abs(std::sin(a)));
      ASSERT_LE(map.segments().size(), 3u);
      double length = 0.0;
      for (const Segment& s : map.segments()) {
        for (const Eigen::Vector2d& p : {s.a, s.b}) {
          EXPECT_LT(FromLine(truth, p), near);
          EXPECT_LT((ClosestPointOnSegment(truth, p).point - p).norm(), kCell);
        }
        EXPECT_LE(AngleBetween(Degrees(s), degrees),
                  std::atan(2 * near / s.Length()) * 180.0 / M_PI);
        length += s.Length();
      }
      // All of it: its length but for the half cells at its ends.
      EXPECT_GT(length, truth.Length() - 2 * kCell);
    }
  }
}

TEST(WallsFromGrid, AThickWallAtAnAngleGivesWallsAlongItOnly) {
  constexpr double kCell = 0.05;
  const double a = 30.0 * M_PI / 180.0;
  const Eigen::Vector2d centre(2.5, 2.5);
  const Eigen::Vector2d half = 1.8 * Eigen::Vector2d(std::cos(a), std::sin(a));
  const Segment truth{centre - half, centre + half};
  for (const double thickness : {0.1, 0.15, 0.25}) {
    SCOPED_TRACE(::testing::Message() << thickness << " m thick");
    const Map map = WallsFromGrid(
        Rasterised({truth}, kCell, 100, 100, Raster::kRounded, thickness),
        "g.pgm");
    // Walls along it, within half a cell of its faces or between them;
    // none across it but at its ends, which are as short as it is thick.
    double along = 0.0;
    for (const Segment& s : map.segments()) {
      for (const Eigen::Vector2d& p : {s.a, s.b}) {
        EXPECT_LT((ClosestPointOnSegment(truth, p).point - p).norm(),
                  thickness / 2 + kCell / 2);
      }
      if (s.Length() <= thickness + kCell) continue;
      EXPECT_LE(AngleBetween(Degrees(s), 30.0),
                std::atan(kCell / s.Length()) * 180.0 / M_PI);
      along += s.Length();
    }
    // Its two faces; one when they are a cell apart (two cells thick),
    // within the map's std of both.
    const int faces = thickness > 2.5 * kCell ? 2 : 1;
    EXPECT_GT(along, faces * (truth.Length() - thickness - 2 * kCell));
  }
}

TEST(WallsFromGrid, APlanThroughCellCentresReadsBackExactly) {
  // A room with a T, a thick wall, a corner and 45-degree walls, every
  // wall through cell centres: the staircase fitting must leave them be.
  constexpr double kCell = 0.05;
  auto at = [](int c, int r) {
    return Eigen::Vector2d((c + 0.5) * kCell, (r + 0.5) * kCell);
  };
  const std::vector<Segment> plan = {
      {at(1, 1), at(60, 1)},    {at(60, 1), at(60, 40)},
      {at(60, 40), at(1, 40)},  {at(1, 40), at(1, 1)},
      {at(20, 1), at(20, 25)},  // a T on the bottom wall
      {at(30, 10), at(45, 25)}, {at(40, 30), at(55, 15)},  // diagonals
      {at(5, 30), at(15, 30)},  {at(15, 30), at(15, 36)},  // a corner
  };
  OccupancyGrid grid = Rasterised(plan, kCell, 64, 44, Raster::kRounded);
  EXPECT_TRUE(SameWalls(Map(plan), WallsFromGrid(grid, "g.pgm"), 1e-12));
  // Made two cells thick (the wall (1, 1)-(60, 1) and one beside it): a
  // wall per row, as before.
  std::vector<Segment> thick = plan;
  thick.push_back({at(2, 2), at(59, 2)});
  grid = Rasterised(thick, kCell, 64, 44, Raster::kRounded);
  const Map map = WallsFromGrid(grid, "g.pgm");
  for (const Segment& s : map.segments()) {
    const double d = AngleBetween(Degrees(s), 0.0);
    EXPECT_TRUE(d < 1e-9 || std::abs(d - 90.0) < 1e-9 ||
                std::abs(d - 45.0) < 1e-9)
        << Degrees(s);
  }
}

TEST(WallsFromGrid, OriginPlacesAndTurnsTheGrid) {
  const Map map =
      WallsFromGrid(Grid({"###"}, 0.5, Pose2(10, 20, M_PI / 2)), "g.pgm");
  // The row runs along the grid's x, which the origin turns to the map's y.
  EXPECT_TRUE(SameWalls(Walls({{{9.75, 20.25}, {9.75, 21.25}}}), map, 1e-12));
}

class RosMapFiles : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream out(path, std::ios::binary);
    out << text;
    return path;
  }
  Map Load(const std::string& yaml_name, const std::string& yaml,
           std::vector<std::string>* warnings = nullptr) {
    const std::string path = Write(yaml_name, yaml);
    std::ifstream in(path);
    return ParseRosMap(in, path, warnings);
  }
  static std::string Yaml(const std::string& image,
                          const std::string& extra = "") {
    return "image: " + image +
           "\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
           "occupied_thresh: 0.65\nfree_thresh: 0.196\n" +
           extra;
  }
};

// A 4 x 2 image: its top row black (occupied), its bottom row white.
const std::string kP5 = std::string("P5\n# a comment\n4 2\n255\n") +
                        std::string(4, '\0') + std::string(4, '\xfe');

TEST_F(RosMapFiles, ReadsP5AndP2WithTheImageRelativeToTheYaml) {
  Write("lrfcal_ros_p5.pgm", kP5);
  // The top image row is grid row 1: cell centres at y = 2 + 1.5 * 0.5.
  const Map expected = Walls({{{1.25, 2.75}, {2.75, 2.75}}});
  EXPECT_TRUE(SameWalls(
      expected, Load("lrfcal_ros_p5.yaml", Yaml("lrfcal_ros_p5.pgm")), 1e-12));
  Write("lrfcal_ros_p2.pgm", "P2\n4 2 # size\n15\n0 0 0 0\n15 15 15 15\n");
  EXPECT_TRUE(SameWalls(
      expected, Load("lrfcal_ros_p2.yaml", Yaml("lrfcal_ros_p2.pgm")), 1e-12));
  // An absolute image path; negate 1 makes white the occupied colour.
  const std::string absolute = Write("lrfcal_ros_abs.pgm", kP5);
  const Map negated = Load(
      "lrfcal_ros_abs.yaml",
      Yaml(absolute).replace(Yaml(absolute).find("negate: 0"), 9, "negate: 1"));
  EXPECT_TRUE(SameWalls(Walls({{{1.25, 2.25}, {2.75, 2.25}}}), negated, 1e-12));
}

TEST_F(RosMapFiles, ThresholdAndModes) {
  // Grey 100: p = 155 / 255 = 0.61, below 0.65; grey 80: 0.69, above.
  Write("lrfcal_ros_grey.pgm", "P2 4 1 255 100 100 80 80\n");
  EXPECT_TRUE(SameWalls(
      Walls({{{2.25, 2.25}, {2.75, 2.25}}}),
      Load("lrfcal_ros_grey.yaml", Yaml("lrfcal_ros_grey.pgm")), 1e-12));
  EXPECT_TRUE(SameWalls(Walls({{{2.25, 2.25}, {2.75, 2.25}}}),
                        Load("lrfcal_ros_grey2.yaml",
                             Yaml("lrfcal_ros_grey.pgm", "mode: scale\n")),
                        1e-12));
  // raw: the value is the occupancy in percent; above 100 unknown.
  Write("lrfcal_ros_raw.pgm", "P2 4 1 255 100 100 255 255\n");
  EXPECT_TRUE(SameWalls(
      Walls({{{1.25, 2.25}, {1.75, 2.25}}}),
      Load("lrfcal_ros_raw.yaml", Yaml("lrfcal_ros_raw.pgm", "mode: raw\n")),
      1e-12));
}

// A change to a good YAML (or its image) and what the error must say.
struct BadRosMap {
  const char* name;
  std::string yaml;   // the whole YAML file; "": a good one
  std::string image;  // written as lrfcal_ros_bad.pgm
  const char* file;   // the file the error names: "yaml" or "image"
  int line;           // the line it names (0: none)
  const char* problem;
};

void PrintTo(const BadRosMap& bad, std::ostream* os) { *os << bad.name; }

class ParseRosMapBadInput : public RosMapFiles,
                            public ::testing::WithParamInterface<BadRosMap> {};

TEST_P(ParseRosMapBadInput, ThrowsNamingFileLineAndProblem) {
  const BadRosMap& bad = GetParam();
  // Files of their own: ctest runs the cases in parallel processes.
  const std::string base = std::string("lrfcal_ros_bad_") + bad.name;
  const std::string image = Write(base + ".pgm", bad.image);
  const std::string yaml = ::testing::TempDir() + base + ".yaml";
  const std::string file = std::string(bad.file) == "yaml" ? yaml : image;
  const std::string where =
      bad.line > 0 ? file + ":" + std::to_string(bad.line) + ":" : file + ":";
  std::string text = bad.yaml.empty() ? Yaml("lrfcal_ros_bad.pgm") : bad.yaml;
  const size_t at = text.find("lrfcal_ros_bad.pgm");
  if (at != std::string::npos) text.replace(at, 18, base + ".pgm");
  EXPECT_TRUE(ThrowsInputError([&] { Load(base + ".yaml", text); },
                               {where, bad.problem}));
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, ParseRosMapBadInput,
    ::testing::Values(
        BadRosMap{"MissingKey", "image: lrfcal_ros_bad.pgm\nresolution: 0.5\n",
                  kP5, "yaml", 0, "missing key 'origin'"},
        BadRosMap{"UnknownKey",
                  "image: lrfcal_ros_bad.pgm\nresolution: 0.5\norigin: [0, 0, "
                  "0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: "
                  "0.2\nfoo: 1\n",
                  kP5, "yaml", 7, "unknown key 'foo'"},
        BadRosMap{"NonNumericResolution",
                  "image: lrfcal_ros_bad.pgm\nresolution: fine\n", kP5, "yaml",
                  2, "resolution 'fine' is not a number"},
        BadRosMap{"NaNResolution",
                  "image: lrfcal_ros_bad.pgm\nresolution: nan\n", kP5, "yaml",
                  2, "resolution is nan"},
        BadRosMap{"NegativeResolution",
                  "image: lrfcal_ros_bad.pgm\nresolution: -0.05\n", kP5, "yaml",
                  2, "must be in (0, 100]"},
        BadRosMap{"OriginOfTwo",
                  "image: lrfcal_ros_bad.pgm\nresolution: 0.5\norigin: [0, "
                  "0]\n",
                  kP5, "yaml", 3, "origin: must be a list of 3 numbers, has 2"},
        BadRosMap{"OriginInf",
                  "image: lrfcal_ros_bad.pgm\nresolution: 0.5\norigin: [0, "
                  "inf, 0]\n",
                  kP5, "yaml", 3, "origin[1] is inf"},
        BadRosMap{"NegateTwo",
                  "image: lrfcal_ros_bad.pgm\nresolution: 0.5\norigin: [0, 0, "
                  "0]\nnegate: 2\n",
                  kP5, "yaml", 4, "negate: must be 0 or 1"},
        BadRosMap{"ThresholdsSwapped",
                  "image: lrfcal_ros_bad.pgm\nresolution: 0.5\norigin: [0, 0, "
                  "0]\nnegate: 0\noccupied_thresh: 0.2\nfree_thresh: 0.65\n",
                  kP5, "yaml", 6, "free_thresh: must be in [0, occupied"},
        BadRosMap{"UnknownMode",
                  "image: lrfcal_ros_bad.pgm\nresolution: 0.5\norigin: [0, 0, "
                  "0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: "
                  "0.2\nmode: fancy\n",
                  kP5, "yaml", 7, "mode: must be trinary, scale or raw"},
        BadRosMap{"NotAPgm", "", "\x89PNG\r\n", "image", 1, "not a PGM"},
        BadRosMap{"EmptyImage", "", "", "image", 1, "not a PGM"},
        BadRosMap{"TruncatedP5", "", std::string("P5 4 2 255\n\0\0\0", 14),
                  "image", 0,
                  "image data has 3 bytes, 4 x 2 needs 8: truncated?"},
        BadRosMap{"BeyondSixteenBits", "", "P5 4 2 65536\n", "image", 1,
                  "maximum grey value 65536 is outside [1, 65535]"},
        BadRosMap{"TruncatedSixteenBitP5", "",
                  std::string("P5 2 1 65535\n\0\0\0", 16), "image", 0,
                  "image data has 3 bytes, 2 x 1 needs 4 (2 bytes a pixel)"},
        BadRosMap{"SixteenBitAboveMax", "",
                  std::string("P5 2 1 1000\n\0\0\x03\xe9", 16), "image", 0,
                  "pixel 1 is 1001, above the maximum 1000"},
        BadRosMap{"NeitherPgmNorPng", "", "\xff\xd8\xff\xe0 a JPEG", "image", 1,
                  "not a PGM image (P5 or P2) nor a PNG"},
        BadRosMap{"NonNumericWidth", "", "P2\nfour 2 255\n", "image", 2,
                  "width 'four' is not a whole number"},
        BadRosMap{"ZeroHeight", "", "P2\n4 0 255\n", "image", 2,
                  "height 0 is outside [1, 100000]"},
        // A whole number beyond the limit (and an int): the limit is said.
        BadRosMap{"WidthBeyondAnInt", "", "P2\n2147483647 2 255\n", "image", 2,
                  "width 2147483647 is outside [1, 100000]"},
        BadRosMap{"MaxValueBeyond16Bits", "", "P2\n4 2 99999999999\n", "image",
                  2, "maximum grey value 99999999999 is outside [1, 65535]"},
        BadRosMap{"HugeImage", "", "P5 100000 100000 255\n", "image", 1,
                  "is more than 1e8"},
        BadRosMap{"NonNumericPixel", "", "P2 2 1 255\n0\nx\n", "image", 3,
                  "pixel 1 'x' is not a whole number"},
        BadRosMap{"PixelAboveMax", "", "P2 2 1 15\n0 16\n", "image", 2,
                  "pixel 1 16 is outside [0, 15]"},
        BadRosMap{"MissingPixels", "", "P2 2 2 255\n0 0 0\n", "image", 3,
                  "ends before the pixel 3: truncated?"},
        BadRosMap{"ExtraPixels", "", "P2 2 1 255\n0 0 0\n", "image", 2,
                  "more pixels than 2 x 1"},
        BadRosMap{"BeyondTheLimit",
                  "image: lrfcal_ros_bad.pgm\nresolution: 100\norigin: "
                  "[99999999, 0, 0]\nnegate: 0\noccupied_thresh: "
                  "0.65\nfree_thresh: 0.2\n",
                  "P2 2 1 255 0 0\n", "image", 0, "beyond 1e8 m"}),
    [](const ::testing::TestParamInfo<BadRosMap>& info) {
      return std::string(info.param.name);
    });

TEST_F(RosMapFiles, MissingImageNamesTheImage) {
  const std::string yaml = Yaml("lrfcal_ros_none.pgm");
  EXPECT_TRUE(ThrowsInputError(
      [&] { Load("lrfcal_ros_none.yaml", yaml); },
      {::testing::TempDir() + "lrfcal_ros_none.pgm", "cannot open map image"}));
}

// A PNG written by libpng: 'samples' top row first, 'channels' a pixel
// ('palette' colours for an index), each 'bit_depth' bits (below 8 given a
// byte a sample, packed by libpng).
struct PngSpec {
  int width = 0, height = 0;
  int colour_type = 0;  // PNG_COLOR_TYPE_*
  int bit_depth = 8;
  std::vector<uint16_t> samples;
  bool interlaced = false;
  std::vector<png_color> palette;
};

PngSpec Png(int width, int height, int colour_type, int bit_depth,
            std::vector<uint16_t> samples) {
  PngSpec spec;
  spec.width = width;
  spec.height = height;
  spec.colour_type = colour_type;
  spec.bit_depth = bit_depth;
  spec.samples = std::move(samples);
  return spec;
}

void WritePng(const std::string& path, const PngSpec& spec) {
  FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, file);
  png_set_IHDR(png, info, spec.width, spec.height, spec.bit_depth,
               spec.colour_type,
               spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!spec.palette.empty()) {
    png_set_PLTE(png, info, spec.palette.data(),
                 static_cast<int>(spec.palette.size()));
  }
  png_write_info(png, info);
  if (spec.bit_depth < 8) png_set_packing(png);
  const size_t per_row = spec.samples.size() / spec.height;
  const size_t bytes = spec.bit_depth == 16 ? 2 : 1;
  std::vector<png_byte> image(per_row * bytes * spec.height);
  for (size_t i = 0; i < spec.samples.size(); ++i) {
    if (bytes == 2) {
      image[2 * i] = static_cast<png_byte>(spec.samples[i] >> 8);
      image[2 * i + 1] = static_cast<png_byte>(spec.samples[i] & 0xff);
    } else {
      image[i] = static_cast<png_byte>(spec.samples[i]);
    }
  }
  std::vector<png_bytep> rows(spec.height);
  for (int r = 0; r < spec.height; ++r) {
    rows[r] = image.data() + r * per_row * bytes;
  }
  png_set_interlace_handling(png);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

// Rows of pixels, each 'channels' samples, repeated 'count' times across.
std::vector<uint16_t> Rows(
    const std::vector<std::vector<uint16_t>>& pixel_per_row, int count) {
  std::vector<uint16_t> samples;
  for (const std::vector<uint16_t>& pixel : pixel_per_row) {
    for (int i = 0; i < count; ++i) {
      samples.insert(samples.end(), pixel.begin(), pixel.end());
    }
  }
  return samples;
}

// Which of the image's rows (top first) are walls, each a row of 4 cells:
// the YAML's cells are 0.5 m from (1, 2), so row k of n has its wall at
// y = 2 + (n - 1 - k + 0.5) * 0.5.
Map RowWalls(const std::vector<int>& rows, int n) {
  std::vector<Segment> walls;
  for (int k : rows) {
    const double y = 2.0 + (n - 1 - k + 0.5) * 0.5;
    walls.push_back({{1.25, y}, {2.75, y}});
  }
  return Map(std::move(walls));
}

TEST_F(RosMapFiles, PngGreyReadsAsItsPgm) {
  // kP5's image as an 8-bit grey PNG, named .png, and named .pgm: the
  // file's first bytes tell its format, as map_server's image loaders do.
  const PngSpec grey = Png(4, 2, PNG_COLOR_TYPE_GRAY, 8, Rows({{0}, {254}}, 4));
  WritePng(::testing::TempDir() + "lrfcal_ros_grey.png", grey);
  WritePng(::testing::TempDir() + "lrfcal_ros_png_named.pgm", grey);
  EXPECT_TRUE(SameWalls(
      RowWalls({0}, 2),
      Load("lrfcal_ros_greypng.yaml", Yaml("lrfcal_ros_grey.png")), 1e-12));
  EXPECT_TRUE(SameWalls(
      RowWalls({0}, 2),
      Load("lrfcal_ros_pngnamed.yaml", Yaml("lrfcal_ros_png_named.pgm")),
      1e-12));
  // 1 bit a pixel: 0 is black.
  WritePng(::testing::TempDir() + "lrfcal_ros_1bit.png",
           Png(4, 2, PNG_COLOR_TYPE_GRAY, 1, Rows({{1}, {0}}, 4)));
  EXPECT_TRUE(SameWalls(
      RowWalls({1}, 2),
      Load("lrfcal_ros_1bit.yaml", Yaml("lrfcal_ros_1bit.png")), 1e-12));
}

TEST_F(RosMapFiles, PngColourIsTheMeanOfItsChannels) {
  // map_server averages red, green and blue: pure green has mean 85,
  // occupancy 170/255 = 0.667 > 0.65, a wall (its luminance, 150, would
  // make it 0.41, free); cyan's mean 170 gives 0.333; grey 60 gives 0.765.
  WritePng(::testing::TempDir() + "lrfcal_ros_rgb.png",
           Png(4, 3, PNG_COLOR_TYPE_RGB, 8,
               Rows({{0, 255, 0}, {0, 255, 255}, {60, 60, 60}}, 4)));
  EXPECT_TRUE(SameWalls(RowWalls({0, 2}, 3),
                        Load("lrfcal_ros_rgb.yaml", Yaml("lrfcal_ros_rgb.png")),
                        1e-12));
  // negate: 1 turns the occupancy to mean / 255: cyan (0.667) is the wall.
  std::string negated = Yaml("lrfcal_ros_rgb.png");
  negated.replace(negated.find("negate: 0"), 9, "negate: 1");
  EXPECT_TRUE(SameWalls(RowWalls({1}, 3),
                        Load("lrfcal_ros_rgbneg.yaml", negated), 1e-12));
}

TEST_F(RosMapFiles, PngAlphaAsMapServerHasIt) {
  // Rows: opaque black; opaque grey 60; transparent black; transparent
  // white. Trinary mode averages alpha in as a fourth channel (both
  // map_servers): opaque grey 60 has mean (3 * 60 + 255) / 4 = 108.75,
  // occupancy 0.574, no wall (as grey alone, 0.765, it is one); transparent
  // black has mean 0, a wall; transparent white 191.25, 0.25, free.
  const std::vector<std::vector<uint16_t>> rgba = {
      {0, 0, 0, 255}, {60, 60, 60, 255}, {0, 0, 0, 0}, {255, 255, 255, 0}};
  WritePng(::testing::TempDir() + "lrfcal_ros_rgba.png",
           Png(4, 4, PNG_COLOR_TYPE_RGBA, 8, Rows(rgba, 4)));
  EXPECT_TRUE(SameWalls(
      RowWalls({0, 2}, 4),
      Load("lrfcal_ros_rgba.yaml", Yaml("lrfcal_ros_rgba.png")), 1e-12));
  // Scale mode averages the colours alone, and a pixel not fully opaque is
  // unknown (nav2), never a wall: grey 60 is one, transparent black not.
  EXPECT_TRUE(SameWalls(RowWalls({0, 1}, 4),
                        Load("lrfcal_ros_rgbas.yaml",
                             Yaml("lrfcal_ros_rgba.png", "mode: scale\n")),
                        1e-12));
  // Grey and alpha: the grey is red, green and blue alike.
  WritePng(::testing::TempDir() + "lrfcal_ros_ga.png",
           Png(4, 4, PNG_COLOR_TYPE_GRAY_ALPHA, 8,
               Rows({{0, 255}, {60, 255}, {0, 0}, {255, 0}}, 4)));
  EXPECT_TRUE(SameWalls(RowWalls({0, 2}, 4),
                        Load("lrfcal_ros_ga.yaml", Yaml("lrfcal_ros_ga.png")),
                        1e-12));
  EXPECT_TRUE(SameWalls(
      RowWalls({0, 1}, 4),
      Load("lrfcal_ros_gas.yaml", Yaml("lrfcal_ros_ga.png", "mode: scale\n")),
      1e-12));
}

TEST_F(RosMapFiles, SixteenBitsKeepTheirPrecision) {
  // Occupied when 1 - v / 65535 > 0.65, v < 22937.25: 22937 is a wall,
  // 22938 not, though both are 0x59 (occupancy 0.651, a wall) in 8 bits.
  const std::vector<std::vector<uint16_t>> grey = {{22938}, {22937}};
  WritePng(::testing::TempDir() + "lrfcal_ros_16.png",
           Png(4, 2, PNG_COLOR_TYPE_GRAY, 16, Rows(grey, 4)));
  EXPECT_TRUE(SameWalls(RowWalls({1}, 2),
                        Load("lrfcal_ros_16.yaml", Yaml("lrfcal_ros_16.png")),
                        1e-12));
  WritePng(::testing::TempDir() + "lrfcal_ros_16rgb.png",
           Png(4, 2, PNG_COLOR_TYPE_RGB, 16,
               Rows({{22938, 22938, 22938}, {22937, 22937, 22937}}, 4)));
  EXPECT_TRUE(SameWalls(
      RowWalls({1}, 2),
      Load("lrfcal_ros_16rgb.yaml", Yaml("lrfcal_ros_16rgb.png")), 1e-12));
  // The same in a 16-bit PGM: P5, two bytes a sample, the high one first
  // (22938 = 0x599a, 22937 = 0x5999), and P2.
  std::string p5 = "P5 4 2 65535\n";
  for (int i = 0; i < 4; ++i) p5 += "\x59\x9a";
  for (int i = 0; i < 4; ++i) p5 += "\x59\x99";
  Write("lrfcal_ros_16.pgm", p5);
  EXPECT_TRUE(SameWalls(
      RowWalls({1}, 2),
      Load("lrfcal_ros_16pgm.yaml", Yaml("lrfcal_ros_16.pgm")), 1e-12));
  // A maximum of 1000: 1 - v / 1000 > 0.65 for v < 350.
  Write("lrfcal_ros_1000.pgm",
        "P2 4 2 1000\n351 351 351 351\n349 349 349 349\n");
  EXPECT_TRUE(SameWalls(
      RowWalls({1}, 2),
      Load("lrfcal_ros_1000.yaml", Yaml("lrfcal_ros_1000.pgm")), 1e-12));
}

TEST_F(RosMapFiles, PalettePngsReadTheirColoursAndInterlacedPngsTheirPlaces) {
  // Index 0 is white, 1 black: the colours count (ROS1's SDL_image gave
  // the index as the grey, index 0 as black).
  PngSpec palette = Png(4, 2, PNG_COLOR_TYPE_PALETTE, 8, Rows({{1}, {0}}, 4));
  palette.palette = {{255, 255, 255}, {0, 0, 0}};
  WritePng(::testing::TempDir() + "lrfcal_ros_pal.png", palette);
  EXPECT_TRUE(SameWalls(RowWalls({0}, 2),
                        Load("lrfcal_ros_pal.yaml", Yaml("lrfcal_ros_pal.png")),
                        1e-12));
  // A room 20 x 13 with a wall inside, Adam7-interlaced and not: the same
  // walls (the passes' pixels put back where they belong).
  const int w = 20, h = 13;
  std::vector<uint16_t> room(w * h, 255);
  for (int c = 0; c < w; ++c) room[c] = room[(h - 1) * w + c] = 0;
  for (int r = 0; r < h; ++r) room[r * w] = room[r * w + w - 1] = 0;
  for (int r = 3; r < h; ++r) room[r * w + 7] = 0;
  PngSpec plain = Png(w, h, PNG_COLOR_TYPE_GRAY, 8, room);
  PngSpec interlaced = plain;
  interlaced.interlaced = true;
  WritePng(::testing::TempDir() + "lrfcal_ros_plain.png", plain);
  WritePng(::testing::TempDir() + "lrfcal_ros_adam7.png", interlaced);
  const Map expected =
      Load("lrfcal_ros_plain.yaml", Yaml("lrfcal_ros_plain.png"));
  EXPECT_EQ(expected.segments().size(), 5u);
  EXPECT_TRUE(SameWalls(
      expected, Load("lrfcal_ros_adam7.yaml", Yaml("lrfcal_ros_adam7.png")),
      1e-12));
}

TEST_F(RosMapFiles, BadPngsNameTheFileAndTheProblem) {
  // A file named .png that is a PGM reads as one, as its first bytes say
  // (PngGreyReadsAsItsPgm has the converse); one that is neither (a GIF) is
  // refused.
  Write("lrfcal_ros_pgm_named.png", kP5);
  EXPECT_TRUE(SameWalls(
      RowWalls({0}, 2),
      Load("lrfcal_ros_pgmnamed.yaml", Yaml("lrfcal_ros_pgm_named.png")),
      1e-12));
  const std::string fake = Write("lrfcal_ros_fake.png", "GIF89a\x04\0\x02\0");
  EXPECT_TRUE(ThrowsInputError(
      [&] { Load("lrfcal_ros_fake.yaml", Yaml("lrfcal_ros_fake.png")); },
      {fake + ":1: not a PNG image: its first bytes are not the PNG "
              "signature"}));
  // A good PNG cut short, and one with a byte of its header changed.
  const std::string good = ::testing::TempDir() + "lrfcal_ros_good.png";
  WritePng(good, Png(4, 2, PNG_COLOR_TYPE_GRAY, 8, Rows({{0}, {254}}, 4)));
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)),
                          std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 40u);
  const std::string cut = Write("lrfcal_ros_cut.png", bytes.substr(0, 40));
  EXPECT_TRUE(ThrowsInputError(
      [&] { Load("lrfcal_ros_cut.yaml", Yaml("lrfcal_ros_cut.png")); },
      {cut + ": bad PNG image: the file ends inside the image: truncated?"}));
  std::string changed = bytes;
  changed[19] = '\x05';  // the IHDR's width, under its CRC
  const std::string crc = Write("lrfcal_ros_crc.png", changed);
  EXPECT_TRUE(ThrowsInputError(
      [&] { Load("lrfcal_ros_crc.yaml", Yaml("lrfcal_ros_crc.png")); },
      {crc + ": bad PNG image: IHDR: CRC error"}));
  // A header claiming more than 1e8 cells, or wider than 100,000.
  auto with_size = [&](uint32_t width, uint32_t height) {
    std::string png = bytes;
    for (int k = 0; k < 4; ++k) {
      png[16 + k] = static_cast<char>(width >> (24 - 8 * k));
      png[20 + k] = static_cast<char>(height >> (24 - 8 * k));
    }
    const uint32_t sum = static_cast<uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(png.data() + 12), 17));
    for (int k = 0; k < 4; ++k) {
      png[29 + k] = static_cast<char>(sum >> (24 - 8 * k));
    }
    return png;
  };
  const std::string huge =
      Write("lrfcal_ros_huge.png", with_size(100000, 100000));
  EXPECT_TRUE(ThrowsInputError(
      [&] { Load("lrfcal_ros_huge.yaml", Yaml("lrfcal_ros_huge.png")); },
      {huge + ": bad PNG image: 100000 x 100000 cells is more than 1e8"}));
  const std::string wide = Write("lrfcal_ros_wide.png", with_size(100001, 2));
  EXPECT_TRUE(ThrowsInputError(
      [&] { Load("lrfcal_ros_wide.yaml", Yaml("lrfcal_ros_wide.png")); },
      {wide + ": bad PNG image: Invalid IHDR data (Image width exceeds "
              "user limit in IHDR)"}));
}

// The real maps: map_server's own test maps (ROS1 navigation) and nav2's
// depot, copied byte for byte into tests/data/realfiles/ros (README there).
std::string RealFile(const std::string& name) {
  return std::string(LRFCAL_SOURCE_DIR) + "/tests/data/realfiles/ros/" + name;
}

Map LoadReal(const std::string& yaml, std::vector<std::string>* warnings) {
  std::ifstream in(RealFile(yaml));
  return ParseRosMap(in, RealFile(yaml), warnings);
}

// Where map_server's consumers put the centre of cell (i, j), column i and
// row j counted from the image's bottom row: origin.xy + R(yaw) ((i + 0.5)
// res, (j + 0.5) res), written out here, not through Pose2.
Eigen::Vector2d CellCentre(double x0, double y0, double yaw, double res, int i,
                           int j) {
  const double u = (i + 0.5) * res, v = (j + 0.5) * res;
  return {x0 + std::cos(yaw) * u - std::sin(yaw) * v,
          y0 + std::sin(yaw) * u + std::cos(yaw) * v};
}

// A run of cells from (column, image row) a to b, in an image 'rows' tall.
struct CellRun {
  int c0, r0, c1, r1;
};

Map WallsOfRuns(const std::vector<CellRun>& runs, double x0, double y0,
                double yaw, double res, int rows) {
  std::vector<Segment> walls;
  for (const CellRun& run : runs) {
    walls.push_back({CellCentre(x0, y0, yaw, res, run.c0, rows - 1 - run.r0),
                     CellCentre(x0, y0, yaw, res, run.c1, rows - 1 - run.r1)});
  }
  return Map(std::move(walls));
}

// The bounding box of the walls' ends.
Eigen::AlignedBox2d Extent(const Map& map) {
  Eigen::AlignedBox2d box;
  for (const Segment& s : map.segments()) {
    box.extend(s.a);
    box.extend(s.b);
  }
  return box;
}

TEST(RealRosMaps, Nav1TestmapRgbPngTurnedByPlusOneRadian) {
  // testmap.png, 10 x 10 RGB, black occupied (negate 0), read by hand (its
  // pixels decoded with Python's zlib): column 0 black but for the bottom
  // row; a block 2 wide at columns 6-7, image rows 1-4; two rows (7, 8)
  // black at columns 0-3 and 6-8. Walls: the column, the block's two
  // columns (a thick wall gives walls along it), the four row runs.
  std::vector<std::string> warnings;
  const Map map = LoadReal("testmap.yaml", &warnings);
  const double x0 = 2.0, y0 = 3.0, yaw = 1.0, res = 0.1;
  const Map expected = WallsOfRuns({{0, 0, 0, 8},
                                    {6, 1, 6, 4},
                                    {7, 1, 7, 4},
                                    {0, 7, 3, 7},
                                    {0, 8, 3, 8},
                                    {6, 7, 8, 7},
                                    {6, 8, 8, 8}},
                                   x0, y0, yaw, res, 10);
  EXPECT_TRUE(SameWalls(expected, map, 1e-12));
  EXPECT_EQ(map.segments().size(), 7u);
  EXPECT_NEAR(map.TotalLength(), 0.8 + 2 * 0.3 + 2 * 0.3 + 2 * 0.2, 1e-12);
  EXPECT_TRUE(warnings.empty());
  // One cell against map_server's formula: the column's bottom end is
  // cell (0, 1) (image row 8), at (2, 3) + R(1) (0.05, 0.15).
  const Eigen::Vector2d corner(
      2.0 + std::cos(1.0) * 0.05 - std::sin(1.0) * 0.15,
      3.0 + std::sin(1.0) * 0.05 + std::cos(1.0) * 0.15);
  bool found = false;
  for (const Segment& s : map.segments()) {
    found =
        found || (s.a - corner).norm() < 1e-12 || (s.b - corner).norm() < 1e-12;
  }
  EXPECT_TRUE(found) << corner.transpose();
  // The extent: the walls' ends are the cells' centres turned by 1 rad.
  const Eigen::AlignedBox2d box = Extent(map);
  const Eigen::AlignedBox2d want = Extent(expected);
  EXPECT_LT((box.min() - want.min()).norm(), 1e-12);
  EXPECT_LT((box.max() - want.max()).norm(), 1e-12);
}

TEST(RealRosMaps, Nav1Testmap2NegatedPngTurnedByMinusOneRadian) {
  // testmap2.png, 12 x 12 RGB, negate: 1 (white occupied, occupancy
  // mean / 255 > 0.5): a white border, a white row 9 at columns 2-9 (its
  // columns 2 and 9 also white in row 8: bumps of one cell, no walls), and
  // white cells alone at (2, 2) and (9, 2), skipped.
  std::vector<std::string> warnings;
  const Map map = LoadReal("testmap2.yaml", &warnings);
  const double x0 = -2.0, y0 = -3.0, yaw = -1.0, res = 0.1;
  const Map expected = WallsOfRuns({{0, 0, 11, 0},
                                    {0, 11, 11, 11},
                                    {0, 0, 0, 11},
                                    {11, 0, 11, 11},
                                    {2, 9, 9, 9}},
                                   x0, y0, yaw, res, 12);
  EXPECT_TRUE(SameWalls(expected, map, 1e-12));
  EXPECT_EQ(map.segments().size(), 5u);
  EXPECT_NEAR(map.TotalLength(), 4 * 1.1 + 0.7, 1e-12);
  EXPECT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings.at(0).find("2 isolated occupied cells skipped"),
            std::string::npos);
  // The bottom-left cell (0, 0) is at (-2, -3) + R(-1) (0.05, 0.05): one
  // end of the bottom wall and of the left one.
  const Eigen::Vector2d corner(
      -2.0 + std::cos(-1.0) * 0.05 - std::sin(-1.0) * 0.05,
      -3.0 + std::sin(-1.0) * 0.05 + std::cos(-1.0) * 0.05);
  int ends = 0;
  for (const Segment& s : map.segments()) {
    ends += (s.a - corner).norm() < 1e-12;
    ends += (s.b - corner).norm() < 1e-12;
  }
  EXPECT_EQ(ends, 2) << corner.transpose();
  // Its extent: the turned square's corners.
  const Eigen::AlignedBox2d box = Extent(map);
  const Eigen::AlignedBox2d want = Extent(expected);
  EXPECT_LT((box.min() - want.min()).norm(), 1e-12);
  EXPECT_LT((box.max() - want.max()).norm(), 1e-12);
}

TEST(RealRosMaps, Nav2DepotTrinaryPgm) {
  // nav2's depot: 604 x 307 P5, 5 cm cells, origin (-7.14, -7.83, 0),
  // trinary, free_thresh 0.25 (map_saver's unknown grey, 205, occupancy
  // 0.196, counts as free). Its pixels (counted with Python): 5947 black
  // (0, occupancy 1: walls), 8894 grey 205, 170587 white 254.
  std::vector<std::string> warnings;
  const Map map = LoadReal("depot.yaml", &warnings);
  // The count and length WallsFromGrid gives (as before this reader read
  // PNG; experiments/results/grid_sweep.md has the same 823 walls).
  EXPECT_EQ(map.segments().size(), 823u);
  EXPECT_NEAR(map.TotalLength(), 288.042, 1e-3);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("82 isolated occupied cells skipped"),
            std::string::npos);
  // The black cells' centres span x in [-7.115, 23.035], y in [-7.705,
  // 7.495] (Python): the walls' ends do too, a wall fitted through a
  // staircase reaching at most half a cell beyond.
  const Eigen::AlignedBox2d box = Extent(map);
  EXPECT_NEAR(box.min().x(), -7.115, 0.025);
  EXPECT_NEAR(box.max().x(), 23.035, 1e-9);
  EXPECT_NEAR(box.min().y(), -7.705, 1e-9);
  EXPECT_NEAR(box.max().y(), 7.495, 1e-9);
  // The longest runs of black (Python): image row 2 (j = 304), columns
  // 155-300, and column 602, image rows 6-219 (j = 300 down to 87): walls
  // through their end cells' centres.
  const double res = 0.05;
  auto at = [&](int i, int j) {
    return CellCentre(-7.14, -7.83, 0.0, res, i, j);
  };
  for (const Segment& known : {Segment{at(155, 304), at(300, 304)},
                               Segment{at(602, 87), at(602, 300)}}) {
    bool found = false;
    for (const Segment& s : map.segments()) {
      found =
          found ||
          ((s.a - known.a).norm() < 1e-9 && (s.b - known.b).norm() < 1e-9) ||
          ((s.a - known.b).norm() < 1e-9 && (s.b - known.a).norm() < 1e-9);
    }
    EXPECT_TRUE(found) << known.a.transpose() << " - " << known.b.transpose();
  }
}

}  // namespace
}  // namespace lrfcal
