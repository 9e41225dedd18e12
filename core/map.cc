#include "core/map.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <tuple>

#include "core/error.h"
#include "core/internal/text_fields.h"

namespace lrfcal {
namespace {

// Coordinates beyond this are taken for a unit mistake (millimetres, or a
// corrupt file), not a building: 1000 km.
constexpr double kMaxCoordinateM = 1e6;

}  // namespace

SegmentPoint ClosestPointOnSegment(const Segment& segment,
                                   const Eigen::Vector2d& query) {
  const Eigen::Vector2d d = segment.b - segment.a;
  const double length_squared = d.squaredNorm();
  double t =
      length_squared > 0.0 ? (query - segment.a).dot(d) / length_squared : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return {segment.a + t * d, t};
}

Map::Map(std::vector<Segment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) return;
  bounds_.min = bounds_.max = segments_.front().a;
  for (const Segment& s : segments_) {
    CHECK(s.a.allFinite() && s.b.allFinite()) << "non-finite wall";
    CHECK_GT(s.Length(), 0.0) << "zero-length wall";
    bounds_.min = bounds_.min.cwiseMin(s.a).cwiseMin(s.b);
    bounds_.max = bounds_.max.cwiseMax(s.a).cwiseMax(s.b);
  }
}

double Map::TotalLength() const {
  double total = 0.0;
  for (const Segment& s : segments_) total += s.Length();
  return total;
}

SampledMap Map::Sample(double points_per_metre) const {
  CHECK_GT(points_per_metre, 0.0);
  SampledMap sampled;
  for (size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const int intervals =
        std::max(1, static_cast<int>(std::ceil(s.Length() * points_per_metre)));
    for (int k = 0; k <= intervals; ++k) {
      const double t = static_cast<double>(k) / intervals;
      sampled.points.push_back(s.a + t * (s.b - s.a));
      sampled.segment.push_back(static_cast<int>(i));
    }
  }
  return sampled;
}

ClosestPoint Map::FindClosest(const Eigen::Vector2d& query) const {
  ClosestPoint best;
  double best_squared = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < segments_.size(); ++i) {
    const SegmentPoint p = ClosestPointOnSegment(segments_[i], query);
    const double d2 = (p.point - query).squaredNorm();
    if (d2 < best_squared) {
      best_squared = d2;
      best.point = p.point;
      best.segment = static_cast<int>(i);
      best.interior = p.t > 0.0 && p.t < 1.0;
    }
  }
  if (best.segment >= 0) best.distance = std::sqrt(best_squared);
  return best;
}

Map ParseMap(std::istream& in, const std::string& file_name,
             std::vector<std::string>* warnings) {
  internal::FieldReader reader(&in, file_name);
  std::vector<Segment> segments;
  std::set<std::tuple<double, double, double, double>> seen;
  bool first = true;
  auto warn = [&](const std::string& text) {
    if (warnings != nullptr) {
      warnings->push_back(file_name + ":" +
                          std::to_string(reader.line_number()) + ": " + text);
    }
  };
  while (reader.Next()) {
    const std::vector<std::string>& fields = reader.fields();
    if (first) {
      first = false;
      // A first line without any number is a header. (One with some
      // numbers is a wall with a typo: reported below, not skipped.)
      double unused;
      if (std::none_of(fields.begin(), fields.end(), [&](const std::string& f) {
            return internal::ParseDouble(f, &unused);
          })) {
        continue;
      }
    }
    if (fields.size() != 4) {
      reader.Fail("expected 4 fields x1,y1,x2,y2, found " +
                  std::to_string(fields.size()));
    }
    const char* names[] = {"x1", "y1", "x2", "y2"};
    double v[4];
    for (int i = 0; i < 4; ++i) {
      v[i] = reader.Finite(i, names[i]);
      if (std::abs(v[i]) > kMaxCoordinateM) {
        reader.Fail(std::string(names[i]) + " = " + fields[i] +
                    " m is beyond 1e6 m: wrong units?");
      }
    }
    Segment s{{v[0], v[1]}, {v[2], v[3]}};
    if (!(s.Length() > 0.0)) {
      warn("zero-length wall skipped");
      continue;
    }
    // The same wall twice (either direction) would count double in e_pp.
    auto key = std::make_tuple(v[0], v[1], v[2], v[3]);
    auto reversed = std::make_tuple(v[2], v[3], v[0], v[1]);
    if (seen.count(key) || seen.count(reversed)) {
      warn("duplicate wall skipped");
      continue;
    }
    seen.insert(key);
    segments.push_back(s);
  }
  if (segments.empty()) {
    throw InputError(file_name, 0, "map has no walls");
  }
  return Map(std::move(segments));
}

Map LoadMap(const std::string& path, std::vector<std::string>* warnings) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open map file");
  return ParseMap(in, path, warnings);
}

}  // namespace lrfcal
