#include "core/map_ros.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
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
        BadRosMap{"SixteenBit", "", "P5 4 2 65535\n", "image", 1,
                  "needs 16 bits"},
        BadRosMap{"NonNumericWidth", "", "P2\nfour 2 255\n", "image", 2,
                  "width 'four' is not a whole number"},
        BadRosMap{"ZeroHeight", "", "P2\n4 0 255\n", "image", 2,
                  "height 0 is outside [1, 100000]"},
        // A whole number beyond the limit (and an int): the limit is said.
        BadRosMap{"WidthBeyondAnInt", "", "P2\n2147483647 2 255\n", "image", 2,
                  "width 2147483647 is outside [1, 100000]"},
        BadRosMap{"MaxValueBeyond16Bits", "", "P2\n4 2 99999999999\n", "image",
                  2, "maximum grey value 99999999999 is outside [1, 255]"},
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
                  "[999999, 0, 0]\nnegate: 0\noccupied_thresh: "
                  "0.65\nfree_thresh: 0.2\n",
                  "P2 2 1 255 0 0\n", "image", 0, "beyond 1e6 m"}),
    [](const ::testing::TestParamInfo<BadRosMap>& info) {
      return std::string(info.param.name);
    });

TEST_F(RosMapFiles, MissingImageNamesTheImage) {
  const std::string yaml = Yaml("lrfcal_ros_none.pgm");
  EXPECT_TRUE(ThrowsInputError(
      [&] { Load("lrfcal_ros_none.yaml", yaml); },
      {::testing::TempDir() + "lrfcal_ros_none.pgm", "cannot open map image"}));
}

}  // namespace
}  // namespace lrfcal
