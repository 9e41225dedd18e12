#include "plot/calibration_plot.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/internal/statistics.h"

namespace lrfcal {
namespace {

// The inset's side over the largest of what it must hold (the ellipses'
// semi-major axes, the distance to the truth): the ellipse fills 80% of it.
constexpr double kInsetSidePerRadius = 2.5;
// The truth is drawn in the inset when it lies within this many ellipse
// radii of the estimate; farther, it would shrink the ellipse to a dot.
constexpr double kInsetTruthRadii = 10.0;
// The main view draws the ellipse too once it spans this many pixels.
constexpr double kVisibleEllipsePx = 3.0;
// Candidates this close to the estimate are the estimate again.
constexpr double kSameCandidateM = 0.01;
constexpr double kSameCandidateRad = 0.1 * M_PI / 180.0;
// Other candidates labelled with their rank and fit on the map.
constexpr int kLabelledCandidates = 3;

template <typename... Args>
std::string Format(const char* format, Args... args) {
  char text[256];
  std::snprintf(text, sizeof(text), format, args...);
  return text;
}

// A zoom factor with two significant digits: 3100, not 3127.4.
std::string ZoomText(double zoom) {
  const double power = std::pow(10.0, std::floor(std::log10(zoom)) - 1.0);
  return Format("%g", std::max(1.0, std::round(zoom / power) * power));
}

bool Finite2x2(const Eigen::Matrix3d& m) {
  return m.topLeftCorner<2, 2>().allFinite();
}

}  // namespace

double DefaultOutlierThreshold(const CalibrationResult& result) {
  if (result.preprocessed.range_std_m.empty()) return 0.0;
  return 3.0 * internal::UpperMedian(result.preprocessed.range_std_m);
}

namespace {

// What the drawing steps of PlotCalibration share.
struct Scene {
  Plot* plot;
  PlotView* view;
  const Map& map;
  const CalibrationResult& result;
  const CalibrationPlotContext& context;
  const PlotColours& colours;
  bool has_estimate;  // a candidate was refined: a pose to draw
  double sigmas;      // the ellipses' Mahalanobis radius
  std::string sigma_text;
};

// The other candidates, ranked as the result lists them: drawn hollow, the
// first few labelled. Returns them.
std::vector<const RefinedCandidate*> DrawOtherCandidates(const Scene& scene) {
  // The other candidates, ranked as the result lists them.
  std::vector<const RefinedCandidate*> others;
  for (const RefinedCandidate& c : scene.result.candidates) {
    const PoseError e = ComparePoses(scene.result.pose, c.pose);
    if (e.position_m <= kSameCandidateM && e.heading_rad <= kSameCandidateRad)
      continue;
    others.push_back(&c);
  }
  for (size_t i = 0; i < others.size(); ++i) {
    scene.view->DrawPose(others[i]->pose, scene.colours.candidate,
                         Fill::kHollow);
    if (static_cast<int>(i) < kLabelledCandidates) {
      scene.view->DrawLabel(
          others[i]->pose.translation(),
          Format("#%zu, e_pp %.0f mm", i + 2, others[i]->rms_error_m * 1e3),
          scene.colours.candidate, Eigen::Vector2d(8, 16));
    }
  }

  return others;
}

// The guess, with whichever parts it has (and ICP's path from a full one).
void DrawGuess(const Scene& scene) {
  const InitialGuess& guess = scene.context.guess;
  const bool has_position = guess.x && guess.y;
  const bool full_guess = has_position && guess.theta_rad;
  std::string guess_text;
  if (full_guess) {
    const Pose2 g(*guess.x, *guess.y, *guess.theta_rad);
    if (!scene.result.icp_path.empty()) {
      std::vector<Eigen::Vector2d> path = {g.translation()};
      for (const Pose2& p : scene.result.icp_path)
        path.push_back(p.translation());
      scene.view->DrawPath(path, scene.colours.path);
      scene.plot->AddLegend(LegendSymbol::kDashedLine, scene.colours.path,
                            Format("ICP path from the guess: %zu iterations",
                                   scene.result.icp_path.size()));
    }
    scene.view->DrawPose(g, scene.colours.guess);
    guess_text = "guess " + g.ToString();
    if (scene.context.truth) {
      const PoseError e = ComparePoses(*scene.context.truth, g);
      guess_text += Format(": %.2f m and %.1f deg from the truth", e.position_m,
                           RadToDeg(e.heading_rad));
    }
    scene.plot->AddLegend(LegendSymbol::kArrow, scene.colours.guess,
                          guess_text);
  } else if (has_position) {
    scene.view->DrawPosition(Eigen::Vector2d(*guess.x, *guess.y),
                             scene.colours.guess);
    scene.plot->AddLegend(
        LegendSymbol::kRing, scene.colours.guess,
        Format("guess: position (%.3f, %.3f), heading unknown", *guess.x,
               *guess.y));
  } else if (guess.theta_rad) {
    // A heading alone has no place: drawn from the estimate, to compare.
    if (scene.has_estimate) {
      scene.view->DrawHeading(scene.result.pose.translation(), *guess.theta_rad,
                              scene.colours.guess);
    }
    scene.plot->AddLegend(
        LegendSymbol::kDashedArrow, scene.colours.guess,
        Format("guess: heading %.3f deg only, ", RadToDeg(*guess.theta_rad)) +
            (scene.has_estimate ? "drawn from the estimate"
                                : "and no estimate to draw it from"));
  } else if (guess.x || guess.y) {
    const bool vertical = guess.x.has_value();
    const double value = vertical ? *guess.x : *guess.y;
    scene.view->DrawCoordinateLine(vertical, value, scene.colours.guess);
    scene.plot->AddLegend(
        LegendSymbol::kDashedLine, scene.colours.guess,
        std::string("guess: ") + (vertical ? "x" : "y") +
            Format(" = %.3f only (ignored: a position needs both x "
                   "and y)",
                   value));
  } else {
    scene.plot->AddLegend(LegendSymbol::kNone, Rgb{0.35, 0.35, 0.35},
                          "no guess: searched the whole map");
  }
}

// The truth under the estimate, and the estimate with its legend.
void DrawEstimate(const Scene& scene) {
  // The truth under the estimate, its arrow longer: where they agree, the
  // truth's tip shows past the estimate's; where they do not, both show.
  if (scene.context.truth) {
    scene.view->DrawPose(*scene.context.truth, scene.colours.truth,
                         Fill::kHollow, 1.45);
  }
  if (scene.has_estimate)
    scene.view->DrawPose(scene.result.pose, scene.colours.estimate);

  if (scene.has_estimate) {
    std::string text =
        "estimate " + scene.result.pose.ToString() + ": scenario " +
        ScenarioName(scene.result.scenario) + " by " + scene.result.method +
        Format(", e_pp %.1f mm, ", scene.result.rms_error_m * 1e3) +
        (scene.result.converged    ? "converged"
         : scene.result.degenerate ? "not converged (degenerate)"
                                   : "NOT converged");
    scene.plot->AddLegend(LegendSymbol::kArrow, scene.colours.estimate, text);
  }
}

// What the plot shows of the uncertainty: what the fit says (the
// covariance's ellipse) and what anyone could know (the bound's).
struct Uncertainty {
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // position, m^2
  Eigen::Matrix2d bound = Eigen::Matrix2d::Zero();
  bool show_covariance = false;
  bool show_bound = false;
  double radius = 0.0;  // the inset's: the larger ellipse, or the truth
  bool truth_in_inset = false;
};

Uncertainty UncertaintyOf(const Scene& scene) {
  const double sigmas = scene.sigmas;
  Uncertainty u;
  u.covariance = scene.result.covariance.topLeftCorner<2, 2>();
  u.show_covariance = scene.has_estimate && scene.result.covariance_valid &&
                      u.covariance.allFinite();
  u.show_bound = scene.has_estimate && !scene.result.degenerate &&
                 Finite2x2(scene.result.observability.bound);
  u.bound = scene.result.observability.bound.topLeftCorner<2, 2>();
  if (u.show_covariance) {
    u.radius = CovarianceEllipse(u.covariance, sigmas).semi_major_m;
  }
  if (u.show_bound) {
    u.radius =
        std::max(u.radius, CovarianceEllipse(u.bound, sigmas).semi_major_m);
  }
  double truth_distance = 0.0;
  if (scene.context.truth && scene.has_estimate) {
    truth_distance =
        (scene.context.truth->translation() - scene.result.pose.translation())
            .norm();
    u.truth_in_inset =
        u.radius == 0.0 || truth_distance <= kInsetTruthRadii * u.radius;
    if (u.truth_in_inset) u.radius = std::max(u.radius, truth_distance);
  }
  return u;
}

// The inset around the estimate, when there is one and an ellipse (or the
// truth) to zoom in on;
// '*zoom' is its zoom factor's text.
void DrawInset(const Scene& scene, const Uncertainty& u, std::string* zoom) {
  const double radius = u.radius;
  if (scene.has_estimate && radius > 0.0) {
    const double side = kInsetSidePerRadius * radius;
    const double zoom_factor =
        scene.plot->options().inset_px / side / scene.view->pixels_per_metre();
    *zoom = ZoomText(zoom_factor);
    PlotView& inset = scene.plot->AddInset(
        scene.result.pose.translation(), side,
        zoom_factor > 1.5 ? "around the estimate, zoomed \u00d7" + *zoom
                          : "around the estimate");
    inset.DrawWalls(scene.map);
    if (u.show_bound) {
      inset.DrawEllipse(scene.result.pose.translation(), u.bound, scene.sigmas,
                        scene.colours.bound, true);
    }
    if (u.show_covariance) {
      inset.DrawEllipse(scene.result.pose.translation(), u.covariance,
                        scene.sigmas, scene.colours.estimate);
    }
    if (u.truth_in_inset) {
      inset.DrawPose(*scene.context.truth, scene.colours.truth, Fill::kHollow,
                     1.45);
    }
    inset.DrawPose(scene.result.pose, scene.colours.estimate);
    inset.DrawScaleBar();
  }
}

// The legend's rows for the ellipses (and the covariance's ellipse on the
// map when it is big enough to see there).
void AddUncertaintyLegend(const Scene& scene, const Uncertainty& u) {
  const double sigmas = scene.sigmas;
  if (u.show_covariance) {
    const Ellipse e = CovarianceEllipse(u.covariance, sigmas);
    const bool visible =
        e.semi_major_m * scene.view->pixels_per_metre() >= kVisibleEllipsePx;
    if (visible) {
      scene.view->DrawEllipse(scene.result.pose.translation(), u.covariance,
                              scene.sigmas, scene.colours.estimate);
    }
    scene.plot->AddLegend(
        LegendSymbol::kEllipse, scene.colours.estimate,
        scene.sigma_text +
            Format(" ellipse of the estimate (%.1f%% of a 2-D normal): std "
                   "x %.2f mm, y %.2f mm, ",
                   100.0 * EllipseCoverage(sigmas), scene.result.std.x_m * 1e3,
                   scene.result.std.y_m * 1e3) +
            Format("theta %.4f deg", RadToDeg(scene.result.std.theta_rad)) +
            (visible ? "" : "; too small for the map, see the inset"));
  } else if (scene.has_estimate) {
    scene.plot->AddLegend(
        LegendSymbol::kNone, scene.colours.outlier,
        "no covariance: the fit is rank deficient (see degenerate)");
  }
  if (u.show_bound) {
    const PoseStd& b = scene.result.observability.bound_std;
    scene.plot->AddLegend(
        LegendSymbol::kDashedEllipse, scene.colours.bound,
        scene.sigma_text + Format(" Cramer-Rao bound of this map, pose and %d "
                                  "sweeps: std x %.2f mm, y %.2f mm",
                                  scene.result.preprocessed.num_sweeps,
                                  b.x_m * 1e3, b.y_m * 1e3));
  }
}

// Uncertainty: the ellipses, in an inset around the estimate when they are
// too small for the map, and their legend rows. Returns whether the truth is
// in the inset; '*zoom' is the inset's zoom ("" none).
bool DrawUncertainty(const Scene& scene, std::string* zoom) {
  const Uncertainty u = UncertaintyOf(scene);
  DrawInset(scene, u, zoom);
  AddUncertaintyLegend(scene, u);
  return u.truth_in_inset;
}

void AddTruthLegend(const Scene& scene, bool truth_in_inset,
                    const std::string& zoom) {
  if (scene.context.truth) {
    std::string text = "truth " + scene.context.truth->ToString();
    if (scene.has_estimate) {
      const PoseError e = ComparePoses(*scene.context.truth, scene.result.pose);
      text += Format(": estimate off by %.2f mm and %.4f deg",
                     e.position_m * 1e3, RadToDeg(e.heading_rad));
      if (!truth_in_inset && !zoom.empty()) text += " (off the inset)";
    }
    scene.plot->AddLegend(LegendSymbol::kHollowArrow, scene.colours.truth,
                          text);
  }
}

// What should make an engineer stop, in the outlier colour, then the
// result's notes.
void AddWarnings(const Scene& scene) {
  if (scene.result.ambiguous) {
    scene.plot->AddLegend(
        LegendSymbol::kNone, scene.colours.outlier,
        "AMBIGUOUS: another pose fits as well (see the candidates)");
  }
  if (scene.result.degenerate) {
    const Eigen::Vector3d& w = scene.result.observability.weakest;
    scene.plot->AddLegend(
        LegendSymbol::kNone, scene.colours.outlier,
        Format("DEGENERATE: the pose cannot be known along (%.2f, "
               "%.2f, %.2f) [x, y, theta]",
               w(0), w(1), w(2)));
  }
  // A degenerate fit is not converged for that reason, said just above.
  if (!scene.result.converged && !scene.result.degenerate) {
    scene.plot->AddLegend(LegendSymbol::kNone, scene.colours.outlier,
                          "NOT CONVERGED: " + scene.result.reason);
  }
  if (scene.result.bad_fit) {
    scene.plot->AddLegend(
        LegendSymbol::kNone, scene.colours.outlier,
        "BAD FIT: do not trust this pose (" + scene.result.reason + ")");
  }
  if (!scene.result.IsUsable()) {
    scene.plot->AddLegend(LegendSymbol::kNone, scene.colours.outlier,
                          std::string("status ") +
                              StatusName(scene.result.status) +
                              ": not a pose to use as it is");
  }
  for (const std::string& note : scene.result.notes) {
    scene.plot->AddLegend(LegendSymbol::kNone, Rgb{0.35, 0.35, 0.35},
                          "note: " + note);
  }
}

}  // namespace

Plot PlotCalibration(const Map& map, const CalibrationResult& result,
                     const CalibrationPlotContext& context,
                     const PlotOptions& options) {
  CHECK_GE(context.outlier_threshold_m, 0.0);
  CHECK_GT(context.confidence_sigmas, 0.0);
  const PlotColours& colours = options.colours;
  const InitialGuess& guess = context.guess;
  const bool has_position = guess.x && guess.y;
  // No candidate was refined: there is no estimate to draw, only the
  // reason.
  const bool has_estimate = !result.method.empty();

  std::vector<Eigen::Vector2d> keep_in_view;
  if (has_estimate) keep_in_view.push_back(result.pose.translation());
  if (has_position) keep_in_view.emplace_back(*guess.x, *guess.y);
  if (context.truth) keep_in_view.push_back(context.truth->translation());
  for (const RefinedCandidate& c : result.candidates) {
    keep_in_view.push_back(c.pose.translation());
  }
  for (const Pose2& p : result.icp_path) {
    keep_in_view.push_back(p.translation());
  }
  Plot plot(PlotBounds(map, keep_in_view), options);
  plot.SetTitle(context.title);
  PlotView& view = plot.map_view();
  view.DrawAxes();
  view.DrawWalls(map);
  plot.AddLegend(LegendSymbol::kLine, colours.wall,
                 Format("walls: %zu segments", map.segments().size()));

  // Beams first, so that every pose marker stays on top of them.
  BeamClassification beams;
  const double threshold = context.outlier_threshold_m > 0.0
                               ? context.outlier_threshold_m
                               : DefaultOutlierThreshold(result);
  if (has_estimate) {
    beams = view.DrawBeams(result.pose, result.preprocessed.Points(), map,
                           threshold);
  }

  const Scene scene{&plot,
                    &view,
                    map,
                    result,
                    context,
                    colours,
                    has_estimate,
                    context.confidence_sigmas,
                    Format("%gσ", context.confidence_sigmas)};
  const std::vector<const RefinedCandidate*> others =
      DrawOtherCandidates(scene);
  DrawGuess(scene);
  DrawEstimate(scene);
  std::string zoom;
  const bool truth_in_inset = DrawUncertainty(scene, &zoom);
  AddTruthLegend(scene, truth_in_inset, zoom);
  if (has_estimate) {
    plot.AddLegend(
        LegendSymbol::kDot, colours.inlier,
        Format("beams at the estimate: %d inliers, within %.1f mm of a wall",
               beams.inliers, threshold * 1e3));
    plot.AddLegend(LegendSymbol::kCross, colours.outlier,
                   Format("%d outliers, farther than %.1f mm from every wall",
                          beams.outliers, threshold * 1e3));
  }
  if (!others.empty()) {
    const RefinedCandidate& next = *others.front();
    plot.AddLegend(LegendSymbol::kHollowArrow, colours.candidate,
                   Format("other candidates: %zu; next best ", others.size()) +
                       next.pose.ToString() + " by " + next.method +
                       Format(", e_pp %.1f mm", next.rms_error_m * 1e3));
  }

  AddWarnings(scene);
  return plot;
}

}  // namespace lrfcal
