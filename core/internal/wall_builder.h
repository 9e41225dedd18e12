#ifndef LRFCAL_CORE_INTERNAL_WALL_BUILDER_H_
#define LRFCAL_CORE_INTERNAL_WALL_BUILDER_H_

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/map.h"

namespace lrfcal {
namespace internal {

// Coordinates beyond this are a corrupt file or a unit mistake, not a
// place: 100,000 km. A national grid's survey coordinates lie within it
// (UTM northings reach 1e7 m, Gauss-Krueger eastings with their zone
// prefix 6e7 m); MapIndex works near them in a local frame. Every map
// reader checks it, and so does every guess.
constexpr double kMaxCoordinateM = 1e8;
// Walls spanning more than this are a unit mistake (a plan drawn in
// millimetres and read as metres), not one site: 1000 km. Every map
// reader's WallBuilder::Finish checks it.
constexpr double kMaxExtentM = 1e6;

// Collects the walls a map reader finds, so that every format skips
// zero-length and duplicate walls the same way, with the same warnings.
class WallBuilder {
 public:
  // 'warnings' may be null.
  WallBuilder(std::string file_name, std::vector<std::string>* warnings);

  // Adds the wall a-b, or skips it with the warning "'where': zero-length
  // wall skipped" / "... duplicate wall skipped". 'where' is what the
  // reader names the wall by, e.g. "walls.csv:3", and 'line' its line in
  // the file (0: none): the wall's Map::source. CHECKs finite points (the
  // readers reject non-finite ones with an InputError first). Throws
  // InputError at 'where' beyond kMaxWalls walls.
  void Add(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
           const std::string& where, int line = 0);
  // The wall a-b as a chord of a curve with unit 'tangents' at a and b
  // (Map::NormalAt).
  void AddChord(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                const CurveTangents& tangents, const std::string& where,
                int line = 0);
  // Adds "'where': 'text'" to the warnings; after kMaxWarnings, only
  // counts them, and Finish adds one warning with the count.
  void Warn(const std::string& where, const std::string& text);

  static constexpr size_t kMaxWarnings = 100;

  size_t size() const { return segments_.size(); }

  // The map; throws InputError "map has no walls" (+ 'hint') when empty,
  // and "the walls span ... wrong units?" (+ 'units_hint', what the
  // reader knows of them) beyond kMaxExtentM.
  Map Finish(const std::string& hint = "", const std::string& units_hint = "");

 private:
  // Whether a-b is a new wall (not zero-length, not a duplicate: each
  // warned), added to segments_; throws beyond kMaxWalls.
  bool Keep(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
            const std::string& where, int line);

  std::string file_name_;
  std::vector<std::string>* warnings_;
  size_t warned_ = 0;
  size_t suppressed_ = 0;
  std::vector<Segment> segments_;
  // One a wall once a chord of a curve was added (straight walls' their
  // direction), else none: Map(segments, tangents).
  std::vector<CurveTangents> tangents_;
  std::vector<WallSource> sources_;  // one a wall
  // The walls' end points (x1, y1, x2, y2), hashed: a 10 MB drawing's
  // 120,000 walls took 8% of its reading in a tree's lookups.
  using Key = std::array<double, 4>;
  struct KeyHash {
    size_t operator()(const Key& k) const {
      // std::hash<double> gives 0.0 and -0.0, which compare equal, one hash.
      size_t h = 0;
      for (double v : k) h = h * 1000003u ^ std::hash<double>()(v);
      return h;
    }
  };
  std::unordered_set<Key, KeyHash> seen_;
};

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_WALL_BUILDER_H_
