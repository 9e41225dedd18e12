#include "plot/plot.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/internal/map_index.h"
#include "core/map.h"
#include "core/pose2.h"
#include "features/internal/features.h"
#include "solvers/internal/voting.h"
#include "tests/plot_test_helpers.h"
#include "tests/test_helpers.h"

namespace lrfcal {
namespace {

using test::PixelIs;
using test::PlotTempDir;
using test::ReadPng;

// The sensor in the room of test::RoomMap, looking 30 degrees left of +x:
// its 180 degree view leaves the wall x = 0 below y = 3 unseen.
const Pose2 kSensor(4.0, 3.0, DegToRad(30.0));

TEST(PlotFormat, ByExtensionInAnyCase) {
  EXPECT_EQ(PlotFormatOf("a/b/plot.png"), PlotFormat::kPng);
  EXPECT_EQ(PlotFormatOf("plot.PNG"), PlotFormat::kPng);
  EXPECT_EQ(PlotFormatOf("plot.svg"), PlotFormat::kSvg);
  EXPECT_EQ(PlotFormatOf("x.y/plot.pdf"), PlotFormat::kPdf);
  EXPECT_TRUE(test::ThrowsInputError([] { PlotFormatOf("out/plot.jpg"); },
                                     {"out/plot.jpg", "'.jpg'", ".png"}));
  // A dot in a folder's name is no extension.
  EXPECT_TRUE(test::ThrowsInputError([] { PlotFormatOf("out.d/plot"); },
                                     {"out.d/plot", "no plot format"}));
}

TEST(PlotOptions, DefaultsAreValidAndBadValuesAreNot) {
  std::string error;
  EXPECT_TRUE(PlotOptions().IsValid(&error)) << error;
  std::vector<PlotOptions> bad(5);
  bad[0].width_px = 10;
  bad[1].font_px = 0.0;
  bad[2].inset_px = 10;
  bad[3].arrow_px = -1.0;
  bad[4].margin_px = -1;
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_FALSE(bad[i].IsValid(&error)) << "case " << i;
    EXPECT_FALSE(error.empty()) << "case " << i;
  }
}

TEST(Plot, ViewHasEqualAspectWithYUp) {
  const Map map = test::RoomMap();
  PlotOptions options;
  options.width_px = 900;
  Plot plot(PlotBounds(map, {}), options);
  const PlotView& view = plot.map_view();
  const Eigen::Vector2d o = view.ToPixel(Eigen::Vector2d(0, 0));
  const Eigen::Vector2d dx = view.ToPixel(Eigen::Vector2d(1, 0)) - o;
  const Eigen::Vector2d dy = view.ToPixel(Eigen::Vector2d(0, 1)) - o;
  EXPECT_NEAR(dx.x(), view.pixels_per_metre(), 1e-9);
  EXPECT_NEAR(dx.y(), 0.0, 1e-9);
  EXPECT_NEAR(dy.x(), 0.0, 1e-9);
  EXPECT_NEAR(dy.y(), -view.pixels_per_metre(), 1e-9);  // y up
  // The whole map is in the view, inside the image.
  const Bounds visible = view.VisibleBounds();
  EXPECT_LE(visible.min.x(), 0.0);
  EXPECT_LE(visible.min.y(), 0.0);
  EXPECT_GE(visible.max.x(), 12.0);
  EXPECT_GE(visible.max.y(), 9.0);
  EXPECT_GE(view.rect().x, 0.0);
  EXPECT_LE(view.rect().x + view.rect().width, options.width_px);
}

TEST(Plot, PngHasTheSizeAndTheColoursAtTheWallAndTheEstimate) {
  const Map map = test::RoomMap();
  PlotOptions options;
  options.width_px = 800;
  Plot plot(PlotBounds(map, {kSensor.translation()}), options);
  PlotView& view = plot.map_view();
  std::vector<Eigen::Vector2d> points = test::SweepPoints(map, kSensor, 1);
  // One beam ending 1 m short of every wall: an unmapped object.
  points.push_back(Eigen::Vector2d(1.5, 0.0));
  view.DrawAxes();
  view.DrawWalls(map);
  const BeamClassification beams = view.DrawBeams(kSensor, points, map, 0.15);
  view.DrawPose(kSensor, options.colours.estimate);
  plot.AddLegend(LegendSymbol::kLine, options.colours.wall, "walls");
  const std::string path = PlotTempDir() + "/room.png";
  plot.Write(path);

  const test::Image image = ReadPng(path);
  EXPECT_EQ(image.width, 800);
  EXPECT_EQ(image.height, plot.height_px());
  EXPECT_TRUE(PixelIs(image, view.ToPixel(Eigen::Vector2d(0.0, 1.5)),
                      options.colours.wall));
  // The dot at the end of the beam straight ahead.
  EXPECT_TRUE(PixelIs(image, view.ToPixel(kSensor * points[points.size() / 2]),
                      options.colours.inlier));
  EXPECT_TRUE(PixelIs(image, view.ToPixel(kSensor.translation()),
                      options.colours.estimate));
  ASSERT_EQ(beams.outlier.size(), points.size());
  EXPECT_TRUE(beams.outlier.back());
  EXPECT_EQ(beams.outliers, 1);
  EXPECT_TRUE(PixelIs(image, view.ToPixel(kSensor * points.back()),
                      options.colours.outlier, 40));
  // Background away from everything.
  EXPECT_TRUE(PixelIs(image, Eigen::Vector2d(2, 2), Rgb{1, 1, 1}));
}

TEST(Plot, SvgHasPathsAndPdfIsAPdf) {
  const Map map = test::RoomMap();
  Plot plot(PlotBounds(map, {}), PlotOptions());
  plot.map_view().DrawWalls(map);
  plot.map_view().DrawPose(kSensor, plot.options().colours.estimate);
  plot.AddLegend(LegendSymbol::kArrow, plot.options().colours.estimate,
                 "estimate");
  const std::string svg = PlotTempDir() + "/room.svg";
  const std::string pdf = PlotTempDir() + "/room.pdf";
  plot.Write(svg);
  plot.Write(pdf);
  const std::string text = test::ReadFile(svg);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("<path"), std::string::npos);
  // Vector output, not a picture of one.
  EXPECT_EQ(text.find("<image"), std::string::npos);
  EXPECT_EQ(test::ReadFile(pdf).rfind("%PDF-", 0), 0u);
}

TEST(Plot, UnknownExtensionOrUnwritablePathIsAnInputErrorNamingTheFile) {
  const Map map = test::RoomMap();
  Plot plot(PlotBounds(map, {}), PlotOptions());
  plot.map_view().DrawWalls(map);
  const std::string jpg = PlotTempDir() + "/room.jpg";
  EXPECT_TRUE(
      test::ThrowsInputError([&] { plot.Write(jpg); }, {jpg, "'.jpg'"}));
  EXPECT_TRUE(test::ReadFile(jpg).empty());
  const std::string nowhere = "/nonexistent/folder/room.png";
  EXPECT_TRUE(test::ThrowsInputError([&] { plot.Write(nowhere); },
                                     {nowhere, "cannot write"}));
}

TEST(Plot, LegendRowsGrowTheImageAndLongOnesWrap) {
  const Map map = test::RoomMap();
  Plot plot(PlotBounds(map, {}), PlotOptions());
  const int empty = plot.height_px();
  plot.AddLegend(LegendSymbol::kLine, Rgb(), "one row");
  const int one = plot.height_px();
  EXPECT_GT(one, empty);
  std::string long_text;
  for (int i = 0; i < 60; ++i) long_text += "word ";
  plot.AddLegend(LegendSymbol::kNone, Rgb(), long_text);
  EXPECT_GE(plot.height_px() - one, 2 * (one - empty));
}

TEST(Plot, InsetIsASquareViewBelowTheMap) {
  const Map map = test::RoomMap();
  PlotOptions options;
  Plot plot(PlotBounds(map, {}), options);
  EXPECT_EQ(plot.inset(), nullptr);
  PlotView& inset = plot.AddInset(kSensor.translation(), 0.01, "zoom");
  EXPECT_NEAR(inset.pixels_per_metre(), options.inset_px / 0.01, 1e-6);
  EXPECT_GE(inset.rect().y,
            plot.map_view().rect().y + plot.map_view().rect().height);
  EXPECT_GE(plot.height_px(), inset.rect().y + inset.rect().height);
  const Eigen::Vector2d center = inset.ToPixel(kSensor.translation());
  EXPECT_NEAR(center.x(), inset.rect().x + 0.5 * inset.rect().width, 1e-9);
  EXPECT_NEAR(center.y(), inset.rect().y + 0.5 * inset.rect().height, 1e-9);
}

TEST(ClassifyBeams, OutliersAreFartherThanTheThresholdFromEveryWall) {
  const Map map = test::RoomMap();
  const Pose2 pose(6.0, 4.0, 0.0);
  // Sensor frame: 6 m ahead is the wall x = 12; 3 m ahead is free space,
  // 1 m from the nearest wall; just short of the wall x = 12.
  const std::vector<Eigen::Vector2d> points = {
      {6.0, 0.0}, {3.0, 0.0}, {5.95, 0.0}};
  const BeamClassification c = ClassifyBeams(pose, points, map, 0.1);
  ASSERT_EQ(c.outlier.size(), 3u);
  EXPECT_FALSE(c.outlier[0]);
  EXPECT_TRUE(c.outlier[1]);
  EXPECT_FALSE(c.outlier[2]);
  EXPECT_EQ(c.inliers, 2);
  EXPECT_EQ(c.outliers, 1);
  EXPECT_TRUE(ClassifyBeams(pose, points, map, 0.01).outlier[2]);
}

TEST(CovarianceEllipse, AxesFromTheEigenvaluesAtTheSigmas) {
  Eigen::Matrix2d c;
  c << 4.0, 0.0, 0.0, 1.0;
  const Ellipse e = CovarianceEllipse(c, 3.0);
  EXPECT_NEAR(e.semi_major_m, 6.0, 1e-12);
  EXPECT_NEAR(e.semi_minor_m, 3.0, 1e-12);
  EXPECT_NEAR(std::abs(std::cos(e.angle_rad)), 1.0, 1e-12);
  // The same rotated by 30 degrees.
  const Eigen::Matrix2d r = Pose2(0, 0, DegToRad(30.0)).rotation();
  const Ellipse turned = CovarianceEllipse(r * c * r.transpose(), 3.0);
  EXPECT_NEAR(turned.semi_major_m, 6.0, 1e-9);
  EXPECT_NEAR(turned.semi_minor_m, 3.0, 1e-9);
  EXPECT_NEAR(
      std::abs(NormalizeAngle(2.0 * (turned.angle_rad - DegToRad(30.0)))), 0.0,
      1e-9);
  // Rank deficient: a line.
  c << 1.0, 1.0, 1.0, 1.0;
  EXPECT_NEAR(CovarianceEllipse(c, 1.0).semi_minor_m, 0.0, 1e-6);
  EXPECT_NEAR(EllipseCoverage(3.0), 0.98889, 1e-5);
  EXPECT_NEAR(EllipseCoverage(1.0), 0.39347, 1e-5);
}

TEST(Plot, VotesAreAHeatMapDarkestAtTheMostVotedCell) {
  const Map map = test::RoomMap();
  const MapIndex index(map, MapIndexOptions());
  VotingOptions voting;
  voting.cell_size_m = 0.25;
  const VoteGrid votes = VotesAtHeading(test::SweepPoints(map, kSensor, 2),
                                        index, kSensor.theta(), voting);
  ASSERT_GT(votes.width, 0);
  PlotOptions options;
  options.width_px = 800;
  Plot plot(PlotBounds(map, {}), options);
  plot.map_view().DrawVotes(votes);
  const std::string path = PlotTempDir() + "/votes.png";
  plot.Write(path);
  const test::Image image = ReadPng(path);

  const size_t best = std::max_element(votes.votes.begin(), votes.votes.end()) -
                      votes.votes.begin();
  const Eigen::Vector2d center =
      votes.origin + votes.cell_m * Eigen::Vector2d(best % votes.width + 0.5,
                                                    best / votes.width + 0.5);
  // The ramp's end, dark red, nearly opaque over white.
  EXPECT_TRUE(PixelIs(image, plot.map_view().ToPixel(center),
                      Rgb{0.525, 0.05, 0.19}, 12));
  // A cell with no vote stays white.
  size_t none = 0;
  while (none < votes.votes.size() && votes.votes[none] != 0) ++none;
  ASSERT_LT(none, votes.votes.size());
  const Eigen::Vector2d empty_cell =
      votes.origin + votes.cell_m * Eigen::Vector2d(none % votes.width + 0.5,
                                                    none / votes.width + 0.5);
  EXPECT_TRUE(
      PixelIs(image, plot.map_view().ToPixel(empty_cell), Rgb{1, 1, 1}));
}

TEST(Plot, FeaturesAreDrawnAtThePose) {
  const Map map = test::RoomMap();
  const std::vector<Eigen::Vector2d> points =
      test::SweepPoints(map, kSensor, 3);
  const ScanFeatures features = ExtractFeatures(
      points, FeatureOptions::FromSensor(SensorModel::Sim180()));
  ASSERT_FALSE(features.segments.empty());
  ASSERT_FALSE(features.vertices.empty());
  PlotOptions options;
  options.width_px = 800;
  Plot plot(PlotBounds(map, {}), options);
  plot.map_view().DrawFeatures(kSensor, features);
  const std::string path = PlotTempDir() + "/features.png";
  plot.Write(path);
  const test::Image image = ReadPng(path);
  // The longest segment's middle: the segment colour at 60% over white.
  const LineSegment* longest = &features.segments.front();
  for (const LineSegment& s : features.segments) {
    if ((s.b - s.a).norm() > (longest->b - longest->a).norm()) longest = &s;
  }
  const Rgb& c = options.colours.feature_segment;
  const Rgb blended{0.4 + 0.6 * c.r, 0.4 + 0.6 * c.g, 0.4 + 0.6 * c.b};
  EXPECT_TRUE(PixelIs(
      image,
      plot.map_view().ToPixel(kSensor * (0.5 * (longest->a + longest->b))),
      blended, 10));
  // A vertex's square outline, 5 px right of its centre.
  const Eigen::Vector2d vertex =
      plot.map_view().ToPixel(kSensor * features.vertices.front().point);
  EXPECT_TRUE(PixelIs(image, vertex + Eigen::Vector2d(5.0, 0.0),
                      options.colours.feature_vertex, 40));
}

TEST(Plot, PolylineIsSolidThroughItsPointsWithDots) {
  // A chart's frame: units that are not metres.
  PlotOptions options;
  options.width_px = 600;
  Plot plot(Bounds{Eigen::Vector2d(0, 0), Eigen::Vector2d(100, 50)}, options);
  PlotView& view = plot.map_view();
  const Rgb red{0.8, 0.1, 0.1}, blue{0.1, 0.1, 0.8};
  view.DrawPolyline({{10, 10}, {50, 40}, {90, 10}}, red, 3.0, false, 4.0);
  view.DrawPolyline({{10, 25}, {90, 25}}, blue, 3.0, true);
  view.DrawLabel(Eigen::Vector2d(50, 5), "label", blue, {0, 0}, 0.5);
  const std::string path = PlotTempDir() + "/polyline.png";
  plot.Write(path);
  const test::Image image = ReadPng(path);
  // Along the first leg, at a point and in its dot's rim.
  EXPECT_TRUE(PixelIs(image, view.ToPixel(Eigen::Vector2d(30, 25)), red, 40));
  EXPECT_TRUE(PixelIs(image, view.ToPixel(Eigen::Vector2d(90, 10)), red, 40));
  EXPECT_TRUE(PixelIs(
      image, view.ToPixel(Eigen::Vector2d(90, 10)) + Eigen::Vector2d(0, 3), red,
      40));
  // Dashed: both colour and gaps along the blue line.
  int on = 0, off = 0;
  for (double x = 60; x < 88; x += 0.25) {
    const bool blue_here =
        PixelIs(image, view.ToPixel(Eigen::Vector2d(x, 25)), blue, 60);
    ++(blue_here ? on : off);
  }
  EXPECT_GT(on, 10);
  EXPECT_GT(off, 10);
}

}  // namespace
}  // namespace lrfcal
