#ifndef LRFCAL_CORE_INTERNAL_WALL_BUILDER_H_
#define LRFCAL_CORE_INTERNAL_WALL_BUILDER_H_

#include <Eigen/Core>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/map.h"

namespace lrfcal {
namespace internal {

// Coordinates beyond this are taken for a unit mistake (millimetres, or a
// corrupt file), not a building: 1000 km. Every map reader checks it.
constexpr double kMaxCoordinateM = 1e6;

// Collects the walls a map reader finds, so that every format skips
// zero-length and duplicate walls the same way, with the same warnings.
class WallBuilder {
 public:
  // 'warnings' may be null.
  WallBuilder(std::string file_name, std::vector<std::string>* warnings);

  // Adds the wall a-b, or skips it with the warning "'where': zero-length
  // wall skipped" / "... duplicate wall skipped". 'where' is what the
  // reader names the wall by, e.g. "walls.csv:3". CHECKs finite points (the
  // readers reject non-finite ones with an InputError first). Throws
  // InputError at 'where' beyond kMaxWalls walls.
  void Add(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
           const std::string& where);
  // Adds "'where': 'text'" to the warnings; after kMaxWarnings, only
  // counts them, and Finish adds one warning with the count.
  void Warn(const std::string& where, const std::string& text);

  static constexpr size_t kMaxWarnings = 100;

  size_t size() const { return segments_.size(); }

  // The map; throws InputError "map has no walls" (+ 'hint') when empty.
  Map Finish(const std::string& hint = "");

 private:
  std::string file_name_;
  std::vector<std::string>* warnings_;
  size_t warned_ = 0;
  size_t suppressed_ = 0;
  std::vector<Segment> segments_;
  std::set<std::tuple<double, double, double, double>> seen_;
};

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_WALL_BUILDER_H_
