#ifndef LRFCAL_SOLVERS_CALIBRATE_H_
#define LRFCAL_SOLVERS_CALIBRATE_H_

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/fit_types.h"
#include "core/map.h"
#include "core/observability.h"
#include "core/pose2.h"
#include "core/scan.h"
#include "core/sensor_model.h"

namespace lrfcal {

class MapIndex;  // core/internal/map_index.h
// Every stage's settings (solvers/internal/calibration_settings.h): what
// CalibrationOptions resolves to, and what the studies vary stage by stage.
struct CalibrationSettings;

// What is known of the sensor's pose before calibration; a missing part is
// unknown. Which parts are given picks the scenario (paper §3).
struct InitialGuess {
  std::optional<double> x;  // metres, map frame
  std::optional<double> y;
  std::optional<double> theta_rad;
  // How far off the given parts may be, one std (CLI --guess_std, network
  // YAML guess_std). The defaults put the paper's scenario A guess (5.5 m
  // and 17 deg off, Table 1) at 2.75 and 1.7 stds, inside the guess's 99%
  // region; a candidate outside that region wins only on a decisive score
  // and is then flagged (CalibrationStatus::kAmbiguous). The searches
  // around a given position reach kGuessSearchSigmas stds.
  double position_std_m = 2.0;
  double heading_std_rad = 10.0 * M_PI / 180.0;

  // The given parts finite (a heading within kMaxHeadingDeg) and both
  // stds positive and finite; false with the reason otherwise. Calibrate
  // refuses an invalid guess as bad input (InputError).
  bool IsValid(std::string* error) const;
};

// The fewest beams that can fix three pose parameters; a scan with fewer
// usable beams is CalibrationStatus::kNoWallsInView.
constexpr int kMinBeams = 3;

// How far around a given position scenario B (and A's verification) search:
// 3 stds hold 98.9% of a two-dimensional normal position error.
constexpr double kGuessSearchSigmas = 3.0;

enum class Scenario { kA, kB, kC, kD };
// A: x, y, theta; B: x and y; C: theta; D: nothing (a lone x or y counts as
// unknown position).
Scenario ScenarioOf(const InitialGuess& guess);
const char* ScenarioName(Scenario scenario);

// The initialiser that proposes poses for the refiner.
enum class Method {
  kAuto,    // by scenario: A icp, B sweep, C bnb, D vertex; then fallbacks
  kIcp,     // ICP from the full guess (§3.2)
  kSweep,   // ICP from the guessed position at many headings (§3.3)
  kVoting,  // back-projection votes around the guessed heading (§3.4)
  kVertex,  // matching scan and map corners (§3.5)
  kGrid,    // ICP from a grid of poses over the map (§6, Figure 10)
  kBnb,     // branch and bound over the grid of poses (Olson 2009)
};
const char* MethodName(Method method);
// "auto", "icp", "sweep", "voting", "vertex", "grid", "bnb"; false
// otherwise.
bool ParseMethod(const std::string& text, Method* method);
// The names ParseMethod takes, as a message lists them.
std::string MethodNames();
// The parts of the guess 'method' needs and 'guess' lacks ("x and y"), or ""
// when it has them (kAuto and kGrid need nothing).
std::string MissingGuessFor(Method method, const InitialGuess& guess);

// How to calibrate, as a user chooses it: the CLI's flags and a network
// YAML's keys fill this same struct, and the library's caller does too.
// Every stage's own settings follow from it in one place
// (solvers/internal/calibration_settings.h, ResolveSettings); a field here
// is never overwritten behind the caller's back.
struct CalibrationOptions {
  // The refinement's robust loss (LossNames()). Trimmed by measurement: with
  // 5-40% of the beams on unmapped objects it was right most often and as
  // accurate as the others on clean scans (experiments/results/
  // outliers.md). Every robust loss also trims the final ICP, which hands
  // the refiner a start the clutter did not pull; kNone is the paper's
  // method end to end (plain ICP, plain least squares).
  LossType loss = LossType::kTrimmed;
  // How ICP and the refiner match a beam to the map (one choice for both):
  // the exact closest point on a wall, or the paper's nearest sampled point.
  Correspondence correspondence = Correspondence::kSegment;
  // How ICP solves each iteration; kPointToLine needs kSegment.
  IcpMetric icp_metric = IcpMetric::kPointToPoint;
  // Samples per metre of wall for the map's kd-tree (what kSampledPoint
  // matches, and what seeds the searches). Unset: 50, thinned to fit the
  // index's cap on a large map when matching is kSegment (the samples are
  // then not the matches); set: kept, or refused when over the cap.
  std::optional<double> points_per_metre;
  // kAuto picks by scenario and falls back while the fit is bad: A -> B ->
  // D, B -> D, C -> D, where D is vertex, then a global branch and bound.
  // A forced method runs alone.
  Method method = Method::kAuto;
  // How far the map's walls may lie from the real ones, one std, for a map
  // that does not know it itself (a vector drawing: CSV, DXF); a grid or a
  // map of points carries its own (Map::std_m), which this overrides when
  // set. Unset and a vector map: 0, the drawing taken as built (set your
  // survey's tolerance). Part of the noise model (NoiseModel).
  std::optional<double> map_std_m;
  // How often, at most, a beam at the right pose may pass through a mapped
  // wall because the map is wrong there (a door drawn shut, glass, a gap
  // the map closed). Light does not pass through walls, so more beams seen
  // through walls than the 99% point of Binomial(beams, this) make the fit
  // a bad one: 5% is a map that misdraws one wall in twenty along the
  // beams' paths.
  double through_wall_rate = 0.05;
  // Scenario A also searches around its guess (as scenario B does) even
  // when ICP fits well, so that a look-alike place within the guess's
  // region is reported as an ambiguity rather than silently taken or
  // missed. Costs 10-20 ms on the shipped maps (experiments/results/
  // bench.txt, "verified"); false gives the paper's ICP-only scenario A in
  // about 3 ms.
  bool verify_guess = true;
  // The sensor is mounted upside down: its beam angles run clockwise in the
  // map (CLI --mirrored; a network config's sensor 'mirrored: true',
  // NetworkSensor::mirrored). The pose is the sensor's x axis in the map
  // either way.
  bool mirrored = false;
  // When the pose is not usable, also fit the beams mirrored, and add a
  // note suggesting 'mirrored' when that fits decisively better (a second
  // calibration, on failures only).
  bool suggest_mirrored = true;
  // Also estimate the sensor's range bias (CLI --estimate=range_bias), and
  // its range scale (range_scale; implies the bias): the ranges are read as
  // scale x the true range + bias. The pose is then fitted with them, and
  // its covariance and bound have them unknown too (range_model). Off by
  // default: with an unbiased sensor it only widens the pose's std
  // (README, "Range bias and scale").
  bool estimate_range_bias = false;
  bool estimate_range_scale = false;
  // Threads for the searches (0: every core); results do not depend on it.
  int num_threads = 0;
  // What error messages about the map call it (its file's name).
  std::string map_name = "map";
  // Told (stage, fraction done) during long stages; may be empty.
  std::function<void(const std::string&, double)> progress;

  // Every value in range and the choices compatible (kPointToLine with
  // kSegment); false with the reason otherwise.
  bool IsValid(std::string* error) const;
};

// A refined candidate, as the report lists it.
struct RefinedCandidate {
  Pose2 pose;
  double rms_error_m = 0.0;  // root of Eq. 1
  // TruncatedErrorStats with free space checked, m^2, and its standard
  // error (the margin within which a rival counts as fitting as well).
  double score = 0.0;
  double score_standard_error = 0.0;
  std::string method;                  // the initialiser that proposed it
  double inlier_fraction = 0.0;        // beams within 3 stds of a wall
  double through_wall_fraction = 0.0;  // beams that would cross a wall
  // Beams within 3 stds of a wall that cross none: not inlier_fraction -
  // through_wall_fraction, which counts a beam that does both twice (and
  // went negative, "-86% of the beams on walls").
  double explained_fraction = 0.0;
  // Squared distance from the guess in its stds, over the parts given (0
  // in scenario D), and whether that is inside the guess's 99% region.
  double guess_distance2 = 0.0;
  bool inside_guess = true;
  RefinerResult refinement;  // the refiner's whole answer for this pose
};

struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

// The one verdict on a calibration (as ceres::Solver::Summary's
// termination type): every caller reads it, or IsUsable(), not its own mix
// of the facts below it in CalibrationResult.
enum class CalibrationStatus {
  kOk,             // a pose to use
  kAmbiguous,      // another pose fits as well, or the best lies far
                   // outside the guess: see 'candidates'
  kDegenerate,     // some components cannot be known (a corridor)
  kBadFit,         // the beams do not fit the map at the best pose found
  kNotConverged,   // the refinement did not settle
  kNoWallsInView,  // nothing to fit: under 3 usable beams, or no mapped
                   // wall within reach of the guessed position (bad input)
};
const char* StatusName(CalibrationStatus status);

// The noise a fit was judged with (docs/ARCHITECTURE.md, "Noise model").
struct NoiseModel {
  double model_m = 0.0;      // the beams' range std, median, after averaging
  double map_m = 0.0;        // the walls' own std (Map::std_m or the option)
  double estimated_m = 0.0;  // RMS residual of the inliers at the solution
  // What a right fit's residuals should show: model and map in quadrature.
  double ExpectedM() const { return std::hypot(model_m, map_m); }
};

// The sensor's own range error, estimated with the pose
// (CalibrationOptions::estimate_range_bias).
struct RangeModelEstimate {
  double bias_m = 0.0;
  double bias_std_m = 0.0;
  bool with_scale = false;
  double scale = 1.0;
  double scale_std = 0.0;
  // The Cramer-Rao bound of the bias (and scale) and of the pose with them
  // unknown, from the beams measured (RangeModelInformation).
  double bias_bound_std_m = 0.0;
  double scale_bound_std = 0.0;
  PoseStd pose_bound_std;
  // The walls in view cannot tell the bias (or scale) from the pose (a
  // single corridor, a round room): nothing is estimated, and the pose is
  // the fit's without them.
  bool degenerate = false;
  // False when the joint fit did not settle in its rounds: nothing is
  // estimated either (a note says so).
  bool settled = true;
};

struct CalibrationResult {
  Pose2 pose;  // T_map_sensor
  Scenario scenario = Scenario::kA;
  std::string method;  // the initialiser whose candidate won, e.g. "icp"
  // The verdict and why; IsUsable() is the test a caller makes.
  CalibrationStatus status = CalibrationStatus::kNoWallsInView;
  std::string reason;
  bool IsUsable() const { return status == CalibrationStatus::kOk; }

  // The facts the status is made of, all set where it is (Assess in
  // calibrate.cc):
  // The refiner settled, and the pose is whole (false when degenerate).
  bool converged = false;
  // Root of Eq. 1's mean squared error at 'pose', metres (every beam).
  double rms_error_m = 0.0;
  // Fewer than half the beams end within 3 expected stds of a wall, or the
  // inliers' residuals are over twice the expected noise: the map does not
  // match the beams at this pose.
  bool bad_fit = false;
  // Another distinct pose (over max(0.5 m, 5 sensor stds) or 5 degrees
  // away, and inside the guess's 99% region) fits within 3 standard errors
  // of the best score: the map looks the same from both (a symmetric room,
  // repeated rooms); or the best fit lies outside that region (won on a
  // decisive score). Both are in 'candidates'.
  bool ambiguous = false;
  // The noise model of the fit; weights, trimming, the bad-fit test and
  // 'std' use it.
  NoiseModel noise;

  // How sure: the refined pose's covariance (Ceres, scaled by the residual
  // variance) and its stds, when the problem was of full rank.
  // It holds the beams' noise and the map's (shared by the beams on one
  // surface, so it does not average away), inflated by any significant
  // excess of 'noise.estimated_m'.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool covariance_valid = false;
  // The covariance's stds, but infinite in a component a 'degenerate' pose
  // leaves unknown (the bound's infinite components): a fit on a round
  // room's chords is sure of a heading no range of the drawn wall fixes.
  PoseStd std;
  // How sure anyone could be from these sweeps: the Cramer-Rao bound at
  // 'pose' for the sensor model and the number of sweeps averaged, and the
  // weakest direction. 'degenerate' (a corridor with no end in view) means
  // 'observability.weakest' cannot be known at all: the pose's components
  // along it are not estimates; 'converged' is then false and 'reason'
  // names them.
  Observability observability;
  bool degenerate = false;
  int icp_iterations = 0;
  int refiner_rounds = 0;
  int solver_iterations = 0;
  int beams_used = 0;
  int inliers = 0;

  PreprocessedScan preprocessed;  // counts of the beams kept and dropped
  // Every refined candidate, best first (the winner is the first).
  std::vector<RefinedCandidate> candidates;
  // What the dispatcher decided beyond the obvious: fallbacks taken, a lone
  // coordinate ignored.
  std::vector<std::string> notes;
  std::vector<Pose2> icp_path;
  std::vector<StageTime> timings;  // preprocess, each initialiser, refine
  double runtime_s = 0.0;
  // When asked for: the range bias (and scale), fitted with the pose, which
  // 'pose', 'covariance' and 'std' are then of.
  std::optional<RangeModelEstimate> range_model;
};

// Calibrates sensors against one map (paper §3): preprocessing (§3.1), the
// initialiser the scenario (or options.method) picks, then the refinement
// of its best candidates, and the verdict. What depends only on the map is
// built once, by the constructor or on first use, and shared by every call:
// the MapIndex (the segment grid and its near-wall lists, the kd-tree, the
// search regions) and the rasters the searches derive from it (distance
// fields, branch and bound's score pyramids, kept by the index). So one
// Calibrator serves every sensor on a map, and a localization stack's
// repeated recalibration pays for the map once. Calibrate is const and
// may run on several threads at once.
class Calibrator {
 public:
  // Builds the map's index; throws InputError as LoadMap does for a map
  // too big to sample at options.points_per_metre. CHECKs
  // options.IsValid() (the CLI and a network config refuse bad values as
  // bad input first).
  Calibrator(const Map& map, const CalibrationOptions& options);
  // On an index already built, shared with other calibrators (other option
  // sets on the same map; CalibrateNetwork's sensors).
  Calibrator(std::shared_ptr<const MapIndex> index,
             const CalibrationOptions& options);
  // The same with every stage's settings given
  // (solvers/internal/calibration_settings.h): for the studies and tests
  // that vary one stage.
  Calibrator(const Map& map, const CalibrationSettings& settings);
  Calibrator(std::shared_ptr<const MapIndex> index,
             const CalibrationSettings& settings);

  // The pose T_map_sensor from the sensor's sweeps 'scans'. Throws
  // InputError when a forced method lacks the part of the guess it needs,
  // when the guess's stds are not positive, or when the guessed position
  // lies farther outside the map's bounds than its search radius (another
  // frame or unit). A fit that fails is data, not an error: see 'status'
  // and 'reason'.
  CalibrationResult Calibrate(const Scans& scans, const SensorModel& model,
                              const InitialGuess& guess) const;

  const MapIndex& index() const { return *index_; }
  const CalibrationSettings& settings() const { return *settings_; }
  // What the constructor spent building the index (0 when given one).
  double index_seconds() const { return index_seconds_; }

 private:
  std::shared_ptr<const MapIndex> index_;
  std::shared_ptr<const CalibrationSettings> settings_;
  double index_seconds_ = 0.0;
};

// Why 'guess' is no guess on 'map': its stds are not positive, or its
// position (when it has x and y) is not finite or lies farther outside the
// map's bounds than kGuessSearchSigmas position stds (another frame or
// unit); empty when it is fine. Calibrate throws it as an InputError; a
// network checks every sensor's before any runs. 'map' and 'guess' may be in
// a frame whose origin lies at 'origin' in map coordinates (MapIndex's):
// the text gives map coordinates.
std::string GuessOutsideMap(
    const Map& map, const InitialGuess& guess,
    const Eigen::Vector2d& origin = Eigen::Vector2d::Zero());

// One calibration, building the map's index first (once per call: a
// Calibrator keeps it for many).
CalibrationResult Calibrate(const Map& map, const Scans& scans,
                            const SensorModel& model, const InitialGuess& guess,
                            const CalibrationOptions& options);

}  // namespace lrfcal

#endif  // LRFCAL_SOLVERS_CALIBRATE_H_
