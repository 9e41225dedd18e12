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

Plot PlotCalibration(const Map& map, const CalibrationResult& result,
                     const CalibrationPlotContext& context,
                     const PlotOptions& options) {
  CHECK_GE(context.outlier_threshold_m, 0.0);
  CHECK_GT(context.confidence_sigmas, 0.0);
  const PlotColours& colours = options.colours;
  const InitialGuess& guess = context.guess;
  const bool has_position = guess.x && guess.y;
  const bool full_guess = has_position && guess.theta_rad;
  // No candidate was refined: there is no estimate to draw, only the
  // reason.
  const bool has_estimate = !result.method.empty();
  const double sigmas = context.confidence_sigmas;
  const std::string sigma_text = Format("%gσ", sigmas);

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

  // The other candidates, ranked as the result lists them.
  std::vector<const RefinedCandidate*> others;
  for (const RefinedCandidate& c : result.candidates) {
    const PoseError e = ComparePoses(result.pose, c.pose);
    if (e.position_m <= kSameCandidateM && e.heading_rad <= kSameCandidateRad)
      continue;
    others.push_back(&c);
  }
  for (size_t i = 0; i < others.size(); ++i) {
    view.DrawPose(others[i]->pose, colours.candidate, Fill::kHollow);
    if (static_cast<int>(i) < kLabelledCandidates) {
      view.DrawLabel(
          others[i]->pose.translation(),
          Format("#%zu, e_pp %.0f mm", i + 2, others[i]->rms_error_m * 1e3),
          colours.candidate, Eigen::Vector2d(8, 16));
    }
  }

  // The guess, with whichever parts it has.
  std::string guess_text;
  if (full_guess) {
    const Pose2 g(*guess.x, *guess.y, *guess.theta_rad);
    if (!result.icp_path.empty()) {
      std::vector<Eigen::Vector2d> path = {g.translation()};
      for (const Pose2& p : result.icp_path) path.push_back(p.translation());
      view.DrawPath(path, colours.path);
      plot.AddLegend(LegendSymbol::kDashedLine, colours.path,
                     Format("ICP path from the guess: %zu iterations",
                            result.icp_path.size()));
    }
    view.DrawPose(g, colours.guess);
    guess_text = "guess " + g.ToString();
    if (context.truth) {
      const PoseError e = ComparePoses(*context.truth, g);
      guess_text += Format(": %.2f m and %.1f deg from the truth", e.position_m,
                           RadToDeg(e.heading_rad));
    }
    plot.AddLegend(LegendSymbol::kArrow, colours.guess, guess_text);
  } else if (has_position) {
    view.DrawPosition(Eigen::Vector2d(*guess.x, *guess.y), colours.guess);
    plot.AddLegend(LegendSymbol::kRing, colours.guess,
                   Format("guess: position (%.3f, %.3f), heading unknown",
                          *guess.x, *guess.y));
  } else if (guess.theta_rad) {
    // A heading alone has no place: drawn from the estimate, to compare.
    if (has_estimate) {
      view.DrawHeading(result.pose.translation(), *guess.theta_rad,
                       colours.guess);
    }
    plot.AddLegend(
        LegendSymbol::kDashedArrow, colours.guess,
        Format("guess: heading %.3f deg only, ", RadToDeg(*guess.theta_rad)) +
            (has_estimate ? "drawn from the estimate"
                          : "and no estimate to draw it from"));
  } else if (guess.x || guess.y) {
    const bool vertical = guess.x.has_value();
    const double value = vertical ? *guess.x : *guess.y;
    view.DrawCoordinateLine(vertical, value, colours.guess);
    plot.AddLegend(LegendSymbol::kDashedLine, colours.guess,
                   std::string("guess: ") + (vertical ? "x" : "y") +
                       Format(" = %.3f only (ignored: a position needs both x "
                              "and y)",
                              value));
  } else {
    plot.AddLegend(LegendSymbol::kNone, Rgb{0.35, 0.35, 0.35},
                   "no guess: searched the whole map");
  }

  // The truth under the estimate, its arrow longer: where they agree, the
  // truth's tip shows past the estimate's; where they do not, both show.
  if (context.truth) {
    view.DrawPose(*context.truth, colours.truth, Fill::kHollow, 1.45);
  }
  if (has_estimate) view.DrawPose(result.pose, colours.estimate);

  if (has_estimate) {
    std::string text = "estimate " + result.pose.ToString() + ": scenario " +
                       ScenarioName(result.scenario) + " by " + result.method +
                       Format(", e_pp %.1f mm, ", result.rms_error_m * 1e3) +
                       (result.converged    ? "converged"
                        : result.degenerate ? "not converged (degenerate)"
                                            : "NOT converged");
    plot.AddLegend(LegendSymbol::kArrow, colours.estimate, text);
  }

  // Uncertainty: what the fit says, and what anyone could know (the bound).
  const Eigen::Matrix2d covariance = result.covariance.topLeftCorner<2, 2>();
  const bool show_covariance =
      has_estimate && result.covariance_valid && covariance.allFinite();
  const bool show_bound = has_estimate && !result.degenerate &&
                          Finite2x2(result.observability.bound);
  const Eigen::Matrix2d bound =
      result.observability.bound.topLeftCorner<2, 2>();
  double radius = 0.0;
  if (show_covariance) {
    radius = CovarianceEllipse(covariance, sigmas).semi_major_m;
  }
  if (show_bound) {
    radius = std::max(radius, CovarianceEllipse(bound, sigmas).semi_major_m);
  }
  double truth_distance = 0.0;
  bool truth_in_inset = false;
  if (context.truth && has_estimate) {
    truth_distance =
        (context.truth->translation() - result.pose.translation()).norm();
    truth_in_inset =
        radius == 0.0 || truth_distance <= kInsetTruthRadii * radius;
    if (truth_in_inset) radius = std::max(radius, truth_distance);
  }
  std::string zoom;
  if (has_estimate && radius > 0.0) {
    const double side = kInsetSidePerRadius * radius;
    const double zoom_factor =
        options.inset_px / side / view.pixels_per_metre();
    zoom = ZoomText(zoom_factor);
    PlotView& inset = plot.AddInset(
        result.pose.translation(), side,
        zoom_factor > 1.5 ? "around the estimate, zoomed \u00d7" + zoom
                          : "around the estimate");
    inset.DrawWalls(map);
    if (show_bound) {
      inset.DrawEllipse(result.pose.translation(), bound, sigmas, colours.bound,
                        true);
    }
    if (show_covariance) {
      inset.DrawEllipse(result.pose.translation(), covariance, sigmas,
                        colours.estimate);
    }
    if (truth_in_inset) {
      inset.DrawPose(*context.truth, colours.truth, Fill::kHollow, 1.45);
    }
    inset.DrawPose(result.pose, colours.estimate);
    inset.DrawScaleBar();
  }
  if (show_covariance) {
    const Ellipse e = CovarianceEllipse(covariance, sigmas);
    const bool visible =
        e.semi_major_m * view.pixels_per_metre() >= kVisibleEllipsePx;
    if (visible) {
      view.DrawEllipse(result.pose.translation(), covariance, sigmas,
                       colours.estimate);
    }
    plot.AddLegend(
        LegendSymbol::kEllipse, colours.estimate,
        sigma_text +
            Format(" ellipse of the estimate (%.1f%% of a 2-D normal): std "
                   "x %.2f mm, y %.2f mm, ",
                   100.0 * EllipseCoverage(sigmas), result.std.x_m * 1e3,
                   result.std.y_m * 1e3) +
            Format("theta %.4f deg", RadToDeg(result.std.theta_rad)) +
            (visible ? "" : "; too small for the map, see the inset"));
  } else if (has_estimate) {
    plot.AddLegend(LegendSymbol::kNone, colours.outlier,
                   "no covariance: the fit is rank deficient (see degenerate)");
  }
  if (show_bound) {
    const PoseStd& b = result.observability.bound_std;
    plot.AddLegend(
        LegendSymbol::kDashedEllipse, colours.bound,
        sigma_text + Format(" Cramer-Rao bound of this map, pose and %d "
                            "sweeps: std x %.2f mm, y %.2f mm",
                            result.preprocessed.num_sweeps, b.x_m * 1e3,
                            b.y_m * 1e3));
  }
  if (context.truth) {
    std::string text = "truth " + context.truth->ToString();
    if (has_estimate) {
      const PoseError e = ComparePoses(*context.truth, result.pose);
      text += Format(": estimate off by %.2f mm and %.4f deg",
                     e.position_m * 1e3, RadToDeg(e.heading_rad));
      if (!truth_in_inset && !zoom.empty()) text += " (off the inset)";
    }
    plot.AddLegend(LegendSymbol::kHollowArrow, colours.truth, text);
  }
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

  // What should make an engineer stop, in the outlier colour.
  if (result.ambiguous) {
    plot.AddLegend(LegendSymbol::kNone, colours.outlier,
                   "AMBIGUOUS: another pose fits as well (see the candidates)");
  }
  if (result.degenerate) {
    const Eigen::Vector3d& w = result.observability.weakest;
    plot.AddLegend(LegendSymbol::kNone, colours.outlier,
                   Format("DEGENERATE: the pose cannot be known along (%.2f, "
                          "%.2f, %.2f) [x, y, theta]",
                          w(0), w(1), w(2)));
  }
  // A degenerate fit is not converged for that reason, said just above.
  if (!result.converged && !result.degenerate) {
    plot.AddLegend(LegendSymbol::kNone, colours.outlier,
                   "NOT CONVERGED: " + result.reason);
  }
  if (result.bad_fit) {
    plot.AddLegend(LegendSymbol::kNone, colours.outlier,
                   "BAD FIT: do not trust this pose (" + result.reason + ")");
  }
  if (!result.IsUsable()) {
    plot.AddLegend(LegendSymbol::kNone, colours.outlier,
                   std::string("status ") + StatusName(result.status) +
                       ": not a pose to use as it is");
  }
  for (const std::string& note : result.notes) {
    plot.AddLegend(LegendSymbol::kNone, Rgb{0.35, 0.35, 0.35}, "note: " + note);
  }
  return plot;
}

}  // namespace lrfcal
