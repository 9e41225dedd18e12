// Robustness to outliers (issue 6). The paper (§6) found that 1% outliers
// in the scan or the map gave ten times the error; this study measures our
// losses against the paper's method where the world is not the map:
// (a) unmapped objects (boxes and people-sized blobs) between the sensor
// and the walls, catching a given fraction of the beams; (b) a map that
// misdescribes a visible wall (shifted, missing) or has one the world lacks;
// (c) spurious returns (a fraction of each sweep's beams at uniform random
// ranges). Scenario A as Calibrate's --method=icp runs it (ICP from the
// guess, the paper's §3.2, then the refiner), at the paper's poses and
// guesses and at random ones, one sweep and 100 averaged. Trials are
// paired: the same pose, guess and noise at every level.

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/simulator.h"
#include "experiments/studies.h"
#include "plot/plot.h"
#include "solvers/internal/parallel.h"

namespace lrfcal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// What the refiner and ICP run: the paper's method, our robust losses, and
// Huber from the paper's ICP (what Calibrate did before ICP was trimmed).
struct Variant {
  const char* name;
  LossType loss;
  bool trimmed_icp;
};
const std::vector<Variant>& Variants() {
  static const std::vector<Variant> variants = {
      {"none", LossType::kNone, false},
      {"huber", LossType::kHuber, true},
      {"cauchy", LossType::kCauchy, true},
      {"trimmed", LossType::kTrimmed, true},
      {"huber_plain_icp", LossType::kHuber, false},
  };
  return variants;
}

enum class MapError { kNone, kShift, kMissing, kExtra };

// One level of one kind of outlier.
struct Level {
  std::string kind;    // "objects", "map", "spurious"
  std::string name;    // as the tables print it
  double value = 0.0;  // fraction of beams, or the shift in metres
  MapError map_error = MapError::kNone;
};

std::vector<Level> Levels() {
  std::vector<Level> levels;
  for (double f : {0.0, 0.01, 0.05, 0.1, 0.2, 0.3, 0.4}) {
    levels.push_back({"objects", Format("%g%%", 100 * f), f});
  }
  for (double shift : {0.1, 0.3, 0.5, 1.0}) {
    levels.push_back(
        {"map", Format("wall shifted %.1f m", shift), shift, MapError::kShift});
  }
  levels.push_back({"map", "wall missing", 0.0, MapError::kMissing});
  levels.push_back({"map", "extra wall", 0.0, MapError::kExtra});
  for (double f : {0.01, 0.05, 0.1, 0.2, 0.3, 0.4}) {
    levels.push_back({"spurious", Format("%g%%", 100 * f), f});
  }
  return levels;
}

constexpr int kSweeps[] = {1, 100};

// A true pose and its scenario A guess: the paper's (fixed) or random ones.
struct PoseSet {
  std::string name;
  std::string map;
  bool random = false;
  Pose2 truth, guess;  // when not random
};

std::vector<PoseSet> PoseSets() {
  auto p = [](double x, double y, double theta_deg) {
    return Pose2(x, y, DegToRad(theta_deg));
  };
  // table1.cc's PaperRows, scenario A.
  return {{"asymmetric, paper's pose", "asymmetric", false, p(75, 0, 90),
           p(73.55, -5.28, 73)},
          {"iter_basement, paper's pose", "iter_basement", false,
           p(33.75, 1, 90), p(32.75, 2, 80)},
          {"asymmetric, random poses", "asymmetric", true, {}, {}},
          {"iter_basement, random poses", "iter_basement", true, {}, {}}};
}

// The random guess of a random pose: the paper's "at least 1 m away", 1 to
// 1.5 m in any direction and up to 5 degrees. Farther guesses test ICP's
// basin on look-alike rooms (montecarlo does), not the outliers.
Pose2 NearGuess(const Pose2& truth, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double distance = 1.0 + 0.5 * u(*rng), direction = 2 * M_PI * u(*rng);
  return Pose2(truth.x() + distance * std::cos(direction),
               truth.y() + distance * std::sin(direction),
               truth.theta() + DegToRad(5.0) * (2.0 * u(*rng) - 1.0));
}

// A generator for one purpose of one trial: the same trial draws the same
// numbers whatever else ran before it, on any thread.
std::mt19937_64 Rng(uint64_t seed, int set, int trial, int purpose) {
  std::seed_seq seq{static_cast<uint32_t>(seed),
                    static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(set), static_cast<uint32_t>(trial),
                    static_cast<uint32_t>(purpose)};
  return std::mt19937_64(seq);
}

Eigen::Vector2d BeamDirection(const Pose2& pose, const SensorModel& model,
                              int beam) {
  const double angle = pose.theta() + model.BeamAngle(beam);
  return Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

// Nominal range of each beam of 'model' from 'pose' in 'world' and the wall
// it ends on (-1, range infinite: none within range).
std::vector<RayHit> CastBeams(const Map& world, const Pose2& pose,
                              const SensorModel& model) {
  std::vector<RayHit> hits(model.NumBeams());
  for (int i = 0; i < model.NumBeams(); ++i) {
    hits[i] = CastRay(world, pose.translation(), BeamDirection(pose, model, i));
    if (hits[i].range_m > model.max_range_m) hits[i] = {kInfinity, -1};
  }
  return hits;
}

// Unmapped objects: the world has them, the map does not.
struct Objects {
  std::vector<Segment> walls;
  double fraction = 0.0;  // of the beams that return, those ending on one
};

// Boxes (0.4-1.2 m sides) and people-sized blobs (circles 0.3-0.5 m across,
// as 12-gons), in equal odds, each centred on a beam that still reaches a
// wall, between the sensor (0.5 m clear) and the wall (0.1 m clear), apart
// from the others; added while the fraction of beams ending on them stays
// under 'target' (within 10% and half a percent) until it reaches 90% of it.
Objects PlaceObjects(const MapIndex& index, const Pose2& truth,
                     const SensorModel& model, double target,
                     std::mt19937_64* rng) {
  Objects objects;
  if (target <= 0.0) return objects;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<RayHit> walls = CastBeams(index.map(), truth, model);
  const int n = model.NumBeams();
  std::vector<double> object_range(n, kInfinity);
  int returns = 0;
  for (const RayHit& h : walls) returns += h.segment >= 0;
  if (returns == 0) return objects;
  std::vector<std::pair<Eigen::Vector2d, double>> placed;  // centre, radius
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const int beam = std::min(n - 1, static_cast<int>(u(*rng) * n));
    if (walls[beam].segment < 0 || object_range[beam] < kInfinity) continue;
    std::vector<Eigen::Vector2d> corners;
    const double turn = M_PI * u(*rng);
    if (u(*rng) < 0.5) {
      const double hx = 0.2 + 0.4 * u(*rng), hy = 0.2 + 0.4 * u(*rng);
      for (const Eigen::Vector2d& c :
           {Eigen::Vector2d(-hx, -hy), Eigen::Vector2d(hx, -hy),
            Eigen::Vector2d(hx, hy), Eigen::Vector2d(-hx, hy)}) {
        corners.push_back(Eigen::Rotation2Dd(turn) * c);
      }
    } else {
      const double radius = 0.15 + 0.1 * u(*rng);
      for (int k = 0; k < 12; ++k) {
        const double a = turn + 2 * M_PI * k / 12;
        corners.push_back(radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
    }
    double radius = 0.0;
    for (const Eigen::Vector2d& c : corners)
      radius = std::max(radius, c.norm());
    const double nearest = radius + 0.5,
                 farthest = walls[beam].range_m - radius - 0.1;
    if (farthest <= nearest) continue;
    const Eigen::Vector2d centre =
        truth.translation() + (nearest + u(*rng) * (farthest - nearest)) *
                                  BeamDirection(truth, model, beam);
    if (index.NearestOnSegments(centre).distance < radius + 0.1) continue;
    bool clear = true;
    for (const auto& [c, r] : placed) {
      clear = clear && (c - centre).norm() > r + radius + 0.05;
    }
    if (!clear) continue;
    std::vector<Segment> polygon;
    for (size_t k = 0; k < corners.size(); ++k) {
      polygon.push_back(
          {centre + corners[k], centre + corners[(k + 1) % corners.size()]});
    }
    const Map object(polygon);
    std::vector<double> ranges = object_range;
    int on = 0;
    for (int i = 0; i < n; ++i) {
      ranges[i] = std::min(ranges[i], CastRay(object, truth.translation(),
                                              BeamDirection(truth, model, i))
                                          .range_m);
      on += ranges[i] < std::min(walls[i].range_m, model.max_range_m);
    }
    const double fraction = static_cast<double>(on) / returns;
    if (fraction > 1.1 * target + 0.005) continue;
    object_range = ranges;
    objects.fraction = fraction;
    placed.push_back({centre, radius});
    objects.walls.insert(objects.walls.end(), polygon.begin(), polygon.end());
    if (fraction >= 0.9 * target) break;
  }
  return objects;
}

// The walls of 'map' hit by at least a tenth of the returning beams from
// 'truth' (the most-hit one when none is), to misdescribe.
std::vector<int> VisibleWalls(const Map& map, const Pose2& truth,
                              const SensorModel& model) {
  std::vector<int> beams(map.segments().size(), 0);
  int returns = 0;
  for (const RayHit& h : CastBeams(map, truth, model)) {
    if (h.segment < 0) continue;
    ++beams[h.segment];
    ++returns;
  }
  std::vector<int> visible;
  for (size_t s = 0; s < beams.size(); ++s) {
    if (beams[s] >= 0.1 * returns && beams[s] > 0) visible.push_back(s);
  }
  if (visible.empty()) {
    visible.push_back(static_cast<int>(
        std::max_element(beams.begin(), beams.end()) - beams.begin()));
  }
  return visible;
}

// A wall of 1-3 m the world lacks, across a random beam between the sensor
// (0.5 m clear) and its wall, clear of every wall by 0.1 m.
Segment ExtraWall(const MapIndex& index, const Pose2& truth,
                  const SensorModel& model, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<RayHit> walls = CastBeams(index.map(), truth, model);
  const int n = model.NumBeams();
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const int beam = std::min(n - 1, static_cast<int>(u(*rng) * n));
    if (walls[beam].segment < 0) continue;
    const double length = 1.0 + 2.0 * u(*rng);
    const double distance = (0.3 + 0.5 * u(*rng)) * walls[beam].range_m;
    const double angle = truth.theta() + model.BeamAngle(beam) +
                         DegToRad(30.0 + 120.0 * u(*rng));
    const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d centre =
        truth.translation() + distance * BeamDirection(truth, model, beam);
    const Segment wall{centre - 0.5 * length * along,
                       centre + 0.5 * length * along};
    const double to_sensor =
        (ClosestPointOnSegment(wall, truth.translation()).point -
         truth.translation())
            .norm();
    if (to_sensor < 0.5 || index.NearestOnSegments(wall.a).distance < 0.1 ||
        index.NearestOnSegments(wall.b).distance < 0.1 ||
        CastRay(index.map(), wall.a, along).range_m < length + 0.1) {
      continue;
    }
    return wall;
  }
  // A map too cramped for one: a short wall right ahead.
  const Eigen::Vector2d ahead = truth * Eigen::Vector2d(0.6, 0.0);
  return {ahead - 0.2 * BeamDirection(truth, model, n / 2 + n / 4),
          ahead + 0.2 * BeamDirection(truth, model, n / 2 + n / 4)};
}

// Replaces round('fraction' x beams) of each sweep's beams, chosen afresh
// per sweep, by ranges uniform between the sensor's minimum and the map's
// diagonal (no wall is farther), rounded as the sensor rounds.
void AddSpuriousReturns(double fraction, const Map& map,
                        const SensorModel& model, std::mt19937_64* rng,
                        Scans* scans) {
  const Bounds b = map.bounds();
  const double far = std::min(model.max_range_m, (b.max - b.min).norm());
  std::uniform_real_distribution<double> range(model.min_range_m, far);
  for (Scan& scan : *scans) {
    std::vector<int> beams(scan.size());
    for (size_t i = 0; i < beams.size(); ++i) beams[i] = static_cast<int>(i);
    const size_t count = std::lround(fraction * beams.size());
    for (size_t k = 0; k < count; ++k) {
      std::uniform_int_distribution<size_t> pick(k, beams.size() - 1);
      std::swap(beams[k], beams[pick(*rng)]);
      double r = range(*rng);
      if (model.linear_resolution_m > 0.0) {
        r = std::round(r / model.linear_resolution_m) *
            model.linear_resolution_m;
      }
      scan.ranges_m[beams[k]] = r;
    }
  }
}

// One calibration's outcome.
struct Outcome {
  double position_mm = 0.0;
  double heading_deg = 0.0;
  bool right = false;
  bool flagged = false;  // not usable (CalibrationResult::IsUsable)
  double runtime_ms = 0.0;
};

// Everything one trial of one pose set gives, indexed [level][sweeps][variant].
struct Trial {
  std::vector<std::vector<std::vector<Outcome>>> outcomes;
  std::vector<double> fraction;  // per level: the beams hit by objects
};

Trial RunTrial(const ShippedMap& shipped, const PoseSet& set, int set_index,
               int trial_index, const std::vector<Level>& levels,
               const ExperimentOptions& options) {
  const SensorModel model = SensorModel::Sim180();
  std::mt19937_64 pose_rng = Rng(options.seed, set_index, trial_index, 0);
  Pose2 truth = set.truth, guess_pose = set.guess;
  if (set.random) {
    truth = RandomTruePose(*shipped.index, &pose_rng);
    guess_pose = NearGuess(truth, &pose_rng);
  }
  const InitialGuess guess = GuessFrom('A', guess_pose);
  // The wall to misdescribe, the same at every map level.
  std::mt19937_64 map_rng = Rng(options.seed, set_index, trial_index, 1);
  const std::vector<int> visible = VisibleWalls(shipped.map, truth, model);
  const int wall = visible[std::uniform_int_distribution<size_t>(
      0, visible.size() - 1)(map_rng)];
  const double side = map_rng() % 2 == 0 ? 1.0 : -1.0;

  Trial trial;
  trial.fraction.assign(levels.size(), 0.0);
  trial.outcomes.resize(levels.size());
  for (size_t l = 0; l < levels.size(); ++l) {
    const Level& level = levels[l];
    const Map* world = &shipped.map;
    const MapIndex* index = shipped.index.get();
    Map world_with_objects;
    std::unique_ptr<MapIndex> wrong_index;
    if (level.kind == "objects" && level.value > 0.0) {
      // The same stream at every level: more objects, from the same start.
      std::mt19937_64 object_rng = Rng(options.seed, set_index, trial_index, 2);
      const Objects objects =
          PlaceObjects(*shipped.index, truth, model, level.value, &object_rng);
      std::vector<Segment> walls = shipped.map.segments();
      walls.insert(walls.end(), objects.walls.begin(), objects.walls.end());
      world_with_objects = Map(walls);
      world = &world_with_objects;
      trial.fraction[l] = objects.fraction;
    }
    if (level.map_error != MapError::kNone) {
      std::vector<Segment> walls = shipped.map.segments();
      const Segment s = walls[wall];
      const Eigen::Vector2d along = (s.b - s.a).normalized();
      const Eigen::Vector2d normal(-along.y(), along.x());
      switch (level.map_error) {
        case MapError::kShift:
          walls[wall] = {s.a + side * level.value * normal,
                         s.b + side * level.value * normal};
          break;
        case MapError::kMissing:
          walls.erase(walls.begin() + wall);
          break;
        case MapError::kExtra: {
          std::mt19937_64 extra_rng =
              Rng(options.seed, set_index, trial_index, 3);
          walls.push_back(ExtraWall(*shipped.index, truth, model, &extra_rng));
          break;
        }
        case MapError::kNone:
          break;
      }
      wrong_index = std::make_unique<MapIndex>(Map(walls),
                                               CalibrationSettings().map_index);
      index = wrong_index.get();
    }
    trial.outcomes[l].resize(std::size(kSweeps));
    for (size_t k = 0; k < std::size(kSweeps); ++k) {
      SimulatorOptions sim;
      sim.num_scans = kSweeps[k];
      // The same noise at every level of this trial.
      sim.seed = Rng(options.seed, set_index, trial_index, 10 + k)();
      Scans scans = Simulate(*world, truth, model, sim);
      if (level.kind == "spurious") {
        std::mt19937_64 spurious_rng =
            Rng(options.seed, set_index, trial_index, 20 + k);
        AddSpuriousReturns(level.value, shipped.map, model, &spurious_rng,
                           &scans);
      }
      for (const Variant& v : Variants()) {
        CalibrationSettings calibration;
        calibration.method = Method::kIcp;
        calibration.num_threads = 1;
        UseLoss(v.loss, &calibration);
        if (!v.trimmed_icp) calibration.icp.trim_sigmas = 0.0;
        const CalibrationResult r =
            Calibrate(*index, scans, model, guess, calibration);
        const PoseError e = ComparePoses(truth, r.pose);
        Outcome o;
        o.position_mm = e.position_m * 1e3;
        o.heading_deg = RadToDeg(e.heading_rad);
        o.right = IsRight(truth, r);
        o.flagged = !r.IsUsable();
        o.runtime_ms = r.runtime_s * 1e3;
        trial.outcomes[l][k].push_back(o);
      }
    }
  }
  return trial;
}

// Percentiles and counts over trials of one (pose set, sweeps, level,
// variant).
struct Summary {
  int trials = 0;
  int right = 0;
  int flagged = 0;
  double position_p50_mm = 0.0, position_p90_mm = 0.0;
  double heading_p50_deg = 0.0, heading_p90_deg = 0.0;
  double runtime_p50_ms = 0.0;
};

Summary Summarize(const std::vector<Outcome>& outcomes) {
  Summary s;
  std::vector<double> position, heading, runtime;
  for (const Outcome& o : outcomes) {
    ++s.trials;
    s.right += o.right;
    s.flagged += o.flagged;
    position.push_back(o.position_mm);
    heading.push_back(o.heading_deg);
    runtime.push_back(o.runtime_ms);
  }
  s.position_p50_mm = Percentile(position, 0.5);
  s.position_p90_mm = Percentile(position, 0.9);
  s.heading_p50_deg = Percentile(heading, 0.5);
  s.heading_p90_deg = Percentile(heading, 0.9);
  s.runtime_p50_ms = Percentile(runtime, 0.5);
  return s;
}

// A length in mm with the digits that matter.
std::string Millimetres(double mm) {
  return mm < 10 ? Format("%.1f", mm) : Format("%.0f", mm);
}

std::string Degrees(double deg) {
  return deg < 0.1 ? Format("%.3f", deg)
                   : (deg < 10 ? Format("%.2f", deg) : Format("%.0f", deg));
}

// The chart: median position error against the fraction of outlier beams,
// one curve per variant, objects solid and spurious returns dashed, one
// panel per number of sweeps; log error axis.
void WriteChart(const std::string& path, const std::vector<Level>& levels,
                const std::vector<std::vector<std::vector<double>>>& p50,
                int trials) {
  // p50[sweeps][level][variant], pooled over the pose sets.
  const Rgb colours[] = {{0.0, 0.0, 0.0},
                         {0.0, 0.447, 0.698},
                         {0.0, 0.620, 0.451},
                         {0.835, 0.369, 0.0},
                         {0.80, 0.475, 0.655}};
  double lo = kInfinity, hi = 0.0;
  for (const auto& per_sweeps : p50) {
    for (const auto& per_level : per_sweeps) {
      for (double v : per_level) {
        lo = std::min(lo, std::max(v, 1e-3));
        hi = std::max(hi, v);
      }
    }
  }
  const double decade_lo = std::floor(std::log10(lo));
  const double decade_hi = std::max(decade_lo + 1, std::ceil(std::log10(hi)));
  // Chart units: a panel's data area is 100 x 70, with room for its labels.
  const double width = 100, height = 70, cell_w = 130, cell_h = 95;
  PlotOptions plot_options;
  plot_options.width_px = 1200;
  Plot plot(Bounds{Eigen::Vector2d(0, 0),
                   Eigen::Vector2d(cell_w * std::size(kSweeps), cell_h)},
            plot_options);
  plot.SetTitle(
      Format("Median position error vs fraction of outlier beams, scenario A "
             "(%d trials x 4 pose sets a point)",
             trials));
  PlotView& view = plot.map_view();
  const Rgb grid{0.85, 0.85, 0.85}, axis{0.3, 0.3, 0.3};
  for (size_t k = 0; k < std::size(kSweeps); ++k) {
    const Eigen::Vector2d origin(k * cell_w + 22, 14);
    auto at = [&](double fraction, double mm) {
      const double y =
          (std::log10(std::max(mm, std::pow(10.0, decade_lo))) - decade_lo) /
          (decade_hi - decade_lo);
      return Eigen::Vector2d(origin.x() + fraction / 0.4 * width,
                             origin.y() + y * height);
    };
    for (double d = decade_lo; d <= decade_hi; d += 1) {
      const double mm = std::pow(10.0, d);
      view.DrawPolyline({at(0, mm), at(0.4, mm)}, grid, 1.0);
      view.DrawLabel(at(0, mm),
                     d >= 0 ? Format("%.0f mm", mm) : Format("%g mm", mm), axis,
                     Eigen::Vector2d(-6, 4), 1.0);
    }
    for (double f = 0; f <= 0.4 + 1e-9; f += 0.1) {
      view.DrawPolyline(
          {at(f, std::pow(10.0, decade_lo)), at(f, std::pow(10.0, decade_hi))},
          grid, 1.0);
      view.DrawLabel(at(f, std::pow(10.0, decade_lo)),
                     Format("%.0f%%", 100 * f), axis, Eigen::Vector2d(0, 16),
                     0.5);
    }
    view.DrawPolyline(
        {at(0, std::pow(10.0, decade_hi)), at(0, std::pow(10.0, decade_lo)),
         at(0.4, std::pow(10.0, decade_lo))},
        axis, 1.5);
    view.DrawLabel(at(0.2, std::pow(10.0, decade_lo)),
                   "fraction of beams on outliers", axis,
                   Eigen::Vector2d(0, 34), 0.5);
    view.DrawLabel(at(0, std::pow(10.0, decade_hi)),
                   Format("%d sweep%s", kSweeps[k], kSweeps[k] > 1 ? "s" : ""),
                   axis, Eigen::Vector2d(0, -10), 0.0);
    for (size_t v = 0; v < Variants().size(); ++v) {
      for (const char* kind : {"objects", "spurious"}) {
        std::vector<Eigen::Vector2d> curve;
        for (size_t l = 0; l < levels.size(); ++l) {
          // Clean (objects at 0%) starts the spurious curve too.
          const bool clean =
              levels[l].kind == "objects" && levels[l].value == 0;
          if (levels[l].kind != kind && !clean) continue;
          curve.push_back(at(levels[l].value, p50[k][l][v]));
        }
        const bool spurious = std::string(kind) == "spurious";
        view.DrawPolyline(curve, colours[v], spurious ? 1.6 : 2.4, spurious,
                          spurious ? 0.0 : 3.0);
      }
    }
  }
  for (size_t v = 0; v < Variants().size(); ++v) {
    plot.AddLegend(LegendSymbol::kLine, colours[v], Variants()[v].name);
  }
  plot.AddLegend(LegendSymbol::kLine, axis,
                 "solid, dots: unmapped objects (boxes, people-sized blobs)");
  plot.AddLegend(LegendSymbol::kDashedLine, axis,
                 "dashed: spurious returns (uniform random ranges)");
  plot.Write(path);
}

}  // namespace

ExperimentReport OutliersStudy(const ExperimentOptions& options) {
  const int trials = options.trials > 0 ? options.trials : 40;
  const std::vector<Level> levels = Levels();
  const std::vector<PoseSet> sets = PoseSets();
  const std::vector<Variant>& variants = Variants();
  std::vector<std::unique_ptr<ShippedMap>> maps;
  for (const PoseSet& set : sets) {
    maps.push_back(std::make_unique<ShippedMap>(
        LoadShippedMap(options.maps_dir, set.map)));
  }
  // Every trial of every pose set, in parallel; each writes its own slot.
  std::vector<Trial> results(sets.size() * trials);
  std::atomic<int> done{0};
  ParallelFor(static_cast<int>(results.size()), options.num_threads,
              [&](int i) {
                const int s = i / trials, t = i % trials;
                results[i] = RunTrial(*maps[s], sets[s], s, t, levels, options);
                if (options.progress) {
                  options.progress(double(++done) / results.size());
                }
              });

  ExperimentReport report;
  report.csv = Table({"pose_set", "map", "sweeps", "kind", "level", "value",
                      "loss", "trials", "right", "success_rate", "flagged",
                      "position_p50_mm", "position_p90_mm", "heading_p50_deg",
                      "heading_p90_deg", "outlier_fraction", "runtime_p50_ms"});
  // summaries[set][sweeps][level][variant]; pooled[sweeps][level][variant].
  std::vector<std::vector<std::vector<std::vector<Summary>>>> summaries(
      sets.size());
  std::vector<std::vector<std::vector<double>>> pooled_p50(
      std::size(kSweeps),
      std::vector<std::vector<double>>(
          levels.size(), std::vector<double>(variants.size(), 0.0)));
  for (size_t s = 0; s < sets.size(); ++s) {
    summaries[s].resize(std::size(kSweeps));
    for (size_t k = 0; k < std::size(kSweeps); ++k) {
      for (size_t l = 0; l < levels.size(); ++l) {
        summaries[s][k].emplace_back();
        double fraction = 0.0;
        for (int t = 0; t < trials; ++t) {
          fraction += results[s * trials + t].fraction[l] / trials;
        }
        for (size_t v = 0; v < variants.size(); ++v) {
          std::vector<Outcome> outcomes;
          for (int t = 0; t < trials; ++t) {
            outcomes.push_back(results[s * trials + t].outcomes[l][k][v]);
          }
          const Summary sum = Summarize(outcomes);
          summaries[s][k][l].push_back(sum);
          const Level& level = levels[l];
          report.csv.AddRow(
              {sets[s].name, sets[s].map, std::to_string(kSweeps[k]),
               level.kind, level.name, Format("%g", level.value),
               variants[v].name, std::to_string(sum.trials),
               std::to_string(sum.right),
               Format("%.4f", double(sum.right) / sum.trials),
               std::to_string(sum.flagged), Format("%.3f", sum.position_p50_mm),
               Format("%.3f", sum.position_p90_mm),
               Format("%.5f", sum.heading_p50_deg),
               Format("%.5f", sum.heading_p90_deg),
               Format("%.4f", level.kind == "objects"    ? fraction
                              : level.kind == "spurious" ? level.value
                                                         : 0.0),
               Format("%.3f", sum.runtime_p50_ms)});
        }
      }
    }
  }
  for (size_t k = 0; k < std::size(kSweeps); ++k) {
    for (size_t l = 0; l < levels.size(); ++l) {
      for (size_t v = 0; v < variants.size(); ++v) {
        std::vector<double> position;
        for (size_t s = 0; s < sets.size(); ++s) {
          for (int t = 0; t < trials; ++t) {
            position.push_back(
                results[s * trials + t].outcomes[l][k][v].position_mm);
          }
        }
        pooled_p50[k][l][v] = Percentile(position, 0.5);
      }
    }
  }

  // The level of the headline: 20% of the beams on unmapped objects.
  size_t clean = 0, headline = 0;
  for (size_t l = 0; l < levels.size(); ++l) {
    if (levels[l].kind != "objects") continue;
    if (levels[l].value == 0.0) clean = l;
    if (std::abs(levels[l].value - 0.2) < 1e-9) headline = l;
  }
  const std::string default_loss = LossName(CalibrationSettings().refiner.loss);

  std::string text =
      "# Outliers: unmapped objects, map errors, spurious returns\n\n";
  text += Format(
      "Scenario A as `lrfcal calibrate --method=icp` runs it (ICP from the "
      "guess, the paper's §3.2, then the refiner; not auto's search around "
      "the guess and fallbacks) with the `sim180` sensor, %d trials per "
      "pose set "
      "(seed %llu), each at every level below with the same pose, guess and "
      "noise (paired). Pose sets: the paper's true poses and guesses "
      "(asymmetric (75, 0, 90) from (73.55, -5.28, 73); iter_basement "
      "(33.75, 1, 90) from (32.75, 2, 80)), and random true poses "
      "(RandomTruePose) with guesses 1-1.5 m and up to 5 deg off. One sweep "
      "and 100 sweeps averaged (§3.1). Kinds: **objects**, boxes (0.4-1.2 m "
      "sides) and people-sized blobs (0.3-0.5 m across) placed between the "
      "sensor and the walls until the fraction of returning beams that end "
      "on them reaches the level (its mean as reached is in the CSV); the "
      "scans see them, the map does not. **map**, one wall that at least a "
      "tenth of the beams see, chosen at random per trial, shifted along its "
      "normal, missing from the map, or a 1-3 m wall in the map across the "
      "view that the world lacks. **spurious**, that fraction of each "
      "sweep's beams (chosen afresh per sweep) replaced by ranges uniform up "
      "to the map's diagonal.\n\n"
      "Losses: `none` is the paper's method end to end (plain ICP, plain "
      "least squares); `huber`, `cauchy` and `trimmed` refine both trimmed "
      "ICP's and the paper's ICP's result (trimmed ICP again before each) "
      "and keep the better truncated score; `huber_plain_icp` is Huber "
      "after the paper's ICP alone (Calibrate before this study). Trimmed "
      "ICP ignores pairs beyond "
      "3 x max(sensor std, 1.4826 x median distance of the pairs it kept); "
      "the trimmed loss fits, each round, the beams within 3 x s of their "
      "own std (s = max(1, 1.4826 x median whitened residual of the last "
      "round's inliers), never growing), from a Cauchy fit, until pose and "
      "inlier set stop changing. right = within 20 mm and 0.2 deg; errors are "
      "percentiles "
      "over trials; flagged = the verdict says the pose is not to be used "
      "(status other than ok: CalibrationResult::IsUsable).\n\n",
      trials, static_cast<unsigned long long>(options.seed));

  // Headline: 20% objects against clean, per pose set and sweeps.
  {
    std::vector<std::string> header = {"pose set", "sweeps"};
    for (const Variant& v : variants) header.push_back(v.name);
    Table table(header);
    for (size_t s = 0; s < sets.size(); ++s) {
      for (size_t k = 0; k < std::size(kSweeps); ++k) {
        std::vector<std::string> row = {sets[s].name,
                                        std::to_string(kSweeps[k])};
        for (size_t v = 0; v < variants.size(); ++v) {
          const Summary& at = summaries[s][k][headline][v];
          const Summary& base = summaries[s][k][clean][v];
          row.push_back(
              Format("%s / %s mm (%.1fx clean), %d%%",
                     Millimetres(at.position_p50_mm).c_str(),
                     Millimetres(at.position_p90_mm).c_str(),
                     at.position_p50_mm / std::max(base.position_p50_mm, 1e-9),
                     (100 * at.right) / at.trials));
        }
        table.AddRow(row);
      }
    }
    text += Format(
        "## At 20%% of the beams on unmapped objects\n\n"
        "Position error p50 / p90, the p50 over the same trials' clean p50 "
        "(objects at 0%%), and the success rate. The default loss is `%s` "
        "(the target: p50 within 2x clean).\n\n",
        default_loss.c_str());
    text += table.Markdown() + "\n";
    // The paper's bad-fit test counts every beam: how often it calls a right
    // pose wrong.
    int right = 0, flagged = 0;
    size_t default_variant = 0;
    for (size_t v = 0; v < variants.size(); ++v) {
      if (variants[v].loss == CalibrationSettings().refiner.loss &&
          variants[v].trimmed_icp) {
        default_variant = v;
      }
    }
    for (size_t s = 0; s < sets.size(); ++s) {
      for (int t = 0; t < trials; ++t) {
        for (size_t k = 0; k < std::size(kSweeps); ++k) {
          const Outcome& o =
              results[s * trials + t].outcomes[headline][k][default_variant];
          right += o.right;
          flagged += o.right && o.flagged;
        }
      }
    }
    text += Format(
        "Of the %d right `%s` results at 20%%, %d (%.0f%%) were flagged "
        "(not usable). The paper's bad-fit test (e_pp, the root of Eq. 1 "
        "over every beam, over 10 sigma) counted the beams on the objects, "
        "metres from any wall, and fired on 94%% of them before the noise "
        "model's test replaced it (issue 13).\n\n",
        right, default_loss.c_str(), flagged,
        right > 0 ? 100.0 * flagged / right : 0.0);
  }

  // Scoreboard: each variant over all pose sets, sweeps and levels.
  {
    Table table({"loss", "right, clean", "right, objects 5-40%",
                 "right, map errors", "right, spurious",
                 "p50 at 20% objects / clean (median, worst of 8)"});
    for (size_t v = 0; v < variants.size(); ++v) {
      int right[4] = {0, 0, 0, 0}, count[4] = {0, 0, 0, 0};
      std::vector<double> ratios;
      for (size_t s = 0; s < sets.size(); ++s) {
        for (size_t k = 0; k < std::size(kSweeps); ++k) {
          for (size_t l = 0; l < levels.size(); ++l) {
            const Level& level = levels[l];
            const int group = l == clean                ? 0
                              : level.kind == "objects" ? 1
                              : level.kind == "map"     ? 2
                                                        : 3;
            if (level.kind == "objects" && level.value > 0 &&
                level.value < 0.05 - 1e-9) {
              continue;  // 1%: in the tables, not the 5-40% column
            }
            right[group] += summaries[s][k][l][v].right;
            count[group] += summaries[s][k][l][v].trials;
          }
          ratios.push_back(
              summaries[s][k][headline][v].position_p50_mm /
              std::max(summaries[s][k][clean][v].position_p50_mm, 1e-9));
        }
      }
      std::vector<std::string> row = {variants[v].name};
      for (int g = 0; g < 4; ++g) {
        row.push_back(Format("%.1f%%", 100.0 * right[g] / count[g]));
      }
      row.push_back(Format("%.2fx, %.2fx", Percentile(ratios, 0.5),
                           Percentile(ratios, 1.0)));
      table.AddRow(row);
    }
    text +=
        "## Each loss over everything\n\n"
        "Success rates over all pose sets, both sweep counts and the "
        "levels of each kind; the ratio of the p50 position error at "
        "20% objects to the clean one, over the 8 (pose set, sweeps) "
        "cells.\n\n" +
        table.Markdown() + "\n";
  }
  text +=
      "What the rows below show beyond the losses:\n\n"
      "- **Spurious returns with 100 sweeps**: from 5% on nearly every "
      "beam has a few random returns among its 100, and the normality test "
      "(§3.1) alone would drop it (then fewer than 3 beams are left and "
      "Calibrate returns the guess, flagged). Preprocessing leaves out a "
      "beam's returns over 5 robust stds from its median first "
      "(PreprocessOptions::stray_sigmas), so the rows below are the clean "
      "rows' whatever the loss, up to 40%. With one sweep there is no test "
      "and the robust losses shrug them off.\n"
      "- **A shifted wall** that alone fixes a direction in view moves the "
      "pose with it: trials whose error equals the shift (the p90 of some "
      "rows) are those; the scan cannot tell the map is wrong there. A "
      "shift of 0.1 m is 2 sigma of one sweep, within the noise, and pulls "
      "every loss part of the way.\n"
      "- **An extra wall** costs scenario A nothing here: the beams that "
      "cross it in the map still end on the real walls, which are their "
      "nearest. **A missing wall** leaves its beams far from any wall: the "
      "robust losses drop them (and the bad-fit test fires, as for "
      "objects).\n\n";

  // The full tables: one per sweep count.
  for (size_t k = 0; k < std::size(kSweeps); ++k) {
    std::vector<std::string> header = {"pose set", "kind", "level"};
    for (const Variant& v : variants) header.push_back(v.name);
    Table table(header);
    for (size_t s = 0; s < sets.size(); ++s) {
      for (size_t l = 0; l < levels.size(); ++l) {
        std::vector<std::string> row = {sets[s].name, levels[l].kind,
                                        levels[l].name};
        for (size_t v = 0; v < variants.size(); ++v) {
          const Summary& sum = summaries[s][k][l][v];
          row.push_back(Format("%s / %s mm, %s / %s deg, %d%%",
                               Millimetres(sum.position_p50_mm).c_str(),
                               Millimetres(sum.position_p90_mm).c_str(),
                               Degrees(sum.heading_p50_deg).c_str(),
                               Degrees(sum.heading_p90_deg).c_str(),
                               (100 * sum.right) / sum.trials));
        }
        table.AddRow(row);
      }
    }
    text += Format(
        "## %d sweep%s: every level\n\n"
        "Each cell: position error p50 / p90, heading error p50 / p90, "
        "success rate.\n\n",
        kSweeps[k], kSweeps[k] > 1 ? "s" : "");
    text += table.Markdown() + "\n";
  }

  if (!options.out_dir.empty()) {
    const std::string path = options.out_dir + "/outliers.png";
    WriteChart(path, levels, pooled_p50, trials);
    report.files.push_back(path);
    text +=
        "![Median position error against the fraction of outlier "
        "beams, per loss](outliers.png)\n";
  }
  report.markdown = text;
  return report;
}

}  // namespace lrfcal
