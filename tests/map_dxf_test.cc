#include "core/map_dxf.h"

#include <gtest/gtest.h>

#include <cmath>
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

// Every vertex of 'map' lies on the circle about 'center' of 'radius', and
// every chord strays at most 'tolerance' from it.
void ExpectChordsOfCircle(const Map& map, const Eigen::Vector2d& center,
                          double radius, double tolerance) {
  for (const Segment& s : map.segments()) {
    EXPECT_NEAR((s.a - center).norm(), radius, 1e-9);
    EXPECT_NEAR((s.b - center).norm(), radius, 1e-9);
    const double sagitta = radius - (0.5 * (s.a + s.b) - center).norm();
    EXPECT_LE(sagitta, tolerance + 1e-12);
  }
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

TEST(ParseDxfMap, LayersFilterIgnoringCase) {
  const std::string text =
      Dxf(Line("1", 0, 0, 1, 0, "Walls") + Line("2", 0, 1, 1, 1, "FURNITURE") +
          "0\nSPLINE\n5\n3\n8\nfurniture\n");
  DxfOptions options;
  options.layers = {"WALLS"};
  EXPECT_TRUE(SameWalls(Walls({{{0, 0}, {1, 0}}}), Parse(text, options), 0));
  // Without the filter the SPLINE on FURNITURE is in the way.
  EXPECT_TRUE(ThrowsInputError([&] { Parse(text); }, {At(text, "SPLINE"),
                                                      "SPLINE 3: on layer "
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
        BadDxf{"HugeCoordinate", Dxf(kLine + "10\n0\n20\n0\n11\n2e6\n21\n1\n"),
               "2e6", "beyond 1e6 m: wrong units"},
        BadDxf{"HugeInMillimetres",
               Dxf(kLine + "10\n0\n20\n0\n11\n2e9\n21\n1\n",
                   "9\n$INSUNITS\n70\n4\n"),
               "2e9", "point (2e+06, 0.001) m is beyond 1e6 m"},
        BadDxf{"UnknownEntity", Dxf("0\nFOO\n5\n9\n10\n0\n"), "FOO",
               "FOO 9: on layer '0' cannot be read as walls"},
        BadDxf{"Insert", Dxf("0\nINSERT\n5\n2B\n2\nDOOR\n10\n0\n20\n0\n"),
               "INSERT", "INSERT 2B: on layer '0' cannot be read as walls"},
        BadDxf{"Ellipse", Dxf("0\nELLIPSE\n5\n2C\n8\nWALLS\n"), "ELLIPSE",
               "explode it into lines"},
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
        BadDxf{"Binary", "AutoCAD Binary DXF\r\n\x1a", "", "binary DXF"},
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
        BadDxf{"TiltedExtrusion",
               Dxf("0\nCIRCLE\n10\n0\n20\n0\n40\n1\n210\n1\n230\n0\n"),
               "CIRCLE", "drawn outside the plan"},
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
