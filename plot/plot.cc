#include "plot/plot.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/internal/file_io.h"
#include "features/internal/features.h"
#include "solvers/internal/voting.h"

namespace lrfcal {
namespace {

constexpr const char* kFont = "DejaVu Sans";
// Layout, in multiples of the font size: the title line, the room for the
// axis labels left of and below the map view, a legend row, the symbol
// column of the legend.
constexpr double kTitleRows = 1.9;
constexpr double kLeftAxisFonts = 4.4;
constexpr double kBottomAxisFonts = 2.4;
constexpr double kLegendRowFonts = 1.5;
constexpr double kSymbolFonts = 3.2;
// Grid lines about this many pixels apart.
constexpr double kGridSpacingPx = 110.0;
// A flat view (a corridor) still gets this fraction of the width in height,
// showing more of the map above and below.
constexpr double kMinViewAspect = 0.2;

void SetColour(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void SetFont(cairo_t* cr, double size_px) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

// 'text' with its baseline at y; 'align' 0 left, 0.5 centre, 1 right of x.
// A white halo keeps it legible over beams and walls.
void ShowText(cairo_t* cr, double x, double y, const std::string& text,
              const Rgb& colour, double align = 0.0, bool halo = false) {
  const double left = x - align * TextWidth(cr, text);
  cairo_move_to(cr, left, y);
  if (halo) {
    cairo_text_path(cr, text.c_str());
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 3.0);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_move_to(cr, left, y);
  }
  SetColour(cr, colour);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
}

// Words of 'text' in lines no wider than 'width' (a longer word gets its own
// line).
std::vector<std::string> WrapText(cairo_t* cr, const std::string& text,
                                  double width) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && TextWidth(cr, longer) > width) {
      lines.push_back(line);
      line = word;
    } else {
      line = longer;
    }
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

// The smallest of 1, 2, 5 times a power of ten that is >= 'value' > 0.
double NiceCeil(double value) {
  const double power = std::pow(10.0, std::floor(std::log10(value)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= value * (1.0 - 1e-9)) return m * power;
  }
  return 10.0 * power;
}

// A tick value as text: no more decimals than the step needs.
std::string TickText(double value, double step) {
  const int decimals =
      std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", decimals,
                std::abs(value) < 0.5 * step ? 0.0 : value);
  return text;
}

// A length with the unit that keeps it between 1 and 1000.
std::string LengthText(double metres) {
  char text[32];
  if (metres >= 1.0) {
    std::snprintf(text, sizeof(text), "%g m", metres);
  } else if (metres >= 1e-3) {
    std::snprintf(text, sizeof(text), "%g mm", metres * 1e3);
  } else {
    std::snprintf(text, sizeof(text), "%g \u00b5m", metres * 1e6);
  }
  return text;
}

// The shaft of an arrow from pixel 'from' to 'to' (up to the head's base),
// and its head at 'to'.
void ShaftPath(cairo_t* cr, const Eigen::Vector2d& from,
               const Eigen::Vector2d& to, double head_px) {
  const Eigen::Vector2d base = to - head_px * (to - from).normalized();
  cairo_move_to(cr, from.x(), from.y());
  cairo_line_to(cr, base.x(), base.y());
}

void HeadPath(cairo_t* cr, const Eigen::Vector2d& from,
              const Eigen::Vector2d& to, double head_px) {
  const Eigen::Vector2d d = (to - from).normalized();
  const Eigen::Vector2d n(-d.y(), d.x());
  const Eigen::Vector2d base = to - head_px * d;
  cairo_move_to(cr, to.x(), to.y());
  cairo_line_to(cr, base.x() + 0.45 * head_px * n.x(),
                base.y() + 0.45 * head_px * n.y());
  cairo_line_to(cr, base.x() - 0.45 * head_px * n.x(),
                base.y() - 0.45 * head_px * n.y());
  cairo_close_path(cr);
}

// An arrow of 'colour' with a white halo; the head is filled, or white with
// a coloured outline when hollow; a dashed arrow has a dashed shaft.
void DrawArrow(cairo_t* cr, const Eigen::Vector2d& from,
               const Eigen::Vector2d& to, const Rgb& colour, Fill fill,
               double width_px, bool dashed = false) {
  const double head = 4.5 * width_px;
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (!dashed) {
    ShaftPath(cr, from, to, head);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, width_px + 2.5);
    cairo_stroke(cr);
  }
  HeadPath(cr, from, to, head);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, width_px + 2.5);
  cairo_stroke_preserve(cr);
  if (fill == Fill::kFilled) SetColour(cr, colour);
  cairo_fill_preserve(cr);
  SetColour(cr, colour);
  cairo_set_line_width(cr, width_px);
  cairo_stroke(cr);
  if (dashed) {
    const double dash[] = {5.0, 3.5};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  }
  ShaftPath(cr, from, to, head);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void DrawDisc(cairo_t* cr, const Eigen::Vector2d& p, double radius,
              const Rgb& colour, Fill fill) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, p.x(), p.y(), radius, 0.0, 2.0 * M_PI);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 4.0);
  cairo_stroke_preserve(cr);
  if (fill == Fill::kFilled) {
    SetColour(cr, colour);
  } else {
    cairo_set_source_rgb(cr, 1, 1, 1);
  }
  cairo_fill_preserve(cr);
  SetColour(cr, colour);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
}

// Vote heat map colour for 'f' = votes / most votes in [0, 1]: from a pale
// translucent yellow to an opaque dark red, premultiplied ARGB32.
uint32_t HeatColour(double f) {
  if (f <= 0.0) return 0;
  struct Stop {
    double f, r, g, b, a;
  };
  static const Stop stops[] = {{0.0, 1.00, 0.96, 0.70, 0.15},
                               {0.4, 1.00, 0.70, 0.30, 0.45},
                               {0.75, 0.89, 0.10, 0.11, 0.75},
                               {1.0, 0.50, 0.0, 0.15, 0.95}};
  int k = 0;
  while (k < 2 && f > stops[k + 1].f) ++k;
  const Stop& lo = stops[k];
  const Stop& hi = stops[k + 1];
  const double t = std::clamp((f - lo.f) / (hi.f - lo.f), 0.0, 1.0);
  auto mix = [t](double a, double b) { return a + t * (b - a); };
  const double a = mix(lo.a, hi.a);
  auto byte = [](double v) {
    return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
  };
  return byte(a) << 24 | byte(mix(lo.r, hi.r) * a) << 16 |
         byte(mix(lo.g, hi.g) * a) << 8 | byte(mix(lo.b, hi.b) * a);
}

cairo_status_t AppendToString(void* closure, const unsigned char* data,
                              unsigned int length) {
  static_cast<std::string*>(closure)->append(
      reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// Where a legend row's symbol goes: from 'left' to 'end' along the row's
// middle line 'mid', in a row 'row' pixels high.
struct SymbolBox {
  Eigen::Vector2d left, end, centre;
  double mid = 0.0;
  double width = 0.0;  // of the symbol
  double row = 0.0;
};

// An ellipse filled lightly, or (dashed) only outlined.
void DrawLegendEllipse(cairo_t* cr, bool dashed, const Rgb& colour,
                       const SymbolBox& box) {
  cairo_save(cr);
  cairo_translate(cr, box.centre.x(), box.centre.y());
  cairo_scale(cr, 0.5 * box.width - 2.0, 0.3 * box.row);
  cairo_arc(cr, 0, 0, 1.0, 0.0, 2.0 * M_PI);
  cairo_restore(cr);
  if (!dashed) {
    SetColour(cr, colour, 0.15);
    cairo_fill_preserve(cr);
  } else {
    const double dash[] = {5.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0.0);
  }
  SetColour(cr, colour);
  cairo_set_line_width(cr, 1.8);
  cairo_stroke(cr);
}

// The heat map's ramp, low to high.
void DrawLegendRamp(cairo_t* cr, const SymbolBox& box) {
  const int n = 8;
  for (int k = 0; k < n; ++k) {
    const uint32_t c = HeatColour((k + 1.0) / n);
    const double a = (c >> 24) / 255.0;
    cairo_set_source_rgba(cr, ((c >> 16) & 255) / 255.0 / a,
                          ((c >> 8) & 255) / 255.0 / a, (c & 255) / 255.0 / a,
                          a);
    const double w = (box.end.x() - box.left.x()) / n;
    cairo_rectangle(cr, box.left.x() + k * w, box.mid - 0.3 * box.row, w + 0.3,
                    0.6 * box.row);
    cairo_fill(cr);
  }
}

// A legend row's symbol in 'colour' (none for kNone).
void DrawLegendSymbol(cairo_t* cr, LegendSymbol symbol, const Rgb& colour,
                      const SymbolBox& box) {
  const Eigen::Vector2d& left = box.left;
  const Eigen::Vector2d& end = box.end;
  const Eigen::Vector2d& centre = box.centre;
  const double mid = box.mid;
  switch (symbol) {
    case LegendSymbol::kNone:
      break;
    case LegendSymbol::kLine:
    case LegendSymbol::kDashedLine: {
      if (symbol == LegendSymbol::kDashedLine) {
        const double dash[] = {6.0, 4.0};
        cairo_set_dash(cr, dash, 2, 0.0);
      }
      SetColour(cr, colour);
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, left.x(), mid);
      cairo_line_to(cr, end.x(), mid);
      cairo_stroke(cr);
      break;
    }
    case LegendSymbol::kDashedArrow:
      DrawArrow(cr, left, end, colour, Fill::kHollow, 2.0, true);
      break;
    case LegendSymbol::kArrow:
    case LegendSymbol::kHollowArrow: {
      const Fill fill =
          symbol == LegendSymbol::kArrow ? Fill::kFilled : Fill::kHollow;
      DrawArrow(cr, left + Eigen::Vector2d(5, 0), end, colour, fill, 2.2);
      DrawDisc(cr, left + Eigen::Vector2d(5, 0),
               fill == Fill::kFilled ? 4.5 : 6.0, colour, fill);
      break;
    }
    case LegendSymbol::kRing:
      DrawDisc(cr, centre, 7.0, colour, Fill::kHollow);
      DrawDisc(cr, centre, 3.0, colour, Fill::kFilled);
      break;
    case LegendSymbol::kDot:
      cairo_arc(cr, centre.x(), centre.y(), 2.5, 0.0, 2.0 * M_PI);
      SetColour(cr, colour);
      cairo_fill(cr);
      break;
    case LegendSymbol::kCross:
      cairo_move_to(cr, centre.x() - 4, mid - 4);
      cairo_line_to(cr, centre.x() + 4, mid + 4);
      cairo_move_to(cr, centre.x() - 4, mid + 4);
      cairo_line_to(cr, centre.x() + 4, mid - 4);
      SetColour(cr, colour);
      cairo_set_line_width(cr, 1.8);
      cairo_stroke(cr);
      break;
    case LegendSymbol::kEllipse:
    case LegendSymbol::kDashedEllipse:
      DrawLegendEllipse(cr, symbol == LegendSymbol::kDashedEllipse, colour,
                        box);
      break;
    case LegendSymbol::kPatch:
      DrawLegendRamp(cr, box);
      break;
  }
}

}  // namespace

bool PlotOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (width_px < 200 || width_px > 20000) {
    return fail("width_px must be in [200, 20000]");
  }
  if (max_view_height_px < 100 || max_view_height_px > 20000) {
    return fail("max_view_height_px must be in [100, 20000]");
  }
  if (margin_px < 0 || margin_px > width_px / 4) {
    return fail("margin_px must be in [0, width_px / 4]");
  }
  if (!(font_px >= 4.0 && font_px <= 100.0)) {
    return fail("font_px must be in [4, 100]");
  }
  if (!(wall_width_px > 0.0 && wall_width_px <= 50.0)) {
    return fail("wall_width_px must be in (0, 50]");
  }
  if (!(arrow_px > 0.0 && arrow_px <= width_px)) {
    return fail("arrow_px must be in (0, width_px]");
  }
  if (inset_px < 50 || inset_px > width_px / 2) {
    return fail("inset_px must be in [50, width_px / 2]");
  }
  return true;
}

PlotFormat PlotFormatOf(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  std::string extension;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
    extension = path.substr(dot);
  }
  std::string lower = extension;
  for (char& c : lower) c = static_cast<char>(std::tolower(c));
  if (lower == ".png") return PlotFormat::kPng;
  if (lower == ".svg") return PlotFormat::kSvg;
  if (lower == ".pdf") return PlotFormat::kPdf;
  throw InputError(
      path, 0,
      (extension.empty() ? std::string("no plot format extension")
                         : "unknown plot format '" + extension + "'") +
          " (want .png, .svg or .pdf)");
}

BeamClassification ClassifyBeams(
    const Pose2& T_map_sensor,
    const std::vector<Eigen::Vector2d>& points_sensor, const Map& map,
    double outlier_threshold_m) {
  CHECK_GE(outlier_threshold_m, 0.0);
  BeamClassification result;
  result.outlier.reserve(points_sensor.size());
  for (const Eigen::Vector2d& p : points_sensor) {
    const ClosestPoint closest = map.FindClosest(T_map_sensor * p);
    const bool outlier =
        closest.segment < 0 || closest.distance > outlier_threshold_m;
    result.outlier.push_back(outlier);
    ++(outlier ? result.outliers : result.inliers);
  }
  return result;
}

Ellipse CovarianceEllipse(const Eigen::Matrix2d& covariance, double sigmas) {
  CHECK(covariance.allFinite()) << covariance;
  CHECK_GE(sigmas, 0.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(
      0.5 * (covariance + covariance.transpose()));
  // Eigenvalues ascending; rounding can leave a zero one slightly negative.
  const Eigen::Vector2d values = solver.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d major = solver.eigenvectors().col(1);
  Ellipse e;
  e.semi_major_m = sigmas * std::sqrt(values(1));
  e.semi_minor_m = sigmas * std::sqrt(values(0));
  e.angle_rad = std::atan2(major.y(), major.x());
  return e;
}

double EllipseCoverage(double sigmas) {
  return 1.0 - std::exp(-0.5 * sigmas * sigmas);
}

Bounds PlotBounds(const Map& map, const std::vector<Eigen::Vector2d>& points,
                  double pad_fraction) {
  Bounds b = map.bounds();
  bool any = !map.empty();
  for (const Eigen::Vector2d& p : points) {
    if (!p.allFinite()) continue;
    if (!any) {
      b.min = b.max = p;
      any = true;
    }
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  const Eigen::Vector2d size = b.max - b.min;
  // A single point, or nothing, still gets a view: a metre around it.
  const double pad = std::max(pad_fraction * size.maxCoeff(), 0.5);
  b.min -= Eigen::Vector2d::Constant(pad);
  b.max += Eigen::Vector2d::Constant(pad);
  return b;
}

// --- PlotView ---------------------------------------------------------------

PlotView::PlotView(cairo_t* cr, const PlotOptions* options,
                   const PixelRect& rect, const Bounds& view)
    : cr_(cr), options_(options), rect_(rect) {
  const Eigen::Vector2d size = view.max - view.min;
  CHECK(size.allFinite() && size.x() > 0.0 && size.y() > 0.0)
      << "empty view " << view.min.transpose() << " .. "
      << view.max.transpose();
  center_m_ = 0.5 * (view.min + view.max);
  pixels_per_metre_ = std::min(rect.width / size.x(), rect.height / size.y());
}

Eigen::Vector2d PlotView::ToPixel(const Eigen::Vector2d& p_map) const {
  return Eigen::Vector2d(rect_.x + 0.5 * rect_.width +
                             (p_map.x() - center_m_.x()) * pixels_per_metre_,
                         rect_.y + 0.5 * rect_.height -
                             (p_map.y() - center_m_.y()) * pixels_per_metre_);
}

Bounds PlotView::VisibleBounds() const {
  const Eigen::Vector2d half(0.5 * rect_.width / pixels_per_metre_,
                             0.5 * rect_.height / pixels_per_metre_);
  return Bounds{center_m_ - half, center_m_ + half};
}

void PlotView::Begin() const {
  cairo_save(cr_);
  cairo_rectangle(cr_, rect_.x, rect_.y, rect_.width, rect_.height);
  cairo_clip(cr_);
  cairo_set_dash(cr_, nullptr, 0, 0.0);
}

void PlotView::End() const { cairo_restore(cr_); }

void PlotView::DrawAxes() {
  const Bounds visible = VisibleBounds();
  const double step = NiceCeil(kGridSpacingPx / pixels_per_metre_);
  const PlotColours& colours = options_->colours;
  Begin();
  SetColour(cr_, colours.grid);
  cairo_set_line_width(cr_, 1.0);
  for (double x = std::ceil(visible.min.x() / step) * step;
       x <= visible.max.x(); x += step) {
    const double px = ToPixel(Eigen::Vector2d(x, 0)).x();
    cairo_move_to(cr_, px, rect_.y);
    cairo_line_to(cr_, px, rect_.y + rect_.height);
  }
  for (double y = std::ceil(visible.min.y() / step) * step;
       y <= visible.max.y(); y += step) {
    const double py = ToPixel(Eigen::Vector2d(0, y)).y();
    cairo_move_to(cr_, rect_.x, py);
    cairo_line_to(cr_, rect_.x + rect_.width, py);
  }
  cairo_stroke(cr_);
  End();

  // Labels outside the view, so not clipped to it.
  cairo_save(cr_);
  const double font = options_->font_px * 0.9;
  SetFont(cr_, font);
  const Rgb label{0.3, 0.3, 0.3};
  const double bottom = rect_.y + rect_.height + 1.3 * font;
  for (double x = std::ceil(visible.min.x() / step) * step;
       x <= visible.max.x(); x += step) {
    ShowText(cr_, ToPixel(Eigen::Vector2d(x, 0)).x(), bottom, TickText(x, step),
             label, 0.5);
  }
  for (double y = std::ceil(visible.min.y() / step) * step;
       y <= visible.max.y(); y += step) {
    ShowText(cr_, rect_.x - 0.4 * font,
             ToPixel(Eigen::Vector2d(0, y)).y() + 0.35 * font,
             TickText(y, step), label, 1.0);
  }
  ShowText(cr_, rect_.x + rect_.width, bottom + 1.1 * font, "x (m)", label,
           1.0);
  // Upright along the left edge: above the view it would run into the
  // title.
  cairo_save(cr_);
  cairo_translate(cr_,
                  rect_.x - kLeftAxisFonts * options_->font_px + 1.1 * font,
                  rect_.y + 0.5 * rect_.height);
  cairo_rotate(cr_, -0.5 * M_PI);
  ShowText(cr_, 0.0, 0.0, "y (m)", label, 0.5);
  cairo_restore(cr_);
  cairo_restore(cr_);
}

void PlotView::DrawScaleBar() {
  const double target = 0.3 * rect_.width / pixels_per_metre_;
  double length = NiceCeil(target);
  if (length > target * 1.01) length = NiceCeil(target / 2.5);
  const double px = length * pixels_per_metre_;
  const double x0 = rect_.x + 0.06 * rect_.width;
  const double y0 = rect_.y + rect_.height - 0.07 * rect_.height;
  Begin();
  cairo_set_source_rgb(cr_, 0.15, 0.15, 0.15);
  cairo_set_line_width(cr_, 2.0);
  cairo_move_to(cr_, x0, y0 - 4);
  cairo_line_to(cr_, x0, y0);
  cairo_line_to(cr_, x0 + px, y0);
  cairo_line_to(cr_, x0 + px, y0 - 4);
  cairo_stroke(cr_);
  SetFont(cr_, options_->font_px * 0.9);
  ShowText(cr_, x0 + 0.5 * px, y0 - 6, LengthText(length),
           Rgb{0.15, 0.15, 0.15}, 0.5, true);
  End();
}

void PlotView::DrawWalls(const Map& map) {
  Begin();
  SetColour(cr_, options_->colours.wall);
  cairo_set_line_width(cr_, options_->wall_width_px);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_SQUARE);
  for (const Segment& s : map.segments()) {
    const Eigen::Vector2d a = ToPixel(s.a), b = ToPixel(s.b);
    cairo_move_to(cr_, a.x(), a.y());
    cairo_line_to(cr_, b.x(), b.y());
  }
  cairo_stroke(cr_);
  End();
}

void PlotView::DrawPose(const Pose2& pose, const Rgb& colour, Fill fill,
                        double length_factor) {
  const Eigen::Vector2d p = ToPixel(pose.translation());
  const double length = options_->arrow_px * length_factor;
  // Pixels have y down: the heading turns the other way.
  const Eigen::Vector2d tip =
      p +
      length * Eigen::Vector2d(std::cos(pose.theta()), -std::sin(pose.theta()));
  Begin();
  DrawArrow(cr_, p, tip, colour, fill, 2.2);
  DrawDisc(cr_, p, fill == Fill::kFilled ? 4.5 : 6.5, colour, fill);
  End();
}

void PlotView::DrawPosition(const Eigen::Vector2d& p_map, const Rgb& colour) {
  const Eigen::Vector2d p = ToPixel(p_map);
  Begin();
  DrawDisc(cr_, p, 8.0, colour, Fill::kHollow);
  DrawDisc(cr_, p, 3.5, colour, Fill::kFilled);
  End();
}

void PlotView::DrawHeading(const Eigen::Vector2d& at, double heading_rad,
                           const Rgb& colour) {
  const Eigen::Vector2d p = ToPixel(at);
  const Eigen::Vector2d tip =
      p + 1.9 * options_->arrow_px *
              Eigen::Vector2d(std::cos(heading_rad), -std::sin(heading_rad));
  Begin();
  DrawArrow(cr_, p, tip, colour, Fill::kHollow, 2.0, true);
  End();
}

void PlotView::DrawCoordinateLine(bool vertical, double value_m,
                                  const Rgb& colour) {
  const Eigen::Vector2d p = ToPixel(Eigen::Vector2d(value_m, value_m));
  Begin();
  const double dash[] = {8.0, 5.0};
  cairo_set_dash(cr_, dash, 2, 0.0);
  SetColour(cr_, colour);
  cairo_set_line_width(cr_, 2.0);
  if (vertical) {
    cairo_move_to(cr_, p.x(), rect_.y);
    cairo_line_to(cr_, p.x(), rect_.y + rect_.height);
  } else {
    cairo_move_to(cr_, rect_.x, p.y());
    cairo_line_to(cr_, rect_.x + rect_.width, p.y());
  }
  cairo_stroke(cr_);
  End();
}

void PlotView::DrawEllipse(const Eigen::Vector2d& center,
                           const Eigen::Matrix2d& covariance, double sigmas,
                           const Rgb& colour, bool dashed) {
  const Ellipse e = CovarianceEllipse(covariance, sigmas);
  const Eigen::Vector2d major(std::cos(e.angle_rad), std::sin(e.angle_rad));
  const Eigen::Vector2d minor(-major.y(), major.x());
  Begin();
  constexpr int kSteps = 90;
  for (int k = 0; k < kSteps; ++k) {
    const double t = 2.0 * M_PI * k / kSteps;
    const Eigen::Vector2d q =
        ToPixel(center + e.semi_major_m * std::cos(t) * major +
                e.semi_minor_m * std::sin(t) * minor);
    if (k == 0) {
      cairo_move_to(cr_, q.x(), q.y());
    } else {
      cairo_line_to(cr_, q.x(), q.y());
    }
  }
  cairo_close_path(cr_);
  if (!dashed) {
    SetColour(cr_, colour, 0.15);
    cairo_fill_preserve(cr_);
  } else {
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr_, dash, 2, 0.0);
  }
  SetColour(cr_, colour);
  cairo_set_line_width(cr_, 1.8);
  cairo_stroke(cr_);
  End();
}

BeamClassification PlotView::DrawBeams(
    const Pose2& T_map_sensor,
    const std::vector<Eigen::Vector2d>& points_sensor, const Map& map,
    double outlier_threshold_m) {
  const BeamClassification beams =
      ClassifyBeams(T_map_sensor, points_sensor, map, outlier_threshold_m);
  const PlotColours& colours = options_->colours;
  const Eigen::Vector2d origin = ToPixel(T_map_sensor.translation());
  Begin();
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
  // Rays, each kind as one path: where rays overlap near the sensor they do
  // not pile up into a dark blot.
  for (const bool outliers : {false, true}) {
    for (size_t i = 0; i < points_sensor.size(); ++i) {
      if (beams.outlier[i] != outliers) continue;
      const Eigen::Vector2d end = ToPixel(T_map_sensor * points_sensor[i]);
      cairo_move_to(cr_, origin.x(), origin.y());
      cairo_line_to(cr_, end.x(), end.y());
    }
    SetColour(cr_, outliers ? colours.outlier : colours.inlier,
              outliers ? 0.55 : 0.22);
    cairo_set_line_width(cr_, outliers ? 1.0 : 0.8);
    cairo_stroke(cr_);
  }
  for (size_t i = 0; i < points_sensor.size(); ++i) {
    if (beams.outlier[i]) continue;
    const Eigen::Vector2d end = ToPixel(T_map_sensor * points_sensor[i]);
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, end.x(), end.y(), 1.7, 0.0, 2.0 * M_PI);
  }
  SetColour(cr_, colours.inlier);
  cairo_fill(cr_);
  for (size_t i = 0; i < points_sensor.size(); ++i) {
    if (!beams.outlier[i]) continue;
    const Eigen::Vector2d end = ToPixel(T_map_sensor * points_sensor[i]);
    cairo_move_to(cr_, end.x() - 3.5, end.y() - 3.5);
    cairo_line_to(cr_, end.x() + 3.5, end.y() + 3.5);
    cairo_move_to(cr_, end.x() - 3.5, end.y() + 3.5);
    cairo_line_to(cr_, end.x() + 3.5, end.y() - 3.5);
  }
  SetColour(cr_, colours.outlier);
  cairo_set_line_width(cr_, 1.8);
  cairo_stroke(cr_);
  End();
  return beams;
}

void PlotView::DrawPath(const std::vector<Eigen::Vector2d>& points_map,
                        const Rgb& colour) {
  if (points_map.empty()) return;
  Begin();
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr_, dash, 2, 0.0);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  for (size_t i = 0; i < points_map.size(); ++i) {
    const Eigen::Vector2d p = ToPixel(points_map[i]);
    if (i == 0) {
      cairo_move_to(cr_, p.x(), p.y());
    } else {
      cairo_line_to(cr_, p.x(), p.y());
    }
  }
  SetColour(cr_, colour);
  cairo_set_line_width(cr_, 1.8);
  cairo_stroke(cr_);
  for (const Eigen::Vector2d& m : points_map) {
    const Eigen::Vector2d p = ToPixel(m);
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, p.x(), p.y(), 2.6, 0.0, 2.0 * M_PI);
  }
  cairo_fill(cr_);
  End();
}

void PlotView::DrawVotes(const VoteGrid& votes) {
  if (votes.width <= 0 || votes.height <= 0) return;
  CHECK_EQ(votes.votes.size(), static_cast<size_t>(votes.width) * votes.height);
  const int32_t most =
      *std::max_element(votes.votes.begin(), votes.votes.end());
  if (most <= 0) return;
  cairo_surface_t* image = cairo_image_surface_create(
      CAIRO_FORMAT_ARGB32, votes.width, votes.height);
  CHECK_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(image);
  unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  for (int y = 0; y < votes.height; ++y) {
    // Image rows go down, the map's y up.
    uint32_t* row = reinterpret_cast<uint32_t*>(
        data + static_cast<size_t>(votes.height - 1 - y) * stride);
    for (int x = 0; x < votes.width; ++x) {
      row[x] = HeatColour(
          static_cast<double>(
              votes.votes[static_cast<size_t>(y) * votes.width + x]) /
          most);
    }
  }
  cairo_surface_mark_dirty(image);
  const Eigen::Vector2d top_left =
      ToPixel(votes.origin + Eigen::Vector2d(0.0, votes.height * votes.cell_m));
  const double scale = votes.cell_m * pixels_per_metre_;
  Begin();
  cairo_translate(cr_, top_left.x(), top_left.y());
  cairo_scale(cr_, scale, scale);
  cairo_set_source_surface(cr_, image, 0, 0);
  // Cells stay cells: no smoothing between them.
  cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
  cairo_paint(cr_);
  End();
  cairo_surface_destroy(image);
}

void PlotView::DrawFeatures(const Pose2& T_map_sensor,
                            const ScanFeatures& features) {
  const PlotColours& colours = options_->colours;
  Begin();
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  for (const LineSegment& s : features.segments) {
    const Eigen::Vector2d a = ToPixel(T_map_sensor * s.a);
    const Eigen::Vector2d b = ToPixel(T_map_sensor * s.b);
    cairo_move_to(cr_, a.x(), a.y());
    cairo_line_to(cr_, b.x(), b.y());
  }
  SetColour(cr_, colours.feature_segment, 0.6);
  cairo_set_line_width(cr_, 5.0);
  cairo_stroke(cr_);
  for (const Vertex& v : features.vertices) {
    const Eigen::Vector2d p = ToPixel(T_map_sensor * v.point);
    cairo_rectangle(cr_, p.x() - 5.0, p.y() - 5.0, 10.0, 10.0);
  }
  SetColour(cr_, colours.feature_vertex);
  cairo_set_line_width(cr_, 2.0);
  cairo_stroke(cr_);
  End();
}

void PlotView::DrawCross(const Eigen::Vector2d& p_map, const Rgb& colour,
                         double half_px) {
  const Eigen::Vector2d p = ToPixel(p_map);
  Begin();
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(cr_, p.x() - half_px, p.y() - half_px);
  cairo_line_to(cr_, p.x() + half_px, p.y() + half_px);
  cairo_move_to(cr_, p.x() - half_px, p.y() + half_px);
  cairo_line_to(cr_, p.x() + half_px, p.y() - half_px);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_set_line_width(cr_, 5.5);
  cairo_stroke_preserve(cr_);
  SetColour(cr_, colour);
  cairo_set_line_width(cr_, 2.8);
  cairo_stroke(cr_);
  End();
}

void PlotView::DrawPoints(const std::vector<Eigen::Vector2d>& points_map,
                          const Rgb& colour, double radius_px) {
  if (points_map.empty()) return;
  Begin();
  for (const Eigen::Vector2d& m : points_map) {
    const Eigen::Vector2d p = ToPixel(m);
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, p.x(), p.y(), radius_px, 0.0, 2.0 * M_PI);
  }
  SetColour(cr_, colour);
  cairo_fill(cr_);
  End();
}

void PlotView::DrawPolyline(const std::vector<Eigen::Vector2d>& points_map,
                            const Rgb& colour, double width_px, bool dashed,
                            double dot_px) {
  if (points_map.empty()) return;
  Begin();
  if (dashed) {
    const double dash[] = {3.0 * width_px, 2.0 * width_px};
    cairo_set_dash(cr_, dash, 2, 0.0);
  }
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  for (size_t i = 0; i < points_map.size(); ++i) {
    const Eigen::Vector2d p = ToPixel(points_map[i]);
    if (i == 0) {
      cairo_move_to(cr_, p.x(), p.y());
    } else {
      cairo_line_to(cr_, p.x(), p.y());
    }
  }
  SetColour(cr_, colour);
  cairo_set_line_width(cr_, width_px);
  cairo_stroke(cr_);
  if (dot_px > 0.0) {
    for (const Eigen::Vector2d& m : points_map) {
      const Eigen::Vector2d p = ToPixel(m);
      cairo_new_sub_path(cr_);
      cairo_arc(cr_, p.x(), p.y(), dot_px, 0.0, 2.0 * M_PI);
    }
    cairo_fill(cr_);
  }
  End();
}

void PlotView::DrawLabel(const Eigen::Vector2d& p_map, const std::string& text,
                         const Rgb& colour, const Eigen::Vector2d& offset_px,
                         double align) {
  const Eigen::Vector2d p = ToPixel(p_map) + offset_px;
  Begin();
  SetFont(cr_, options_->font_px * 0.9);
  ShowText(cr_, p.x(), p.y(), text, colour, align, true);
  End();
}

// --- Plot
// -------------------------------------------------------------------

struct Plot::Surface {
  cairo_surface_t* recording = nullptr;
  cairo_t* cr = nullptr;
  ~Surface() {
    if (cr != nullptr) cairo_destroy(cr);
    if (recording != nullptr) cairo_surface_destroy(recording);
  }
};

Plot::Plot(const Bounds& view, const PlotOptions& options)
    : options_(std::make_unique<PlotOptions>(options)),
      surface_(std::make_unique<Surface>()) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  // Unbounded: the image's height is known only once the legend is.
  surface_->recording =
      cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, nullptr);
  surface_->cr = cairo_create(surface_->recording);
  CHECK_EQ(cairo_status(surface_->cr), CAIRO_STATUS_SUCCESS);

  const double font = options.font_px;
  PixelRect rect;
  rect.x = options.margin_px + kLeftAxisFonts * font;
  rect.y = options.margin_px + kTitleRows * font;
  rect.width = options.width_px - options.margin_px - rect.x;
  const Eigen::Vector2d size = view.max - view.min;
  CHECK(size.allFinite() && size.x() > 0.0 && size.y() > 0.0)
      << "empty view " << view.min.transpose() << " .. "
      << view.max.transpose();
  rect.height = std::clamp(
      rect.width * size.y() / size.x(),
      std::min(kMinViewAspect * rect.width, 1.0 * options.max_view_height_px),
      1.0 * options.max_view_height_px);
  map_view_.reset(new PlotView(surface_->cr, options_.get(), rect, view));
}

Plot::~Plot() = default;
Plot::Plot(Plot&&) noexcept = default;
Plot& Plot::operator=(Plot&&) noexcept = default;

double Plot::LegendTop() const {
  const PixelRect& r = map_view_->rect();
  return r.y + r.height + (kBottomAxisFonts + 1.2) * options_->font_px;
}

void Plot::SetTitle(const std::string& title) { title_ = title; }

PlotView& Plot::AddInset(const Eigen::Vector2d& center_m, double side_m,
                         const std::string& title) {
  CHECK(inset_ == nullptr) << "one inset a plot";
  CHECK(center_m.allFinite());
  CHECK(std::isfinite(side_m) && side_m > 0.0) << side_m;
  PixelRect rect;
  rect.width = rect.height = options_->inset_px;
  rect.x = options_->width_px - options_->margin_px - rect.width;
  rect.y = LegendTop() + kLegendRowFonts * options_->font_px;
  const Eigen::Vector2d half = Eigen::Vector2d::Constant(0.5 * side_m);
  inset_.reset(new PlotView(surface_->cr, options_.get(), rect,
                            Bounds{center_m - half, center_m + half}));
  inset_title_ = title;
  // The inset's own background, under what is drawn into it.
  cairo_t* cr = surface_->cr;
  cairo_save(cr);
  cairo_rectangle(cr, rect.x, rect.y, rect.width, rect.height);
  cairo_set_source_rgb(cr, 0.985, 0.985, 0.985);
  cairo_fill(cr);
  cairo_restore(cr);
  return *inset_;
}

void Plot::AddLegend(LegendSymbol symbol, const Rgb& colour,
                     const std::string& text) {
  legend_.push_back({symbol, colour, text});
}

int Plot::height_px() const {
  const double font = options_->font_px;
  const double row = kLegendRowFonts * font;
  const double text_x = options_->margin_px + kSymbolFonts * font;
  const double right = inset_ != nullptr
                           ? inset_->rect().x - font
                           : options_->width_px - options_->margin_px;
  cairo_t* cr = surface_->cr;
  cairo_save(cr);
  SetFont(cr, font);
  double bottom = LegendTop();
  for (const LegendRow& r : legend_) {
    bottom += row * WrapText(cr, r.text, right - text_x).size();
  }
  cairo_restore(cr);
  if (inset_ != nullptr) {
    bottom = std::max(bottom, inset_->rect().y + inset_->rect().height);
  }
  return static_cast<int>(std::ceil(bottom + options_->margin_px));
}

void Plot::DrawFrame(cairo_t* cr) const {
  const double font = options_->font_px;
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  SetFont(cr, 1.1 * font);
  ShowText(cr, options_->margin_px, options_->margin_px + 1.1 * font, title_,
           options_->colours.text);
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  cairo_set_line_width(cr, 1.0);
  for (const PlotView* view : {map_view_.get(), inset_.get()}) {
    if (view == nullptr) continue;
    const PixelRect& r = view->rect();
    cairo_rectangle(cr, r.x + 0.5, r.y + 0.5, r.width - 1.0, r.height - 1.0);
    cairo_stroke(cr);
  }
  if (inset_ != nullptr) {
    SetFont(cr, 0.95 * font);
    const PixelRect& r = inset_->rect();
    ShowText(cr, r.x, r.y - 0.45 * font, inset_title_, options_->colours.text);
  }
  cairo_restore(cr);
}

void Plot::DrawLegend(cairo_t* cr) const {
  const double font = options_->font_px;
  const double row = kLegendRowFonts * font;
  const double x0 = options_->margin_px;
  const double symbol_width = (kSymbolFonts - 0.7) * font;
  const double text_x = x0 + kSymbolFonts * font;
  const double right = inset_ != nullptr
                           ? inset_->rect().x - font
                           : options_->width_px - options_->margin_px;
  cairo_save(cr);
  SetFont(cr, font);
  double y = LegendTop();
  for (const LegendRow& r : legend_) {
    SymbolBox box;
    box.mid = y + 0.5 * row;
    box.left = Eigen::Vector2d(x0 + 2.0, box.mid);
    box.end = Eigen::Vector2d(x0 + symbol_width, box.mid);
    box.centre = 0.5 * (box.left + box.end);
    box.width = symbol_width;
    box.row = row;
    cairo_set_dash(cr, nullptr, 0, 0.0);
    DrawLegendSymbol(cr, r.symbol, r.colour, box);
    const Rgb text_colour =
        r.symbol == LegendSymbol::kNone ? r.colour : options_->colours.text;
    for (const std::string& line : WrapText(cr, r.text, right - text_x)) {
      ShowText(cr, text_x, y + 0.5 * row + 0.36 * font, line, text_colour);
      y += row;
    }
  }
  cairo_restore(cr);
}

void Plot::Write(const std::string& path) const {
  const PlotFormat format = PlotFormatOf(path);
  const int width = width_px(), height = height_px();
  std::string bytes;
  cairo_surface_t* target = nullptr;
  switch (format) {
    case PlotFormat::kPng:
      // No alpha channel: a plot is opaque, and viewers show it the same.
      target = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
      break;
    case PlotFormat::kSvg:
      target = cairo_svg_surface_create_for_stream(AppendToString, &bytes,
                                                   width, height);
      break;
    case PlotFormat::kPdf:
      target = cairo_pdf_surface_create_for_stream(AppendToString, &bytes,
                                                   width, height);
      break;
  }
  CHECK_EQ(cairo_surface_status(target), CAIRO_STATUS_SUCCESS);
  cairo_t* cr = cairo_create(target);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_surface(cr, surface_->recording, 0, 0);
  cairo_paint(cr);
  DrawFrame(cr);
  DrawLegend(cr);
  CHECK_EQ(cairo_status(cr), CAIRO_STATUS_SUCCESS);
  cairo_destroy(cr);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (format == PlotFormat::kPng) {
    status = cairo_surface_write_to_png_stream(target, AppendToString, &bytes);
  }
  // Finishing flushes an SVG or PDF stream.
  cairo_surface_finish(target);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(target);
  cairo_surface_destroy(target);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw InputError(path, 0,
                     std::string("cairo cannot draw the plot: ") +
                         cairo_status_to_string(status));
  }
  WriteFileAtomically(path, bytes);
}

}  // namespace lrfcal
