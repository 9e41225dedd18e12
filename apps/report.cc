#include "apps/report.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "solvers/internal/calibration_settings.h"

namespace lrfcal {

nlohmann::json PoseJson(const Pose2& pose) {
  return {
      {"x", pose.x()}, {"y", pose.y()}, {"theta_deg", RadToDeg(pose.theta())}};
}

nlohmann::json StdJson(double value, double scale) {
  return std::isfinite(value) && value >= 0.0 ? nlohmann::json(value * scale)
                                              : nlohmann::json(nullptr);
}

nlohmann::json PoseStdJson(const PoseStd& std) {
  return {{"x_mm", StdJson(std.x_m, 1e3)},
          {"y_mm", StdJson(std.y_m, 1e3)},
          {"theta_deg", StdJson(std.theta_rad, 180.0 / M_PI)}};
}

namespace {

nlohmann::json OptionalJson(const std::optional<double>& value, double scale) {
  return value ? nlohmann::json(*value * scale) : nlohmann::json(nullptr);
}

// How sure the fit is, and how sure anyone could be (the Cramer-Rao bound
// for this map, pose, sensor and number of sweeps).
void AddUncertainty(const CalibrationResult& result, nlohmann::json* report) {
  if (result.covariance_valid) {
    (*report)["std"] = PoseStdJson(result.std);
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) {
      rows.push_back({result.covariance(r, 0), result.covariance(r, 1),
                      result.covariance(r, 2)});
    }
    (*report)["covariance"] = {{"units", "x, y in m; theta in rad"},
                               {"matrix", rows}};
  } else {
    (*report)["std"] = nullptr;
    (*report)["covariance"] = nullptr;
  }
  const Observability& obs = result.observability;
  if (result.range_model) {
    const RangeModelEstimate& m = *result.range_model;
    nlohmann::json range = {{"degenerate", m.degenerate},
                            {"settled", m.settled}};
    if (!m.degenerate && m.settled) {
      range["bias_mm"] = m.bias_m * 1e3;
      range["bias_std_mm"] = m.bias_std_m * 1e3;
      range["bias_crlb_mm"] = m.bias_bound_std_m * 1e3;
      if (m.with_scale) {
        range["scale"] = m.scale;
        range["scale_std"] = m.scale_std;
        range["scale_crlb"] = m.scale_bound_std;
      }
      range["pose_crlb"] = PoseStdJson(m.pose_bound_std);
    }
    (*report)["range_model"] = range;
  }
  (*report)["crlb"] = PoseStdJson(obs.bound_std);
  (*report)["crlb"]["sweeps"] = result.preprocessed.num_sweeps;
  (*report)["degenerate"] = result.degenerate;
  if (result.degenerate) {
    // The pose's components along the weakest direction are no estimates.
    (*report)["unobservable"] = {obs.weakest(0), obs.weakest(1),
                                 obs.weakest(2)};
    (*report)["unobservable_theta_scale_m"] = obs.length_m;
    (*report)["pose"]["unknown"] = UnknownComponents(obs);
  }
}

// What the calibration did: its candidates, iterations, beams,
// preprocessing, time and ICP's path.
void AddWork(const CalibrationResult& result,
             const CalibrationSettings& settings, nlohmann::json* report) {
  const PreprocessedScan& pre = result.preprocessed;
  nlohmann::json candidates = nlohmann::json::array();
  for (const RefinedCandidate& c : result.candidates) {
    candidates.push_back({{"pose", PoseJson(c.pose)},
                          {"e_pp_mm", c.rms_error_m * 1e3},
                          {"method", c.method}});
  }
  (*report)["candidates"] = candidates;
  (*report)["runtime_s"] = result.runtime_s;
  (*report)["iterations"] = {{"icp", result.icp_iterations},
                             {"refiner_rounds", result.refiner_rounds},
                             {"solver", result.solver_iterations}};
  (*report)["beams"] = {{"total", pre.beams_total},
                        {"used", result.beams_used},
                        {"inliers", result.inliers},
                        {"dropped_few_returns", pre.beams_dropped_few_returns},
                        {"dropped_non_normal", pre.beams_dropped_non_normal}};
  (*report)["preprocessing"] = {
      {"sweeps", pre.num_sweeps},
      {"normality_test", PreprocessedScan::kNormalityTest},
      {"normality_alpha", settings.preprocess.normality_alpha},
      {"sigma_one_return_mm", pre.sigma_one_return_m * 1e3}};
  nlohmann::json timings = nlohmann::json::object();
  // A stage that ran more than once (refine after each initialiser) adds up.
  for (const StageTime& t : result.timings) {
    timings[t.stage] = timings.value(t.stage, 0.0) + t.seconds;
  }
  (*report)["timings_s"] = timings;
  nlohmann::json path = nlohmann::json::array();
  for (const Pose2& p : result.icp_path) path.push_back(PoseJson(p));
  (*report)["icp_path"] = path;
}

// How it was asked for: the guess and what each stage ran with.
nlohmann::json SettingsJson(const ReportContext& context,
                            const CalibrationSettings& settings) {
  return {
      {"loss", LossName(settings.refiner.loss)},
      {"loss_scale_sigmas", settings.refiner.LossScale()},
      {"residual", CorrespondenceName(settings.refiner.residual)},
      {"icp_correspondence", CorrespondenceName(settings.icp.correspondence)},
      {"icp_metric", IcpMetricName(settings.icp.metric)},
      {"points_per_metre", context.points_per_metre_used > 0.0
                               ? context.points_per_metre_used
                               : settings.map_index.points_per_metre},
      {"method", MethodName(settings.method)},
      {"mirrored", settings.mirrored},
      {"threads", settings.num_threads}};
}

nlohmann::json GuessJson(const InitialGuess& guess) {
  return {{"x", OptionalJson(guess.x, 1.0)},
          {"y", OptionalJson(guess.y, 1.0)},
          {"theta_deg", OptionalJson(guess.theta_rad, 180.0 / M_PI)},
          {"std",
           {{"position_m", guess.position_std_m},
            {"theta_deg", RadToDeg(guess.heading_std_rad)}}}};
}

}  // namespace

nlohmann::json CalibrationReport(const CalibrationResult& result,
                                 const ReportContext& context) {
  // What each stage ran with: the options as every caller resolves them.
  const CalibrationSettings settings = ResolveSettings(context.options);
  nlohmann::json report;
  report["pose"] = PoseJson(result.pose);
  report["scenario"] = ScenarioName(result.scenario);
  report["method"] = result.method;
  // Eq. 1 reported as its root, the RMS distance to the walls, in mm.
  report["e_pp_mm"] = result.rms_error_m * 1e3;
  // The verdict, and why; the flags below are its facts.
  report["status"] = StatusName(result.status);
  report["usable"] = result.IsUsable();
  report["converged"] = result.converged;
  report["reason"] = result.reason;
  report["noise"] = {{"model_m", result.noise.model_m},
                     {"map_m", result.noise.map_m},
                     {"estimated_m", result.noise.estimated_m}};
  report["bad_fit"] = result.bad_fit;
  report["ambiguous"] = result.ambiguous;
  AddUncertainty(result, &report);
  report["notes"] = result.notes;
  AddWork(result, settings, &report);
  report["guess"] = GuessJson(context.guess);
  report["inputs"] = {{"map", context.map_path},
                      {"scans", context.scans_path},
                      {"sensor", context.sensor}};
  if (!context.map_digest.empty()) {
    report["inputs"]["map_digest"] = context.map_digest;
  }
  if (!context.sensor_digest.empty()) {
    report["inputs"]["sensor_digest"] = context.sensor_digest;
  }
  report["settings"] = SettingsJson(context, settings);
  if (context.truth) {
    const PoseError error = ComparePoses(*context.truth, result.pose);
    report["truth"] = PoseJson(*context.truth);
    report["error"] = {{"position_mm", error.position_m * 1e3},
                       {"heading_deg", RadToDeg(error.heading_rad)}};
  }
  return report;
}

std::string SummaryLine(const CalibrationResult& result) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "scenario %s, %s: pose %s, e_pp %.1f mm, %d/%d beams near "
                "walls, %s, %.1f ms",
                ScenarioName(result.scenario), result.method.c_str(),
                result.pose.ToString().c_str(), result.rms_error_m * 1e3,
                result.inliers, result.beams_used,
                result.converged    ? "converged"
                : result.degenerate ? "not converged (degenerate)"
                                    : "NOT CONVERGED",
                result.runtime_s * 1e3);
  std::string text = line;
  if (result.covariance_valid) {
    // "unknown" where the beams do not fix a component (an infinite std).
    const auto shown = [](double value, double scale, const char* format) {
      if (!std::isfinite(value)) return std::string("unknown");
      char number[32];
      std::snprintf(number, sizeof(number), format, value * scale);
      return std::string(number);
    };
    text += "; std " + shown(result.std.x_m, 1e3, "%.1f mm") + ", " +
            shown(result.std.y_m, 1e3, "%.1f mm") + ", " +
            shown(result.std.theta_rad, 180.0 / M_PI, "%.3f deg");
  }
  if (result.degenerate) {
    const Eigen::Vector3d& w = result.observability.weakest;
    std::snprintf(line, sizeof(line),
                  "; DEGENERATE: the pose cannot be known along (%.2f, %.2f, "
                  "%.2f) [x, y, theta x %.1f m]",
                  w(0), w(1), w(2), result.observability.length_m);
    text += line;
  }
  if (result.ambiguous) {
    text += "; AMBIGUOUS: another pose fits as well (see the candidates)";
  }
  if (result.bad_fit) text += "; BAD FIT";
  std::snprintf(line, sizeof(line), "; noise %.1f mm (expected %.1f mm)",
                result.noise.estimated_m * 1e3, result.noise.ExpectedM() * 1e3);
  text += line;
  text += std::string("; status ") + StatusName(result.status);
  return text;
}

}  // namespace lrfcal
