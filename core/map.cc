#include "core/map.h"

#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "core/internal/file_io.h"
#include "core/internal/limits.h"
#include "core/internal/map_dxf.h"
#include "core/internal/map_points.h"
#include "core/internal/map_ros.h"
#include "core/internal/text_fields.h"
#include "core/internal/wall_builder.h"

namespace lrfcal {
namespace {
constexpr double kNoHit = std::numeric_limits<double>::infinity();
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

Map::Map(std::vector<Segment> segments, std::vector<CurveTangents> tangents)
    : Map(std::move(segments)) {
  CHECK(tangents.empty() || tangents.size() == segments_.size())
      << tangents.size() << " tangents for " << segments_.size() << " walls";
  for (const CurveTangents& t : tangents) {
    CHECK(t.at_a.allFinite() && t.at_b.allFinite() &&
          std::abs(t.at_a.norm() - 1.0) < 1e-9 &&
          std::abs(t.at_b.norm() - 1.0) < 1e-9)
        << "curve tangents not unit";
  }
  tangents_ = std::move(tangents);
}

Eigen::Vector2d Map::NormalAt(int i, double t) const {
  CHECK(i >= 0 && static_cast<size_t>(i) < segments_.size()) << i;
  Eigen::Vector2d along = segments_[i].b - segments_[i].a;
  if (!tangents_.empty()) {
    const CurveTangents& c = tangents_[i];
    // Tangents within a half turn of each other (a chord spans less than
    // one): their blend never vanishes.
    const Eigen::Vector2d blend = (1.0 - t) * c.at_a + t * c.at_b;
    if (blend.squaredNorm() > 1e-12) along = blend;
  }
  along.normalize();
  return Eigen::Vector2d(-along.y(), along.x());
}

double RayRangeToSegment(const Segment& segment, const Eigen::Vector2d& origin,
                         const Eigen::Vector2d& direction) {
  const Eigen::Vector2d e = segment.b - segment.a;
  // Solve origin + r * direction = a + u * e for r > 0, u in [0, 1].
  const double denominator = direction.x() * e.y() - direction.y() * e.x();
  if (std::abs(denominator) < 1e-15) return kNoHit;  // parallel
  const Eigen::Vector2d w = segment.a - origin;
  const double r = (w.x() * e.y() - w.y() * e.x()) / denominator;
  const double u =
      (w.x() * direction.y() - w.y() * direction.x()) / denominator;
  return r > 0.0 && u >= 0.0 && u <= 1.0 ? r : kNoHit;
}

void Map::set_std_m(double std_m) {
  CHECK(std::isfinite(std_m) && std_m >= 0.0) << std_m;
  std_m_ = std_m;
}

WallSource Map::source(int i) const {
  CHECK(i >= 0 && i < static_cast<int>(segments_.size())) << i;
  return sources_.empty() ? WallSource() : sources_[i];
}

void Map::set_sources(std::vector<WallSource> sources) {
  CHECK(sources.empty() || sources.size() == segments_.size())
      << sources.size() << " sources for " << segments_.size() << " walls";
  sources_ = std::move(sources);
}

Map Map::Translated(const Eigen::Vector2d& offset) const {
  std::vector<Segment> moved = segments_;
  for (Segment& s : moved) {
    s.a += offset;
    s.b += offset;
  }
  Map map(std::move(moved), tangents_);
  map.std_m_ = std_m_;
  map.sources_ = sources_;
  return map;
}

Map Map::Without(const std::vector<bool>& drop) const {
  CHECK_EQ(drop.size(), segments_.size());
  std::vector<Segment> kept;
  std::vector<CurveTangents> tangents;
  std::vector<WallSource> sources;
  for (size_t i = 0; i < segments_.size(); ++i) {
    if (drop[i]) continue;
    kept.push_back(segments_[i]);
    if (!tangents_.empty()) tangents.push_back(tangents_[i]);
    if (!sources_.empty()) sources.push_back(sources_[i]);
  }
  Map map(std::move(kept), std::move(tangents));
  map.std_m_ = std_m_;
  map.sources_ = std::move(sources);
  return map;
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
  ClosestSoFar best(query);
  for (size_t i = 0; i < segments_.size(); ++i) {
    best.Offer(segments_[i], static_cast<int>(i));
  }
  return best.Result();
}

namespace {

// A first line without any number is a header. (One with some numbers is
// a wall with a typo: reported by ReadMapNumbers, not skipped.)
bool IsMapHeader(const std::vector<std::string>& fields) {
  double unused;
  return std::none_of(fields.begin(), fields.end(), [&](const std::string& f) {
    return internal::ParseDouble(f, &unused);
  });
}

// The numbers of the reader's line, which must have the 'columns' fields
// of the first data line ('first_data_line'): a wall's x1, y1, x2, y2 or
// a point's x, y, each within the coordinate limit.
void ReadMapNumbers(const internal::FieldReader& reader, int columns,
                    int first_data_line, double (&v)[4]) {
  const std::vector<std::string>& fields = reader.fields();
  if (static_cast<int>(fields.size()) != columns) {
    reader.Fail("expected " + std::to_string(columns) + " fields " +
                (columns == 4 ? "x1,y1,x2,y2" : "x,y (a map of points)") +
                " as on line " + std::to_string(first_data_line) + ", found " +
                std::to_string(fields.size()));
  }
  const char* wall_names[] = {"x1", "y1", "x2", "y2"};
  const char* point_names[] = {"x", "y"};
  for (int i = 0; i < columns; ++i) {
    const char* name = columns == 4 ? wall_names[i] : point_names[i];
    v[i] = reader.Finite(i, name);
    if (std::abs(v[i]) > internal::kMaxCoordinateM) {
      reader.Fail(std::string(name) + " = " + fields[i] +
                  " m is beyond 1e8 m: wrong units?");
    }
  }
}

// The walls of a map of points, made from them (map_points.h), with a
// warning that says how.
Map WallsOfPointMap(const std::vector<Eigen::Vector2d>& points,
                    const std::string& file_name,
                    internal::WallBuilder* walls) {
  PointMapStats stats;
  const std::vector<Segment> extracted =
      WallsFromPoints(points, PointMapOptions(), &stats);
  char summary[200];
  std::snprintf(summary, sizeof(summary),
                "%d points made %d walls (median spacing %.3g m, tolerance "
                "%.3g m, median gap bridged %.3g m)",
                stats.points, stats.walls, stats.spacing_m, stats.tolerance_m,
                stats.max_gap_m);
  walls->Warn(file_name, summary);
  if (stats.unexplained_points > 0 && stats.walls > 0) {
    walls->Warn(file_name, std::to_string(stats.unexplained_points) +
                               " points lie on no wall and were skipped");
  }
  for (size_t i = 0; i < extracted.size(); ++i) {
    walls->Add(extracted[i].a, extracted[i].b,
               file_name + ": extracted wall " + std::to_string(i + 1));
  }
  Map map =
      walls->Finish(": its " + std::to_string(stats.points) +
                    " points make no straight wall of " +
                    std::to_string(PointMapOptions().min_points) + " points");
  // The walls are fitted through points scattered about them by this much
  // (the tolerance is three times the median scatter, map_points.h).
  map.set_std_m(stats.tolerance_m / 3.0);
  return map;
}

}  // namespace

Map ParseMap(std::istream& in, const std::string& file_name,
             std::vector<std::string>* warnings) {
  internal::FieldReader reader(&in, file_name);
  internal::WallBuilder walls(file_name, warnings);
  // The first line with numbers says what the file holds: walls
  // "x1,y1,x2,y2", or points "x,y" (a map of points, made walls below).
  int columns = 0, first_data_line = 0;
  std::vector<Eigen::Vector2d> points;
  bool first = true;
  while (reader.Next()) {
    const std::vector<std::string>& fields = reader.fields();
    if (first) {
      first = false;
      if (IsMapHeader(fields)) continue;
    }
    if (columns == 0) {
      if (fields.size() != 2 && fields.size() != 4) {
        reader.Fail(
            "expected 4 fields x1,y1,x2,y2 (a wall) or 2 fields x,y "
            "(a map of points), found " +
            std::to_string(fields.size()));
      }
      columns = static_cast<int>(fields.size());
      first_data_line = reader.line_number();
    }
    double v[4];
    ReadMapNumbers(reader, columns, first_data_line, v);
    if (columns == 2) {
      if (points.size() >= internal::kMaxMapPoints) {
        reader.Fail("more than " + std::to_string(internal::kMaxMapPoints) +
                    " points: thin the cloud first (a point a centimetre "
                    "is plenty)");
      }
      points.emplace_back(v[0], v[1]);
      continue;
    }
    walls.Add({v[0], v[1]}, {v[2], v[3]},
              file_name + ":" + std::to_string(reader.line_number()),
              reader.line_number());
  }
  if (columns != 2) return walls.Finish();
  return WallsOfPointMap(points, file_name, &walls);
}

namespace {

// The extension of 'path' in lower case, without the dot ("" if none).
std::string Extension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return "";
  }
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(c));
  return ext;
}

}  // namespace

Map LoadMap(const std::string& path, std::vector<std::string>* warnings) {
  return LoadMap(path, MapLoadOptions(), warnings);
}

Map LoadMap(const std::string& path, const MapLoadOptions& options,
            std::vector<std::string>* warnings) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  const std::string ext = Extension(path);
  // Formats users may try that have a reader next door.
  if (ext == "pgm" || ext == "png") {
    throw InputError(path, 0,
                     "give the map_server .yaml file that names this image, "
                     "not the image");
  }
  if (ext == "dwg") {
    throw InputError(path, 0, "DWG is not read: save the drawing as DXF");
  }
  std::ifstream in;
  OpenForReading(path, "map file", &in);
  if (ext == "dxf") return ParseDxfMap(in, path, options.dxf, warnings);
  if (ext == "yaml" || ext == "yml") return ParseRosMap(in, path, warnings);
  return ParseMap(in, path, warnings);
}

}  // namespace lrfcal
