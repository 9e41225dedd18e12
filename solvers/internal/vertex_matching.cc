#include "solvers/internal/vertex_matching.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "core/internal/distance_field.h"
#include "solvers/internal/parallel.h"

namespace lrfcal {
namespace {

double Heading(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

// A scan feature to align: a point (vertex or segment end) and the line
// directions leaving it.
struct Anchor {
  Eigen::Vector2d point;
  std::vector<Eigen::Vector2d> directions;
};

// The pose putting 'scan_point' on 'map_point' with 'scan_direction' along
// 'map_direction'.
Pose2 Align(const Eigen::Vector2d& scan_point,
            const Eigen::Vector2d& scan_direction,
            const Eigen::Vector2d& map_point,
            const Eigen::Vector2d& map_direction) {
  const double theta = Heading(map_direction) - Heading(scan_direction);
  const Pose2 rotation(0.0, 0.0, theta);
  return Pose2(map_point - rotation * scan_point, theta);
}

// Mean of min(d^2, cap^2) over 'beams' at 'pose', d from the field.
double FieldScore(const std::vector<Eigen::Vector2d>& beams, const Pose2& pose,
                  const DistanceField& field) {
  const Eigen::Matrix2d r = pose.rotation();
  double sum = 0.0;
  for (const Eigen::Vector2d& p : beams) {
    const double d = field.Distance(r * p + pose.translation());
    sum += d * d;
  }
  return sum / beams.size();
}

// Forms every hypothesis of 'anchors' against 'map_vertices' (each scan
// direction against each map direction) and returns the best
// 'options.full_score_hypotheses' by a score on all beams, after pruning on
// the subsample. Deterministic: per-anchor outputs, ordered merge.
std::vector<Candidate> ScoreHypotheses(
    const std::vector<Anchor>& anchors, const std::vector<Vertex>& map_vertices,
    const std::vector<Eigen::Vector2d>& points, const DistanceField& field,
    const VertexMatchingOptions& options, const char* method, int* hypotheses) {
  const std::vector<Eigen::Vector2d> few =
      Subsample(points, options.prune_beams);
  std::vector<std::vector<Candidate>> per_anchor(anchors.size());
  ParallelFor(
      static_cast<int>(anchors.size()), options.num_threads, [&](int k) {
        const Anchor& anchor = anchors[k];
        for (const Vertex& m : map_vertices) {
          for (const Eigen::Vector2d& sd : anchor.directions) {
            for (const Eigen::Vector2d& md : {m.direction_a, m.direction_b}) {
              const Pose2 pose = Align(anchor.point, sd, m.point, md);
              per_anchor[k].push_back(
                  {pose, FieldScore(few, pose, field), method});
            }
          }
        }
      });
  std::vector<Candidate> all;
  for (auto& list : per_anchor) all.insert(all.end(), list.begin(), list.end());
  *hypotheses += static_cast<int>(all.size());
  // Pruning (the comment the issue asks for): the subsample score ranks all
  // hypotheses at 'prune_beams' lookups each; only the best
  // 'full_score_hypotheses' pay for every beam. A right hypothesis is off by
  // the line fits' error only, so it ranks near the top even on few beams.
  const size_t keep =
      std::min<size_t>(options.full_score_hypotheses, all.size());
  auto by_score = [](const Candidate& a, const Candidate& b) {
    return std::make_tuple(a.score, a.pose.x(), a.pose.y(), a.pose.theta()) <
           std::make_tuple(b.score, b.pose.x(), b.pose.y(), b.pose.theta());
  };
  std::partial_sort(all.begin(), all.begin() + keep, all.end(), by_score);
  all.resize(keep);
  for (Candidate& c : all) c.score = FieldScore(points, c.pose, field);
  std::sort(all.begin(), all.end(), by_score);
  return all;
}

// The features of the first step of the schedule (by default simulation's
// then the field's) that finds a vertex, or of the last; '*step_found' is
// set to the step that found one, and left as it was when none did.
ScanFeatures ScheduledFeatures(const std::vector<Eigen::Vector2d>& points,
                               const VertexMatchingOptions& options,
                               int* step_found) {
  const std::vector<FeatureOptions> schedule =
      options.schedule.empty()
          ? std::vector<FeatureOptions>{FeatureOptions::Simulation(),
                                        FeatureOptions::Field()}
          : options.schedule;
  ScanFeatures features;
  for (size_t step = 0; step < schedule.size(); ++step) {
    features = ExtractFeatures(points, schedule[step]);
    if (!features.vertices.empty()) {
      *step_found = static_cast<int>(step);
      break;
    }
  }
  return features;
}

// The field's cells: a fraction of the cap, so that the capped score
// still ranks hypotheses; at most about a million of them.
std::shared_ptr<const DistanceField> ScoringField(
    const MapIndex& index, const VertexMatchingOptions& options) {
  const Bounds b = index.map().bounds();
  const double area = (b.max.x() - b.min.x() + 2 * options.truncation_m) *
                      (b.max.y() - b.min.y() + 2 * options.truncation_m);
  const double resolution =
      std::max(options.truncation_m / 2.5, std::sqrt(area / 1e6));
  return index.Field(resolution, options.truncation_m);
}

// ICP from the 'options.icp_starts' distinct best of 'scored', each result
// keeping its start's method.
std::vector<Candidate> RefineByIcp(
    std::vector<Candidate> scored,
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const VertexMatchingOptions& options) {
  scored = SelectDistinct(std::move(scored), options.icp_starts, Separation());
  std::vector<Pose2> starts;
  for (const Candidate& c : scored) starts.push_back(c.pose);
  std::vector<Candidate> aligned = AlignIcpFromEach(
      points_sensor, index, starts, options.icp, options.icp_points,
      options.truncation_m, options.num_threads,
      scored.empty() ? "vertex" : scored.front().method);
  for (size_t i = 0; i < aligned.size(); ++i)
    aligned[i].method = scored[i].method;
  return aligned;
}

// Whether the best of 'candidates' scores at most 'good'.
bool SomeFitsWithin(const std::vector<Candidate>& candidates, double good) {
  return !candidates.empty() && std::min_element(
                                    candidates.begin(), candidates.end(),
                                    [](const Candidate& x, const Candidate& y) {
                                      return x.score < y.score;
                                    })->score <= good;
}

// The extremes method: each segment end, with the direction into its
// segment, against each map vertex's two walls.
std::vector<Anchor> SegmentEndAnchors(const ScanFeatures& features) {
  std::vector<Anchor> anchors;
  for (const LineSegment& s : features.segments) {
    const Eigen::Vector2d along = (s.b - s.a).normalized();
    anchors.push_back({s.a, {along}});
    anchors.push_back({s.b, {-along}});
  }
  return anchors;
}

}  // namespace

bool VertexMatchingOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* text) {
    if (error != nullptr) *error = text;
    return false;
  };
  for (const FeatureOptions& f : schedule) {
    if (!f.IsValid(error)) return false;
  }
  if (!(min_map_vertex_angle_rad > 0.0 &&
        min_map_vertex_angle_rad < M_PI / 2)) {
    return fail("min_map_vertex_angle_rad must be in (0, pi/2)");
  }
  if (prune_beams < 3) return fail("prune_beams must be >= 3");
  if (full_score_hypotheses < 1)
    return fail("full_score_hypotheses must be >= 1");
  if (icp_starts < 1) return fail("icp_starts must be >= 1");
  if (max_candidates < 1) return fail("max_candidates must be >= 1");
  if (!(good_fit_sigmas > 0.0)) return fail("good_fit_sigmas must be positive");
  if (!(sigma_m > 0.0)) return fail("sigma_m must be positive");
  if (!(truncation_m > 0.0)) return fail("truncation_m must be positive");
  if (num_threads < 0) return fail("num_threads must be >= 0");
  return icp.IsValid(error);
}

VertexMatchingResult MatchVertices(
    const std::vector<Eigen::Vector2d>& points_sensor, const MapIndex& index,
    const VertexMatchingOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  VertexMatchingResult result;
  const std::vector<Vertex> map_vertices =
      MapVertices(index.map(), options.min_map_vertex_angle_rad);
  result.map_vertices = static_cast<int>(map_vertices.size());
  if (map_vertices.empty() || points_sensor.size() < 3) return result;

  const ScanFeatures features =
      ScheduledFeatures(points_sensor, options, &result.schedule_step);
  result.scan_vertices = static_cast<int>(features.vertices.size());
  const std::shared_ptr<const DistanceField> shared_field =
      ScoringField(index, options);
  const DistanceField& field = *shared_field;

  std::vector<Candidate> hypotheses;
  if (!features.vertices.empty()) {
    std::vector<Anchor> anchors;
    for (const Vertex& v : features.vertices) {
      anchors.push_back({v.point, {v.direction_a, v.direction_b}});
    }
    hypotheses = ScoreHypotheses(anchors, map_vertices, points_sensor, field,
                                 options, "vertex", &result.hypotheses);
  }
  const double good = std::pow(options.good_fit_sigmas * options.sigma_m, 2);
  std::vector<Candidate> candidates =
      RefineByIcp(hypotheses, points_sensor, index, options);
  if (!SomeFitsWithin(candidates, good)) {
    result.used_extremes = true;
    const std::vector<Candidate> extremes =
        RefineByIcp(ScoreHypotheses(SegmentEndAnchors(features), map_vertices,
                                    points_sensor, field, options, "extremes",
                                    &result.hypotheses),
                    points_sensor, index, options);
    candidates.insert(candidates.end(), extremes.begin(), extremes.end());
  }
  result.candidates = SelectDistinct(std::move(candidates),
                                     options.max_candidates, Separation());
  return result;
}

}  // namespace lrfcal
