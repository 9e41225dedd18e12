#ifndef LRFCAL_PLOT_PLOT_H_
#define LRFCAL_PLOT_PLOT_H_

// Plots of maps, poses and scans, drawn with cairo: a canvas whose views map
// metres to pixels at equal aspect, drawing functions in the map frame, a
// legend, and output as PNG, SVG or PDF by the file's extension.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/map.h"
#include "core/pose2.h"

typedef struct _cairo cairo_t;  // keeps cairo.h out of this header

namespace lrfcal {

// The studies' figures draw these (features/internal/features.h,
// solvers/internal/voting.h); declared only, so that this public header
// does not include the implementation's.
struct ScanFeatures;
struct VoteGrid;

// A colour, channels in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

// The colours of the plot's elements. The defaults are the Okabe-Ito
// palette, which stays distinct under the common colour-vision deficiencies.
struct PlotColours {
  Rgb wall{0.10, 0.10, 0.10};
  Rgb guess{0.902, 0.624, 0.0};       // orange
  Rgb estimate{0.0, 0.447, 0.698};    // blue
  Rgb truth{0.0, 0.620, 0.451};       // bluish green
  Rgb candidate{0.80, 0.475, 0.655};  // reddish purple
  Rgb inlier{0.337, 0.706, 0.914};    // sky blue
  Rgb outlier{0.835, 0.369, 0.0};     // vermillion
  Rgb path{0.40, 0.22, 0.60};         // purple
  Rgb bound{0.45, 0.45, 0.45};        // the Cramer-Rao bound's ellipse
  Rgb feature_segment{0.067, 0.467, 0.20};
  Rgb feature_vertex{0.533, 0.133, 0.333};
  Rgb grid{0.90, 0.90, 0.90};
  Rgb text{0.0, 0.0, 0.0};
};

struct PlotOptions {
  // Width of the image; its height follows from the view's aspect and the
  // legend (Plot::height_px()).
  int width_px = 1200;
  // The map view is at most this high; a taller view shrinks to fit (and
  // shows more of the map on its sides).
  int max_view_height_px = 1200;
  // White space around the image's content.
  int margin_px = 14;
  double font_px = 13.0;
  double wall_width_px = 2.0;
  // A pose is an arrow of this length whatever the scale: a heading must
  // stay readable on a 100 m map.
  double arrow_px = 30.0;
  // Side of the zoomed inset (Plot::AddInset), square.
  int inset_px = 250;
  PlotColours colours;

  bool IsValid(std::string* error) const;
};

enum class PlotFormat { kPng, kSvg, kPdf };
// The format of 'path' by its extension, .png, .svg or .pdf (any case).
// Throws InputError naming 'path' otherwise.
PlotFormat PlotFormatOf(const std::string& path);

enum class Fill { kFilled, kHollow };

// Which beams' end points, moved by a pose, lie farther than a threshold
// from every wall.
struct BeamClassification {
  std::vector<bool> outlier;  // one per beam
  int inliers = 0;
  int outliers = 0;
};
BeamClassification ClassifyBeams(
    const Pose2& T_map_sensor,
    const std::vector<Eigen::Vector2d>& points_sensor, const Map& map,
    double outlier_threshold_m);

// The semi-axes (major first) and the angle of the major axis, radians,
// map frame, of the ellipse of Mahalanobis radius 'sigmas' of the 2x2
// 'covariance'. CHECKs that it is finite.
struct Ellipse {
  double semi_major_m = 0.0;
  double semi_minor_m = 0.0;
  double angle_rad = 0.0;
};
Ellipse CovarianceEllipse(const Eigen::Matrix2d& covariance, double sigmas);

// How much of a 2-D normal distribution lies within Mahalanobis radius
// 'sigmas': 1 - exp(-sigmas^2 / 2) (98.9% at 3 sigma, not 1-D's 99.7%).
double EllipseCoverage(double sigmas);

// A rectangle of the image, in pixels (x right, y down).
struct PixelRect {
  double x = 0.0;
  double y = 0.0;
  double width = 0.0;
  double height = 0.0;
};

// One area of a plot that shows part of the map frame at equal aspect, x to
// the right and y up. Drawing is clipped to the area. Sizes of markers,
// arrows and lines are in pixels, so they read the same at any scale.
class PlotView {
 public:
  // The image pixel of 'p_map' (x right, y down, origin top-left).
  Eigen::Vector2d ToPixel(const Eigen::Vector2d& p_map) const;
  double pixels_per_metre() const { return pixels_per_metre_; }
  const PixelRect& rect() const { return rect_; }
  // The part of the map frame the view shows.
  Bounds VisibleBounds() const;

  // Light grid lines at a round spacing, labelled in metres along the
  // left and bottom edges (outside the view, in the margin).
  void DrawAxes();
  // A bar of a round length at the view's lower left, labelled.
  void DrawScaleBar();
  void DrawWalls(const Map& map);
  // An arrow from the pose's position along its heading, 'length_factor'
  // times the options' arrow length; a disc (or ring) at the position.
  void DrawPose(const Pose2& pose, const Rgb& colour, Fill fill = Fill::kFilled,
                double length_factor = 1.0);
  // A position without a heading: a ringed disc.
  void DrawPosition(const Eigen::Vector2d& p_map, const Rgb& colour);
  // A heading without a position, drawn dashed from 'at'.
  void DrawHeading(const Eigen::Vector2d& at, double heading_rad,
                   const Rgb& colour);
  // The line x = 'value_m' ('vertical') or y = 'value_m', dashed.
  void DrawCoordinateLine(bool vertical, double value_m, const Rgb& colour);
  // The ellipse of Mahalanobis radius 'sigmas' of the 2x2 position
  // 'covariance' (m^2) around 'center', filled lightly; dashed outline when
  // 'dashed'.
  void DrawEllipse(const Eigen::Vector2d& center,
                   const Eigen::Matrix2d& covariance, double sigmas,
                   const Rgb& colour, bool dashed = false);
  // The beams 'points_sensor' from 'T_map_sensor': faint rays with dots at
  // their end points for inliers, strong rays and crosses for the outliers
  // of ClassifyBeams. Returns the classification.
  BeamClassification DrawBeams(
      const Pose2& T_map_sensor,
      const std::vector<Eigen::Vector2d>& points_sensor, const Map& map,
      double outlier_threshold_m);
  // A dashed polyline through 'points_map' with a dot at each point.
  void DrawPath(const std::vector<Eigen::Vector2d>& points_map,
                const Rgb& colour);
  // The vote accumulator as a heat map, transparent where there are no
  // votes, darkest red at the most.
  void DrawVotes(const VoteGrid& votes);
  // The segments (thick lines) and vertices (squares) of a scan's features,
  // in the sensor frame, moved by 'T_map_sensor'.
  void DrawFeatures(const Pose2& T_map_sensor, const ScanFeatures& features);
  // A cross ('x') of half-width 'half_px' at 'p_map', with a white halo:
  // a sensor that failed, where it was guessed to be.
  void DrawCross(const Eigen::Vector2d& p_map, const Rgb& colour,
                 double half_px = 7.0);
  // Dots of 'radius_px' at 'points_map' (beam end points of an overview).
  void DrawPoints(const std::vector<Eigen::Vector2d>& points_map,
                  const Rgb& colour, double radius_px = 1.7);
  // A polyline through 'points_map', 'width_px' wide, solid or dashed, with
  // a dot of radius 'dot_px' at each point (none at 0): a chart's curve or
  // axis (the view's frame need not be metres).
  void DrawPolyline(const std::vector<Eigen::Vector2d>& points_map,
                    const Rgb& colour, double width_px = 2.0,
                    bool dashed = false, double dot_px = 0.0);
  // 'text' at 'p_map', offset by 'offset_px' (pixels, x right, y down),
  // starting there ('align' 0), centred on it (0.5) or ending there (1).
  void DrawLabel(const Eigen::Vector2d& p_map, const std::string& text,
                 const Rgb& colour,
                 const Eigen::Vector2d& offset_px = Eigen::Vector2d(6, -6),
                 double align = 0.0);

 private:
  friend class Plot;
  PlotView(cairo_t* cr, const PlotOptions* options, const PixelRect& rect,
           const Bounds& view);
  void Begin() const;  // save and clip to the view
  void End() const;

  cairo_t* cr_;                 // owned by the Plot
  const PlotOptions* options_;  // the Plot's
  PixelRect rect_;
  Eigen::Vector2d center_m_ = Eigen::Vector2d::Zero();
  double pixels_per_metre_ = 1.0;
};

// What a legend row shows beside its text.
enum class LegendSymbol {
  kNone,  // text only, in the row's colour
  kLine,
  kDashedLine,
  kArrow,
  kHollowArrow,
  kDashedArrow,  // hollow head
  kRing,
  kDot,
  kCross,
  kEllipse,
  kDashedEllipse,
  kPatch,
};

// A plot: a title, a map view, an optional zoomed inset below it on the
// right, and a legend below it on the left. Drawing goes to a cairo
// recording surface, so that one plot can be written in any format.
class Plot {
 public:
  // A plot of 'view' (map frame, metres) at equal aspect. CHECKs the
  // options and that 'view' has a positive width and height.
  Plot(const Bounds& view, const PlotOptions& options);
  ~Plot();
  Plot(Plot&&) noexcept;
  Plot& operator=(Plot&&) noexcept;
  Plot(const Plot&) = delete;
  Plot& operator=(const Plot&) = delete;

  const PlotOptions& options() const { return *options_; }
  int width_px() const { return options_->width_px; }
  // The image's height with the legend rows added so far.
  int height_px() const;

  void SetTitle(const std::string& title);
  PlotView& map_view() { return *map_view_; }
  // A square view of side 'side_m' around 'center_m', below the map view
  // on the right, with 'title' above it. CHECKs that there is none yet.
  PlotView& AddInset(const Eigen::Vector2d& center_m, double side_m,
                     const std::string& title);
  PlotView* inset() { return inset_.get(); }
  void AddLegend(LegendSymbol symbol, const Rgb& colour,
                 const std::string& text);

  // Writes the plot to 'path' in the format of its extension, through a
  // temporary file renamed into place. Throws InputError naming 'path' for
  // an unknown extension or when it cannot be written.
  void Write(const std::string& path) const;

 private:
  struct Surface;  // the recording surface and its context
  struct LegendRow {
    LegendSymbol symbol;
    Rgb colour;
    std::string text;
  };

  double LegendTop() const;
  void DrawFrame(cairo_t* cr) const;
  void DrawLegend(cairo_t* cr) const;

  std::unique_ptr<PlotOptions> options_;  // stable address for the views
  std::unique_ptr<Surface> surface_;
  std::unique_ptr<PlotView> map_view_;
  std::unique_ptr<PlotView> inset_;
  std::string title_;
  std::string inset_title_;
  std::vector<LegendRow> legend_;
};

// The bounds of 'map' grown to hold 'points', then by 'pad_fraction' of the
// larger side on every side.
Bounds PlotBounds(const Map& map, const std::vector<Eigen::Vector2d>& points,
                  double pad_fraction = 0.03);

}  // namespace lrfcal

#endif  // LRFCAL_PLOT_PLOT_H_
