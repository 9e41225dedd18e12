#include "solvers/calibrate.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <utility>

#include "core/error.h"
#include "core/internal/enum_names.h"
#include "core/internal/statistics.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/internal/range_model.h"

namespace lrfcal {
namespace {

using Clock = std::chrono::steady_clock;
using internal::BinomialQuantile99;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// One stage of the dispatcher: an initialiser, and whether it may narrow
// its search by the guess (a fallback that distrusts the guess may not).
struct Step {
  Method method;
  bool use_guess = true;
};

// What auto runs for 'scenario': the first initialiser, then the ones to
// fall back on while the fit is bad (§3.2: "other case scenarios are
// applied"), ending in the global search of scenario D. Branch and bound
// takes scenario C from voting and D's global stage from the grid ICP
// search: as reliable, and faster (experiments/results/bnb_study.md). A
// branch and bound within the guess's 3 stds did not take B (and A's
// verification) from the sweep: on the field study it missed a rival the
// grid search found, one more silent wrong pose (docs/ARCHITECTURE.md,
// "Speed").
std::vector<Step> AutoChain(Scenario scenario) {
  const Step vertex{Method::kVertex, false}, global{Method::kBnb, false};
  switch (scenario) {
    case Scenario::kA:  // A -> B: keep the position, drop the heading
      return {{Method::kIcp}, {Method::kSweep}, vertex, global};
    case Scenario::kB:
      return {{Method::kSweep}, vertex, global};
    case Scenario::kC:
      return {{Method::kBnb}, vertex, global};
    case Scenario::kD:
      return {vertex, global};
  }
  return {vertex, global};
}

// Sorted by score, best first; ties keep the order found.
std::vector<RefinedCandidate> BestFirst(
    std::vector<RefinedCandidate> candidates) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const RefinedCandidate& a, const RefinedCandidate& b) {
                     return a.score < b.score;
                   });
  return candidates;
}

// Whether the best-scoring candidate distinct from 'best' (over max(0.5 m,
// 5 stds) or 5 degrees away) fits within 3 of best's standard errors.
// 'candidates' best first.
bool HasRival(const RefinedCandidate& best,
              const std::vector<RefinedCandidate>& candidates,
              const SensorModel& model) {
  const double distinct_m = std::max(0.5, 5.0 * model.std_m);
  for (const RefinedCandidate& c : candidates) {
    // A look-alike far outside the guess is no rival of a fit inside it
    // (Choose says when one outside wins).
    if (!c.inside_guess) continue;
    const PoseError e = ComparePoses(best.pose, c.pose);
    if (e.position_m <= distinct_m && e.heading_rad <= DegToRad(5.0)) continue;
    return c.score <= best.score + 3.0 * best.score_standard_error;
  }
  return false;
}

// chi-square's 99% points for 1, 2 and 3 degrees of freedom: the guess's
// 99% region in its stds, squared.
constexpr double kChiSquare99[] = {6.635, 9.210, 11.345};
// A candidate outside the guess's region beats the best inside it only by
// this many standard errors of the score difference: 3.09 is the one-sided
// 0.1% point of the standard normal, "decisive" (a look-alike place that
// fits a little better by chance does not move the sensor).
constexpr double kDecisiveZ = 3.09;

// The guess's squared distance of 'pose' in its stds (RefinedCandidate::
// guess_distance2) and the number of parts given.
double GuessDistance2(const InitialGuess& guess, const Pose2& pose, int* dof) {
  double d2 = 0.0;
  *dof = 0;
  if (guess.x && guess.y) {
    d2 += (pose.translation() - Eigen::Vector2d(*guess.x, *guess.y))
              .squaredNorm() /
          (guess.position_std_m * guess.position_std_m);
    *dof += 2;
  }
  if (guess.theta_rad) {
    const double e = NormalizeAngle(pose.theta() - *guess.theta_rad);
    d2 += e * e / (guess.heading_std_rad * guess.heading_std_rad);
    *dof += 1;
  }
  return d2;
}

// The winner among 'candidates' (best first, non-empty) given the guess: the
// best-scoring one inside the guess's 99% region, unless one outside it
// scores better by kDecisiveZ standard errors (or none is inside); '*far'
// then says why it is flagged. Scenario D has every candidate inside.
size_t Choose(const std::vector<RefinedCandidate>& candidates,
              std::string* far) {
  far->clear();
  size_t inside = candidates.size();
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].inside_guess) {
      inside = i;
      break;
    }
  }
  if (inside == 0) return 0;
  const RefinedCandidate& best = candidates[0];
  char text[300];
  if (inside == candidates.size()) {
    std::snprintf(text, sizeof(text),
                  "no fit lies inside the guess's 99%% region; the best is "
                  "%.1f stds from the guess",
                  std::sqrt(best.guess_distance2));
    *far = text;
    return 0;
  }
  const RefinedCandidate& near = candidates[inside];
  const double margin = kDecisiveZ * std::hypot(near.score_standard_error,
                                                best.score_standard_error);
  if (near.score - best.score <= margin) return inside;
  std::snprintf(text, sizeof(text),
                "the best fit lies %.1f stds from the guess, outside its 99%% "
                "region, and beats the best fit inside it (%.1f stds) "
                "decisively: a moved sensor or a look-alike place",
                std::sqrt(best.guess_distance2),
                std::sqrt(near.guess_distance2));
  *far = text;
  return 0;
}

// Refined candidates, best first, the winner (Choose) moved to the front.
std::vector<RefinedCandidate> WinnerFirst(
    std::vector<RefinedCandidate> candidates, std::string* far) {
  candidates = BestFirst(std::move(candidates));
  if (candidates.empty()) return candidates;
  const size_t winner = Choose(candidates, far);
  std::rotate(candidates.begin(), candidates.begin() + winner,
              candidates.begin() + winner + 1);
  return candidates;
}

// Runs the calibration stages for one sensor; one object per Calibrate call.
class Dispatcher {
 public:
  Dispatcher(const MapIndex& index, const SensorModel& model,
             const InitialGuess& guess, const CalibrationSettings& options,
             const std::vector<Eigen::Vector2d>& points,
             const std::vector<double>& sigmas, CalibrationResult* result)
      : index_(index),
        model_(model),
        guess_(guess),
        options_(options),
        points_(points),
        sigmas_(sigmas),
        result_(result),
        map_std_m_(MapStdOf(options, index.map())),
        median_beam_std_m_(internal::UpperMedian(sigmas)),
        truncation_m_(options.truncation_sigmas *
                      std::hypot(model.std_m, map_std_m_)) {
    // The refiner's inlier test (3 expected stds of the beam and the map).
    for (double sigma : sigmas) {
      explained_radius_m_.push_back(3.0 * std::hypot(sigma, map_std_m_));
    }
  }

  // Initial candidates of 'step', scored, best first.
  std::vector<Candidate> Propose(const Step& step) {
    const Clock::time_point start = Clock::now();
    std::vector<Candidate> candidates;
    const Method method = step.method;
    switch (method) {
      case Method::kIcp:
        candidates = ProposeIcp();
        break;
      case Method::kSweep:
        candidates = ProposeSweep();
        break;
      case Method::kVoting: {
        VotingOptions voting = options_.voting;
        voting.num_threads = options_.num_threads;
        voting.truncation_m = truncation_m_;
        candidates = VoteForPose(points_, index_, *guess_.theta_rad, voting);
        break;
      }
      case Method::kVertex:
        candidates = ProposeVertex();
        break;
      case Method::kGrid:
        candidates = GridIcpSearch(points_, index_, GridOptions());
        break;
      case Method::kBnb:
        candidates = ProposeBnb(step);
        break;
      case Method::kAuto:
        LOG(FATAL) << "kAuto is resolved before proposing";
    }
    std::string stage = MethodName(method);
    if (method == Method::kBnb && !step.use_guess) stage += "_global";
    result_->timings.push_back({stage, SecondsSince(start)});
    return candidates;
  }

  // Scenario A (§3.2): trimmed ICP from the full guess, and the paper's
  // plain ICP beside it.
  std::vector<Candidate> ProposeIcp() {
    std::vector<Candidate> candidates;
    const Pose2 guess(*guess_.x, *guess_.y, *guess_.theta_rad);
    const IcpOptions trimmed = FinalIcp();
    const IcpResult icp = AlignIcp(points_, index_, guess, trimmed);
    result_->icp_iterations += icp.iterations;
    result_->icp_path = icp.path;
    candidates.push_back(
        {icp.pose,
         TruncatedMeanSquaredError(points_, icp.pose, index_, truncation_m_),
         "icp"});
    // Trimmed ICP ignores the clutter, and sometimes also the far beams
    // that pull a guess a metre and ten degrees off out of a basement's
    // pillars; the paper's ICP follows them. Both are refined and the
    // truncated score picks.
    if (trimmed.trim_sigmas > 0.0) {
      IcpOptions plain = trimmed;
      plain.trim_sigmas = 0.0;
      const IcpResult paper = AlignIcp(points_, index_, guess, plain);
      result_->icp_iterations += paper.iterations;
      candidates.push_back({paper.pose,
                            TruncatedMeanSquaredError(points_, paper.pose,
                                                      index_, truncation_m_),
                            "icp"});
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const Candidate& a, const Candidate& b) {
                         return a.score < b.score;
                       });
      // Two ends closer than ICP's own step tolerance are one answer:
      // the refiner would take both to the same optimum, and keep the
      // first (Refine's rule for a pose found again), so only the first
      // is refined (on clean sweeps they lie half a millimetre apart,
      // and the second refinement was a sixth of the local fit).
      const PoseError apart = ComparePoses(icp.pose, paper.pose);
      if (apart.position_m < trimmed.min_step_m &&
          apart.heading_rad < trimmed.min_step_rad) {
        candidates.pop_back();
      }
    }
    return candidates;
  }

  std::vector<Candidate> ProposeSweep() {
    std::vector<Candidate> candidates;
    // The paper's sweep at the given position, and beside it a grid
    // search within the position's uncertainty: a position guess metres
    // off puts ICP from it in another minimum on a cluttered map.
    const Eigen::Vector2d position(*guess_.x, *guess_.y);
    AngleSweepOptions sweep = options_.sweep;
    sweep.num_threads = options_.num_threads;
    sweep.truncation_m = truncation_m_;
    candidates = SweepHeadings(points_, index_, position, sweep);
    GridSearchOptions grid = GridOptions();
    grid.window.center = position;
    grid.window.radius_m = kGuessSearchSigmas * guess_.position_std_m;
    const std::vector<Candidate> nearby = GridIcpSearch(points_, index_, grid);
    candidates.insert(candidates.end(), nearby.begin(), nearby.end());
    candidates = SelectDistinct(std::move(candidates),
                                options_.refine_candidates, Separation());
    return candidates;
  }

  // Scenario D's first step (§3.5): scan and map corners matched, over
  // the sensor's feature thresholds and the paper's two presets.
  std::vector<Candidate> ProposeVertex() {
    std::vector<Candidate> candidates;
    VertexMatchingOptions vertex = options_.vertex;
    vertex.num_threads = options_.num_threads;
    vertex.truncation_m = truncation_m_;
    vertex.sigma_m = model_.std_m;
    if (vertex.schedule.empty()) {
      vertex.schedule = {FeatureOptions::FromSensor(model_),
                         FeatureOptions::Simulation(), FeatureOptions::Field()};
    }
    candidates = MatchVertices(points_, index_, vertex).candidates;
    return candidates;
  }

  // Branch and bound over the grid of poses (Olson 2009), within the
  // guess's parts when the step uses them.
  std::vector<Candidate> ProposeBnb(const Step& step) {
    std::vector<Candidate> candidates;
    BranchAndBoundOptions bnb = options_.bnb;
    bnb.num_threads = options_.num_threads;
    bnb.truncation_m = truncation_m_;
    // A partial guess narrows the search as it does the others'.
    if (step.use_guess && guess_.x && guess_.y) {
      bnb.window.center = Eigen::Vector2d(*guess_.x, *guess_.y);
      bnb.window.radius_m = kGuessSearchSigmas * guess_.position_std_m;
    }
    if (step.use_guess && guess_.theta_rad) {
      bnb.window.heading_rad = *guess_.theta_rad;
      bnb.window.heading_window_rad = options_.voting.heading_window_rad;
    }
    bnb.peaks = Widened(bnb.peaks);
    bnb.max_candidates = Widened(bnb.max_candidates);
    BranchAndBoundSummary summary;
    candidates = BranchAndBoundSearch(points_, index_, bnb, &summary);
    if (summary.stopped) {
      // The log is off in the CLI; the result says it.
      char text[300];
      std::snprintf(
          text, sizeof(text),
          "the branch and bound%s stopped at its budget of %lld nodes "
          "(BranchAndBoundOptions::max_nodes) before it had searched "
          "everywhere: a better pose may lie where it did not reach "
          "(a guessed x and y narrow the search)",
          step.use_guess ? "" : " over the whole map",
          static_cast<long long>(bnb.max_nodes));
      result_->notes.push_back(text);
    }
    return candidates;
  }

  // ICP then the refiner from each of the best candidates; the refined ones
  // not already known join result->candidates (Choose picks among them).
  void Refine(const std::vector<Candidate>& candidates) {
    const Clock::time_point start = Clock::now();
    const int n =
        std::min<int>(Widened(options_.refine_candidates), candidates.size());
    const double best_proposed = candidates.empty() ? 0.0 : candidates[0].score;
    RefinerOptions refiner = options_.refiner;
    // Averaging K sweeps shrinks each beam's jitter as it does its range
    // noise (by sqrt(K)); left at one sweep's, it swamped the far beams that
    // fix the heading (RMS error 2.2x the Cramer-Rao bound in theta at 100
    // sweeps, accuracy_study).
    refiner.angular_std_rad =
        AveragedAngularStd(model_, result_->preprocessed.num_sweeps);
    refiner.map_std_m = map_std_m_;
    for (int i = 0; i < n; ++i) {
      // A proposal that leaves over half the beams at the cap, and scores
      // over 4x the best, is another place, not a rival: not worth a
      // refinement (they cost most of the time on a map of many corners).
      const double cap = truncation_m_ * truncation_m_;
      if (i > 0 && candidates[i].score > 0.5 * cap &&
          candidates[i].score > 4.0 * best_proposed) {
        continue;
      }
      // The search ICP settings: a candidate is in its basin already or
      // not worth 200 iterations; trimmed as the final ICP is, or it would
      // pull scenario A's trimmed result back to the clutter's.
      IcpOptions search_icp = SearchIcpOptions();
      search_icp.trim_sigmas = options_.icp.trim_sigmas;
      search_icp.sigma_m = FinalIcp().sigma_m;
      const IcpResult icp =
          AlignIcp(points_, index_, candidates[i].pose, search_icp);
      const RefinerResult refined =
          lrfcal::Refine(points_, sigmas_, index_, icp.pose, refiner);
      RefinedCandidate c;
      c.pose = refined.pose;
      c.rms_error_m = std::sqrt(refined.mean_squared_error);
      const TruncatedError stats =
          TruncatedErrorStats(points_, refined.pose, index_, truncation_m_,
                              /*free_space=*/true, &explained_radius_m_);
      c.score = stats.mean;
      c.score_standard_error = stats.standard_error;
      c.through_wall_fraction =
          static_cast<double>(stats.through_walls) / points_.size();
      c.method = candidates[i].method;
      c.inlier_fraction = static_cast<double>(refined.inliers) / points_.size();
      c.explained_fraction =
          static_cast<double>(stats.explained) / points_.size();
      int dof = 0;
      c.guess_distance2 = GuessDistance2(guess_, c.pose, &dof);
      c.inside_guess = dof == 0 || c.guess_distance2 <= kChiSquare99[dof - 1];
      c.refinement = refined;
      // An initialiser that refines onto a pose an earlier one found adds
      // nothing: the first keeps the credit (scenario A's ICP, not the
      // search that verified it). But a pose within the separation that
      // scores better by more than the known one's standard error is
      // another optimum, not the same one found again (two refinements of
      // one optimum differ by numerical noise, far below it): it replaces
      // the known one. Kept first, a local minimum of ICP 28 cm from the
      // truth (half its beams through walls) hid the truth that the
      // searches then found, and scenario A fell back to a place 17 m away
      // (field study, Intel sweep 145).
      const auto known =
          std::find_if(result_->candidates.begin(), result_->candidates.end(),
                       [&](const RefinedCandidate& k) {
                         const PoseError e = ComparePoses(k.pose, c.pose);
                         return e.position_m < Separation().position_m &&
                                e.heading_rad < Separation().heading_rad;
                       });
      if (known == result_->candidates.end()) {
        result_->candidates.push_back(c);
      } else if (c.score < known->score - known->score_standard_error) {
        *known = c;
      }
    }
    result_->timings.push_back({"refine", SecondsSince(start)});
  }

  GridSearchOptions GridOptions() const {
    GridSearchOptions grid = options_.grid;
    grid.num_threads = options_.num_threads;
    grid.truncation_m = truncation_m_;
    if (options_.progress) {
      grid.progress = [this](double f) { options_.progress("grid", f); };
    }
    return grid;
  }

  // options.icp with the beams' median range std as its trimming floor.
  IcpOptions FinalIcp() const {
    IcpOptions icp = options_.icp;
    if (icp.sigma_m == 0.0) icp.sigma_m = median_beam_std_m_;
    return icp;
  }

  double map_std_m() const { return map_std_m_; }
  const CalibrationSettings& options() const { return options_; }

  // The global search keeps and refines 'factor' times its candidates.
  void Widen(int factor) { widen_ *= factor; }
  // 'count' widened, in int whatever the options say.
  int Widened(int count) const {
    return static_cast<int>(std::min<int64_t>(int64_t{count} * widen_,
                                              std::numeric_limits<int>::max()));
  }

  // What a right fit's residuals show (NoiseModel::ExpectedM) for the
  // beams as averaged: their median range std and the map's.
  double ExpectedNoiseM() const {
    return std::hypot(MedianBeamStdM(), map_std_m_);
  }
  double MedianBeamStdM() const { return median_beam_std_m_; }

  // Replaces the paper's test (e_pp over all beams above 10 stds, which
  // every person and cupboard in view trips): the map does not match at
  // 'c' when fewer than half the beams end within 3 expected stds of a wall
  // (beyond the trimmed estimators' breakdown point: the fit is then
  // decided by what it chose to ignore), or when the residuals it fitted
  // are over twice the expected noise (their mean square 4 times the
  // expected: chi-square with 3 degrees of freedom exceeds 3 x 4 with
  // probability 0.7%, fewer with more beams, so a right fit trips it under
  // 1% of the time even with the fewest beams that fix a pose).
  std::string BadFitReason(const RefinedCandidate& c) const {
    char text[300];
    if (c.inlier_fraction < 0.5) {
      std::snprintf(text, sizeof(text),
                    "bad fit: %.0f%% of the beams end within 3 expected stds "
                    "(%.0f mm) of a wall, fewer than half: the map does not "
                    "match here",
                    100.0 * c.inlier_fraction, 3e3 * ExpectedNoiseM());
      return text;
    }
    const int beams = static_cast<int>(points_.size());
    const int through =
        static_cast<int>(std::lround(c.through_wall_fraction * beams));
    if (through > BinomialQuantile99(beams, options_.through_wall_rate)) {
      std::snprintf(text, sizeof(text),
                    "bad fit: %.0f%% of the beams would pass through walls, "
                    "more than a map that misdraws %.0f%% of them explains",
                    100.0 * c.through_wall_fraction,
                    100.0 * options_.through_wall_rate);
      return text;
    }
    if (c.refinement.inlier_rms_m > 2.0 * ExpectedNoiseM()) {
      std::snprintf(text, sizeof(text),
                    "bad fit: the fitted beams' RMS distance to the walls is "
                    "%.0f mm, over twice the %.0f mm the sensor and the map "
                    "explain",
                    1e3 * c.refinement.inlier_rms_m, 1e3 * ExpectedNoiseM());
      return text;
    }
    return "";
  }
  bool BadFit(const RefinedCandidate& c) const {
    return !BadFitReason(c).empty();
  }
  // Measurably worse than its noise, though not bad: a fit scenario D does
  // not take without the global search. Either the fitted beams are noisier
  // than the model says (RefinerResult::noise_excess, a 1% test), or more
  // beams are unexplained (beyond 3 expected stds of a wall, or seen
  // through one) than the noise model allows: at a right pose on a right
  // map a beam misses with probability 0.27%, so more misses than the 99%
  // point of that binomial say clutter, a map error or a wrong pose, and
  // only the global search tells which.
  bool MeasurablyWorse(const RefinedCandidate& c) const {
    const int beams = static_cast<int>(points_.size());
    const int missed =
        static_cast<int>(std::lround((1.0 - c.explained_fraction) * beams));
    return BadFit(c) || c.refinement.noise_excess ||
           missed > BinomialQuantile99(beams, 0.0027);
  }

 private:
  const MapIndex& index_;
  const SensorModel& model_;
  const InitialGuess& guess_;
  const CalibrationSettings& options_;
  const std::vector<Eigen::Vector2d>& points_;
  const std::vector<double>& sigmas_;
  CalibrationResult* result_;
  const double map_std_m_;
  const double median_beam_std_m_;
  const double truncation_m_;
  std::vector<double> explained_radius_m_;  // a beam's 3 expected stds
  int widen_ = 1;
};

// How many of 'ranked' (best first) fit as well as the best: within 3 of
// its score's standard errors (HasRival's test), the best included. They
// are distinct poses: Refine merges those within the separation.
int TiesWithBest(const std::vector<RefinedCandidate>& ranked) {
  if (ranked.empty()) return 0;
  const RefinedCandidate& best = ranked[0];
  return static_cast<int>(
      std::count_if(ranked.begin(), ranked.end(), [&](const auto& c) {
        return c.score <= best.score + 3.0 * best.score_standard_error;
      }));
}

// How much the global search widens, once, when ties fill its list: from 8
// candidates to 32, a row of 8 identical rooms seen 4 ways. Each widening
// costs about a global search more (seconds on a 300 m site), paid only on
// such maps.
constexpr int kWiden = 4;

}  // namespace

Scenario ScenarioOf(const InitialGuess& guess) {
  const bool position = guess.x.has_value() && guess.y.has_value();
  const bool heading = guess.theta_rad.has_value();
  if (position && heading) return Scenario::kA;
  if (position) return Scenario::kB;
  if (heading) return Scenario::kC;
  return Scenario::kD;
}

constexpr internal::NamedValue<Scenario> kScenarioNames[] = {
    {Scenario::kA, "A"},
    {Scenario::kB, "B"},
    {Scenario::kC, "C"},
    {Scenario::kD, "D"}};
constexpr internal::NamedValue<Method> kMethodNames[] = {
    {Method::kAuto, "auto"},     {Method::kIcp, "icp"},
    {Method::kSweep, "sweep"},   {Method::kVoting, "voting"},
    {Method::kVertex, "vertex"}, {Method::kGrid, "grid"},
    {Method::kBnb, "bnb"}};
constexpr internal::NamedValue<CalibrationStatus> kStatusNames[] = {
    {CalibrationStatus::kOk, "ok"},
    {CalibrationStatus::kAmbiguous, "ambiguous"},
    {CalibrationStatus::kDegenerate, "degenerate"},
    {CalibrationStatus::kBadFit, "bad_fit"},
    {CalibrationStatus::kNotConverged, "not_converged"},
    {CalibrationStatus::kNoWallsInView, "no_walls_in_view"}};

const char* ScenarioName(Scenario scenario) {
  return internal::NameIn(kScenarioNames, scenario);
}

const char* MethodName(Method method) {
  return internal::NameIn(kMethodNames, method);
}

bool ParseMethod(const std::string& text, Method* method) {
  return internal::ValueIn(kMethodNames, text, method);
}

std::string MethodNames() { return internal::NamesIn(kMethodNames); }

std::string MissingGuessFor(Method method, const InitialGuess& guess) {
  const bool position = guess.x && guess.y;
  switch (method) {
    case Method::kIcp:
      return position && guess.theta_rad ? "" : "x, y and theta";
    case Method::kSweep:
      return position ? "" : "x and y";
    case Method::kVoting:
      return guess.theta_rad ? "" : "theta";
    default:
      return "";
  }
}

void UseLoss(LossType loss, CalibrationSettings* options) {
  options->refiner.loss = loss;
  options->icp.trim_sigmas =
      loss == LossType::kNone ? 0.0 : IcpOptions().trim_sigmas;
}

double MapStdOf(const CalibrationSettings& settings, const Map& map) {
  return settings.map_std_m.value_or(map.std_m());
}

CalibrationSettings ResolveSettings(const CalibrationOptions& options) {
  CalibrationSettings settings;
  UseLoss(options.loss, &settings);
  // One matching for both: the refiner's residuals are what ICP matched.
  settings.icp.correspondence = options.correspondence;
  settings.refiner.residual = options.correspondence;
  settings.icp.metric = options.icp_metric;
  // Thinned samples are exact for the walls' matches, not as the matches
  // themselves; a density asked for is kept or refused.
  if (options.points_per_metre) {
    settings.map_index.points_per_metre = *options.points_per_metre;
    settings.map_index.thin_to_fit = false;
  } else {
    settings.map_index.thin_to_fit =
        options.correspondence == Correspondence::kSegment;
  }
  settings.map_index.map_name = options.map_name;
  settings.method = options.method;
  settings.map_std_m = options.map_std_m;
  settings.through_wall_rate = options.through_wall_rate;
  settings.verify_guess = options.verify_guess;
  settings.mirrored = options.mirrored;
  settings.suggest_mirrored = options.suggest_mirrored;
  // A scale is fitted with a bias: a scale alone would be asked to absorb
  // an offset.
  settings.estimate_range_scale = options.estimate_range_scale;
  settings.estimate_range_bias =
      options.estimate_range_bias || options.estimate_range_scale;
  settings.num_threads = options.num_threads;
  settings.progress = options.progress;
  return settings;
}

bool CalibrationOptions::IsValid(std::string* error) const {
  if (icp_metric == IcpMetric::kPointToLine &&
      correspondence != Correspondence::kSegment) {
    if (error != nullptr) {
      *error = "point_to_line ICP needs the walls: the segment correspondence";
    }
    return false;
  }
  return ResolveSettings(*this).IsValid(error);
}

bool CalibrationSettings::IsValid(std::string* error) const {
  if (!preprocess.IsValid(error) || !map_index.IsValid(error) ||
      !icp.IsValid(error) || !refiner.IsValid(error) || !sweep.IsValid(error) ||
      !voting.IsValid(error) || !vertex.IsValid(error) ||
      !grid.IsValid(error) || !bnb.IsValid(error)) {
    return false;
  }
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(truncation_sigmas > 0.0))
    return fail("truncation_sigmas must be positive");
  if (refine_candidates < 1) return fail("refine_candidates must be >= 1");
  if (map_std_m && !(*map_std_m >= 0.0 && std::isfinite(*map_std_m))) {
    return fail("map_std_m must be a finite number >= 0");
  }
  if (!(through_wall_rate >= 0.0 && through_wall_rate < 1.0)) {
    return fail("through_wall_rate must be in [0, 1)");
  }
  if (num_threads < 0) return fail("num_threads must be >= 0");
  return true;
}

bool InitialGuess::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  char text[160];
  for (const auto& [name, value] : {std::pair{"x", x}, std::pair{"y", y}}) {
    if (value && !std::isfinite(*value)) {
      std::snprintf(text, sizeof(text), "the guess's %s = %g is not a number",
                    name, *value);
      return fail(text);
    }
  }
  if (theta_rad && !(std::abs(RadToDeg(*theta_rad)) <= kMaxHeadingDeg)) {
    std::snprintf(text, sizeof(text),
                  "the guess's heading %g deg is not a heading (finite, "
                  "within %g deg)",
                  RadToDeg(*theta_rad), kMaxHeadingDeg);
    return fail(text);
  }
  if (!(position_std_m > 0.0 && std::isfinite(position_std_m))) {
    return fail("the guess's position std must be a positive number");
  }
  if (!(heading_std_rad > 0.0 && std::isfinite(heading_std_rad))) {
    return fail("the guess's heading std must be a positive number");
  }
  return true;
}

const char* StatusName(CalibrationStatus status) {
  return internal::NameIn(kStatusNames, status);
}

std::string GuessOutsideMap(const Map& map, const InitialGuess& guess,
                            const Eigen::Vector2d& origin) {
  std::string error;
  if (!guess.IsValid(&error)) return error;
  if (!guess.x || !guess.y) return "";
  // Farther from the map than a guess may be off: another frame or unit,
  // not a guess (it would be searched around for nothing).
  const Bounds b = map.bounds();
  const Eigen::Vector2d p(*guess.x, *guess.y);
  const Eigen::Vector2d outside = (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0);
  char text[200];
  if (outside.norm() <= kGuessSearchSigmas * guess.position_std_m) return "";
  std::snprintf(text, sizeof(text),
                "x, y = (%g, %g) lies %.1f m outside the map's bounds "
                "(%g..%g, %g..%g), over %g stds of the guess: another frame "
                "or unit?",
                p.x() + origin.x(), p.y() + origin.y(), outside.norm(),
                b.min.x() + origin.x(), b.max.x() + origin.x(),
                b.min.y() + origin.y(), b.max.y() + origin.y(),
                kGuessSearchSigmas);
  return text;
}

namespace {

// The verdict (CalibrationResult::status and reason) from the facts the
// rest of Calibrate found, in one place: the first that applies of no walls
// in view, not converged, bad fit, degenerate, ambiguous, ok.
void Assess(const std::string& refiner_reason, const std::string& bad_fit,
            const std::string& far, CalibrationResult* result) {
  if (result->inliers < kMinBeams) {
    // Walls were in view (or there would be no pose to judge): the search
    // ended where the beams miss them, a failed fit, not bad input.
    result->converged = false;
    result->bad_fit = true;
    result->status = CalibrationStatus::kBadFit;
    result->reason = "fewer than " + std::to_string(kMinBeams) +
                     " beams end near a wall at the best pose found: are the "
                     "walls in view mapped, and is the guess in their frame?";
    return;
  }
  if (!result->converged) {
    result->status = CalibrationStatus::kNotConverged;
    result->reason = "not converged: " + refiner_reason;
    return;
  }
  if (result->bad_fit) {
    result->status = CalibrationStatus::kBadFit;
    result->reason = bad_fit + " (a bad guess, or the map does not match)";
    return;
  }
  if (result->degenerate) {
    // The solver stopped, but at one of a line of poses that fit as well
    // (all beams on one wall, a corridor with no end in view): the pose as
    // a whole is not found, so the caller's 'converged' check must fail.
    result->converged = false;
    std::string unknown;
    for (const std::string& name : UnknownComponents(result->observability)) {
      unknown += (unknown.empty() ? "" : ", ") + name;
    }
    result->status = CalibrationStatus::kDegenerate;
    result->reason = "degenerate: the beams do not fix " + unknown +
                     " (all returns on one wall, on parallel walls only, "
                     "or on arcs of one circle)";
    return;
  }
  if (result->ambiguous) {
    result->status = CalibrationStatus::kAmbiguous;
    result->reason = far.empty()
                         ? "ambiguous: another distinct pose fits as well "
                           "(see the candidates)"
                         : "ambiguous: " + far;
    return;
  }
  result->status = CalibrationStatus::kOk;
  result->reason = refiner_reason;
}

}  // namespace

namespace {

// 'complete_ties': widen the global search when ties fill its list (the
// mirrored check, which only asks whether the mirror fits better, does not).
// The steps the guess and options.method call for (a forced method runs
// alone), once the guess is checked: InputError for a guess that is no
// guess, or lacks what a forced method needs. Notes a lone coordinate.
std::vector<Step> CheckedChain(const MapIndex& index, const InitialGuess& guess,
                               const CalibrationSettings& options,
                               CalibrationResult* result) {
  std::string error;
  result->scenario = ScenarioOf(guess);
  if (guess.x.has_value() != guess.y.has_value()) {
    result->notes.push_back(
        std::string("only ") + (guess.x ? "x" : "y") +
        " was given: a lone coordinate is no position, so the position counts "
        "as unknown (scenario " +
        ScenarioName(result->scenario) + ")");
  }
  const std::vector<Step> chain = options.method == Method::kAuto
                                      ? AutoChain(result->scenario)
                                      : std::vector<Step>{{options.method}};
  if (!guess.IsValid(&error)) throw InputError("initial guess", 0, error);
  const std::string missing = MissingGuessFor(chain[0].method, guess);
  if (!missing.empty()) {
    throw InputError("initial guess", 0,
                     std::string("method '") + MethodName(chain[0].method) +
                         "' needs " + missing + " in the guess");
  }
  const std::string outside =
      GuessOutsideMap(index.map(), guess, index.origin());
  if (!outside.empty()) throw InputError("initial guess", 0, outside);

  return chain;
}

// Preprocesses the sweeps (§3.1) into result->preprocessed, with the
// sensor model's and the map's warnings as notes. False, with the verdict
// kNoWallsInView, when nothing can be fitted: under kMinBeams usable beams,
// or no mapped wall within reach of the guessed position.
bool PreprocessForFit(const MapIndex& index, const Scans& scans,
                      const SensorModel& model, const InitialGuess& guess,
                      const CalibrationSettings& options,
                      CalibrationResult* result) {
  Clock::time_point stage = Clock::now();
  result->preprocessed = Preprocess(scans, model, options.preprocess);
  if (options.mirrored) MirrorBeams(&result->preprocessed);
  result->timings.push_back({"preprocess", SecondsSince(stage)});
  // A wrong sensor model shows as a wrong status (degenerate, bad fit):
  // the report says why.
  for (const std::string& warning : ScanModelWarnings(scans, model)) {
    result->notes.push_back(warning);
  }
  for (const std::string& warning :
       MapScaleWarnings(scans, index.map().bounds())) {
    result->notes.push_back(warning);
  }
  result->beams_used = static_cast<int>(result->preprocessed.size());
  if (guess.x && guess.y) {
    result->pose = Pose2(*guess.x, *guess.y, guess.theta_rad.value_or(0.0));
  }
  if (result->beams_used < kMinBeams) {
    result->reason = "only " + std::to_string(result->beams_used) +
                     " usable beams after preprocessing; a pose needs " +
                     std::to_string(kMinBeams);
    result->bad_fit = true;
    result->status = CalibrationStatus::kNoWallsInView;
    return false;
  }
  if (guess.x && guess.y) {
    // The beams reach max range, the guess is off by up to
    // kGuessSearchSigmas stds: past both, no wall of this map can be seen.
    const double reach =
        model.max_range_m + kGuessSearchSigmas * guess.position_std_m;
    const ClosestPoint wall =
        index.map().FindClosest(Eigen::Vector2d(*guess.x, *guess.y));
    if (wall.segment < 0 || wall.distance > reach) {
      char text[200];
      std::snprintf(text, sizeof(text),
                    "no mapped wall within %.1f m of the guessed position "
                    "(the sensor's max range and %g stds of the guess): "
                    "the nearest is %.1f m away",
                    reach, kGuessSearchSigmas, wall.distance);
      result->reason = text;
      result->bad_fit = true;
      result->status = CalibrationStatus::kNoWallsInView;
      return false;
    }
  }
  return true;
}

// Runs the chain's steps, each initialiser's candidates refined, until one
// fits well enough to stop (see the comments below) or the chain ends.
// True when its last step ran (D's: the global search); 'far' as
// WinnerFirst says it.
bool RunChain(const std::vector<Step>& chain, const InitialGuess& guess,
              const SensorModel& model, const CalibrationSettings& options,
              Dispatcher* dispatcher, CalibrationResult* result,
              std::string* far) {
  bool chain_ended = false;
  for (size_t i = 0; i < chain.size(); ++i) {
    std::vector<Candidate> proposed;
    try {
      proposed = dispatcher->Propose(chain[i]);
    } catch (const InputError& e) {
      // With a guessed position, a fallback too big to run (a raster over
      // MapIndex::CheckRaster's cap: the global search of a huge site)
      // leaves the guessed searches' answer, assessed as any other. Without
      // one the global search is the scenario's answer, and its error the
      // calibration's.
      if (i == 0 || !(guess.x && guess.y)) throw;
      result->notes.push_back(std::string(MethodName(chain[i].method)) +
                              " skipped: " + e.problem());
      break;
    }
    if (!proposed.empty()) dispatcher->Refine(proposed);
    if (i + 1 == chain.size()) {
      chain_ended = true;
      break;
    }
    const std::vector<RefinedCandidate> ranked =
        WinnerFirst(result->candidates, far);
    const bool have_best = !ranked.empty();
    const RefinedCandidate* best = have_best ? &ranked[0] : nullptr;
    const bool bad = !have_best || dispatcher->BadFit(*best);
    if (!bad) {
      // A good ICP fit can still be the wrong one of two look-alike places
      // within the guess's uncertainty (two corners, a row of pillars): the
      // search of scenario B around the guess finds the other, and the
      // ambiguity test below then says so.
      if (chain[i].method == Method::kIcp && options.verify_guess) continue;
      // Scenario D takes no initialiser's answer on its own: vertex
      // matching that found look-alike places may have missed others (one
      // of them the truth), and a fit measurably worse than its noise may be
      // a look-alike of the truth (a point-symmetric map): the global search
      // lists them all.
      if (chain[i].method == Method::kVertex) {
        if (HasRival(*best, ranked, model)) {
          result->notes.push_back(
              "vertex found look-alike places: searched the whole map for "
              "more");
          continue;
        }
        if (dispatcher->MeasurablyWorse(*best)) {
          result->notes.push_back(
              "vertex's best fit is measurably worse than the noise model: "
              "searched the whole map for a better one");
          continue;
        }
      }
      break;
    }
    char note[300];
    std::snprintf(
        note, sizeof(note), "%s ended with %s: fell back to %s",
        MethodName(chain[i].method),
        have_best ? dispatcher->BadFitReason(*best).c_str() : "no candidate",
        MethodName(chain[i + 1].method));
    result->notes.push_back(note);
  }

  return chain_ended;
}

// Widens the global search while its ties with the best fill its list.
void CompleteTies(const Step& global, const CalibrationSettings& options,
                  Dispatcher* dispatcher, CalibrationResult* result) {
  // A map of many look-alike places (repeated bays, rows of identical
  // rooms) fills the global search's list with poses that fit as well as
  // the best: the truth may be one it did not keep, and an ambiguous
  // verdict would then list look-alikes without it. While the ties fill the
  // list, the search keeps and refines four times as many.
  if (TiesWithBest(BestFirst(result->candidates)) <
      options.bnb.max_candidates) {
    return;
  }
  dispatcher->Widen(kWiden);
  const std::vector<Candidate> more = dispatcher->Propose(global);
  if (!more.empty()) dispatcher->Refine(more);
  const int ties = TiesWithBest(BestFirst(result->candidates));
  const int kept = dispatcher->Widened(options.bnb.max_candidates);
  result->notes.push_back("look-alike places filled the global search's " +
                          std::to_string(options.bnb.max_candidates) +
                          " candidates: it kept " + std::to_string(kept) +
                          ", and " + std::to_string(ties) +
                          " fit as well as the best" +
                          (ties >= kept ? " (there may be more)" : ""));
}

// The verdict on the refined candidates: the winner first, its fit, its
// uncertainty and bound, and the status (Assess).
// The range bias (and scale) fitted with the pose from 'pose', the best
// candidate's (CalibrationOptions::estimate_range_bias).
RangeModelFit FitRangeModelAt(const Dispatcher& dispatcher,
                              const MapIndex& index, const SensorModel& model,
                              const CalibrationResult& result,
                              const Pose2& pose) {
  const PreprocessedScan& scan = result.preprocessed;
  RangeModelOptions options;
  // As the refiner's: averaged over the sweeps.
  options.angular_std_rad = AveragedAngularStd(model, scan.num_sweeps);
  options.scale = dispatcher.options().estimate_range_scale;
  options.map_std_m = dispatcher.map_std_m();
  options.min_incidence_factor =
      dispatcher.options().refiner.min_incidence_factor;
  return FitRangeModel(scan.angles_rad, scan.ranges_m, scan.range_std_m, index,
                       pose, options);
}

// The joint fit's pose and covariance, and its estimate with the joint
// Cramer-Rao bound. Where the walls cannot tell a bias from the pose, or
// the fit did not settle, nothing changes but a note.
void ApplyRangeModel(const RangeModelFit& fit, const MapIndex& index,
                     const SensorModel& model, CalibrationResult* result) {
  RangeModelEstimate estimate;
  estimate.with_scale = fit.with_scale;
  estimate.degenerate = fit.degenerate || !fit.covariance_valid;
  estimate.settled = fit.converged;
  if (!fit.Usable()) {
    result->notes.push_back(
        estimate.degenerate
            ? "the walls in view cannot tell the range bias from the pose (a "
              "single corridor, parallel walls): no range bias is estimated"
            : "the joint fit of the pose and the range bias did not settle: "
              "no range bias is estimated");
    result->range_model = estimate;
    return;
  }
  const int k = static_cast<int>(fit.covariance.rows());
  const PreprocessedScan& scan = result->preprocessed;
  const Eigen::MatrixXd information =
      RangeModelInformation(index.map(), fit.pose, model, scan.angles_rad,
                            scan.num_returns, estimate.with_scale);
  const Eigen::MatrixXd bound =
      information.ldlt().solve(Eigen::MatrixXd::Identity(k, k));
  estimate.bias_m = fit.bias_m;
  estimate.bias_std_m = std::sqrt(fit.covariance(3, 3));
  estimate.bias_bound_std_m = std::sqrt(bound(3, 3));
  if (estimate.with_scale) {
    estimate.scale = fit.scale;
    estimate.scale_std = std::sqrt(fit.covariance(4, 4));
    estimate.scale_bound_std = std::sqrt(bound(4, 4));
  }
  estimate.pose_bound_std = {std::sqrt(bound(0, 0)), std::sqrt(bound(1, 1)),
                             std::sqrt(bound(2, 2))};
  result->pose = fit.pose;
  result->covariance = fit.covariance.topLeftCorner<3, 3>();
  result->covariance_valid = true;
  result->range_model = estimate;
}

void Conclude(const MapIndex& index, const SensorModel& model,
              const Dispatcher& dispatcher, std::string far,
              CalibrationResult* result) {
  result->candidates = WinnerFirst(std::move(result->candidates), &far);
  result->noise.model_m = dispatcher.MedianBeamStdM();
  result->noise.map_m = dispatcher.map_std_m();
  if (result->candidates.empty()) {
    // The map has walls in view, but no search found a place to start
    // from (a map that encloses no position: a lone wall, open polylines).
    result->status = CalibrationStatus::kBadFit;
    result->reason =
        "no pose found: no search found a position inside the walls to "
        "start from (does the map enclose the sensor? give --x, --y)";
    result->bad_fit = true;
    return;
  }
  const RefinedCandidate& best = result->candidates[0];
  const RefinerResult& refined = best.refinement;
  result->method = best.method;
  result->pose = best.pose;
  result->converged = refined.converged;
  result->refiner_rounds = refined.rounds;
  result->solver_iterations = refined.solver_iterations;
  result->inliers = refined.inliers;
  result->rms_error_m = best.rms_error_m;
  // Asked for, the range model's joint fit is the one judged: a biased
  // sensor's beams fit only with the bias.
  std::optional<RangeModelFit> joint;
  RefinedCandidate judged = best;
  if (dispatcher.options().estimate_range_bias) {
    joint = FitRangeModelAt(dispatcher, index, model, *result, best.pose);
    if (joint->Usable()) {
      judged.refinement.inlier_rms_m = joint->inlier_rms_m;
      judged.inlier_fraction = joint->explained_fraction;
    }
  }
  result->noise.estimated_m = judged.refinement.inlier_rms_m;
  const std::string bad_fit = dispatcher.BadFitReason(judged);
  result->bad_fit = !bad_fit.empty();
  result->ambiguous = !far.empty() || HasRival(best, result->candidates, model);
  if (!far.empty()) result->notes.push_back(far);

  // Uncertainty: what the fit says, and what the geometry allows.
  result->covariance = refined.covariance;
  result->covariance_valid = refined.covariance_valid;
  if (joint) ApplyRangeModel(*joint, index, model, result);
  if (result->covariance_valid) {
    result->std = {std::sqrt(result->covariance(0, 0)),
                   std::sqrt(result->covariance(1, 1)),
                   std::sqrt(result->covariance(2, 2))};
  }
  // The bound of the beams measured and kept, not of every beam the model
  // has: near-grazing hits on far walls, which would dominate the heading's
  // information, return nothing.
  result->observability = ObservabilityOfBeams(
      index.map(), result->pose, model, result->preprocessed.angles_rad,
      result->preprocessed.num_returns);
  result->degenerate = result->observability.degenerate;
  if (result->degenerate && result->covariance_valid) {
    // A component the drawn walls do not fix has no std, whatever the fit's
    // curvature says (a round room's chords' corners, ARCHITECTURE.md
    // "Curved walls"): infinite, as the bound's.
    const PoseStd& bound = result->observability.bound_std;
    if (!std::isfinite(bound.x_m)) result->std.x_m = bound.x_m;
    if (!std::isfinite(bound.y_m)) result->std.y_m = bound.y_m;
    if (!std::isfinite(bound.theta_rad))
      result->std.theta_rad = bound.theta_rad;
  }
  Assess(refined.reason, bad_fit, far, result);
}

CalibrationResult CalibrateOnce(const MapIndex& index, const Scans& scans,
                                const SensorModel& model,
                                const InitialGuess& guess,
                                const CalibrationSettings& options,
                                bool complete_ties = true) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK(model.IsValid(&error)) << error;
  const Clock::time_point start = Clock::now();
  CalibrationResult result;
  const std::vector<Step> chain = CheckedChain(index, guess, options, &result);
  if (!PreprocessForFit(index, scans, model, guess, options, &result)) {
    result.runtime_s = SecondsSince(start);
    return result;
  }
  const std::vector<Eigen::Vector2d> points = result.preprocessed.Points();
  Dispatcher dispatcher(index, model, guess, options, points,
                        result.preprocessed.range_std_m, &result);
  std::string far;
  const bool chain_ended =
      RunChain(chain, guess, model, options, &dispatcher, &result, &far);
  // A map of many look-alike places (repeated bays, rows of identical
  // rooms) fills the global search's list with poses that fit as well as
  // the best: the truth may be one it did not keep, and an ambiguous
  // verdict would then list look-alikes without it. While the ties fill the
  // list, the search keeps and refines four times as many.
  if (complete_ties && chain_ended && chain.back().method == Method::kBnb &&
      !chain.back().use_guess) {
    CompleteTies(chain.back(), options, &dispatcher, &result);
  }
  Conclude(index, model, dispatcher, std::move(far), &result);
  result.runtime_s = SecondsSince(start);
  return result;
}

// Calibrate in the index's frame (MapIndex::origin), with the mirrored
// check.
CalibrationResult CalibrateInFrame(const MapIndex& index, const Scans& scans,
                                   const SensorModel& model,
                                   const InitialGuess& guess,
                                   const CalibrationSettings& options) {
  CalibrationResult result = CalibrateOnce(index, scans, model, guess, options);
  if (result.IsUsable() || !options.suggest_mirrored ||
      result.status == CalibrationStatus::kNoWallsInView ||
      result.candidates.empty()) {
    return result;
  }
  // A pose that is not to be used may be an upside-down sensor's, whose
  // angles run the other way: when the mirrored beams give a usable pose
  // that scores decisively better (as Choose weighs an outside candidate),
  // say so. Costs a second calibration, on failures only.
  CalibrationSettings mirrored_options = options;
  mirrored_options.mirrored = !options.mirrored;
  mirrored_options.suggest_mirrored = false;
  mirrored_options.progress = nullptr;
  const CalibrationResult mirrored =
      CalibrateOnce(index, scans, model, guess, mirrored_options,
                    /*complete_ties=*/false);
  result.timings.push_back({"mirrored_check", mirrored.runtime_s});
  result.runtime_s += mirrored.runtime_s;
  if (!mirrored.IsUsable() || mirrored.candidates.empty()) return result;
  const RefinedCandidate& ours = result.candidates[0];
  const RefinedCandidate& theirs = mirrored.candidates[0];
  const double margin = kDecisiveZ * std::hypot(ours.score_standard_error,
                                                theirs.score_standard_error);
  if (theirs.score + margin < ours.score) {
    char note[300];
    std::snprintf(note, sizeof(note),
                  "the beams fit decisively better mirrored (%s at %s, e_pp "
                  "%.1f mm): an upside-down sensor? Use --mirrored%s",
                  StatusName(mirrored.status),
                  index.ToMap(mirrored.pose).ToString().c_str(),
                  mirrored.rms_error_m * 1e3, options.mirrored ? "=false" : "");
    result.notes.push_back(note);
  }
  return result;
}

}  // namespace

Calibrator::Calibrator(const Map& map, const CalibrationOptions& options)
    : Calibrator(map, ResolveSettings(options)) {}

Calibrator::Calibrator(std::shared_ptr<const MapIndex> index,
                       const CalibrationOptions& options)
    : Calibrator(std::move(index), ResolveSettings(options)) {}

Calibrator::Calibrator(const Map& map, const CalibrationSettings& settings)
    : settings_(std::make_shared<const CalibrationSettings>(settings)) {
  std::string error;
  CHECK(settings_->IsValid(&error)) << error;
  const Clock::time_point start = Clock::now();
  index_ = std::make_shared<const MapIndex>(map, settings_->map_index);
  index_seconds_ = SecondsSince(start);
}

Calibrator::Calibrator(std::shared_ptr<const MapIndex> index,
                       const CalibrationSettings& settings)
    : index_(std::move(index)),
      settings_(std::make_shared<const CalibrationSettings>(settings)) {
  CHECK(index_ != nullptr);
  std::string error;
  CHECK(settings_->IsValid(&error)) << error;
}

CalibrationResult Calibrator::Calibrate(const Scans& scans,
                                        const SensorModel& model,
                                        const InitialGuess& guess) const {
  return lrfcal::Calibrate(*index_, scans, model, guess, *settings_);
}

CalibrationResult Calibrate(const MapIndex& index, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationSettings& options) {
  if (index.origin().isZero()) {
    return CalibrateInFrame(index, scans, model, guess, options);
  }
  InitialGuess local = guess;
  if (local.x) *local.x -= index.origin().x();
  if (local.y) *local.y -= index.origin().y();
  CalibrationResult result =
      CalibrateInFrame(index, scans, model, local, options);
  // Every pose the result holds; the rest (covariance, stds, the bound and
  // its weakest direction, scores) does not depend on where the origin is.
  result.pose = index.ToMap(result.pose);
  for (RefinedCandidate& c : result.candidates) {
    c.pose = index.ToMap(c.pose);
    c.refinement.pose = index.ToMap(c.refinement.pose);
  }
  for (Pose2& p : result.icp_path) p = index.ToMap(p);
  return result;
}

CalibrationResult Calibrate(const Map& map, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationOptions& options) {
  return Calibrate(map, scans, model, guess, ResolveSettings(options));
}

CalibrationResult Calibrate(const Map& map, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationSettings& settings) {
  const Calibrator calibrator(map, settings);
  CalibrationResult result = calibrator.Calibrate(scans, model, guess);
  result.timings.insert(result.timings.begin(),
                        {"map_index", calibrator.index_seconds()});
  result.runtime_s += calibrator.index_seconds();
  return result;
}

}  // namespace lrfcal
