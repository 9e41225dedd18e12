#include "plot/network_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace lrfcal {
namespace {

// Rival poses of an ambiguous sensor drawn on the overview.
constexpr int kMaxRivals = 3;

template <typename... Args>
std::string Format(const char* format, Args... args) {
  char text[256];
  std::snprintf(text, sizeof(text), format, args...);
  return text;
}

bool HasPose(const NetworkSensorResult& s) {
  return s.status != SensorStatus::kFailed && s.calibration &&
         !s.calibration->method.empty();
}

// The candidates that make 'result' ambiguous, by Calibrate's test:
// distinct from the estimate (over max(0.5 m, 5 stds) or 5 degrees away)
// and scoring within 3 of the best's standard errors.
std::vector<Pose2> Rivals(const CalibrationResult& result,
                          const SensorModel& model) {
  std::vector<Pose2> rivals;
  if (result.candidates.empty()) return rivals;
  const RefinedCandidate& best = result.candidates.front();
  const double distinct_m = std::max(0.5, 5.0 * model.std_m);
  for (const RefinedCandidate& c : result.candidates) {
    const PoseError e = ComparePoses(result.pose, c.pose);
    if (e.position_m <= distinct_m && e.heading_rad <= DegToRad(5.0)) continue;
    if (c.score > best.score + 3.0 * best.score_standard_error) continue;
    rivals.push_back(c.pose);
    if (static_cast<int>(rivals.size()) == kMaxRivals) break;
  }
  return rivals;
}

// Where a sensor's name goes, in pixels from its position: below right
// when its arrow points up, above right otherwise, so that the arrow does
// not cross it.
Eigen::Vector2d LabelOffset(double heading_rad) {
  return std::sin(heading_rad) > 0.0 ? Eigen::Vector2d(10, 18)
                                     : Eigen::Vector2d(10, -9);
}

std::string StdText(const CalibrationResult& r) {
  if (!r.covariance_valid) return "std unknown";
  auto part = [](double v, double scale, const char* format) {
    return std::isfinite(v) ? Format(format, v * scale)
                            : std::string("unobservable");
  };
  return "std " + part(r.std.x_m, 1e3, "%.1f mm") + ", " +
         part(r.std.y_m, 1e3, "%.1f mm") + ", " +
         part(r.std.theta_rad, 180.0 / M_PI, "%.3f deg");
}

}  // namespace

Rgb NetworkSensorColour(int index) {
  static const Rgb kColours[] = {
      {0.0, 0.447, 0.698},    // blue
      {0.0, 0.620, 0.451},    // bluish green
      {0.80, 0.475, 0.655},   // reddish purple
      {0.902, 0.624, 0.0},    // orange
      {0.337, 0.706, 0.914},  // sky blue
      {0.25, 0.25, 0.25},     // dark grey
  };
  const int n = static_cast<int>(sizeof(kColours) / sizeof(kColours[0]));
  return kColours[((index % n) + n) % n];
}

namespace {

// What the overview must show: each sensor's pose, or its guessed position
// when it has none.
std::vector<Eigen::Vector2d> KeepInView(const NetworkResult& result) {
  std::vector<Eigen::Vector2d> keep_in_view;
  for (const NetworkSensorResult& s : result.sensors) {
    if (HasPose(s)) {
      keep_in_view.push_back(s.calibration->pose.translation());
    } else if (s.guess.x && s.guess.y) {
      keep_in_view.emplace_back(*s.guess.x, *s.guess.y);
    }
  }
  return keep_in_view;
}

// Beams under every marker, lighter than the arrows.
void DrawBeams(const NetworkResult& result, PlotView* view) {
  for (size_t i = 0; i < result.sensors.size(); ++i) {
    const NetworkSensorResult& s = result.sensors[i];
    if (!HasPose(s)) continue;
    std::vector<Eigen::Vector2d> ends;
    for (const Eigen::Vector2d& p : s.calibration->preprocessed.Points()) {
      ends.push_back(s.calibration->pose * p);
    }
    Rgb colour = NetworkSensorColour(static_cast<int>(i));
    // Halfway to white: the walls stay readable under the dots.
    colour = {0.5 * (1.0 + colour.r), 0.5 * (1.0 + colour.g),
              0.5 * (1.0 + colour.b)};
    view->DrawPoints(ends, colour, 1.6);
  }
}

// A sensor without a pose: a cross at its guessed position, if it has one,
// and its legend row.
void DrawUnplaced(const NetworkSensorResult& s, const Rgb& failed_colour,
                  Plot* plot, PlotView* view) {
  const std::string label =
      s.status == SensorStatus::kNotRun ? "NOT RUN" : "FAILED";
  std::string where = "no position known";
  if (s.guess.x && s.guess.y) {
    const Eigen::Vector2d at(*s.guess.x, *s.guess.y);
    view->DrawCross(at, failed_colour);
    view->DrawLabel(at, s.name + ": " + label, failed_colour,
                    Eigen::Vector2d(10, -8));
    where = Format("cross at its guessed position (%.2f, %.2f)", *s.guess.x,
                   *s.guess.y);
  }
  plot->AddLegend(LegendSymbol::kCross, failed_colour,
                  s.name + ": " + label + " (" + where + "): " + s.reason);
}

// What the legend adds for an ambiguous sensor (after drawing its rivals)
// or a degenerate one; nothing for one that is ok.
std::string StatusNote(const NetworkSensorResult& s, const Rgb& colour,
                       PlotView* view) {
  const CalibrationResult& r = *s.calibration;
  std::string status;
  if (s.status == SensorStatus::kAmbiguous) {
    const std::vector<Pose2> rivals = Rivals(r, *s.model);
    for (const Pose2& rival : rivals) {
      view->DrawPose(rival, colour, Fill::kHollow);
      view->DrawLabel(rival.translation(), s.name + "?", colour,
                      Eigen::Vector2d(10, 16));
    }
    status = Format(
        ", AMBIGUOUS: %zu rival pose%s fit%s as well (hollow "
        "arrows, '%s?')",
        rivals.size(), rivals.size() == 1 ? "" : "s",
        rivals.size() == 1 ? "s" : "", s.name.c_str());
  } else if (s.status == SensorStatus::kDegenerate) {
    const Eigen::Vector3d& w = r.observability.weakest;
    status = Format(", DEGENERATE: unknown along (%.2f, %.2f, %.2f)", w(0),
                    w(1), w(2));
  }
  return status;
}

// A sensor with a pose: its arrow and name, its rivals when ambiguous, and
// its legend row.
void DrawPlaced(const NetworkSensorResult& s, const Rgb& colour, Plot* plot,
                PlotView* view) {
  const CalibrationResult& r = *s.calibration;
  const std::string status = StatusNote(s, colour, view);
  view->DrawPose(r.pose, colour);
  view->DrawLabel(r.pose.translation(),
                  s.status == SensorStatus::kOk
                      ? s.name
                      : s.name + " (" + SensorStatusName(s.status) + ")",
                  colour, LabelOffset(r.pose.theta()));
  plot->AddLegend(LegendSymbol::kArrow, colour,
                  Format("%s: %s %s, e_pp %.1f mm, ", s.name.c_str(),
                         SensorStatusName(s.status), r.pose.ToString().c_str(),
                         r.rms_error_m * 1e3) +
                      StdText(r) +
                      Format(", scenario %s, %s", ScenarioName(r.scenario),
                             r.method.c_str()) +
                      status);
}

}  // namespace

Plot PlotNetwork(const Map& map, const NetworkResult& result,
                 const NetworkPlotContext& context,
                 const PlotOptions& options) {
  const Rgb failed_colour = options.colours.outlier;
  Plot plot(PlotBounds(map, KeepInView(result)), options);
  plot.SetTitle(context.title);
  PlotView& view = plot.map_view();
  view.DrawAxes();
  view.DrawWalls(map);
  plot.AddLegend(LegendSymbol::kLine, options.colours.wall,
                 Format("walls: %zu segments", map.segments().size()));
  plot.AddLegend(LegendSymbol::kNone, options.colours.text,
                 Format("%d sensors: %d ok, %d ambiguous, %d degenerate, %d "
                        "failed",
                        static_cast<int>(result.sensors.size()),
                        result.Count(SensorStatus::kOk),
                        result.Count(SensorStatus::kAmbiguous),
                        result.Count(SensorStatus::kDegenerate),
                        result.Count(SensorStatus::kFailed)));
  if (context.draw_beams) DrawBeams(result, &view);
  for (size_t i = 0; i < result.sensors.size(); ++i) {
    const NetworkSensorResult& s = result.sensors[i];
    const Rgb colour = NetworkSensorColour(static_cast<int>(i));
    if (!HasPose(s)) {
      DrawUnplaced(s, failed_colour, &plot, &view);
    } else {
      DrawPlaced(s, colour, &plot, &view);
    }
  }
  return plot;
}

}  // namespace lrfcal
