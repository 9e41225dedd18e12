#include "core/internal/wall_builder.h"

#include <glog/logging.h>

#include "core/error.h"

namespace lrfcal {
namespace internal {

WallBuilder::WallBuilder(std::string file_name,
                         std::vector<std::string>* warnings)
    : file_name_(std::move(file_name)), warnings_(warnings) {}

void WallBuilder::Warn(const std::string& where, const std::string& text) {
  if (warnings_ != nullptr) warnings_->push_back(where + ": " + text);
}

void WallBuilder::Add(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const std::string& where) {
  CHECK(a.allFinite() && b.allFinite()) << where;
  const Segment s{a, b};
  if (!(s.Length() > 0.0)) {
    Warn(where, "zero-length wall skipped");
    return;
  }
  // The same wall twice (either direction) would count double in e_pp.
  const auto key = std::make_tuple(a.x(), a.y(), b.x(), b.y());
  const auto reversed = std::make_tuple(b.x(), b.y(), a.x(), a.y());
  if (seen_.count(key) || seen_.count(reversed)) {
    Warn(where, "duplicate wall skipped");
    return;
  }
  seen_.insert(key);
  segments_.push_back(s);
}

Map WallBuilder::Finish(const std::string& hint) {
  if (segments_.empty()) {
    throw InputError(file_name_, 0, "map has no walls" + hint);
  }
  return Map(std::move(segments_));
}

}  // namespace internal
}  // namespace lrfcal
