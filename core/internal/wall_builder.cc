#include "core/internal/wall_builder.h"

#include <glog/logging.h>

#include <cstdio>

#include "core/error.h"
#include "core/internal/limits.h"

namespace lrfcal {
namespace internal {

WallBuilder::WallBuilder(std::string file_name,
                         std::vector<std::string>* warnings)
    : file_name_(std::move(file_name)), warnings_(warnings) {}

void WallBuilder::Warn(const std::string& where, const std::string& text) {
  if (warnings_ == nullptr) return;
  // A file of a million duplicates must not make a million warnings.
  if (warned_ == kMaxWarnings) {
    ++suppressed_;
    return;
  }
  ++warned_;
  warnings_->push_back(where + ": " + text);
}

namespace {

// A straight wall's tangents: its own direction at both ends.
CurveTangents Straight(const Segment& s) {
  const Eigen::Vector2d along = (s.b - s.a).normalized();
  return {along, along};
}

}  // namespace

void WallBuilder::Add(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const std::string& where, int line) {
  if (!Keep(a, b, where, line)) return;
  if (!tangents_.empty()) tangents_.push_back(Straight(segments_.back()));
}

void WallBuilder::AddChord(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const CurveTangents& tangents,
                           const std::string& where, int line) {
  const size_t before = segments_.size();
  if (!Keep(a, b, where, line)) return;
  if (tangents_.empty()) {
    for (size_t i = 0; i < before; ++i) {
      tangents_.push_back(Straight(segments_[i]));
    }
  }
  tangents_.push_back(tangents);
}

bool WallBuilder::Keep(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const std::string& where, int line) {
  CHECK(a.allFinite() && b.allFinite()) << where;
  const Segment s{a, b};
  if (!(s.Length() > 0.0)) {
    Warn(where, "zero-length wall skipped");
    return false;
  }
  // The same wall twice (either direction) would count double in e_pp.
  const Key key = {a.x(), a.y(), b.x(), b.y()};
  const Key reversed = {b.x(), b.y(), a.x(), a.y()};
  if (seen_.count(key) || seen_.count(reversed)) {
    Warn(where, "duplicate wall skipped");
    return false;
  }
  if (segments_.size() >= kMaxWalls) {
    throw InputError(where, 0,
                     "more than " + std::to_string(kMaxWalls) +
                         " walls: not a building plan (or one to split)");
  }
  seen_.insert(key);
  segments_.push_back(s);
  sources_.push_back({line, where});
  return true;
}

Map WallBuilder::Finish(const std::string& hint,
                        const std::string& units_hint) {
  if (suppressed_ > 0) {
    warnings_->push_back(file_name_ + ": " + std::to_string(suppressed_) +
                         " more warnings like these (not listed)");
  }
  if (segments_.empty()) {
    throw InputError(file_name_, 0, "map has no walls" + hint);
  }
  Map map(std::move(segments_), std::move(tangents_));
  map.set_sources(std::move(sources_));
  const Eigen::Vector2d span = map.bounds().max - map.bounds().min;
  if (span.maxCoeff() > kMaxExtentM) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "the walls span %.3g m by %.3g m, over the %.0f km of any "
                  "one site: wrong units?",
                  span.x(), span.y(), kMaxExtentM / 1e3);
    throw InputError(file_name_, 0, text + units_hint);
  }
  return map;
}

}  // namespace internal
}  // namespace lrfcal
