#include "core/map.h"

#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "core/file_io.h"
#include "core/internal/text_fields.h"
#include "core/internal/wall_builder.h"
#include "core/map_dxf.h"
#include "core/map_ros.h"

namespace lrfcal {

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
  internal::WallBuilder walls(file_name, warnings);
  bool first = true;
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
      if (std::abs(v[i]) > internal::kMaxCoordinateM) {
        reader.Fail(std::string(names[i]) + " = " + fields[i] +
                    " m is beyond 1e6 m: wrong units?");
      }
    }
    walls.Add({v[0], v[1]}, {v[2], v[3]},
              file_name + ":" + std::to_string(reader.line_number()));
  }
  return walls.Finish();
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
