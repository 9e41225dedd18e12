// AuditMap (solvers/monitor.h): which walls of a map disagree with what
// calibrated sensors see (docs/ARCHITECTURE.md, "Auditing a map").

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/internal/map_index.h"
#include "core/internal/map_points.h"
#include "core/internal/preprocess.h"
#include "core/internal/statistics.h"
#include "core/simulator.h"
#include "solvers/internal/calibration_settings.h"
#include "solvers/internal/refiner.h"
#include "solvers/monitor.h"

namespace lrfcal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Beams within this many of their robust stds of their wall's fitted line
// are on it (the refiner's trim, RangeModelOptions::trim_sigmas).
constexpr double kTrimSigmas = 3.0;
// tan(0.2) = 1.014 x 0.2: below it a turned wall's first-order model holds.
constexpr double kSmallAngleRad = 0.2;
constexpr const char* kTooFewBeams =
    "not tested: fewer beams on its line than a wall needs";

// One beam of one sensor, at its calibrated pose, in the index's frame.
struct Beam {
  int sensor = 0;
  int wall = -1;        // nearest wall with the end point beside it; -1 none
  bool member = false;  // on its wall's fitted line
  double e = 0.0;       // signed distance of the end point from the wall
  double w = 0.0;       // 1 / the beam's own std across the wall
  double s = 0.0;       // along the wall from its midpoint, metres
  Eigen::Vector3d j = Eigen::Vector3d::Zero();  // de / d(x, y, theta)
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double range = 0.0, range_std = 0.0;
  double distance = kInf;  // to the nearest wall
};

// The beams of 'sensor' at its pose, each matched to its nearest wall's
// line with the refiner's noise model (range std across the wall, the
// angular jitter along, floored for a grazing beam).
void MatchSensor(const MapIndex& index, const CalibrationSettings& settings,
                 const AuditedSensor& sensor, int number,
                 std::vector<Beam>* beams, std::vector<Beam>* silent) {
  PreprocessedScan scan =
      Preprocess(sensor.scans, sensor.model, settings.preprocess);
  if (sensor.mirrored) MirrorBeams(&scan);
  const double jitter = AveragedAngularStd(sensor.model, scan.num_sweeps);
  const double floor = settings.refiner.min_incidence_factor;
  const Eigen::Vector2d t = sensor.pose.translation() - index.origin();
  const Eigen::Matrix2d rotation = sensor.pose.rotation();
  for (size_t i = 0; i < scan.size(); ++i) {
    Beam beam;
    beam.sensor = number;
    beam.origin = t;
    beam.direction = rotation * Eigen::Vector2d(std::cos(scan.angles_rad[i]),
                                                std::sin(scan.angles_rad[i]));
    beam.range = scan.ranges_m[i];
    beam.range_std = scan.range_std_m[i];
    beam.end = t + beam.range * beam.direction;
    const ClosestPoint closest = index.NearestOnSegments(beam.end);
    beam.distance = closest.distance;
    if (closest.segment >= 0 && closest.interior) {
      const Segment& wall = index.map().segments()[closest.segment];
      const Eigen::Vector2d along = (wall.b - wall.a).normalized();
      const Eigen::Vector2d n(-along.y(), along.x());
      const double own = ResidualStdAcrossWall(
          beam.range, beam.range_std, beam.direction, n, jitter, floor);
      const Eigen::Vector2d rp = beam.end - t;
      beam.wall = closest.segment;
      beam.e = n.dot(beam.end - closest.point);
      beam.w = 1.0 / own;
      beam.s = along.dot(beam.end - 0.5 * (wall.a + wall.b));
      beam.j << n.x(), n.y(), n.dot(Eigen::Vector2d(-rp.y(), rp.x()));
    }
    beams->push_back(beam);
  }
  // The beams that returned nothing in any sweep: where the map has a wall
  // in reach along one, the beam passed through it (or it absorbed them
  // all: glass, black cloth).
  if (sensor.scans.empty()) return;
  const Scan& first = sensor.scans[0];
  for (size_t i = 0; i < first.size(); ++i) {
    bool returned = false;
    for (const Scan& sweep : sensor.scans) {
      returned |= i < sweep.size() && Scan::IsValidRange(sweep.ranges_m[i]) &&
                  sweep.ranges_m[i] >= sensor.model.min_range_m;
    }
    if (returned) continue;
    const double angle =
        sensor.mirrored ? -first.angles_rad[i] : first.angles_rad[i];
    Beam beam;
    beam.sensor = number;
    beam.origin = t;
    beam.direction =
        rotation * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    beam.range = kInf;
    silent->push_back(beam);
  }
}

// A wall's line through its beams: offset 'delta' at 'centre' (along the
// wall) and rotation 'phi', from those within kTrimSigmas robust stds of
// it, from the median residual on (beams on objects in front of the wall,
// or a person, are left out as the refiner leaves them out).
struct WallLine {
  double centre = 0.0;
  double delta = 0.0, phi = 0.0;
  std::vector<int> members;
  std::string why_none = kTooFewBeams;  // why, when it has no members
};

WallLine FitWallLine(const std::vector<Beam>& beams,
                     const std::vector<int>& on_wall, int min_beams,
                     double max_rotation_rad) {
  WallLine line;
  std::vector<double> e;
  for (int i : on_wall) e.push_back(beams[i].e);
  line.delta = internal::Median(e);
  double sw = 0.0, sws = 0.0;
  for (int i : on_wall) {
    sw += beams[i].w * beams[i].w;
    sws += beams[i].w * beams[i].w * beams[i].s;
  }
  line.centre = sws / sw;
  for (int round = 0; round < 20; ++round) {
    std::vector<double> z;
    for (int i : on_wall) {
      const Beam& b = beams[i];
      z.push_back(std::abs(b.e - line.delta - line.phi * (b.s - line.centre)) *
                  b.w);
    }
    const double cut =
        kTrimSigmas * std::max(1.0, internal::kMadToStd * internal::Median(z));
    std::vector<int> members;
    for (size_t k = 0; k < on_wall.size(); ++k) {
      if (z[k] <= cut) members.push_back(on_wall[k]);
    }
    if (static_cast<int>(members.size()) < min_beams) {
      line.members.clear();
      return line;
    }
    // Weighted least squares of e = delta + phi (s - centre) on them.
    Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (int i : members) {
      const Eigen::Vector2d c(1.0, beams[i].s - line.centre);
      const double w2 = beams[i].w * beams[i].w;
      a += w2 * c * c.transpose();
      g += w2 * beams[i].e * c;
    }
    const Eigen::Vector2d x = a.ldlt().solve(g);
    if (!x.allFinite()) return line;
    if (std::abs(x(1)) > max_rotation_rad) {
      // Beams along a line that turns away from the wall: another surface
      // near it (a corner's other wall, furniture), not this one misdrawn.
      line.members.clear();
      line.why_none =
          "not tested: its beams lie along a line turned away from it (another "
          "surface near it; they are left to the missing walls)";
      return line;
    }
    line.delta = x(0);
    line.phi = x(1);
    const bool settled = members == line.members;
    line.members = std::move(members);
    if (settled) break;
  }
  return line;
}

// The normal equations of one sensor's beams on its walls' lines: its
// pose's block, and per wall the cross terms with the wall's (offset,
// rotation) and the wall's own block. Residual model: e = e0 + J dp - c'w,
// c = (1, s - centre).
struct WallTerms {
  Eigen::Matrix<double, 3, 2> b = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix2d d = Eigen::Matrix2d::Zero();
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
};
struct SensorTerms {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  Eigen::Matrix3d h_inverse = Eigen::Matrix3d::Zero();  // pseudo-inverse
  std::map<int, WallTerms> walls;
};

// The inverse of a symmetric information matrix along its directions of at
// least kRelativeInformationFloor of the strongest (AnalyseInformation's
// floor), and nothing along the others: the unknowns there are free and
// carry nothing.
Eigen::MatrixXd FlooredInverse(const Eigen::MatrixXd& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(m);
  const Eigen::VectorXd values = eigen.eigenvalues();
  const int n = static_cast<int>(values.size());
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (values(n - 1) > 0.0 &&
        values(i) >= kRelativeInformationFloor * values(n - 1))
      inverse(i) = 1.0 / values(i);
  }
  return eigen.eigenvectors() * inverse.asDiagonal() *
         eigen.eigenvectors().transpose();
}

// The pseudo-inverse of a pose's information in (x, y, L theta) units:
// along a direction the sensor's beams do not fix (a corridor's axis) the
// pose is free and carries nothing to the walls.
Eigen::Matrix3d PoseInverse(const Eigen::Matrix3d& h, double length_m) {
  const Eigen::DiagonalMatrix<double, 3> unscale(1.0, 1.0, 1.0 / length_m);
  const Eigen::Matrix3d scaled = unscale * h * unscale;
  return unscale * FlooredInverse(scaled) * unscale;
}

std::vector<SensorTerms> Terms(const std::vector<Beam>& beams,
                               const std::vector<WallLine>& lines,
                               int num_sensors) {
  std::vector<SensorTerms> terms(num_sensors);
  std::vector<std::vector<double>> ranges(num_sensors);
  for (size_t k = 0; k < lines.size(); ++k) {
    for (int i : lines[k].members) {
      const Beam& beam = beams[i];
      const double w2 = beam.w * beam.w;
      SensorTerms& t = terms[beam.sensor];
      t.h += w2 * beam.j * beam.j.transpose();
      t.g += w2 * beam.e * beam.j;
      const Eigen::Vector2d c(1.0, beam.s - lines[k].centre);
      WallTerms& wall = t.walls[static_cast<int>(k)];
      wall.b -= w2 * beam.j * c.transpose();
      wall.d += w2 * c * c.transpose();
      wall.g -= w2 * beam.e * c;
      ranges[beam.sensor].push_back(beam.range);
    }
  }
  for (int s = 0; s < num_sensors; ++s) {
    if (ranges[s].empty()) continue;
    terms[s].h_inverse =
        PoseInverse(terms[s].h, std::max(1e-3, internal::Median(ranges[s])));
  }
  return terms;
}

// What the map's own std allows a correct wall: its offset that std (the
// refiner's per-surface model, NoiseModel::map_m) and its rotation that of
// two ends each off by it, independently, across its length.
Eigen::Matrix2d MapPrior(double map_std_m, double length_m) {
  return Eigen::Vector2d(map_std_m * map_std_m,
                         2.0 * map_std_m * map_std_m / (length_m * length_m))
      .asDiagonal();
}

// How far a beam may end from where a wall says and still be explained
// by it: 3 stds of its range and of the map's walls.
double RangeGate(const Beam& beam, double map_std_m) {
  return kTrimSigmas * std::hypot(beam.range_std, map_std_m);
}

// Wall 'k' of the index's map in map coordinates.
Segment MapSegment(const MapIndex& index, int k) {
  Segment s = index.map().segments()[k];
  s.a += index.origin();
  s.b += index.origin();
  return s;
}

// The walls' lines and every sensor's terms: what each wall's test reads.
struct Problem {
  std::vector<Beam> beams;
  std::vector<Beam> silent;     // beams with no return in any sweep
  std::vector<WallLine> lines;  // one per wall of the map
  std::vector<SensorTerms> terms;
  std::vector<std::vector<int>> sensors_of_wall;  // with beams on its line
  std::vector<int> matched;  // per wall, the beams nearest it
  double map_std_m = 0.0;
};

// One wall's (offset, rotation), estimated with the poses of the sensors
// that see it free, and 'free' walls' too, and the other walls they see
// held to the map's std (or, with none, where drawn): the joint least
// squares with the poses eliminated (their Schur complement).
struct WallEstimate {
  Eigen::Vector2d value = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  bool observable = false;
};

// The normal equations 'm' x = 'r' reduced to x's first two unknowns: the
// rest eliminated by their Schur complement, through a pseudo-inverse
// (directions of the rest below kRelativeInformationFloor of its strongest
// carry nothing).
void EliminateAllButFirst(const Eigen::MatrixXd& m, const Eigen::VectorXd& r,
                          Eigen::Matrix2d* info, Eigen::Vector2d* rhs) {
  const int n = static_cast<int>(m.rows());
  *info = m.topLeftCorner<2, 2>();
  *rhs = r.head<2>();
  if (n <= 2) return;
  const Eigen::MatrixXd cross = m.topRightCorner(2, n - 2);
  const Eigen::MatrixXd rest =
      FlooredInverse(m.bottomRightCorner(n - 2, n - 2));
  *info -= cross * rest * cross.transpose();
  *rhs -= cross * (rest * r.tail(n - 2));
}

WallEstimate EstimateWall(const Problem& p, int k, const std::set<int>& free,
                          const Map& map) {
  const std::vector<int>& sensors = p.sensors_of_wall[k];
  std::vector<int> vars = {k};
  for (int s : sensors) {
    for (const auto& [j, unused] : p.terms[s].walls) {
      if (j == k) continue;
      if (free.count(j) || p.map_std_m > 0.0) vars.push_back(j);
    }
  }
  std::sort(vars.begin() + 1, vars.end());
  vars.erase(std::unique(vars.begin() + 1, vars.end()), vars.end());
  std::map<int, int> slot;
  for (size_t v = 0; v < vars.size(); ++v) slot[vars[v]] = 2 * v;
  const int n = 2 * static_cast<int>(vars.size());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  for (size_t v = 1; v < vars.size(); ++v) {
    if (free.count(vars[v])) continue;
    m.block<2, 2>(2 * v, 2 * v) +=
        MapPrior(p.map_std_m, map.segments()[vars[v]].Length()).inverse();
  }
  for (int s : sensors) {
    for (const auto& [j, wall] : p.terms[s].walls) {
      const auto at = slot.find(j);
      if (at == slot.end()) continue;
      m.block<2, 2>(at->second, at->second) += wall.d;
      r.segment<2>(at->second) -= wall.g;
    }
  }
  // The walls' own information (and priors), before the poses' share.
  const Eigen::VectorXd own = m.diagonal();
  for (int s : sensors) {
    const SensorTerms& t = p.terms[s];
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(3, n);
    for (const auto& [j, wall] : t.walls) {
      const auto at = slot.find(j);
      if (at != slot.end()) b.middleCols<2>(at->second) = wall.b;
    }
    m -= b.transpose() * t.h_inverse * b;
    r += b.transpose() * t.h_inverse * t.g;
  }
  // Wall k's own information with every other unknown eliminated: the
  // poses above, the other walls here (their Schur complement, by a
  // pseudo-inverse: a freed wall that alone fixes some pose direction
  // carries nothing to k, and leaves k testable).
  Eigen::VectorXd unit = Eigen::VectorXd::Ones(n);
  for (size_t v = 0; v < vars.size(); ++v) {
    const double d0 = own(2 * v), d1 = own(2 * v + 1);
    if (d0 > 0.0 && d1 > 0.0) unit(2 * v + 1) = std::sqrt(d0 / d1);
  }
  const Eigen::MatrixXd scaled = unit.asDiagonal() * m * unit.asDiagonal();
  const Eigen::VectorXd rs = unit.asDiagonal() * r;
  Eigen::Matrix2d info;
  Eigen::Vector2d rhs;
  EliminateAllButFirst(scaled, rs, &info, &rhs);
  WallEstimate estimate;
  // Against the information the wall had before the poses and the other
  // walls took their share: a wall that alone fixes a pose along its
  // normal keeps almost none (its offset and rotation both).
  const double before = std::max(own(0), unit(1) * unit(1) * own(1));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(info);
  if (!(eigen.eigenvalues()(0) >= kRelativeInformationFloor * before) ||
      !(before > 0.0)) {
    return estimate;
  }
  const Eigen::Matrix2d covariance_scaled = info.inverse();
  const Eigen::DiagonalMatrix<double, 2> u(unit(0), unit(1));
  estimate.value = u * (covariance_scaled * rhs);
  estimate.covariance = u * covariance_scaled * u;
  estimate.observable = estimate.value.allFinite();
  return estimate;
}

// The test of wall k's estimate against the map's std: chi-square(2).
void TestWall(const Problem& p, int k, const std::set<int>& free,
              const Map& map, WallAudit* audit) {
  const WallEstimate estimate = EstimateWall(p, k, free, map);
  audit->dof = 0;
  audit->suspect = false;
  if (!estimate.observable) {
    audit->reason =
        "its offset cannot be told from the poses of the sensors that see it "
        "(it alone fixes them along its normal)";
    return;
  }
  const Eigen::Matrix2d total =
      estimate.covariance + MapPrior(p.map_std_m, map.segments()[k].Length());
  audit->offset_m = estimate.value(0);
  audit->rotation_rad = estimate.value(1);
  audit->offset_std_m = std::sqrt(estimate.covariance(0, 0));
  audit->rotation_std_rad = std::sqrt(estimate.covariance(1, 1));
  audit->statistic = estimate.value.dot(total.ldlt().solve(estimate.value));
  audit->dof = 2;
  audit->p_value = internal::ChiSquareSurvival(audit->statistic, 2);
}

Problem BuildProblem(const MapIndex& index, const CalibrationSettings& settings,
                     const std::vector<AuditedSensor>& sensors,
                     const AuditOptions& options) {
  Problem p;
  p.map_std_m = MapStdOf(settings, index.map());
  for (size_t s = 0; s < sensors.size(); ++s) {
    MatchSensor(index, settings, sensors[s], static_cast<int>(s), &p.beams,
                &p.silent);
  }
  const size_t num_walls = index.map().segments().size();
  std::vector<std::vector<int>> on_wall(num_walls);
  for (size_t i = 0; i < p.beams.size(); ++i) {
    if (p.beams[i].wall >= 0) on_wall[p.beams[i].wall].push_back(i);
  }
  p.lines.resize(num_walls);
  p.sensors_of_wall.resize(num_walls);
  p.matched.resize(num_walls);
  for (size_t k = 0; k < num_walls; ++k) {
    p.matched[k] = static_cast<int>(on_wall[k].size());
    if (static_cast<int>(on_wall[k].size()) < options.min_beams) continue;
    // Beams within reach of the drawn wall (AuditOptions::max_offset_m).
    std::vector<int> near;
    for (int i : on_wall[k]) {
      const Beam& b = p.beams[i];
      if (std::abs(b.e) <= options.max_offset_m +
                               kTrimSigmas * std::hypot(1.0 / b.w, p.map_std_m))
        near.push_back(i);
    }
    if (static_cast<int>(near.size()) < options.min_beams) continue;
    // A wall drawn within max_offset_m at both ends is turned by at most
    // 2 max_offset_m / length; and the first-order model of a turned wall
    // (e = delta + phi s) holds within 1.4% only below 0.2 rad.
    const double length = index.map().segments()[k].Length();
    const double max_rotation =
        std::min(kSmallAngleRad, 2.0 * options.max_offset_m / length);
    p.lines[k] = FitWallLine(p.beams, near, options.min_beams, max_rotation);
    std::set<int> seen;
    for (int i : p.lines[k].members) {
      p.beams[i].member = true;
      seen.insert(p.beams[i].sensor);
    }
    p.sensors_of_wall[k].assign(seen.begin(), seen.end());
  }
  p.terms = Terms(p.beams, p.lines, static_cast<int>(sensors.size()));
  return p;
}

// Every wall with beams on it, tested: the most significant one below the
// level freed and the rest tested again (Baarda's data snooping), until
// none is; then each suspect's estimate with the other suspects free.
std::vector<WallAudit> TestWalls(const Problem& p, const MapIndex& index,
                                 const std::vector<bool>& tested,
                                 double test_level) {
  const Map& map = index.map();
  std::vector<WallAudit> audits;
  for (size_t k = 0; k < p.lines.size(); ++k) {
    if (p.matched[k] == 0) continue;
    WallAudit audit;
    audit.wall = static_cast<int>(k);
    audit.source = map.source(k);
    audit.segment = MapSegment(index, k);
    audit.beams =
        tested[k] ? static_cast<int>(p.lines[k].members.size()) : p.matched[k];
    audit.sensors = static_cast<int>(p.sensors_of_wall[k].size());
    const Eigen::Vector2d along =
        (audit.segment.b - audit.segment.a).normalized();
    audit.centre =
        0.5 * (audit.segment.a + audit.segment.b) + p.lines[k].centre * along;
    if (!tested[k]) audit.reason = p.lines[k].why_none;
    audits.push_back(audit);
  }
  std::set<int> free;
  for (;;) {
    int worst = -1;
    for (size_t a = 0; a < audits.size(); ++a) {
      const int k = audits[a].wall;
      if (!tested[k] || free.count(k)) continue;
      TestWall(p, k, free, map, &audits[a]);
      if (audits[a].dof > 0 && audits[a].p_value < test_level &&
          (worst < 0 || audits[a].statistic > audits[worst].statistic)) {
        worst = static_cast<int>(a);
      }
    }
    if (worst < 0) break;
    free.insert(audits[worst].wall);
  }
  for (size_t a = 0; a < audits.size(); ++a) {
    const int k = audits[a].wall;
    if (!free.count(k)) continue;
    std::set<int> others = free;
    others.erase(k);
    TestWall(p, k, others, map, &audits[a]);
    audits[a].suspect = audits[a].dof > 0 && audits[a].p_value < test_level;
    // The walls that freeing k left untold, but that were told without it.
    for (size_t b = 0; b < audits.size(); ++b) {
      const int w = audits[b].wall;
      if (w == k || !tested[w] || free.count(w) || audits[b].dof > 0) continue;
      if (EstimateWall(p, w, others, map).observable) {
        audits[a].confounded_with.push_back(w);
      }
    }
  }
  for (WallAudit& audit : audits) {
    if (audit.dof == 0) continue;
    char text[160];
    std::snprintf(text, sizeof(text),
                  "offset %.1f +- %.1f mm, rotation %.3f +- %.3f deg: p = %.3g",
                  audit.offset_m * 1e3, audit.offset_std_m * 1e3,
                  RadToDeg(audit.rotation_rad),
                  RadToDeg(audit.rotation_std_rad), audit.p_value);
    audit.reason = text;
    for (int j : audit.confounded_with) {
      const WallSource source = map.source(j);
      audit.reason +=
          "; or " +
          (source.where.empty() ? "wall " + std::to_string(j) : source.where) +
          " is off instead (the beams cannot tell which)";
    }
  }
  return audits;
}

// Per wall, the beams whose rays meet it first, and those of them that end
// beyond it by more than 3 stds of the range and the map: through it.
struct RayCounts {
  std::vector<int> beams, through;
};

RayCounts CountRays(const Problem& p, const MapIndex& index,
                    const std::vector<AuditedSensor>& sensors) {
  const size_t num_walls = index.map().segments().size();
  RayCounts counts{std::vector<int>(num_walls, 0),
                   std::vector<int>(num_walls, 0)};
  for (const Beam& beam : p.beams) {
    const RayHit hit = index.CastRay(beam.origin, beam.direction,
                                     sensors[beam.sensor].model.max_range_m);
    if (hit.segment < 0 || !std::isfinite(hit.range_m)) continue;
    ++counts.beams[hit.segment];
    if (beam.member && beam.wall == hit.segment) continue;
    if (beam.range > hit.range_m + RangeGate(beam, p.map_std_m))
      ++counts.through[hit.segment];
  }
  for (const Beam& beam : p.silent) {
    const SensorModel& model = sensors[beam.sensor].model;
    const RayHit hit =
        index.CastRay(beam.origin, beam.direction, model.max_range_m);
    if (hit.segment < 0 || !(hit.range_m < model.max_range_m) ||
        hit.range_m < model.min_range_m) {
      continue;
    }
    // A wall the model would detect there (of kWallReflectivity, at the
    // beam's incidence, as the simulator decides): its silence is a beam
    // through it. A grazing or far one's is not.
    const Segment& wall = index.map().segments()[hit.segment];
    const Eigen::Vector2d along = (wall.b - wall.a).normalized();
    const double incidence =
        std::abs(beam.direction.dot(Eigen::Vector2d(-along.y(), along.x())));
    if (!Detected(model, hit.range_m, incidence, kWallReflectivity)) continue;
    ++counts.beams[hit.segment];
    ++counts.through[hit.segment];
  }
  return counts;
}

std::vector<PhantomWall> Phantoms(const RayCounts& counts,
                                  const MapIndex& index,
                                  const AuditOptions& options,
                                  double test_level) {
  std::vector<PhantomWall> phantoms;
  for (size_t k = 0; k < counts.beams.size(); ++k) {
    if (counts.beams[k] < options.min_beams) continue;
    const double p_value = internal::BinomialSurvival(
        counts.through[k], counts.beams[k], options.through_wall_rate);
    if (!(p_value < test_level)) continue;
    PhantomWall phantom;
    phantom.wall = static_cast<int>(k);
    phantom.source = index.map().source(k);
    phantom.segment = MapSegment(index, k);
    phantom.beams = counts.beams[k];
    phantom.through = counts.through[k];
    phantom.p_value = p_value;
    phantoms.push_back(phantom);
  }
  return phantoms;
}

// Lines through the returns no wall explains (off every wall's line by
// more than 3 stds of the range and the map), by the point map's line
// extraction: min_beams of them in a line are a wall the map lacks, or a
// large object.
std::vector<MissingWall> Missing(const Problem& p, const MapIndex& index,
                                 const AuditOptions& options) {
  std::vector<Eigen::Vector2d> points;
  std::vector<int> sensor;
  for (const Beam& beam : p.beams) {
    if (beam.member || beam.distance <= RangeGate(beam, p.map_std_m)) continue;
    points.push_back(beam.end + index.origin());
    sensor.push_back(beam.sensor);
  }
  std::vector<MissingWall> missing;
  if (static_cast<int>(points.size()) < options.min_beams) return missing;
  PointMapOptions lines;
  lines.min_points = options.min_beams;
  PointMapStats stats;
  for (const Segment& segment : WallsFromPoints(points, lines, &stats)) {
    MissingWall wall;
    wall.segment = segment;
    std::set<int> seen;
    for (size_t i = 0; i < points.size(); ++i) {
      const SegmentPoint on = ClosestPointOnSegment(segment, points[i]);
      if ((on.point - points[i]).norm() > stats.tolerance_m) continue;
      ++wall.beams;
      seen.insert(sensor[i]);
    }
    wall.sensors = static_cast<int>(seen.size());
    if (wall.beams >= options.min_beams) missing.push_back(wall);
  }
  return missing;
}

// The sensors with beams on a suspect wall, or through a phantom one,
// calibrated again on the map without all of those walls.
std::vector<AuditRefit> Refit(const Calibrator& calibrator, const Problem& p,
                              const AuditResult& result,
                              const std::vector<AuditedSensor>& sensors) {
  const MapIndex& index = calibrator.index();
  std::vector<bool> drop(index.map().segments().size(), false);
  std::vector<std::set<int>> walls_of(sensors.size());
  for (const WallAudit& audit : result.walls) {
    if (!audit.suspect) continue;
    drop[audit.wall] = true;
    for (int s : p.sensors_of_wall[audit.wall]) walls_of[s].insert(audit.wall);
  }
  for (const PhantomWall& phantom : result.phantom_walls) {
    drop[phantom.wall] = true;
    for (const Beam& beam : p.beams) {
      const RayHit hit = index.CastRay(beam.origin, beam.direction, beam.range);
      if (hit.segment == phantom.wall)
        walls_of[beam.sensor].insert(hit.segment);
    }
  }
  std::vector<AuditRefit> refits;
  const Map reduced = index.map().Without(drop).Translated(index.origin());
  if (reduced.empty()) return refits;
  for (size_t s = 0; s < sensors.size(); ++s) {
    if (walls_of[s].empty()) continue;
    CalibrationSettings settings = calibrator.settings();
    settings.mirrored = sensors[s].mirrored;
    settings.progress = nullptr;
    InitialGuess guess;
    guess.x = sensors[s].pose.x();
    guess.y = sensors[s].pose.y();
    guess.theta_rad = sensors[s].pose.theta();
    AuditRefit refit;
    refit.name = sensors[s].name;
    refit.walls.assign(walls_of[s].begin(), walls_of[s].end());
    refit.before = sensors[s].pose;
    try {
      refit.fit = Calibrate(reduced, sensors[s].scans, sensors[s].model, guess,
                            settings);
    } catch (const InputError& e) {
      refit.error = e.what();
      refits.push_back(std::move(refit));
      continue;
    }
    refit.shift << refit.fit.pose.x() - refit.before.x(),
        refit.fit.pose.y() - refit.before.y(),
        NormalizeAngle(refit.fit.pose.theta() - refit.before.theta());
    refits.push_back(std::move(refit));
  }
  return refits;
}

}  // namespace

bool AuditOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (!(level > 0.0 && level < 1.0)) return fail("level must be in (0, 1)");
  if (!(through_wall_rate > 0.0 && through_wall_rate < 1.0))
    return fail("through_wall_rate must be in (0, 1)");
  if (min_beams < 3) return fail("min_beams must be at least 3");
  if (!(max_offset_m > 0.0 && std::isfinite(max_offset_m)))
    return fail("max_offset_m must be positive and finite");
  return true;
}

AuditResult AuditMap(const Calibrator& calibrator,
                     const std::vector<AuditedSensor>& sensors,
                     const AuditOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  const MapIndex& index = calibrator.index();
  const Problem p =
      BuildProblem(index, calibrator.settings(), sensors, options);
  const RayCounts rays = CountRays(p, index, sensors);
  AuditResult result;
  result.map_std_m = p.map_std_m;
  std::vector<bool> tested(p.lines.size(), false);
  for (size_t k = 0; k < p.lines.size(); ++k) {
    tested[k] = !p.lines[k].members.empty();
    result.tests += tested[k];
    result.tests += rays.beams[k] >= options.min_beams;
  }
  result.test_level = options.level / std::max(1, result.tests);
  result.walls = TestWalls(p, index, tested, result.test_level);
  // The walls' own variance tau^2 by the method of moments with inverse-
  // variance weights w = 1 / s^2 (DerSimonian and Laird 1986, with the mean
  // known to be 0): E[sum w offset^2] = n + tau^2 sum w. The surest walls
  // tell it best; one seen by a beam or two adds little.
  double q = 0.0, sum_w = 0.0;
  for (const WallAudit& w : result.walls) {
    if (w.dof == 0 || w.suspect || !(w.offset_std_m > 0.0) ||
        !std::isfinite(w.offset_std_m))
      continue;
    const double weight = 1.0 / (w.offset_std_m * w.offset_std_m);
    q += weight * w.offset_m * w.offset_m;
    sum_w += weight;
    ++result.estimated_from;
  }
  if (sum_w > 0.0) {
    result.map_std_estimate_m =
        std::sqrt(std::max(0.0, (q - result.estimated_from) / sum_w));
  }
  result.phantom_walls = Phantoms(rays, index, options, result.test_level);
  result.missing_walls = Missing(p, index, options);
  if (options.refit) {
    result.refits = Refit(calibrator, p, result, sensors);
  }
  return result;
}
}  // namespace lrfcal
