#include "core/internal/map_dxf.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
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

constexpr char kFile[] = "plan.dxf";

// A drawing with 'entities' (group lines) in its ENTITIES section and
// 'header' variables in its HEADER.
std::string Dxf(const std::string& entities, const std::string& header = "") {
  return "0\nSECTION\n2\nHEADER\n" + header +
         "0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" + entities +
         "0\nENDSEC\n0\nEOF\n";
}

std::string Line(const std::string& handle, double x1, double y1, double x2,
                 double y2, const std::string& layer = "0") {
  std::ostringstream out;
  out << "0\nLINE\n5\n"
      << handle << "\n8\n"
      << layer << "\n10\n"
      << x1 << "\n20\n"
      << y1 << "\n11\n"
      << x2 << "\n21\n"
      << y2 << "\n";
  return out.str();
}

Map Parse(const std::string& text, const DxfOptions& options = DxfOptions(),
          std::vector<std::string>* warnings = nullptr) {
  std::istringstream in(text);
  return ParseDxfMap(in, kFile, options, warnings);
}

// The 1-based line of the first line of 'text' equal to 'wanted'.
int LineOf(const std::string& text, const std::string& wanted) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line == wanted) return n;
  }
  return -1;
}

std::string At(const std::string& text, const std::string& wanted) {
  return std::string(kFile) + ":" + std::to_string(LineOf(text, wanted)) + ":";
}

Map Walls(std::vector<Segment> segments) { return Map(std::move(segments)); }

// How many of 'warnings' contain 'text'.
int CountWarnings(const std::vector<std::string>& warnings,
                  const std::string& text) {
  int n = 0;
  for (const std::string& w : warnings) n += w.find(text) != std::string::npos;
  return n;
}

// A drawing with 'blocks' (BLOCK ... ENDBLK each) in its BLOCKS section.
std::string DxfWithBlocks(const std::string& blocks,
                          const std::string& entities,
                          const std::string& header = "") {
  return "0\nSECTION\n2\nHEADER\n" + header +
         "0\nENDSEC\n0\nSECTION\n2\nBLOCKS\n" + blocks +
         "0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" + entities +
         "0\nENDSEC\n0\nEOF\n";
}

std::string Block(const std::string& name, const std::string& body,
                  double base_x = 0, double base_y = 0) {
  std::ostringstream out;
  out << "0\nBLOCK\n8\n0\n2\n"
      << name << "\n70\n0\n10\n"
      << base_x << "\n20\n"
      << base_y << "\n"
      << body << "0\nENDBLK\n";
  return out.str();
}

// An INSERT of 'name' at (x, y); 'more' adds groups (scale, rotation, ...).
std::string Insert(const std::string& handle, const std::string& name, double x,
                   double y, const std::string& more = "",
                   const std::string& layer = "0") {
  std::ostringstream out;
  out << "0\nINSERT\n5\n"
      << handle << "\n8\n"
      << layer << "\n2\n"
      << name << "\n10\n"
      << x << "\n20\n"
      << y << "\n"
      << more;
  return out.str();
}

TEST(ParseDxfMap, ReadsLinesWithTheirHandles) {
  std::vector<std::string> warnings;
  const Map map = Parse(Dxf(Line("1A", 0, 0, 4, 0) + Line("1B", 4, 0, 4, 3)),
                        DxfOptions(), &warnings);
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {4, 0}}, {{4, 0}, {4, 3}}}), map, 0));
  EXPECT_TRUE(warnings.empty());
}

TEST(ParseDxfMap, AcceptsIndentedCodesCrlfCommentsAndNoHandles) {
  const std::string text =
      "999\r\nwritten by hand\r\n  0\r\nSECTION\r\n  2\r\nENTITIES\r\n"
      "  0\r\nLINE\r\n  8\r\nWALLS\r\n 10\r\n1.5\r\n 20\r\n-2\r\n 30\r\n0\r\n"
      " 11\r\n1.5\r\n 21\r\n2e0\r\n  0\r\nENDSEC\r\n  0\r\nEOF\r\n";
  EXPECT_TRUE(SameWalls(Walls({{{1.5, -2}, {1.5, 2}}}), Parse(text), 0));
}

TEST(ParseDxfMap, IgnoresAByteOrderMarkAndATrailingCtrlZ) {
  const std::string text = "\xEF\xBB\xBF" + Dxf(Line("1", 0, 0, 1, 0)) + "\x1a";
  EXPECT_EQ(Parse(text).segments().size(), 1u);
}

TEST(ParseDxfMap, LwPolylineHonoursTheClosedFlag) {
  const std::string vertices = "10\n0\n20\n0\n10\n2\n20\n0\n10\n2\n20\n1\n";
  const Map open =
      Parse(Dxf("0\nLWPOLYLINE\n5\n2A\n90\n3\n70\n0\n" + vertices));
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {2, 0}}, {{2, 0}, {2, 1}}}), open, 0));
  const Map closed =
      Parse(Dxf("0\nLWPOLYLINE\n5\n2A\n90\n3\n70\n1\n" + vertices));
  EXPECT_TRUE(
      SameWalls(Walls({{{0, 0}, {2, 0}}, {{2, 0}, {2, 1}}, {{2, 1}, {0, 0}}}),
                closed, 0));
  // Other flag bits (128: linetype generation) do not open it.
  EXPECT_EQ(Parse(Dxf("0\nLWPOLYLINE\n90\n3\n70\n129\n" + vertices))
                .segments()
                .size(),
            3u);
}

TEST(ParseDxfMap, PolylineReadsItsVerticesUntilSeqend) {
  const std::string polyline =
      "0\nPOLYLINE\n5\n3C\n66\n1\n70\n1\n"
      "0\nVERTEX\n10\n0\n20\n0\n0\nVERTEX\n10\n3\n20\n0\n"
      "0\nVERTEX\n10\n3\n20\n2\n0\nSEQEND\n";
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {3, 0}},
                               {{3, 0}, {3, 2}},
                               {{3, 2}, {0, 0}},
                               {{5, 5}, {6, 6}}}),
                        Parse(Dxf(polyline + Line("1", 5, 5, 6, 6))), 0));
  // A spline-fit polyline's control points (vertex flag 16) are skipped.
  const Map fitted = Parse(
      Dxf("0\nPOLYLINE\n70\n4\n0\nVERTEX\n10\n9\n20\n9\n70\n16\n"
          "0\nVERTEX\n10\n0\n20\n0\n70\n8\n0\nVERTEX\n10\n1\n20\n0\n70\n8\n"
          "0\nSEQEND\n"));
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {1, 0}}}), fitted, 0));
}

// Every vertex of 'map' lies on the circle about 'center' of 'radius',
// every chord strays at most 'tolerance' from it, and the wall's normal
// along each chord is the circle's, radial (Map::NormalAt), not the chord's.
void ExpectChordsOfCircle(const Map& map, const Eigen::Vector2d& center,
                          double radius, double tolerance) {
  ASSERT_TRUE(map.has_curves());
  for (size_t i = 0; i < map.segments().size(); ++i) {
    const Segment& s = map.segments()[i];
    EXPECT_NEAR((s.a - center).norm(), radius, 1e-9);
    EXPECT_NEAR((s.b - center).norm(), radius, 1e-9);
    const double sagitta = radius - (0.5 * (s.a + s.b) - center).norm();
    EXPECT_LE(sagitta, tolerance + 1e-12);
    for (double t : {0.0, 0.37, 1.0}) {
      const Eigen::Vector2d radial =
          (s.a + t * (s.b - s.a) - center).normalized();
      EXPECT_NEAR(std::abs(map.NormalAt(static_cast<int>(i), t).dot(radial)),
                  1.0, 1e-9)
          << "chord " << i << " at " << t;
    }
  }
}

TEST(ParseDxfMap, StraightWallsBesideACurveKeepTheirOwnNormal) {
  // A LINE before and after an ARC: the map has curves, but a line's normal
  // is its own at any t.
  const Map map =
      Parse(Dxf(Line("1", 0, 0, 4, 0) +
                "0\nARC\n5\n2\n10\n0\n20\n0\n40\n3\n50\n0\n51\n90\n" +
                Line("3", 0, 0, 0, 4)));
  ASSERT_TRUE(map.has_curves());
  const int last = static_cast<int>(map.segments().size()) - 1;
  for (double t : {0.0, 0.5, 1.0}) {
    EXPECT_NEAR(std::abs(map.NormalAt(0, t).y()), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(map.NormalAt(last, t).x()), 1.0, 1e-12);
  }
  // A map of lines only carries no tangents.
  EXPECT_FALSE(Parse(Dxf(Line("1", 0, 0, 4, 0))).has_curves());
}

TEST(ParseDxfMap, AMirroredInsertsCircleKeepsItsRadialNormals) {
  // Mirrored in x and stretched 2x uniformly: still a circle, of radius 2
  // about (10 - 2, 5).
  const Map map =
      Parse(DxfWithBlocks(Block("RING", "0\nCIRCLE\n10\n1\n20\n0\n40\n1\n"),
                          Insert("9", "RING", 10, 5, "41\n-2\n42\n2\n")));
  ExpectChordsOfCircle(map, {8, 5}, 2, 0.01 + 1e-9);
}

TEST(ParseDxfMap, ArcBecomesChordsWithinTheTolerance) {
  const std::string arc = "0\nARC\n5\n4D\n10\n1\n20\n2\n40\n3\n50\n0\n51\n90\n";
  DxfOptions options;
  const Map map = Parse(Dxf(arc), options);
  ExpectChordsOfCircle(map, {1, 2}, 3, options.chord_tolerance_m);
  // The fewest chords that keep the tolerance: 2 acos(1 - 0.01 / 3) per
  // chord, over a quarter turn.
  const int n =
      static_cast<int>(std::ceil(0.5 * M_PI / (2 * std::acos(1 - 0.01 / 3.0))));
  EXPECT_EQ(map.segments().size(), static_cast<size_t>(n));
  EXPECT_NEAR((map.segments().front().a - Eigen::Vector2d(4, 2)).norm(), 0,
              1e-12);
  EXPECT_NEAR((map.segments().back().b - Eigen::Vector2d(1, 5)).norm(), 0,
              1e-12);
  // A coarser tolerance, fewer chords.
  options.chord_tolerance_m = 0.1;
  const Map coarse = Parse(Dxf(arc), options);
  EXPECT_LT(coarse.segments().size(), map.segments().size());
  ExpectChordsOfCircle(coarse, {1, 2}, 3, 0.1);
  // From 350 to 10 degrees is 20 degrees through 0, not 340.
  const Map wrap =
      Parse(Dxf("0\nARC\n10\n0\n20\n0\n40\n1\n50\n350\n51\n10\n"), options);
  for (const Segment& s : wrap.segments()) EXPECT_GT(s.a.x(), 0.98);
}

TEST(ParseDxfMap, CircleIsAClosedRingOfChords) {
  const Map map = Parse(Dxf("0\nCIRCLE\n5\n77\n10\n-1\n20\n1\n40\n0.5\n"));
  ExpectChordsOfCircle(map, {-1, 1}, 0.5, 0.01);
  EXPECT_NEAR((map.segments().front().a - map.segments().back().b).norm(), 0,
              1e-12);
  // A circle smaller than the tolerance is still a triangle, not a point.
  EXPECT_EQ(
      Parse(Dxf("0\nCIRCLE\n10\n0\n20\n0\n40\n0.001\n")).segments().size(), 3u);
}

TEST(ParseDxfMap, BulgedEdgeIsAnArc) {
  // Bulge 1 is a half turn counter-clockwise: from (0, 0) to (2, 0) about
  // (1, 0), passing below.
  const Map map = Parse(
      Dxf("0\nLWPOLYLINE\n90\n2\n70\n0\n10\n0\n20\n0\n42\n1\n10\n2\n20\n0\n"));
  ASSERT_GT(map.segments().size(), 2u);
  ExpectChordsOfCircle(map, {1, 0}, 1, 0.01);
  for (const Segment& s : map.segments()) EXPECT_LE(s.b.y(), 1e-12);
  EXPECT_EQ(map.segments().back().b, Eigen::Vector2d(2, 0));
  // Negative bulge: clockwise, passing above.
  const Map above = Parse(
      Dxf("0\nLWPOLYLINE\n90\n2\n10\n0\n20\n0\n42\n-0.5\n10\n2\n20\n0\n"));
  for (const Segment& s : above.segments()) EXPECT_GE(s.b.y(), -1e-12);
}

TEST(ParseDxfMap, EllipseIsChordsOnTheCurve) {
  // Centre (1, 2), major axis (3, 0), ratio 0.5: x = 1 + 3 cos t,
  // y = 2 + 1.5 sin t; perimeter 14.53261 (Ramanujan's formula, exact to
  // 1e-5 at this ratio).
  const std::string full =
      "0\nELLIPSE\n5\nE1\n10\n1\n20\n2\n11\n3\n21\n0\n40\n0.5\n";
  DxfOptions options;
  options.chord_tolerance_m = 0.001;
  const Map map = Parse(Dxf(full), options);
  for (const Segment& s : map.segments()) {
    for (const Eigen::Vector2d& p : {s.a, s.b}) {
      EXPECT_NEAR(std::pow((p.x() - 1) / 3, 2) + std::pow((p.y() - 2) / 1.5, 2),
                  1.0, 1e-12);
    }
  }
  EXPECT_NEAR(map.TotalLength(), 14.53261, 0.003);
  EXPECT_NEAR(map.bounds().min.x(), -2, 1e-12);
  EXPECT_NEAR(map.bounds().max.x(), 4, 1e-12);
  EXPECT_NEAR(map.bounds().min.y(), 0.5, 0.001);  // the chord tolerance
  EXPECT_NEAR(map.bounds().max.y(), 3.5, 0.001);

  // Half of it, parameters 0 to pi: above the centre seen from +z, below
  // it from -z (the minor axis is the extrusion cross the major).
  const std::string half =
      "0\nELLIPSE\n5\nE2\n10\n1\n20\n2\n11\n3\n21\n0\n"
      "40\n0.5\n41\n0\n42\n3.14159265358979\n";
  const Map up = Parse(Dxf(half));
  EXPECT_NEAR(up.bounds().min.y(), 2, 1e-9);
  EXPECT_NEAR(up.bounds().max.y(), 3.5, 0.01);
  const Map down = Parse(Dxf(half + "230\n-1\n"));
  EXPECT_NEAR(down.bounds().min.y(), 0.5, 0.01);
  EXPECT_NEAR(down.bounds().max.y(), 2, 1e-9);
}

// The rational quadratic with control points (1, 0), (1, 1), (0, 1) and
// weights 1, sqrt(2)/2, 1 is exactly the quarter of the unit circle: a
// SPLINE's groups after its type and handle, the control points at heights
// 'z'.
std::string QuarterCircleSplineGroups(const std::array<const char*, 3>& z) {
  return std::string("70\n12\n71\n2\n72\n6\n73\n3\n") +
         "40\n0\n40\n0\n40\n0\n40\n1\n40\n1\n40\n1\n" +
         "41\n1\n41\n0.70710678118654752\n41\n1\n" + "10\n1\n20\n0\n30\n" +
         z[0] + "\n10\n1\n20\n1\n30\n" + z[1] + "\n10\n0\n20\n1\n30\n" + z[2] +
         "\n";
}

// Chords of that quarter within 'tolerance' (DxfOptions::chord_tolerance_m).
void ExpectQuarterOfUnitCircle(const Map& map, double tolerance) {
  EXPECT_GE(map.segments().size(), 8u);
  for (const Segment& s : map.segments()) {
    EXPECT_NEAR(s.a.norm(), 1.0, 1e-12);
    EXPECT_NEAR(s.b.norm(), 1.0, 1e-12);
  }
  // On the circle, within the tolerance, and normal to it (radial).
  ExpectChordsOfCircle(map, {0, 0}, 1.0, tolerance);
  EXPECT_NEAR(map.TotalLength(), M_PI / 2, tolerance);
  EXPECT_NEAR(map.bounds().min.x(), 0, 1e-12);
  EXPECT_NEAR(map.bounds().max.y(), 1, 1e-12);
}

TEST(ParseDxfMap, SplineIsChordsOnTheCurve) {
  DxfOptions options;
  options.chord_tolerance_m = 0.001;
  ExpectQuarterOfUnitCircle(
      Parse(Dxf("0\nSPLINE\n5\nS1\n" +
                QuarterCircleSplineGroups({"0", "0", "0"})),
            options),
      0.001);

  // Degree 1: the control polygon itself, in order, end to end.
  const std::string polygon =
      "0\nSPLINE\n5\nS2\n71\n1\n40\n0\n40\n0\n40\n1\n40\n2\n40\n2\n"
      "10\n0\n20\n0\n10\n1\n20\n1\n10\n2\n20\n0\n";
  const Map line = Parse(Dxf(polygon));
  EXPECT_NEAR(line.TotalLength(), 2 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(line.bounds().max.y(), 1, 1e-12);
  EXPECT_NEAR(line.bounds().max.x(), 2, 1e-12);
}

TEST(ParseDxfMap, HelixIsItsSplineProjectedToThePlan) {
  // The quarter circle as a helix's curve, rising (z 0, 0.5, 1), and the
  // AcDbHelix groups after it (axis base point, start point, axis, radius,
  // turns, turn height), whose 10, 20, 40 and 41 must not be taken for
  // control points, knots or weights.
  const std::string helix =
      "0\nHELIX\n5\nH1\n100\nAcDbEntity\n8\n0\n100\nAcDbSpline\n" +
      QuarterCircleSplineGroups({"0", "0.5", "1"}) +
      "100\nAcDbHelix\n90\n31\n91\n105\n10\n5\n20\n5\n30\n0\n11\n6\n21\n5\n"
      "31\n0\n12\n0\n22\n0\n32\n1\n40\n99\n41\n7\n42\n0.5\n290\n1\n280\n1\n";
  DxfOptions options;
  options.chord_tolerance_m = 0.001;
  ExpectQuarterOfUnitCircle(Parse(Dxf(helix), options), 0.001);
}

TEST(ParseDxfMap, MirroredExtrusionFlipsX) {
  // Extrusion (0, 0, -1): object x is world -x. The arc about object (1, 0)
  // from 0 to 90 degrees runs in the world from (-2, 0) to (-1, 1).
  const Map map = Parse(Dxf(
      "0\nARC\n10\n1\n20\n0\n40\n1\n210\n0\n220\n0\n230\n-1\n50\n0\n51\n90\n"));
  ExpectChordsOfCircle(map, {-1, 0}, 1, 0.01);
  EXPECT_NEAR((map.segments().front().a - Eigen::Vector2d(-2, 0)).norm(), 0,
              1e-12);
  EXPECT_NEAR((map.segments().back().b - Eigen::Vector2d(-1, 1)).norm(), 0,
              1e-12);
  // A LINE is always in world coordinates.
  EXPECT_TRUE(SameWalls(
      Walls({{{1, 0}, {2, 0}}}),
      Parse(Dxf("0\nLINE\n10\n1\n20\n0\n11\n2\n21\n0\n230\n-1\n")), 0));
}

TEST(ParseDxfMap, UnitsFromInsunitsOrTheOptions) {
  const std::string line = Line("1", 0, 0, 1000, 0);
  EXPECT_DOUBLE_EQ(Parse(Dxf(line)).TotalLength(), 1000.0);  // metres
  EXPECT_DOUBLE_EQ(Parse(Dxf(line, "9\n$INSUNITS\n70\n4\n")).TotalLength(),
                   1.0);  // millimetres
  EXPECT_DOUBLE_EQ(Parse(Dxf(line, "9\n$INSUNITS\n70\n1\n")).TotalLength(),
                   25.4);  // inches
  EXPECT_DOUBLE_EQ(Parse(Dxf(line, "9\n$INSUNITS\n70\n0\n")).TotalLength(),
                   1000.0);  // unitless: metres
  DxfOptions options;
  options.unit_m = 0.01;  // overrides $INSUNITS
  EXPECT_DOUBLE_EQ(
      Parse(Dxf(line, "9\n$INSUNITS\n70\n4\n"), options).TotalLength(), 10.0);
  // Radii scale too.
  const Map circle =
      Parse(Dxf("0\nCIRCLE\n10\n0\n20\n0\n40\n500\n", "9\n$INSUNITS\n70\n4\n"));
  ExpectChordsOfCircle(circle, {0, 0}, 0.5, 0.01);
}

TEST(ParseDxfMap, ImplausibleSpanWarnsNamingTheUnitsOverride) {
  // 50 m of walls drawn in metres, but $INSUNITS says mm: 5 cm.
  const std::string line = Line("1", 0, 0, 50, 0) + Line("2", 0, 0, 0, 20);
  std::vector<std::string> warnings;
  EXPECT_DOUBLE_EQ(
      Parse(Dxf(line, "9\n$INSUNITS\n70\n4\n"), DxfOptions(), &warnings)
          .TotalLength(),
      0.07);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("span 0.05 m by 0.02 m, outside the 1 m to 10 km"),
            std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("in mm units ($INSUNITS 4)"), std::string::npos);
  EXPECT_NE(
      warnings[0].find("It would span (in): m 50 m, in 1.27 m, ft 15.2 m."),
      std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("--map_units=m|mm|cm|in|ft"), std::string::npos);

  // 50,000 units without $INSUNITS (metres): 50 km, a plan in mm.
  warnings.clear();
  Parse(Dxf(Line("1", 0, 0, 50000, 0)), DxfOptions(), &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no $INSUNITS, so metres"), std::string::npos);
  EXPECT_NE(
      warnings[0].find("It would span (in): mm 50 m, cm 500 m, in 1.27e+03 m."),
      std::string::npos)
      << warnings[0];

  // The override: said, once, and then plausible.
  warnings.clear();
  DxfOptions metres;
  ASSERT_TRUE(ParseUnitName("m", &metres.unit_m));
  EXPECT_DOUBLE_EQ(Parse(Dxf(line, "9\n$INSUNITS\n70\n4\n"), metres, &warnings)
                       .TotalLength(),
                   70.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("the units given (m) override $INSUNITS 4 (mm)"),
            std::string::npos)
      << warnings[0];
}

TEST(ParseUnitName, NamesTheUnitsAUserGives) {
  double m = 0.0;
  EXPECT_TRUE(ParseUnitName("mm", &m));
  EXPECT_EQ(m, 1e-3);
  EXPECT_TRUE(ParseUnitName("cm", &m));
  EXPECT_EQ(m, 1e-2);
  EXPECT_TRUE(ParseUnitName("in", &m));
  EXPECT_EQ(m, 0.0254);
  EXPECT_TRUE(ParseUnitName("ft", &m));
  EXPECT_EQ(m, 0.3048);
  EXPECT_FALSE(ParseUnitName("MM", &m));
  EXPECT_FALSE(ParseUnitName("inch", &m));
}

TEST(ParseDxfMap, LayersFilterIgnoringCase) {
  const std::string text =
      Dxf(Line("1", 0, 0, 1, 0, "Walls") + Line("2", 0, 1, 1, 1, "FURNITURE") +
          "0\nMESH\n5\n3\n8\nfurniture\n");
  DxfOptions options;
  options.layers = {"WALLS"};
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {1, 0}}}), Parse(text, options), 0));
  // Without the filter the MESH on FURNITURE is in the way.
  EXPECT_TRUE(ThrowsInputError([&] { Parse(text); }, {At(text, "MESH"),
                                                      "MESH 3: on layer "
                                                      "'furniture' cannot be "
                                                      "read as walls"}));
  options.layers = {"walls", "doors"};
  EXPECT_TRUE(ThrowsInputError(
      [&] { Parse(text, options); },
      {"plan.dxf: layer 'doors' is not in the drawing (layers: FURNITURE, "
       "WALLS)"}));
  // Nothing on the selected layers.
  const std::string labels = Dxf(Line("1", 0, 0, 1, 0, "WALLS") +
                                 "0\nTEXT\n8\nLABELS\n10\n0\n20\n0\n1\nx\n");
  options.layers = {"labels"};
  EXPECT_TRUE(ThrowsInputError([&] { Parse(labels, options); },
                               {"map has no walls on the selected layers"}));
}

TEST(ParseDxfMap, ListsTheLayersWithTheirEntitiesWhenNoneIsChosen) {
  // Two LINEs on WALLS, a TEXT on NOTES, and a block of one LINE on layer 0
  // inserted twice on DOORS: drawn on DOORS.
  const std::string text = DxfWithBlocks(
      Block("D", Line("B1", 0, 0, 1, 0)),
      Line("1", 0, 0, 5, 0, "WALLS") + Line("2", 5, 0, 5, 4, "WALLS") +
          "0\nTEXT\n8\nNOTES\n1\nroom\n" +
          Insert("I1", "D", 1, 1, "", "DOORS") +
          Insert("I2", "D", 3, 1, "", "DOORS"));
  std::vector<std::string> warnings;
  Parse(text, DxfOptions(), &warnings);
  ASSERT_EQ(warnings.size(), 2u);  // the TEXT skipped, and the layers
  EXPECT_EQ(warnings[1],
            "plan.dxf: every layer was read; the layers (entities): DOORS "
            "(2), NOTES (1), WALLS (2). Choose the walls' with "
            "--dxf_layers=A,B (DxfOptions::layers)");
  DxfOptions walls;
  walls.layers = {"WALLS"};
  warnings.clear();
  Parse(text, walls, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST(ParseDxfMap, SkipsAnnotationAndPaperSpaceWithWarnings) {
  std::vector<std::string> warnings;
  const Map map =
      Parse(Dxf(Line("1", 0, 0, 1, 0) + "0\nTEXT\n10\n0\n20\n0\n1\nRoom\n" +
                "0\nTEXT\n10\n0\n20\n0\n1\nHall\n" + "0\nDIMENSION\n70\n0\n" +
                "0\nLINE\n67\n1\n10\n0\n20\n0\n11\n9\n21\n9\n"),
            DxfOptions(), &warnings);
  EXPECT_EQ(map.segments().size(), 1u);
  EXPECT_EQ(warnings, (std::vector<std::string>{
                          "plan.dxf: skipped 1 DIMENSION entity (not walls)",
                          "plan.dxf: skipped 2 TEXT entities (not walls)",
                          "plan.dxf: skipped 1 paper-space entity (not walls)",
                      }));
}

// An entity drawn in a plane tilted from the plan (a ramp, a roof: its
// extrusion neither +z nor -z) outlines no wall: skipped with a warning, and
// the plan's walls are read (ezdxf's POLI-ALL210 was refused whole for one).
TEST(ParseDxfMap, SkipsEntitiesInTiltedPlanesWithAWarning) {
  const std::string tilted =
      "0\nCIRCLE\n10\n0\n20\n0\n40\n1\n210\n1\n230\n0\n"
      "0\nPOLYLINE\n66\n1\n70\n0\n210\n0\n220\n0.6\n230\n0.8\n"
      "0\nVERTEX\n10\n0\n20\n0\n0\nVERTEX\n10\n1\n20\n0\n0\nSEQEND\n";
  std::vector<std::string> warnings;
  EXPECT_TRUE(SameWalls(
      Walls({{{0, 0}, {4, 0}}}),
      Parse(Dxf(Line("L1", 0, 0, 4, 0) + tilted), DxfOptions(), &warnings),
      1e-12));
  EXPECT_EQ(CountWarnings(warnings, "skipped 2 out-of-plan (tilted) entities"),
            1);
  // Nothing in the plan: no walls, said as such.
  EXPECT_TRUE(ThrowsInputError([&] { Parse(Dxf(tilted)); }, {"no walls"}));
}

// A 3DFACE as a plan view draws it: its visible edges projected to the
// plan. A vertical face (a wall's face in a 3D model) is one wall; the
// edges a flag hides (group 70 bit k-1 hides edge k) are not drawn.
TEST(ParseDxfMap, ThreeDFaceIsItsVisibleEdgesInThePlan) {
  auto face = [](const std::string& handle, const std::string& corners,
                 int hidden) {
    return "0\n3DFACE\n5\n" + handle + "\n8\nWALLS\n" + corners + "70\n" +
           std::to_string(hidden) + "\n";
  };
  // From (0,0) to (4,0), 0 to 3 m high: its four edges project onto one
  // segment, and two are seen end on.
  const std::string vertical = face(
      "F1",
      "10\n0\n20\n0\n30\n0\n11\n4\n21\n0\n31\n0\n12\n4\n22\n0\n32\n3\n13\n0\n"
      "23\n0\n33\n3\n",
      0);
  std::vector<std::string> warnings;
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {4, 0}}}),
                        Parse(Dxf(vertical), DxfOptions(), &warnings), 1e-12));
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  // A horizontal square with edge 2 hidden (flag 2): three walls.
  const std::string flat = face(
      "F2",
      "10\n0\n20\n0\n30\n0\n11\n2\n21\n0\n31\n0\n12\n2\n22\n2\n32\n0\n13\n0\n"
      "23\n2\n33\n0\n",
      2);
  EXPECT_TRUE(
      SameWalls(Walls({{{0, 0}, {2, 0}}, {{2, 2}, {0, 2}}, {{0, 2}, {0, 0}}}),
                Parse(Dxf(flat)), 1e-12));
}

// An MLINE is its elements' lines, each offset along its vertices' miters;
// the dashes its parameters list are drawn, the cuts between them (a door
// MLEDIT cut into a wall) are not. Here a wall 1 m thick turning a corner,
// its outer line cut from 4 to 5 m.
TEST(ParseDxfMap, MlineIsItsElementsLinesWithTheirCuts) {
  auto vertex = [](const std::string& xy, const std::string& miter,
                   const std::string& outer, const std::string& inner) {
    return "11\n" + xy + "\n12\n1\n22\n0\n32\n0\n13\n" + miter + "\n" + outer +
           "75\n0\n" + inner + "75\n0\n";
  };
  // Parameters: "74\nN\n" and N 41s.
  auto params = [](std::initializer_list<const char*> values) {
    std::string text = "74\n" + std::to_string(values.size()) + "\n";
    for (const char* v : values) text += std::string("41\n") + v + "\n";
    return text;
  };
  const std::string mline =
      "0\nMLINE\n5\nM1\n100\nAcDbEntity\n8\nWALLS\n100\nAcDbMline\n2\nSTANDARD"
      "\n"
      "40\n1\n70\n0\n71\n1\n72\n3\n73\n2\n10\n0\n20\n0\n30\n0\n" +
      vertex("0\n21\n0\n31\n0", "0\n23\n1\n33\n0", params({"0", "0", "4", "5"}),
             params({"1", "0"})) +
      vertex("10\n21\n0\n31\n0",
             "-0.70710678118654752\n23\n0.70710678118654752\n33\n0",
             params({"0", "0"}), params({"1.4142135623730951", "0"})) +
      vertex("10\n21\n10\n31\n0", "-1\n23\n0\n33\n0", params({"0", "0"}),
             params({"1", "0"}));
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {4, 0}},
                               {{5, 0}, {10, 0}},
                               {{0, 1}, {9, 1}},
                               {{10, 0}, {10, 10}},
                               {{9, 1}, {9, 10}}}),
                        Parse(Dxf(mline)), 1e-9));
  // A vertex that lists fewer elements than the style has.
  const std::string short_vertex =
      "0\nMLINE\n5\nM2\n100\nAcDbMline\n71\n1\n72\n2\n73\n2\n" +
      vertex("0\n21\n0\n31\n0", "0\n23\n1\n33\n0", params({"0"}),
             params({"1"})) +
      "11\n5\n21\n0\n13\n0\n23\n1\n" + params({"0"}) + "75\n0\n";
  EXPECT_TRUE(ThrowsInputError(
      [&] { Parse(Dxf(short_vertex)); },
      {"MLINE M2: vertex with 1 element parameter lists, not the style's 2 "
       "(group 73)"}));
}

// A SOLID or TRACE (a wall drawn filled) is its outline. Its corners are
// listed 1, 2, 3, 4 but drawn 1, 2, 4, 3: the square below is listed in a
// "Z", and read in the "Z" order it would be a bow tie. Without a fourth
// corner it is a triangle; mirrored by its extrusion, x is -x.
TEST(ParseDxfMap, SolidAndTraceAreTheirOutline) {
  const Map square = Walls(
      {{{0, 0}, {2, 0}}, {{2, 0}, {2, 1}}, {{2, 1}, {0, 1}}, {{0, 1}, {0, 0}}});
  for (const std::string type : {"SOLID", "TRACE"}) {
    EXPECT_TRUE(SameWalls(
        square,
        Parse(Dxf("0\n" + type +
                  "\n5\nS1\n10\n0\n20\n0\n11\n2\n21\n0\n12\n0\n22\n1\n13\n2\n"
                  "23\n1\n")),
        1e-12))
        << type;
  }
  EXPECT_TRUE(SameWalls(
      Walls({{{0, 0}, {2, 0}}, {{2, 0}, {0, 1}}, {{0, 1}, {0, 0}}}),
      Parse(Dxf("0\nSOLID\n10\n0\n20\n0\n11\n2\n21\n0\n12\n0\n22\n1\n")),
      1e-12));
  EXPECT_TRUE(
      SameWalls(Walls({{{0, 0}, {-2, 0}}, {{-2, 0}, {0, 1}}, {{0, 1}, {0, 0}}}),
                Parse(Dxf("0\nSOLID\n10\n0\n20\n0\n11\n2\n21\n0\n12\n0\n22\n1\n"
                          "210\n0\n220\n0\n230\n-1\n")),
                1e-12));
  EXPECT_TRUE(ThrowsInputError(
      [&] { Parse(Dxf("0\nTRACE\n5\nT9\n10\n0\n20\n0\n11\n2\n")); },
      {"TRACE T9: missing corner 2 y (group 21)"}));
}

TEST(ParseDxfMap, ZeroLengthAndDuplicateWallsAreWarnedByEntity) {
  const std::string text = Dxf(Line("1A", 0, 0, 1, 0) + Line("1B", 2, 2, 2, 2) +
                               Line("1C", 1, 0, 0, 0));
  std::vector<std::string> warnings;
  EXPECT_EQ(Parse(text, DxfOptions(), &warnings).segments().size(), 1u);
  ASSERT_EQ(warnings.size(), 2u);
  // Named by the line of the entity's type, and its handle.
  auto where = [&](const std::string& handle) {
    return std::string(kFile) + ":" + std::to_string(LineOf(text, handle) - 2) +
           ": LINE " + handle;
  };
  EXPECT_EQ(warnings[0], where("1B") + ": zero-length wall skipped");
  EXPECT_EQ(warnings[1], where("1C") + ": duplicate wall skipped");
}

TEST(ParseDxfMap, SkipsOtherSectionsAndTheirEntities) {
  // A BLOCKS section's entities are drawn only through INSERT.
  const std::string text =
      "0\nSECTION\n2\nBLOCKS\n0\nBLOCK\n2\nDOOR\n" + Line("9", 5, 5, 9, 9) +
      "0\nENDBLK\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" +
      Line("1", 0, 0, 1, 0) +
      "0\nENDSEC\n0\nSECTION\n2\nOBJECTS\n0\nDICTIONARY\n0\nENDSEC\n0\nEOF\n";
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {1, 0}}}), Parse(text), 0));
}

TEST(ParseDxfMapInsert, PlacesTheBlockScaledAndRotatedAboutItsBase) {
  // Block point p lands at insertion + R(90) * diag(2, 3) * (p - base).
  const std::string blocks =
      Block("Door", Line("B1", 1, 1, 2, 1) + Line("B2", 1, 1, 1, 2), 1, 1);
  const Map map = Parse(
      DxfWithBlocks(blocks, Insert("I1", "DOOR", 10, 20,
                                   "41\n2\n42\n3\n50\n90\n")));  // any case
  EXPECT_TRUE(SameWalls(Walls({{{10, 20}, {10, 22}}, {{10, 20}, {7, 20}}}), map,
                        1e-12));
}

TEST(ParseDxfMapInsert, MirroringByScaleOrExtrusion) {
  const std::string blocks = Block("B", Line("B1", 1, 0, 2, 1));
  // x scale -1, y scale -1, and extrusion -z (the insert's x mirrored,
  // insertion point included).
  const Map map =
      Parse(DxfWithBlocks(blocks, Insert("I1", "B", 0, 0, "41\n-1\n") +
                                      Insert("I2", "B", 10, 0, "42\n-1\n") +
                                      Insert("I3", "B", 20, 0, "230\n-1\n")));
  EXPECT_TRUE(SameWalls(
      Walls({{{-1, 0}, {-2, 1}}, {{11, 0}, {12, -1}}, {{-21, 0}, {-22, 1}}}),
      map, 1e-12));
}

TEST(ParseDxfMapInsert, ArcUnderNonUniformScaleBecomesAnEllipsesChords) {
  // A unit circle inserted with x scale 2 is the ellipse (x/2)^2 + y^2 = 1,
  // perimeter 9.688448 (Ramanujan's formula, exact to 1e-5 at this ratio).
  const std::string blocks =
      Block("C", "0\nCIRCLE\n5\nC1\n10\n0\n20\n0\n40\n1\n");
  DxfOptions options;
  options.chord_tolerance_m = 0.001;
  const Map map =
      Parse(DxfWithBlocks(blocks, Insert("I1", "C", 5, 0, "41\n2\n")), options);
  for (const Segment& s : map.segments()) {
    for (const Eigen::Vector2d& p : {s.a, s.b}) {
      EXPECT_NEAR(std::pow((p.x() - 5) / 2, 2) + p.y() * p.y(), 1.0, 1e-12);
    }
    // The chord's midpoint strays at most the tolerance inside the curve:
    // there the ellipse's "radius" (x/2)^2 + y^2 is at least (1 - tol/1)^2
    // in the tightest direction (curvature radius 0.5 at x = +-2 is
    // smaller, but the stray is measured in the stretched frame).
    const Eigen::Vector2d m = 0.5 * (s.a + s.b);
    EXPECT_GE(std::pow((m.x() - 5) / 2, 2) + m.y() * m.y(),
              std::pow(1 - 0.001, 2));
  }
  EXPECT_NEAR(map.TotalLength(), 9.688448, 0.002);
  EXPECT_NEAR(map.bounds().min.x(), 3, 1e-12);
  EXPECT_NEAR(map.bounds().max.x(), 7, 1e-12);

  // Mirrored: the arc 0..90 degrees runs from (-1, 0) to (0, 1).
  const std::string arc =
      Block("A", "0\nARC\n5\nA1\n10\n0\n20\n0\n40\n1\n50\n0\n51\n90\n");
  const Map mirrored =
      Parse(DxfWithBlocks(arc, Insert("I1", "A", 0, 0, "41\n-1\n")));
  EXPECT_NEAR(mirrored.bounds().min.x(), -1, 1e-12);
  EXPECT_NEAR(mirrored.bounds().max.x(), 0, 1e-12);
  EXPECT_NEAR(mirrored.bounds().min.y(), 0, 1e-12);
  EXPECT_NEAR(mirrored.bounds().max.y(), 1, 1e-12);
}

TEST(ParseDxfMapInsert, MinsertDrawsRowsAndColumnsInTheRotatedFrame) {
  const std::string blocks = Block("P", Line("P1", 0, 0, 1, 0));
  // 3 columns 5 apart, 2 rows 4 apart, rotated 90 degrees: column c, row r
  // lands at R(90) * (5c, 4r) = (-4r, 5c).
  const Map map = Parse(DxfWithBlocks(
      blocks, Insert("M1", "P", 0, 0, "50\n90\n70\n3\n71\n2\n44\n5\n45\n4\n")));
  std::vector<Segment> expected;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 2; ++r) {
      expected.push_back({{-4.0 * r, 5.0 * c}, {-4.0 * r, 5.0 * c + 1}});
    }
  }
  EXPECT_TRUE(SameWalls(Walls(expected), map, 1e-12));
}

TEST(ParseDxfMapInsert, NestedInsertsComposeAndLayer0TakesTheInsertsLayer) {
  // INNER's line is on layer 0, so it is drawn on its INSERT's layer: OUTER's
  // insert of INNER is on layer 0 too, so both take WALLS from the model
  // space INSERT. Units (mm) apply to the whole.
  const std::string blocks =
      Block("INNER", Line("L1", 0, 0, 1, 0)) +
      Block("OUTER", Insert("I2", "INNER", 1, 0, "50\n90\n") +
                         Line("L2", 0, 0, 0, 1, "DOORS"));
  const std::string text = DxfWithBlocks(
      blocks, Insert("I1", "OUTER", 1000, 0, "41\n2\n42\n2\n", "WALLS"),
      "9\n$INSUNITS\n70\n4\n");
  // INNER (0,0)-(1,0) -> R(90) + (1,0): (1,0)-(1,1) -> *2 + 1000 -> mm.
  EXPECT_TRUE(
      SameWalls(Walls({{{1.002, 0}, {1.002, 0.002}}, {{1.0, 0}, {1.0, 0.002}}}),
                Parse(text), 1e-12));
  DxfOptions walls;
  walls.layers = {"walls"};
  EXPECT_TRUE(SameWalls(Walls({{{1.002, 0}, {1.002, 0.002}}}),
                        Parse(text, walls), 1e-12));
  DxfOptions doors;
  doors.layers = {"DOORS"};
  EXPECT_TRUE(
      SameWalls(Walls({{{1.0, 0}, {1.0, 0.002}}}), Parse(text, doors), 1e-12));
}

// A LAYER table entry: 'flags' its group 70 (1: frozen), 'colour' its group
// 62 (negative: the layer is off).
std::string LayerEntry(const std::string& name, int flags, int colour) {
  return "0\nLAYER\n2\n" + name + "\n70\n" + std::to_string(flags) + "\n62\n" +
         std::to_string(colour) + "\n";
}

std::string DxfWithLayers(const std::string& layers, const std::string& blocks,
                          const std::string& entities) {
  return "0\nSECTION\n2\nTABLES\n0\nTABLE\n2\nLAYER\n" + layers +
         "0\nENDTAB\n0\nENDSEC\n0\nSECTION\n2\nBLOCKS\n" + blocks +
         "0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" + entities +
         "0\nENDSEC\n0\nEOF\n";
}

// What a CAD program does not show is not a wall the plan shows (issue 15's
// held-out files: GDAL's frozen-off test drawing read 1,466 m of walls where
// it shows 240 m): invisible entities (group 60), layers frozen (flag 1) or
// off (negative colour). An INSERT on a frozen layer hides its whole block;
// on a layer that is off, only the block's entities on layer 0, which take
// its layer. Naming a hidden layer in the options reads it.
TEST(ParseDxfMap, SkipsInvisibleEntitiesAndFrozenOrOffLayers) {
  const std::string layers = LayerEntry("WALLS", 0, 7) +
                             LayerEntry("OLD", 1, 7) +
                             LayerEntry("DRAFT", 0, -7);
  const std::string blocks =
      Block("B", Line("B1", 0, 0, 1, 0) + Line("B2", 0, 0, 0, 1, "WALLS"));
  const std::string entities =
      Line("W1", 0, 0, 5, 0, "WALLS") + Line("W2", 0, 1, 5, 1, "WALLS") +
      "60\n1\n" + Line("O1", 0, 2, 5, 2, "OLD") +
      Line("D1", 0, 3, 5, 3, "DRAFT") + Insert("I1", "B", 10, 0, "", "OLD") +
      Insert("I2", "B", 20, 0, "", "DRAFT");
  const std::string text = DxfWithLayers(layers, blocks, entities);
  std::vector<std::string> warnings;
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {5, 0}}, {{20, 0}, {20, 1}}}),
                        Parse(text, DxfOptions(), &warnings), 1e-12));
  auto warned = [&](const std::string& part) {
    return CountWarnings(warnings, part) > 0;
  };
  EXPECT_TRUE(warned("skipped 1 entity marked invisible (group 60)"));
  // O1 and I1 (the INSERT counts for its block).
  EXPECT_TRUE(
      warned("skipped 2 entities on layer 'OLD', which the drawing "
             "has frozen"));
  // D1, and B1 drawn on DRAFT through I2.
  EXPECT_TRUE(
      warned("skipped 2 entities on layer 'DRAFT', which the drawing "
             "has off"));
  EXPECT_TRUE(warned("Name it in --dxf_layers to read it"));
  EXPECT_TRUE(warned("every layer shown was read"));
  // Named, the frozen layer is read, its INSERT's block whole.
  DxfOptions old;
  old.layers = {"walls", "old"};
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {5, 0}},
                               {{0, 2}, {5, 2}},
                               {{10, 0}, {11, 0}},
                               {{10, 0}, {10, 1}},
                               {{20, 0}, {20, 1}}}),
                        Parse(text, old), 1e-12));
  // Nothing shown: the error says why.
  const std::string hidden =
      DxfWithLayers(layers, "", Line("O1", 0, 2, 5, 2, "OLD"));
  EXPECT_TRUE(ThrowsInputError([&] { Parse(hidden); },
                               {"no walls shown", "frozen or off layers"}));
}

TEST(ParseDxfMapInsert, SkipsAttributesAndPaperSpaceInserts) {
  std::vector<std::string> warnings;
  const std::string blocks = Block("B", Line("B1", 0, 0, 1, 0));
  const Map map = Parse(
      DxfWithBlocks(blocks, Insert("I1", "B", 0, 0, "66\n1\n") +
                                "0\nATTRIB\n5\nA1\n1\nROOM 1\n0\nSEQEND\n" +
                                Insert("I2", "B", 5, 0, "67\n1\n")),
      DxfOptions(), &warnings);
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {1, 0}}}), map, 1e-12));
  EXPECT_EQ(warnings.size(), 2u);  // 1 ATTRIB, 1 paper-space
}

TEST(ParseDxfMapInsert, NestingIsCappedAt64Levels) {
  // N0 inserts N1 ... inserts N<levels - 1>, which holds a line.
  auto nested = [](int levels) {
    std::string blocks;
    for (int k = 0; k < levels; ++k) {
      const std::string body = k + 1 < levels
                                   ? Insert("I" + std::to_string(k),
                                            "N" + std::to_string(k + 1), 0, 0)
                                   : Line("L", 0, 0, 1, 0);
      blocks += Block("N" + std::to_string(k), body);
    }
    return DxfWithBlocks(blocks, Insert("I", "N0", 0, 0));
  };
  EXPECT_EQ(Parse(nested(64)).segments().size(), 1u);
  const std::string deep = nested(65);
  EXPECT_TRUE(
      ThrowsInputError([&] { Parse(deep); }, {At(deep, "N64"),
                                              "INSERT I63: blocks nested "
                                              "more than 64 deep"}));
}

// The expected figures of the real files below were computed by a separate
// Python script (no ezdxf was installed) that reads the file's group pairs,
// composes each INSERT's 3x3 matrix as
// diag(ocs_sign,1) * T(insertion) * R(rotation) * S(41, 42) * T(-base)
// by hand, flattens ARC/CIRCLE with the documented chord rule (n = ceil(
// sweep / (2 acos(1 - tol / (r * stretch))))), and drops zero-length and
// duplicate walls.
Map ReadRealFile(const std::string& name,
                 std::vector<std::string>* warnings = nullptr,
                 const DxfOptions& options = DxfOptions()) {
  const std::string path =
      std::string(LRFCAL_SOURCE_DIR) + "/tests/data/realfiles/" + name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return ParseDxfMap(in, name, options, warnings);
}

// Whether 'map' has the wall a-b (either direction) within 'tol'.
bool HasWall(const Map& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             double tol = 1e-9) {
  for (const Segment& s : map.segments()) {
    if (((s.a - a).norm() < tol && (s.b - b).norm() < tol) ||
        ((s.a - b).norm() < tol && (s.b - a).norm() < tol)) {
      return true;
    }
  }
  return false;
}

void ExpectExtent(const Map& map, double x0, double y0, double x1, double y1) {
  EXPECT_NEAR(map.bounds().min.x(), x0, 1e-8);
  EXPECT_NEAR(map.bounds().min.y(), y0, 1e-8);
  EXPECT_NEAR(map.bounds().max.x(), x1, 1e-8);
  EXPECT_NEAR(map.bounds().max.y(), y1, 1e-8);
}

// ezdxf's R12 polyline test drawing: its 30 POLYLINEs all lie in tilted
// planes (extrusion about (0.02, 0.32, 0.95)), skipped with one warning; its
// one 3DFACE, a 24 m square at z = 0, is the walls read.
TEST(ParseDxfMapRealFiles, PolylinesInTiltedPlanesSkippedAndA3dFaceRead) {
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("ezdxf__POLI-ALL210_12.DXF", &warnings);
  EXPECT_EQ(map.segments().size(), 4u);
  EXPECT_NEAR(map.TotalLength(), 96.0, 1e-9);
  ExpectExtent(map, -6.0, -11.0, 18.0, 13.0);
  EXPECT_TRUE(HasWall(map, {-6.0, 13.0}, {18.0, 13.0}));
  EXPECT_EQ(CountWarnings(warnings, "skipped 30 out-of-plan (tilted) entities"),
            1);
}

TEST(ParseDxfMapRealFiles, BricscadNestedMirroredAndRotatedInserts) {
  // 6 model-space INSERTs of arrows_lv1, which inserts arrows (6 LINE) 9
  // times, mirrored (41 or 42 = -1) and rotated 45 and 90 degrees: 324
  // walls, and 6 closed LWPOLYLINEs of 4 edges; $INSUNITS 6 (m).
  const Map map = ReadRealFile("ezdxf__insert_bricscad_level_1.dxf");
  EXPECT_EQ(map.segments().size(), 348u);
  EXPECT_NEAR(map.TotalLength(), 258.989856783, 1e-6);
  ExpectExtent(map, -1.864662309, 7.044442958, 15.703369897, 18.456152920);
  EXPECT_TRUE(HasWall(map, {-0.481055199758, 7.861085190823},
                      {0.518944800242, 7.861085190823}));
}

TEST(ParseDxfMapRealFiles, OpenscadMirroredInsertsRotated360) {
  // 18 LINE and 6 INSERTs of 7 LINEs each; 42 = -1 and rotation 360; 0.5
  // scale at 45 and -135 degrees; $INSUNITS 4: millimetres.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("openscad__transform-insert.dxf", &warnings);
  // A test part 7.7 cm across, not a plan: the units warning says so.
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("span 0.0771 m by 0.028 m"), std::string::npos)
      << warnings[0];
  EXPECT_EQ(map.segments().size(), 60u);
  EXPECT_NEAR(map.TotalLength(), 0.28, 1e-9);
  ExpectExtent(map, -0.01, -0.014, 0.067071068, 0.014);
  EXPECT_TRUE(HasWall(map, {0.06388908729652601, -0.004596194077712559},
                      {0.06318198051533946, -0.0038890872965260115}));
}

TEST(ParseDxfMapRealFiles, WipeoutDoorInInches) {
  // 136 LINE, 2 ARC, 2 CIRCLE, 2 LWPOLYLINE and 2 INSERTs of a door block
  // (66 LINE, an ARC and a CIRCLE); $INSUNITS 1 (inch). Of the 420 walls
  // drawn, 48 repeat others exactly and are skipped with a warning.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("ezdxf__wipeout_door.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 372u);
  EXPECT_NEAR(map.TotalLength(), 939.521666708, 1e-6);
  ExpectExtent(map, 238.344615956, 94.534661205, 331.025981907, 172.212454156);
  EXPECT_TRUE(HasWall(map, {331.0259819073775, 118.5056378663278},
                      {240.01743010040965, 118.5056378663278}));
}

TEST(ParseDxfMapRealFiles, AsciiR12InsertOfTextOnAnEscapedLayer) {
  // The INSERT (on a layer named in \U+XXXX escapes and cp1252 bytes) draws
  // a block of one TEXT: the walls are the 2 LINEs.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("ezdxf__ASCII_R12.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 2u);
  EXPECT_NEAR(map.TotalLength(), 14.926864205, 1e-8);
  ExpectExtent(map, 10.510590032, 12.758489402, 17.428608003, 19.616495596);
  EXPECT_TRUE(HasWall(map, {10.51059003162321, 14.9994153561635},
                      {17.11942286894863, 19.6164955962701}));
}

// Binary DXF: the same Python script decodes the groups by the DXF
// reference's code ranges (its own decoder) before the same expansion.
TEST(ParseDxfMapRealFiles, BinaryR12AndR14AreTheSameDrawing) {
  // 1-byte group codes (R12) and 2-byte ones (R14, with CLASSES and
  // OBJECTS); CR LF sentinel; 3 LINE, no $INSUNITS.
  for (const char* name :
       {"ezdxf__bin_dxf_r12.dxf", "ezdxf__bin_dxf_r14.dxf"}) {
    SCOPED_TRACE(name);
    std::vector<std::string> warnings;
    const Map map = ReadRealFile(name, &warnings);
    EXPECT_EQ(map.segments().size(), 3u);
    EXPECT_NEAR(map.TotalLength(), 619.150554353, 1e-8);
    ExpectExtent(map, 335.717551222, 304.270352047, 595.878080283,
                 439.770627600);
    EXPECT_TRUE(HasWall(map, {335.7175512218761, 383.1616235910567},
                        {533.2468418052385, 304.2703520470918}));
    EXPECT_TRUE(warnings.empty()) << warnings[0];
  }
}

TEST(ParseDxfMapRealFiles, BinaryWithTheLfSentinelOfDxfRs) {
  // 21-byte sentinel (LF), 1-byte codes, no HEADER: 12 LINE of a 90 x 90
  // diamond-in-a-square, of which 3 repeat others (warned and skipped).
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("dxf-rs__diamond-bin.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 9u);
  EXPECT_NEAR(map.TotalLength(), 741.837661841, 1e-8);
  ExpectExtent(map, -45, -45, 45, 45);
  EXPECT_TRUE(HasWall(map, {45, 45}, {45, -45}));
  ASSERT_FALSE(warnings.empty());
  // Warnings name the byte offset in a binary file.
  EXPECT_NE(warnings[0].find("dxf-rs__diamond-bin.dxf: byte "),
            std::string::npos)
      << warnings[0];
}

// A chord of half-angle phi is shorter than its arc by 2r(phi - sin phi) <=
// r phi^3 / 3, i.e. r phi^2 / 6 per radian; the chord rule keeps
// r (1 - cos phi) <= tol, so phi^2 <= 2 (tol / r) / (1 - phi^2 / 12): at
// most (tol / 3) * 1.04 per radian for any radius >= 5 tol. In units of tol.
constexpr double kChordShortfall = 1.04 / 3;

TEST(ParseDxfMapRealFiles, QcadExtendedDataAndUninitialisedExtents) {
  // 8 LINE, each carrying QCAD's XDATA (a 1001 appid and 1000 strings after
  // the line's groups), and a VIEWPORT; $EXTMIN 1e20 > $EXTMAX -1e20 (never
  // set), not used; $INSUNITS 4: millimetres. The drawing is a 20 mm
  // square with its diagonals and a roof, drawn in one stroke.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("dxf-parser__extendeddata.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 8u);
  EXPECT_NEAR(map.TotalLength(), 0.164852814, 1e-9);
  ExpectExtent(map, -0.01, -0.01, 0.01, 0.02);
  EXPECT_TRUE(HasWall(map, {-0.01, -0.01}, {-0.01, 0.01}));
  // The VIEWPORT is paper space's; the 2 cm span is warned as unlikely
  // units, the extents playing no part in it.
  ASSERT_EQ(warnings.size(), 2u) << ::testing::PrintToString(warnings);
  EXPECT_EQ(CountWarnings(warnings, "skipped 1 paper-space entity"), 1);
  EXPECT_EQ(CountWarnings(warnings, "span 0.02 m by 0.03 m"), 1);
}

TEST(ParseDxfMapRealFiles, HeavyPolylinesWithoutAHeader) {
  // No HEADER (so no $INSUNITS: metres), an ENTITIES section only: 12 open
  // 3D POLYLINE (flag 8) of 316 VERTEX in all, so 304 edges; MSVC-style
  // three-digit exponents ("-4.22994972382185e-014").
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("dxf-parser__polylines.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 304u);
  EXPECT_NEAR(map.TotalLength(), 2132.771690564, 1e-6);
  ExpectExtent(map, 0.0, -0.982264666, 442.673942701, 60.0);
  EXPECT_TRUE(
      HasWall(map, {-4.22994972382185e-14, 60.0}, {18.5402455661664, 60.0}));
  for (const std::string& w : warnings) ADD_FAILURE() << w;

  // The POLYLINEs are on layer LaserWeb, their VERTEXes on MY3DLAYER: a
  // polyline is one entity, on its POLYLINE's layer (as CAD programs show
  // it), so selecting LaserWeb reads every edge and MY3DLAYER none.
  DxfOptions laserweb;
  laserweb.layers = {"LaserWeb"};
  EXPECT_EQ(ReadRealFile("dxf-parser__polylines.dxf", nullptr, laserweb)
                .segments()
                .size(),
            304u);
  DxfOptions vertices;
  vertices.layers = {"MY3DLAYER"};
  EXPECT_TRUE(ThrowsInputError(
      [&] { ReadRealFile("dxf-parser__polylines.dxf", nullptr, vertices); },
      {"dxf-parser__polylines.dxf", "map has no walls"}));
}

TEST(ParseDxfMapRealFiles, Ac1003GroupsOutOfOrderAndIndented) {
  // AutoCAD 2.x era: LINE groups in the order 10 11 20 21 30 31, codes
  // with and without leading spaces, values "-0.0000"; 13 LINE and 9 ARC,
  // no $INSUNITS (metres). The arcs (radii 0.05 to 0.5) become 32 chords
  // by the chord rule, 0.048 m shorter in all than the arcs.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("ezdxf__AC1003_LINE_Example.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 45u);
  EXPECT_NEAR(map.TotalLength(), 13.458051541, 1e-8);
  ExpectExtent(map, 0.0, 0.0, 3.625, 1.625);
  // 10 1.5, 11 2.0, 20 -0.0000, 21 -0.0000: not (1.5, 2.0) - (-0, -0).
  EXPECT_TRUE(HasWall(map, {1.5, 0.0}, {2.0, 0.0}));
  for (const std::string& w : warnings) ADD_FAILURE() << w;
  // The chords fall short of the exact length (lines + r * sweep of the
  // arcs) by at most kChordShortfall per radian (radii >= 5 tol): the 9
  // arcs sweep 17.279 rad.
  const double exact = 13.505939467;
  EXPECT_LE(map.TotalLength(), exact);
  EXPECT_GE(map.TotalLength(), exact - 17.279 * kChordShortfall * 0.01);
}

TEST(ParseDxfMapRealFiles, LeicaDistoLaserMeterWithSubclassMarkers) {
  // A Leica DISTO S910 export: R12 entities carrying group 100 subclass
  // markers, 3D points (z ignored); 10 LINE are the walls, the 11 POINT and
  // 11 TEXT are annotation.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("ezdxf__Leica_Disto_S910.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 10u);
  EXPECT_NEAR(map.TotalLength(), 2.200069552, 1e-9);
  ExpectExtent(map, -0.116359, -0.827625, 1.080163, 0.066894);
  EXPECT_TRUE(HasWall(map, {0.0, 0.0}, {-0.028899, 0.001331}));
  EXPECT_EQ(CountWarnings(warnings, "skipped 11 POINT entities"), 1)
      << ::testing::PrintToString(warnings);
  EXPECT_EQ(CountWarnings(warnings, "skipped 11 TEXT entities"), 1)
      << ::testing::PrintToString(warnings);

  // Its layers are named for what they hold: the lines are LEICA_DISTO_3D,
  // the one layer a user would choose, and the same 10 walls.
  DxfOptions lines;
  lines.layers = {"leica_disto_3d"};
  warnings.clear();
  const Map chosen =
      ReadRealFile("ezdxf__Leica_Disto_S910.dxf", &warnings, lines);
  EXPECT_EQ(chosen.segments().size(), 10u);
  EXPECT_NEAR(chosen.TotalLength(), 2.200069552, 1e-9);
  EXPECT_TRUE(warnings.empty()) << ::testing::PrintToString(warnings);
}

TEST(ParseDxfMapRealFiles, CloudCompare3dPolylineAfterComments) {
  // CloudCompare through dxflib: three 999 comments open the file; one 3D
  // POLYLINE of 5 VERTEX (z non-zero, ignored) whose last is its first.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("ezdxf__cc_dxflib.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 4u);
  EXPECT_NEAR(map.TotalLength(), 3.906058995, 1e-8);
  ExpectExtent(map, 0.102193356, -1.579475760, 1.250792861, -0.361930072);
  EXPECT_TRUE(HasWall(map, {0.9176285266876221, -0.3619300723075867},
                      {0.1021933555603027, -0.5972375273704529}));
  for (const std::string& w : warnings) ADD_FAILURE() << w;
}

TEST(ParseDxfMapRealFiles, R13WithAShiftJisCodePage) {
  // $DWGCODEPAGE dos932, though every byte is ASCII (so no name needs
  // decoding); 16 2D POLYLINE of 43 VERTEX,
  // 3 closed: 30 edges, of which 5 join a vertex to its repeat (skipped
  // with a warning each).
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("ezdxf__small_r13.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 25u);
  EXPECT_NEAR(map.TotalLength(), 15.0790402, 1e-8);
  ExpectExtent(map, -0.1749972, -0.010833, 1.4249996, 2.5891618);
  EXPECT_TRUE(HasWall(map, {-0.1749972, 0.8891652}, {1.4249996, 0.8891652}));
  EXPECT_EQ(CountWarnings(warnings, "zero-length wall skipped"), 5)
      << ::testing::PrintToString(warnings);
}

TEST(ParseDxfMapRealFiles, OpenscadFanOfLinesCirclesArcsOnSixLayers) {
  // QCAD: 26 LINE, 12 CIRCLE, 24 ARC, 4 DIMENSION on 6 layers; $INSUNITS 4
  // (mm). At the 1 cm chord tolerance the circles of radius under 1 cm are
  // triangles (the fewest chords of a ring); the body's 4 screw circles
  // repeat the plate's: 12 duplicate chords.
  std::vector<std::string> warnings;
  const Map map = ReadRealFile("openscad__example009.dxf", &warnings);
  EXPECT_EQ(map.segments().size(), 74u);
  EXPECT_NEAR(map.TotalLength(), 0.906704639, 1e-9);
  ExpectExtent(map, -0.02, -0.05, 0.02, 0.02);
  EXPECT_TRUE(HasWall(map, {-0.02, 0.02}, {0.02, 0.02}));
  EXPECT_EQ(CountWarnings(warnings, "duplicate wall skipped"), 12)
      << ::testing::PrintToString(warnings);
  EXPECT_EQ(CountWarnings(warnings, "DIMENSION"), 1)
      << ::testing::PrintToString(warnings);

  // One layer, finer chords: fan_top's 8 LINE, 8 ARC and a CIRCLE (radii
  // >= 15 tol), sweeping 10.962 rad.
  DxfOptions fine;
  fine.layers = {"fan_top"};
  fine.chord_tolerance_m = 1e-4;
  const Map top = ReadRealFile("openscad__example009.dxf", nullptr, fine);
  const double exact = 0.136759029;  // lines + r * sweep of each curve
  EXPECT_EQ(top.segments().size(), 37u);
  EXPECT_LE(top.TotalLength(), exact);
  EXPECT_GE(top.TotalLength(), exact - 10.962 * kChordShortfall * 1e-4);
  EXPECT_NEAR(top.TotalLength(), 0.136462680, 1e-9);
  ExpectExtent(top, -0.017117243, -0.017117243, 0.017117243, 0.017117243);
  EXPECT_TRUE(HasWall(top, {0.002, 0.017}, {0.002, 0.0060827625302982185}));
}

TEST(ParseDxfMap, BinaryErrorsNameTheByte) {
  // A 2-byte-code file whose LINE lacks its y2: the error names the byte
  // of the LINE's type group.
  std::string bin("AutoCAD Binary DXF\r\n\x1a\0", 22);
  auto group = [&bin](int code, const std::string& text) {
    bin += static_cast<char>(code & 0xff);
    bin += static_cast<char>(code >> 8);
    bin += text;
    bin += '\0';
  };
  auto number = [&bin](int code, double v) {
    bin += static_cast<char>(code & 0xff);
    bin += static_cast<char>(code >> 8);
    char bytes[8];
    std::memcpy(bytes, &v, 8);
    bin.append(bytes, 8);
  };
  group(0, "SECTION");
  group(2, "ENTITIES");
  const size_t line_at = bin.size();
  group(0, "LINE");
  group(5, "2F");
  number(10, 1.0);
  number(20, 2.0);
  number(11, 3.0);
  group(0, "ENDSEC");
  group(0, "EOF");
  EXPECT_TRUE(ThrowsInputError(
      [&] { Parse(bin); },
      {std::string(kFile) + ": byte " + std::to_string(line_at) +
       ": LINE 2F: missing y2 (group 21)"}));
  // Cut inside the double: truncated.
  const std::string cut = bin.substr(0, line_at + 20);
  EXPECT_TRUE(ThrowsInputError([&] { Parse(cut); },
                               {"the file ends inside a group: truncated?"}));
}

// A drawing and what the error must say about it. 'where' is the line the
// error names, given by its text (the first line equal to it).
struct BadDxf {
  const char* name;
  std::string text;
  const char* where;  // "" when the error names no line
  const char* problem;
};

void PrintTo(const BadDxf& bad, std::ostream* os) { *os << bad.name; }

class ParseDxfMapBadInput : public ::testing::TestWithParam<BadDxf> {};

TEST_P(ParseDxfMapBadInput, ThrowsNamingFileLineAndProblem) {
  const BadDxf& bad = GetParam();
  const std::string where = std::string(bad.where).empty()
                                ? std::string(kFile) + ":"
                                : At(bad.text, bad.where);
  EXPECT_TRUE(ThrowsInputError([&] { Parse(bad.text); }, {where, bad.problem}));
}

const std::string kLine = "0\nLINE\n5\n1A\n";

INSTANTIATE_TEST_SUITE_P(
    AllKinds, ParseDxfMapBadInput,
    ::testing::Values(
        BadDxf{"Empty", "", "", "empty DXF file"},
        BadDxf{"OnlyComment", "999\nnothing\n", "", "no 0/EOF at the end"},
        BadDxf{"CodeWithoutValue", Dxf(Line("1", 0, 0, 1, 0)) + "999\n", "",
               "group code 999 has no value line: truncated"},
        BadDxf{"NotAGroupCode", "0\nSECTION\nx1,y1,x2,y2\n0,0,1,1\n",
               "x1,y1,x2,y2", "group code 'x1,y1,x2,y2' is not an integer"},
        BadDxf{"NonNumeric", Dxf(kLine + "10\nabc\n20\n0\n11\n1\n21\n1\n"),
               "abc", "LINE 1A: x1 'abc' is not a number"},
        BadDxf{"TrailingGarbage",
               Dxf(kLine + "10\n1.5abc\n20\n0\n11\n1\n21\n1\n"), "1.5abc",
               "LINE 1A: x1 '1.5abc' is not a number"},
        BadDxf{"EmptyValue", Dxf(kLine + "10\n\n20\n0\n11\n1\n21\n1\n"), "",
               "LINE 1A: x1 '' is not a number"},
        BadDxf{"NaN", Dxf(kLine + "10\n0\n20\nnan\n11\n1\n21\n1\n"), "nan",
               "LINE 1A: y1 is nan"},
        BadDxf{"Inf", Dxf(kLine + "10\n0\n20\n0\n11\n-inf\n21\n1\n"), "-inf",
               "LINE 1A: x2 is -inf"},
        BadDxf{"MissingCoordinate", Dxf(kLine + "10\n0\n20\n0\n11\n1\n"),
               "LINE", "LINE 1A: missing y2 (group 21)"},
        BadDxf{"RepeatedCoordinate",
               Dxf(kLine + "10\n0\n20\n0\n11\n1\n21\n1\n21\n7\n"), "7",
               "LINE 1A: group 21 given twice"},
        BadDxf{"HugeCoordinate", Dxf(kLine + "10\n0\n20\n0\n11\n2e8\n21\n1\n"),
               "2e8", "beyond 1e8 m: wrong units"},
        BadDxf{"HugeInMillimetres",
               Dxf(kLine + "10\n0\n20\n0\n11\n2e11\n21\n1\n",
                   "9\n$INSUNITS\n70\n4\n"),
               "2e11", "point (2e+08, 0.001) m is beyond 1e8 m"},
        BadDxf{"UnknownEntity", Dxf("0\nFOO\n5\n9\n10\n0\n"), "FOO",
               "FOO 9: on layer '0' cannot be read as walls"},
        BadDxf{"InsertOfNoBlock",
               Dxf("0\nINSERT\n5\n2B\n2\nDOOR\n10\n0\n20\n0\n"), "DOOR",
               "INSERT 2B: block 'DOOR' is not in the BLOCKS section"},
        BadDxf{"SelfInsert",
               DxfWithBlocks(Block("Loop", Insert("3A", "LOOP", 1, 0)),
                             Insert("3B", "Loop", 0, 0)),
               "LOOP", "INSERT 3A: block 'Loop' inserts itself (Loop -> Loop)"},
        BadDxf{"InsertCycle",
               DxfWithBlocks(Block("a", Line("L", 0, 0, 1, 0) +
                                            Insert("3C", "B", 1, 0)) +
                                 Block("b", Insert("3D", "A", 1, 0)),
                             Insert("3E", "a", 0, 0)),
               "A", "INSERT 3D: block 'a' inserts itself (a -> b -> a)"},
        BadDxf{"InsertScale0",
               DxfWithBlocks(Block("B", Line("L", 0, 0, 1, 0)),
                             Insert("3F", "B", 0, 0, "41\n1\n42\n0.0\n")),
               "0.0", "INSERT 3F: scale 0"},
        BadDxf{"MinsertOf0Rows",
               DxfWithBlocks(Block("B", Line("L", 0, 0, 1, 0)),
                             Insert("40", "B", 0, 0, "71\n00\n")),
               "00", "INSERT 40: column and row counts"},
        BadDxf{"RunawayMinsert",
               DxfWithBlocks(Block("B", ""),
                             Insert("41", "B", 0, 0, "70\n1001\n71\n1000\n")),
               "INSERT",
               "INSERT 41: more than 1000000 entities drawn through "
               "INSERTs"},
        BadDxf{"AttribsWithoutSeqend",
               DxfWithBlocks(Block("B", Line("L", 0, 0, 1, 0)),
                             Insert("42", "B", 0, 0, "66\n1\n") +
                                 "0\nATTRIB\n1\nX\n"),
               "INSERT",
               "INSERT 42: attributes follow (group 66) but no SEQEND"},
        BadDxf{"Xref",
               DxfWithBlocks("0\nBLOCK\n2\nPLAN\n70\n4\n0\nENDBLK\n",
                             Insert("43", "plan", 0, 0)),
               "plan", "INSERT 43: block 'PLAN' is an external reference"},
        BadDxf{"BlockWithoutEndblk",
               "0\nSECTION\n2\nBLOCKS\n0\nBLOCK\n2\nB\n0\nENDSEC\n"
               "0\nSECTION\n2\nENTITIES\n0\nENDSEC\n0\nEOF\n",
               "BLOCK", "block 'B' has no ENDBLK"},
        BadDxf{"EllipseRatio",
               Dxf("0\nELLIPSE\n5\n2D\n10\n0\n20\n0\n11\n1\n21\n0\n40\n1.5\n"),
               "1.5", "ELLIPSE 2D: axis ratio (group 40) must be in (0, 1]"},
        BadDxf{"SplineWithoutPoints", Dxf("0\nSPLINE\n5\n2C\n8\nWALLS\n"),
               "SPLINE", "SPLINE 2C: no control points (group 10)"},
        BadDxf{"SplineOfFitPointsOnly",
               Dxf("0\nSPLINE\n5\n2E\n71\n3\n11\n0\n21\n0\n"), "SPLINE",
               "SPLINE 2E: fit points without control points"},
        BadDxf{"SplineKnots",
               Dxf("0\nSPLINE\n5\n2F\n71\n1\n40\n0\n40\n1\n10\n0\n20\n0\n"
                   "10\n1\n20\n1\n"),
               "SPLINE",
               "SPLINE 2F: 2 control points of degree 1 need 4 knots"},
        BadDxf{
            "LayerFlagsHuge",
            "0\nSECTION\n2\nTABLES\n0\nTABLE\n2\nLAYER\n0\nLAYER\n2\nA\n70\n"
            "1e123\n0\nENDTAB\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nENDSEC\n"
            "0\nEOF\n",
            "1e123",
            "LAYER flags (group 70) '1e123' is not an integer 0 to 65535"},
        BadDxf{"Solid", Dxf("0\n3DSOLID\n5\n30\n8\nWALLS\n"), "3DSOLID",
               "explode it into lines"},
        BadDxf{"FaceWithoutCorner",
               Dxf("0\n3DFACE\n5\n30\n8\nWALLS\n10\n0\n20\n0\n11\n1\n21\n0\n"
                   "12\n1\n22\n1\n"),
               "3DFACE", "corner 4 x"},
        BadDxf{"NoEof",
               Dxf(Line("1", 0, 0, 1, 0))
                   .substr(0, Dxf(Line("1", 0, 0, 1, 0)).size() - 6),
               "", "no 0/EOF at the end: truncated file?"},
        BadDxf{"NoEndsec", "0\nSECTION\n2\nENTITIES\n" + Line("1", 0, 0, 1, 0),
               "SECTION", "section ENTITIES has no 0/ENDSEC: truncated"},
        BadDxf{"NoEntities", "0\nSECTION\n2\nHEADER\n0\nENDSEC\n0\nEOF\n", "",
               "no ENTITIES section"},
        BadDxf{"SectionWithoutName", "0\nSECTION\n0\nENDSEC\n0\nEOF\n",
               "SECTION", "SECTION without a name"},
        BadDxf{"GroupOutsideSection", "8\nWALLS\n0\nEOF\n", "WALLS",
               "expected 0 and SECTION or EOF"},
        BadDxf{"GroupBeforeFirstEntity", Dxf("8\nWALLS\n"), "WALLS",
               "expected 0 and an entity type"},
        BadDxf{"BinarySentinelCut", "AutoCAD Binary DXF\r\n\x1a", "",
               "starts as binary DXF, but not with its sentinel"},
        BadDxf{"BinaryEmpty", std::string("AutoCAD Binary DXF\r\n\x1a\0", 22),
               "", "empty DXF file"},
        BadDxf{"ControlBytes", Dxf(kLine + "10\n0\x01\n"), "", "binary file"},
        BadDxf{"VertexWithoutPolyline", Dxf("0\nVERTEX\n10\n0\n20\n0\n"),
               "VERTEX", "VERTEX: without a POLYLINE"},
        BadDxf{"PolylineWithoutSeqend",
               Dxf("0\nPOLYLINE\n5\n6\n0\nVERTEX\n10\n0\n20\n0\n" +
                   Line("1", 0, 0, 1, 0)),
               "POLYLINE", "POLYLINE 6: POLYLINE without SEQEND"},
        BadDxf{"PolyfaceMesh", Dxf("0\nPOLYLINE\n70\n64\n0\nSEQEND\n"),
               "POLYLINE", "meshes"},
        BadDxf{"VertexCountMismatch",
               Dxf("0\nLWPOLYLINE\n5\n7\n90\n3\n10\n0\n20\n0\n10\n1\n20\n0\n"),
               "3", "LWPOLYLINE 7: says 3 vertices (group 90), has 2"},
        BadDxf{"HugeVertexCount",
               Dxf("0\nLWPOLYLINE\n90\n2000000000\n10\n0\n20\n0\n"),
               "2000000000", "says 2000000000 vertices"},
        // UBSan in fuzz/map_dxf_fuzzer: a count beyond long long was cast
        // to one for the message (undefined behaviour).
        BadDxf{"VertexCountBeyondAnyInteger",
               Dxf("0\nLWPOLYLINE\n90\n1e300\n10\n0\n20\n0\n"), "1e300",
               "says 1e300 vertices (group 90), has 1"},
        BadDxf{"VertexWithoutY",
               Dxf("0\nLWPOLYLINE\n10\n0\n20\n0\n10\n1\n10\n4\n20\n0\n"), "4",
               "vertex without a y"},
        BadDxf{"BulgeTooLarge",
               Dxf("0\nLWPOLYLINE\n10\n0.5\n20\n0\n42\n1e12\n10\n1\n20\n0\n"),
               "0.5", "bulge"},
        BadDxf{"NegativeRadius", Dxf("0\nCIRCLE\n10\n0\n20\n0\n40\n-1\n"), "-1",
               "radius must be positive"},
        BadDxf{"HugeRadius", Dxf("0\nCIRCLE\n10\n0\n20\n0\n40\n1e300\n"),
               "CIRCLE", "chords: wrong units"},
        BadDxf{"ArcAngleNaN",
               Dxf("0\nARC\n10\n0\n20\n0\n40\n1\n50\nnan\n51\n0\n"), "nan",
               "start angle is nan"},
        BadDxf{"BadInsunits",
               Dxf(Line("1", 0, 0, 1, 0), "9\n$INSUNITS\n70\n99\n"), "99",
               "$INSUNITS 99 is not a unit code"},
        BadDxf{"NonIntegerFlags",
               Dxf("0\nLWPOLYLINE\n70\n1.5\n10\n0\n20\n0\n10\n1\n20\n0\n"),
               "1.5", "flags '1.5' are not an integer"},
        BadDxf{"OnlyAnnotation", Dxf("0\nTEXT\n10\n0\n20\n0\n1\nRoom\n"), "",
               "map has no walls"}),
    [](const ::testing::TestParamInfo<BadDxf>& info) {
      return std::string(info.param.name);
    });

}  // namespace
}  // namespace lrfcal
